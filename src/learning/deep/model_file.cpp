#include "yamabico_rl/learning/deep/model_file.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "yamabico_rl/common/atomic_file.h"
#include "yamabico_rl/learning/policy.h"
#include "yamabico_rl/learning/state_space.h"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the model file stores little-endian float32");

namespace yamabico_rl {
namespace learning {
namespace deep {

namespace {
constexpr const char* kMagic = "yamabico_deep_model";
constexpr const char* kChecksum = "checksum ";

std::string fmt(float v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.9g", static_cast<double>(v));
  return buf;
}

void putLayer(std::ostringstream& os, const DenseLayer& l) { os << "layer " << l.in << " " << l.out << "\n"; }

void putWeights(std::string& out, const DenseLayer& l) {
  out.append(reinterpret_cast<const char*>(l.w.data()), l.w.size() * sizeof(float));
  out.append(reinterpret_cast<const char*>(l.b.data()), l.b.size() * sizeof(float));
}

/** A cursor over the file's bytes that throws ModelError naming the file. */
class Reader {
 public:
  Reader(const std::string& bytes, size_t end, std::string source) : s_(bytes), end_(end), source_(std::move(source)) {}
  [[noreturn]] void fail(const std::string& what) const { throw ModelError(source_ + ": " + what); }
  std::string line(const char* what) {
    const size_t nl = s_.find('\n', pos_);
    if (nl == std::string::npos || nl >= end_) fail(std::string("ends before ") + what);
    std::string l = s_.substr(pos_, nl - pos_);
    pos_ = nl + 1;
    return l;
  }
  /** The line's words after `key`, which must be its first word. */
  std::istringstream keyed(const std::string& key) {
    const std::string l = line(("the '" + key + "' line").c_str());
    std::istringstream is(l);
    std::string k;
    is >> k;
    if (k != key) fail("expected a '" + key + "' line, found '" + l.substr(0, 60) + "'");
    return is;
  }
  std::string bytes(size_t n, const char* what) {
    if (n > end_ - pos_) fail(std::string("ends inside ") + what);
    std::string b = s_.substr(pos_, n);
    pos_ += n;
    return b;
  }
  size_t pos() const { return pos_; }

