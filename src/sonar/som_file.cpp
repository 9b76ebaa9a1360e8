#include "yamabico_rl/sonar/som_file.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "yamabico_rl/common/atomic_file.h"

namespace yamabico_rl {
namespace sonar {

namespace {

std::uint64_t fnv1a64(const char* data, std::size_t size) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 0x100000001b3ULL;
  }
  return h;
}

// Shortest text that reads back as exactly the same double, independent of the C locale.
std::string formatDouble(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = '_';
  return s;
}

class Parser {
 public:
  explicit Parser(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw SomFileError("SOM map '" + source_ + "': " + what);
  }
  [[noreturn]] void failAt(std::size_t line, const std::string& what) const {
    fail("line " + std::to_string(line) + ": " + what);
  }

  double parseDouble(const std::string& s, std::size_t line, const std::string& what) const {
    double v = 0.0;
    const char* b = s.data();
    const char* e = b + s.size();
    const auto res = std::from_chars(b, e, v);
    if (res.ec != std::errc() || res.ptr != e) failAt(line, what + " '" + s + "' is not a number");
    if (!std::isfinite(v)) failAt(line, what + " '" + s + "' is not finite");
    return v;
  }

  long long parseInt(const std::string& s, std::size_t line, const std::string& what) const {
    long long v = 0;
    const char* b = s.data();
    const char* e = b + s.size();
    const auto res = std::from_chars(b, e, v);
    if (res.ec != std::errc() || res.ptr != e) failAt(line, what + " '" + s + "' is not an integer");
    return v;
  }

 private:
  std::string source_;
};

std::vector<std::string> splitWords(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream is(line);
  std::string w;
  while (is >> w) out.push_back(w);
  return out;
}

}  // namespace

std::string somMapToString(const KohonenMap& map, const SomFileInfo& info) {
  std::ostringstream os;
  os << kSomFileMagic << ' ' << kSomFileVersion << '\n';
  os << "# Kohonen map of the yamabico_rl sonar quantizer; format: docs/SOM.md. Do not edit: checksummed.\n";
  os << "inputs " << map.inputs() << '\n';
  os << "cols " << map.cols() << '\n';
  os << "rows " << map.rows() << '\n';
  os << "topology " << topologyName(map.topology()) << '\n';
  os << "max_range " << formatDouble(map.maxRange()) << '\n';
  os << "samples " << info.samples << '\n';
  os << "updates " << info.updates << '\n';
  os << "seed " << info.seed << '\n';
  os << "epochs " << info.epochs << '\n';
  os << "near_threshold " << formatDouble(info.near_threshold) << '\n';
  os << "quantization_error " << formatDouble(info.quantization_error) << '\n';
  os << "topographic_error " << formatDouble(info.topographic_error) << '\n';
  os << "data " << oneLine(info.data) << '\n';
  os << "weights " << map.nodeCount() << '\n';
  const Eigen::MatrixXd w = map.weights();
  for (int n = 0; n < map.nodeCount(); ++n) {
    for (int d = 0; d < map.inputs(); ++d) os << (d ? " " : "") << formatDouble(w(n, d));
    os << '\n';
  }
  os << "end\n";
  std::string body = os.str();
  char sum[32];
  std::snprintf(sum, sizeof(sum), "%016llx", static_cast<unsigned long long>(fnv1a64(body.data(), body.size())));
  body += "checksum ";
  body += sum;
  body += '\n';
  return body;
}

