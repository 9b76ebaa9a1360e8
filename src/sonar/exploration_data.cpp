#include "yamabico_rl/sonar/exploration_data.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "yamabico_rl/common/atomic_file.h"
#include "yamabico_rl/sonar/sonar_state.h"

namespace yamabico_rl {
namespace sonar {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream is(line);
  while (std::getline(is, field, ',')) out.push_back(trim(field));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

bool parseValue(const std::string& s, double& v) {
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = b + s.size();
  if (*b == '+') ++b;
  const auto res = std::from_chars(b, e, v);
  return res.ec == std::errc() && res.ptr == e;
}

std::string formatDouble(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

}  // namespace

SampleMatrix readSonarCsv(const std::string& path, bool* cut_short) {
  if (cut_short) *cut_short = false;
  std::ifstream in(path);
  if (!in) throw DataError("data '" + path + "': cannot open the file (does it exist?)");
  std::string line;
  std::size_t line_no = 0;
  std::vector<int> columns;
  std::size_t width = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!trim(line).empty()) break;
  }
  if (trim(line).empty()) throw DataError("data '" + path + "': the file is empty (expected a header d0,...,d6)");
  const auto header = splitCsv(line);
  width = header.size();
  for (int i = 0; i < kFrontSonars; ++i) {
    const std::string name = "d" + std::to_string(i);
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == name) columns.push_back(static_cast<int>(c));
  }
  if (static_cast<int>(columns.size()) != kFrontSonars) {
    double probe;
    if (!header.empty() && parseValue(header[0], probe))
      throw DataError("data '" + path + "': line 1 is numbers, expected a header row d0,...,d6");
    if (header.size() != static_cast<std::size_t>(kFrontSonars))
      throw DataError("data '" + path + "': the header names no columns d0 .. d6 and has " +
                      std::to_string(header.size()) + " columns instead of 7");
    columns.clear();
    for (int i = 0; i < kFrontSonars; ++i) columns.push_back(i);
  }

  std::vector<double> values;
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    // getline sets eof when the file ends without a newline: a recording cut short mid-row. A cut
    // inside the last number can still parse ("0.", "4.9"), so with cut_short the line is left out
    // whether or not it parses.
    const bool unterminated = in.eof();
    if (unterminated && cut_short) {
      *cut_short = true;
      break;
    }
    const char* hint = unterminated ? " (the last line, without a newline: cut short?)" : "";
    const auto fields = splitCsv(line);
    if (fields.size() != width)
      throw DataError("data '" + path + "': line " + std::to_string(line_no) + " has " +
                      std::to_string(fields.size()) + " fields, the header has " + std::to_string(width) + hint);
    for (int i = 0; i < kFrontSonars; ++i) {
      double v;
      const std::string& f = fields[static_cast<std::size_t>(columns[i])];
      if (!parseValue(f, v))
        throw DataError("data '" + path + "': line " + std::to_string(line_no) + ", column d" + std::to_string(i) +
                        ": '" + f + "' is not a number" + hint);
      values.push_back(v);
    }
    ++rows;
  }
  if (in.bad()) throw DataError("data '" + path + "': read error");
  SampleMatrix m(static_cast<Eigen::Index>(rows), kFrontSonars);
  for (std::size_t r = 0; r < rows; ++r)
    for (int c = 0; c < kFrontSonars; ++c) m(static_cast<Eigen::Index>(r), c) = values[r * kFrontSonars + c];
  return m;
}

void writeSonarCsv(const std::string& path, const SampleMatrix& ranges) {
  if (ranges.cols() != kFrontSonars) throw DataError("data '" + path + "': expected 7 columns to write");
  std::string out = "d0,d1,d2,d3,d4,d5,d6\n";
  out.reserve(static_cast<std::size_t>(ranges.rows()) * 7 * 8 + out.size());
  for (Eigen::Index r = 0; r < ranges.rows(); ++r) {
    for (int c = 0; c < kFrontSonars; ++c) {
      if (c) out += ',';
      out += formatDouble(ranges(r, c));
    }
    out += '\n';
  }
  try {
    writeFileAtomically(path, out);
  } catch (const std::runtime_error& e) {
    throw DataError(e.what());
  }
}

FarZoneSamples selectFarZone(const SampleMatrix& ranges, double near_threshold, double max_range) {
  if (ranges.cols() != kFrontSonars) throw DataError("exploration data: expected 7 columns");
  FarZoneSamples out;
  out.rows = static_cast<std::uint64_t>(ranges.rows());
  std::vector<Readings> kept;
  kept.reserve(static_cast<std::size_t>(ranges.rows()));
  for (Eigen::Index r = 0; r < ranges.rows(); ++r) {
    const Readings rd = applyReadingRules(ranges.row(r).data(), near_threshold, max_range);
    if (rd.invalid) {
      ++out.invalid;
    } else if (rd.occupied) {
      ++out.near;
    } else {
      if (rd.clamped) ++out.clamped;
      kept.push_back(rd);
    }
  }
  out.normalised.resize(static_cast<Eigen::Index>(kept.size()), kFrontSonars);
  for (std::size_t i = 0; i < kept.size(); ++i)
    for (int c = 0; c < kFrontSonars; ++c) out.normalised(static_cast<Eigen::Index>(i), c) = kept[i].used[c] / max_range;
  return out;
}

}  // namespace sonar
}  // namespace yamabico_rl