 private:
  const std::string& s_;
  size_t end_;
  std::string source_;
  size_t pos_ = 0;
};

template <class T>
T number(std::istringstream& is, Reader& r, const char* what) {
  T v{};
  if (!(is >> v)) r.fail(std::string("malformed ") + what);
  return v;
}
}  // namespace

std::string encodeModel(const DeepModel& m) {
  const std::string shape = m.net.shapeError(m.layout.size(), kNumActions);
  if (!shape.empty()) throw ModelError("cannot save a model whose network does not fit its layout: " + shape);
  std::ostringstream os;
  os << kMagic << " " << kModelVersion << "\n";
  os << "actions " << kNumActions << "\n";
  os << "layout " << m.layout.size() << "\n";
  for (int i = 0; i < m.layout.size(); ++i) {
    const size_t k = static_cast<size_t>(i);
    os << m.layout.names[k] << " " << fmt(m.layout.offset[k]) << " " << fmt(m.layout.scale[k]) << "\n";
  }
  os << "network " << (m.net.dueling ? 1 : 0) << " " << m.net.hidden.size() << "\n";
  for (const DenseLayer& l : m.net.hidden) putLayer(os, l);
  putLayer(os, m.net.head);
  if (m.net.dueling) putLayer(os, m.net.value);
  os << "config " << m.config_yaml.size() << "\n" << m.config_yaml << "\n";
  os << "weights " << m.net.parameterCount() << "\n";
  std::string out = os.str();
  for (const DenseLayer& l : m.net.hidden) putWeights(out, l);
  putWeights(out, m.net.head);
  if (m.net.dueling) putWeights(out, m.net.value);
  out += "\n";
  out += kChecksum + contentHash(out) + "\n";
  return out;
}

DeepModel decodeModel(const std::string& bytes, const std::string& source) {
  // The checksum line first: nothing is parsed from a file cut short or changed.
  const std::string hint = " (a truncated or corrupted model file; train or copy it again)";
  if (bytes.size() < 2 || bytes.back() != '\n') {
    throw ModelError(source + ": does not end with its checksum line" + hint);
  }
  const size_t last = bytes.rfind('\n', bytes.size() - 2);
  const size_t body = last == std::string::npos ? 0 : last + 1;
  const std::string tail = bytes.substr(body, bytes.size() - 1 - body);
  if (tail.compare(0, std::strlen(kChecksum), kChecksum) != 0) {
    throw ModelError(source + ": does not end with its checksum line" + hint);
  }
  const std::string want = tail.substr(std::strlen(kChecksum));
  const std::string have = contentHash(bytes.substr(0, body));
  if (want != have) throw ModelError(source + ": checksum mismatch (file says " + want + ", content is " + have + ")" + hint);

  Reader r(bytes, body, source);
  {
    std::istringstream is = r.keyed(kMagic);
    const int version = number<int>(is, r, "version");
    if (version != kModelVersion) r.fail("model file version " + std::to_string(version) + ", this build reads " + std::to_string(kModelVersion));
  }
  {
    std::istringstream is = r.keyed("actions");
    const int a = number<int>(is, r, "action count");
    if (a != kNumActions) r.fail("a model of " + std::to_string(a) + " actions; the robot has " + std::to_string(kNumActions));
  }
  DeepModel m;
  std::istringstream ls = r.keyed("layout");
  const long long n = number<long long>(ls, r, "layout size");
  if (n < 1 || n > 10000000) r.fail("layout size " + std::to_string(n) + " out of range");
  for (long long i = 0; i < n; ++i) {
    std::istringstream is(r.line("the end of the layout"));
    std::string name;
    float off = 0, sc = 0;
    if (!(is >> name >> off >> sc) || !std::isfinite(off) || !std::isfinite(sc) || sc == 0.0f) {
      r.fail("malformed layout entry " + std::to_string(i));
    }
    m.layout.add(name, off, sc);
  }
  std::istringstream ns = r.keyed("network");
  const int dueling = number<int>(ns, r, "network line");
  const long long hidden = number<long long>(ns, r, "network line");
  if ((dueling != 0 && dueling != 1) || hidden < 0 || hidden > 64) r.fail("malformed network line");
  m.net.dueling = dueling == 1;
  auto layer = [&](DenseLayer& l) {
    std::istringstream is = r.keyed("layer");
    l.in = number<int>(is, r, "layer line");
    l.out = number<int>(is, r, "layer line");
    if (l.in < 1 || l.out < 1 || static_cast<long long>(l.in) * l.out > 100000000LL) r.fail("layer of impossible size");
  };
  m.net.hidden.resize(static_cast<size_t>(hidden));
  for (DenseLayer& l : m.net.hidden) layer(l);
  layer(m.net.head);
  if (m.net.dueling) layer(m.net.value);
  std::istringstream cs = r.keyed("config");
  const long long cbytes = number<long long>(cs, r, "config size");
  if (cbytes < 0) r.fail("malformed config size");
  m.config_yaml = r.bytes(static_cast<size_t>(cbytes), "the config");
  if (r.line("the config's end") != "") r.fail("the config is longer than its stated size");
  std::istringstream ws = r.keyed("weights");
  const long long count = number<long long>(ws, r, "weight count");
  std::vector<DenseLayer*> layers;
  for (DenseLayer& l : m.net.hidden) layers.push_back(&l);
  layers.push_back(&m.net.head);
  if (m.net.dueling) layers.push_back(&m.net.value);
  long long expect = 0;
  for (const DenseLayer* l : layers) expect += static_cast<long long>(l->in) * l->out + l->out;
  if (count != expect) r.fail("states " + std::to_string(count) + " weights where the layers need " + std::to_string(expect));
  // before anything is allocated: the layers' weights must be in the file
  if (static_cast<unsigned long long>(expect) * sizeof(float) > static_cast<unsigned long long>(body - r.pos())) {
    r.fail("ends inside the weights (" + std::to_string(expect) + " declared)");
  }
  for (DenseLayer* l : layers) {
    l->w.resize(static_cast<size_t>(l->in) * static_cast<size_t>(l->out));
    l->b.resize(static_cast<size_t>(l->out));
    const std::string w = r.bytes(l->w.size() * sizeof(float), "the weights");
    std::memcpy(l->w.data(), w.data(), w.size());
    const std::string b = r.bytes(l->b.size() * sizeof(float), "the weights");
    std::memcpy(l->b.data(), b.data(), b.size());
    for (float v : l->w) {
      if (!std::isfinite(v)) r.fail("a weight is not finite");
    }
    for (float v : l->b) {
      if (!std::isfinite(v)) r.fail("a bias is not finite");
    }
  }
  if (r.bytes(1, "the weights' end") != "\n" || r.pos() != body) r.fail("bytes after the weights");
  const std::string shape = m.net.shapeError(m.layout.size(), kNumActions);
  if (!shape.empty()) r.fail("the network does not fit the layout: " + shape);
  return m;
}

void saveModel(const std::string& path, const DeepModel& m) { writeFileAtomically(path, encodeModel(m)); }

DeepModel loadModel(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError("cannot open model file " + path);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ModelError("cannot read model file " + path);
  return decodeModel(ss.str(), path);
}

void checkLayout(const ObservationLayout& model, const ObservationLayout& perception, const std::string& source) {
  const std::string d = layoutDifference(model, perception);
  if (!d.empty()) {
    throw ModelError(source + ": the model was trained on another observation layout than this perception gives (" + d +
                     "); use the configuration the model was trained with, or train one for this one");
  }
}

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