KohonenMap somMapFromString(const std::string& text, const std::string& source, const SomExpectation& expect,
                            SomFileInfo* info_out) {
  const Parser p(source);
  if (text.empty()) p.fail("the file is empty");

  // Magic first, so that a file of another kind gets a clear message rather than a checksum error.
  const std::string first = text.substr(0, text.find('\n'));
  const auto magic = splitWords(first);
  if (magic.empty() || magic[0] != kSomFileMagic)
    p.fail(std::string("not a map file (the first line must be '") + kSomFileMagic + " <version>')");
  if (magic.size() != 2) p.failAt(1, "expected '" + std::string(kSomFileMagic) + " <version>'");
  const long long version = p.parseInt(magic[1], 1, "version");
  if (version != kSomFileVersion)
    p.fail("format version " + magic[1] + " is not supported (this build reads version " +
           std::to_string(kSomFileVersion) + ")");

  // The checksum line closes the file; everything before it is covered.
  std::size_t pos = text.rfind("\nchecksum ");
  if (pos == std::string::npos) p.fail("truncated or corrupt: no 'checksum' line at the end");
  const std::size_t body_end = pos + 1;
  std::string sum_line = text.substr(body_end);
  while (!sum_line.empty() && (sum_line.back() == '\n' || sum_line.back() == '\r')) sum_line.pop_back();
  const auto sum_words = splitWords(sum_line);
  if (sum_words.size() != 2 || sum_words[1].size() != 16) p.fail("malformed checksum line '" + sum_line + "'");
  char expected[32];
  std::snprintf(expected, sizeof(expected), "%016llx",
                static_cast<unsigned long long>(fnv1a64(text.data(), body_end)));
  if (sum_words[1] != expected)
    p.fail("checksum mismatch (file says " + sum_words[1] + ", content gives " + expected +
           "): the file is corrupt, truncated or was edited");

  std::istringstream is(text.substr(0, body_end));
  std::string line;
  std::size_t line_no = 0;
  std::map<std::string, std::pair<std::string, std::size_t>> header;
  long long weights_count = -1;
  while (std::getline(is, line)) {
    ++line_no;
    if (line_no == 1) continue;  // magic
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const auto space = line.find(' ');
    const std::string key = line.substr(0, space);
    const std::string value = space == std::string::npos ? "" : line.substr(space + 1);
    if (key == "weights") {
      weights_count = p.parseInt(value, line_no, "weights count");
      break;
    }
    if (header.count(key)) p.failAt(line_no, "duplicate key '" + key + "'");
    header[key] = {value, line_no};
  }
  if (weights_count < 0) p.fail("no 'weights' line");

  auto req = [&](const std::string& key) -> const std::pair<std::string, std::size_t>& {
    const auto it = header.find(key);
    if (it == header.end()) p.fail("missing key '" + key + "'");
    return it->second;
  };
  static const char* known[] = {"inputs", "cols", "rows", "topology", "max_range", "samples", "updates",
                                "seed", "epochs", "near_threshold", "quantization_error", "topographic_error",
                                "data"};
  for (const auto& kv : header) {
    bool ok = false;
    for (const char* k : known) ok = ok || kv.first == k;
    if (!ok) p.failAt(kv.second.second, "unknown key '" + kv.first + "'");
  }

  const long long inputs = p.parseInt(req("inputs").first, req("inputs").second, "inputs");
  const long long cols = p.parseInt(req("cols").first, req("cols").second, "cols");
  const long long rows = p.parseInt(req("rows").first, req("rows").second, "rows");
  const double max_range = p.parseDouble(req("max_range").first, req("max_range").second, "max_range");
  Topology topology;
  try {
    topology = parseTopology(req("topology").first);
  } catch (const std::exception& e) {
    p.failAt(req("topology").second, e.what());
  }
  if (inputs < 1 || inputs > 1000) p.fail("inputs " + std::to_string(inputs) + " is not in 1..1000");
  if (cols < 1 || rows < 1 || cols * rows > 1000000)
    p.fail("grid " + std::to_string(cols) + "x" + std::to_string(rows) + " is not a valid size");
  if (!(max_range > 0.0)) p.fail("max_range must be > 0");
  if (weights_count != cols * rows)
    p.fail("'weights " + std::to_string(weights_count) + "' does not match the grid " + std::to_string(cols) + "x" +
           std::to_string(rows));

  if (expect.inputs > 0 && inputs != expect.inputs)
    p.fail("the map has " + std::to_string(inputs) + " inputs, " + std::to_string(expect.inputs) + " are needed");
  if (expect.nodes > 0 && cols * rows != expect.nodes)
    p.fail("the map has " + std::to_string(cols * rows) + " nodes (" + std::to_string(cols) + "x" +
           std::to_string(rows) + "), " + std::to_string(expect.nodes) + " are needed");
  if (expect.max_range > 0.0 && std::abs(max_range - expect.max_range) > 1e-6)
    p.fail("the map was trained for a sonar range of " + formatDouble(max_range) + " m, the sonar reads up to " +
           formatDouble(expect.max_range) + " m");

  KohonenMap map(static_cast<int>(cols), static_cast<int>(rows), topology, static_cast<int>(inputs), max_range);
  Eigen::MatrixXd w(map.nodeCount(), map.inputs());
  for (int n = 0; n < map.nodeCount(); ++n) {
    if (!std::getline(is, line)) p.fail("truncated: " + std::to_string(n) + " of " + std::to_string(map.nodeCount()) + " weight lines");
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto words = splitWords(line);
    if (static_cast<long long>(words.size()) != inputs)
      p.failAt(line_no, "node " + std::to_string(n) + " has " + std::to_string(words.size()) + " weights, expected " +
                            std::to_string(inputs));
    for (int d = 0; d < map.inputs(); ++d) w(n, d) = p.parseDouble(words[d], line_no, "weight");
  }
  if (!std::getline(is, line) || (++line_no, line != "end")) p.failAt(line_no, "expected 'end' after the weights");
  while (std::getline(is, line)) {
    ++line_no;
    if (!line.empty()) p.failAt(line_no, "unexpected content after 'end'");
  }
  map.setWeights(w);

  if (info_out) {
    SomFileInfo info;
    auto opt = [&](const char* key) -> const std::pair<std::string, std::size_t>* {
      const auto it = header.find(key);
      return it == header.end() ? nullptr : &it->second;
    };
    if (auto v = opt("samples")) info.samples = static_cast<std::uint64_t>(p.parseInt(v->first, v->second, "samples"));
    if (auto v = opt("updates")) info.updates = static_cast<std::uint64_t>(p.parseInt(v->first, v->second, "updates"));
    if (auto v = opt("seed")) info.seed = p.parseInt(v->first, v->second, "seed");
    if (auto v = opt("epochs")) info.epochs = static_cast<int>(p.parseInt(v->first, v->second, "epochs"));
    if (auto v = opt("near_threshold")) info.near_threshold = p.parseDouble(v->first, v->second, "near_threshold");
    if (auto v = opt("quantization_error"))
      info.quantization_error = p.parseDouble(v->first, v->second, "quantization_error");
    if (auto v = opt("topographic_error"))
      info.topographic_error = p.parseDouble(v->first, v->second, "topographic_error");
    if (auto v = opt("data")) info.data = v->first;
    *info_out = info;
  }
  return map;
}

void saveSomMap(const std::string& path, const KohonenMap& map, const SomFileInfo& info) {
  try {
    writeFileAtomically(path, somMapToString(map, info));
  } catch (const std::runtime_error& e) {
    throw SomFileError(std::string("cannot save SOM map: ") + e.what());
  }
}

KohonenMap loadSomMap(const std::string& path, const SomExpectation& expect, SomFileInfo* info) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw SomFileError("SOM map '" + path + "': is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SomFileError("SOM map '" + path + "': cannot open the file (does it exist?)");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw SomFileError("SOM map '" + path + "': read error");
  return somMapFromString(ss.str(), path, expect, info);
}

}  // namespace sonar
}  // namespace yamabico_rl
