// Map files (save/load round trip, refusal of corrupt, truncated and mismatched files), the atomic
// writer they use, and the exploration CSV reader.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "yamabico_rl/common/atomic_file.h"
#include "yamabico_rl/sonar/exploration_data.h"
#include "yamabico_rl/sonar/som_file.h"

using namespace yamabico_rl;
using namespace yamabico_rl::sonar;
namespace fs = std::filesystem;

namespace {

class TempDir {
 public:
  TempDir() {
    std::string templ = (fs::temp_directory_path() / "yamabico_som_test_XXXXXX").string();
    path_ = ::mkdtemp(templ.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (fs::path(path_) / name).string(); }
  std::size_t entries() const { return static_cast<std::size_t>(std::distance(fs::directory_iterator(path_), {})); }

 private:
  std::string path_;
};

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void writeRaw(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// The checksum rule of docs/SOM.md, to build files that are well-formed but inconsistent.
std::string withChecksum(std::string body) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : body) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  char sum[32];
  std::snprintf(sum, sizeof(sum), "%016llx", static_cast<unsigned long long>(h));
  return body + "checksum " + sum + "\n";
}

std::string bodyOf(const std::string& text) { return text.substr(0, text.rfind("checksum ")); }

KohonenMap trainedLike(int cols, int rows, Topology topo) {
  KohonenMap m(cols, rows, topo, 7, 2.5);
  m.initRandom(42);
  Eigen::MatrixXd w = m.weights();
  w(0, 0) = 1.0 / 3.0;  // not representable in short decimal form
  w(1, 1) = 1e-300;
  w(2, 2) = -0.0;
  m.setWeights(w);
  return m;
}

std::string loadError(const std::string& path, const SomExpectation& expect = {}) {
  try {
    loadSomMap(path, expect);
  } catch (const SomFileError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SomFile, RoundTripsExactly) {
  TempDir dir;
  for (const Topology topo : {Topology::kRectangular, Topology::kHexagonal}) {
    const KohonenMap m = trainedLike(7, 5, topo);
    SomFileInfo info;
    info.samples = 12345;
    info.updates = 123450;
    info.seed = 77;
    info.epochs = 10;
    info.near_threshold = 0.2;
    info.quantization_error = 0.0123456789012345;
    info.topographic_error = 0.05;
    info.data = "explore run\nwith newline.csv";
    const std::string path = dir.file(std::string("map_") + topologyName(topo) + ".som");
    saveSomMap(path, m, info);
    SomFileInfo back;
    const KohonenMap loaded = loadSomMap(path, {}, &back);
    EXPECT_TRUE(loaded == m);
    EXPECT_EQ(loaded.topology(), topo);
    EXPECT_EQ(loaded.cols(), 7);
    EXPECT_EQ(loaded.rows(), 5);
    EXPECT_EQ(loaded.maxRange(), 2.5);
    EXPECT_EQ(back.samples, info.samples);
    EXPECT_EQ(back.updates, info.updates);
    EXPECT_EQ(back.seed, info.seed);
    EXPECT_EQ(back.epochs, info.epochs);
    EXPECT_EQ(back.near_threshold, info.near_threshold);
    EXPECT_EQ(back.quantization_error, info.quantization_error);
    EXPECT_EQ(back.topographic_error, info.topographic_error);
    EXPECT_EQ(back.data, "explore run_with newline.csv");
    // Saving what was loaded gives the same bytes.
    EXPECT_EQ(somMapToString(loaded, back), readAll(path));
  }
}

TEST(SomFile, RefusesCorruptAndTruncatedFiles) {
  TempDir dir;
  const std::string good = somMapToString(trainedLike(12, 8, Topology::kRectangular));
  const std::string path = dir.file("bad.som");

  // One changed digit in a weight.
  std::string flipped = good;
  const auto pos = flipped.find('\n', flipped.find("weights ")) + 3;
  flipped[pos] = flipped[pos] == '5' ? '6' : '5';
  writeRaw(path, flipped);
  EXPECT_NE(loadError(path).find("checksum mismatch"), std::string::npos) << loadError(path);

  // Cut anywhere: in the weights, just before the checksum, inside the checksum.
  for (const std::size_t cut : {good.size() / 2, good.rfind("checksum"), good.size() - 5}) {
    writeRaw(path, good.substr(0, cut));
    const std::string err = loadError(path);
    EXPECT_FALSE(err.empty()) << "cut at " << cut;
    EXPECT_NE(err.find(path), std::string::npos) << err;
  }
  writeRaw(path, good.substr(0, good.size() / 2));
  EXPECT_NE(loadError(path).find("truncated"), std::string::npos) << loadError(path);

  writeRaw(path, "");
  EXPECT_NE(loadError(path).find("empty"), std::string::npos);
  writeRaw(path, "d0,d1,d2,d3,d4,d5,d6\n1,2,3,4,5,6,7\n");
  EXPECT_NE(loadError(path).find("not a map file"), std::string::npos);
  std::string v2 = good;
  v2.replace(0, v2.find('\n'), "yamabico_som 2");
  writeRaw(path, v2);
  EXPECT_NE(loadError(path).find("version 2 is not supported"), std::string::npos) << loadError(path);

  EXPECT_NE(loadError(dir.file("missing.som")).find("cannot open"), std::string::npos);
  fs::create_directory(dir.file("adir"));
  EXPECT_NE(loadError(dir.file("adir")).find("directory"), std::string::npos);
}

TEST(SomFile, RefusesWellFormedButInconsistentFiles) {
  TempDir dir;
  const std::string path = dir.file("odd.som");
  const std::string body = bodyOf(somMapToString(trainedLike(3, 2, Topology::kRectangular)));
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string b = body;
    b.replace(b.find(from), from.size(), to);
    return withChecksum(b);
  };
  struct Case {
    std::string text, message;
  };
  const std::vector<Case> cases = {
      {replaced("cols 3", "cols 4"), "does not match the grid"},
      {replaced("weights 6", "weights 5"), "does not match the grid"},
      {replaced("topology rectangular", "topology triangular"), "triangular"},
      {replaced("max_range 2.5", "max_range -1"), "max_range must be > 0"},
      {replaced("max_range 2.5", "max_range abc"), "not a number"},
      {replaced("inputs 7", "inputz 7"), "unknown key 'inputz'"},
      {replaced("end\n", ""), "expected 'end'"},
      {replaced("end\n", "0 0 0 0 0 0 0\nend\n"), "expected 'end'"},
  };
  for (const Case& c : cases) {
    writeRaw(path, c.text);
    const std::string err = loadError(path);
    EXPECT_NE(err.find(c.message), std::string::npos) << "got: " << err;
  }
  // A weight line with a missing value, or a non-finite one.
  std::string b = body;
  const auto wl = b.find('\n', b.find("weights ")) + 1;
  std::string short_line = b;
  short_line.replace(wl, short_line.find('\n', wl) - wl, "0.1 0.2 0.3");
  writeRaw(path, withChecksum(short_line));
  EXPECT_NE(loadError(path).find("has 3 weights, expected 7"), std::string::npos) << loadError(path);
  std::string nan_line = b;
  nan_line.replace(wl, nan_line.find('\n', wl) - wl, "0.1 0.2 0.3 nan 0.5 0.6 0.7");
  writeRaw(path, withChecksum(nan_line));
  EXPECT_NE(loadError(path).find("not finite"), std::string::npos) << loadError(path);
}

TEST(SomFile, RefusesAMapOfAnotherShapeThanExpected) {
  TempDir dir;
  const std::string path = dir.file("small.som");
  saveSomMap(path, trainedLike(4, 3, Topology::kHexagonal));
  SomExpectation e;
  e.nodes = 96;
  EXPECT_NE(loadError(path, e).find("12 nodes (4x3), 96 are needed"), std::string::npos) << loadError(path, e);
  e = SomExpectation();
  e.max_range = 3.0;
  EXPECT_NE(loadError(path, e).find("sonar range"), std::string::npos) << loadError(path, e);
  e = SomExpectation();
  e.inputs = 5;
  EXPECT_NE(loadError(path, e).find("7 inputs, 5 are needed"), std::string::npos);
  e = SomExpectation();
  e.nodes = 12;
  e.max_range = 2.5;
  EXPECT_NO_THROW(loadSomMap(path, e));
}

TEST(AtomicFile, ReplacesWholeFilesAndLeavesNoTemporaries) {
  TempDir dir;
  const std::string path = dir.file("a.txt");
  writeFileAtomically(path, "first");
  writeFileAtomically(path, "second, longer content");
  EXPECT_EQ(readAll(path), "second, longer content");
  EXPECT_EQ(dir.entries(), 1u);
  try {
    writeFileAtomically(dir.file("no/such/dir/a.txt"), "x");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/dir"), std::string::npos) << e.what();
  }
  EXPECT_THROW(saveSomMap(dir.file("no/such/dir/m.som"), trainedLike(2, 2, Topology::kRectangular)), SomFileError);
  EXPECT_EQ(dir.entries(), 1u);
  EXPECT_THROW(writeFileAtomically("", "x"), std::runtime_error);
}

TEST(AtomicFile, MakeDirectoriesCreatesEveryMissingParent) {
  TempDir dir;
  makeDirectories(dir.file("a/b//c/"));  // a doubled and a trailing slash are fine
  writeFileAtomically(dir.file("a/b/c/x.txt"), "x");
  EXPECT_EQ(readAll(dir.file("a/b/c/x.txt")), "x");
  EXPECT_NO_THROW(makeDirectories(dir.file("a/b")));  // existing: nothing to do
  writeFileAtomically(dir.file("file"), "y");
  try {
    makeDirectories(dir.file("file/sub"));
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("file"), std::string::npos) << e.what();
  }
}

TEST(ExplorationCsv, ReadsTheExploreFormatByColumnName) {
  TempDir dir;
  const std::string path = dir.file("e.csv");
  writeRaw(path, "step,d0,d1,d2,d3,d4,d5,d6\n0,1,2,3,4,5,6,2.5\n\n1,nan,inf,-inf,0.1,0.2,+0.3,1e-1\n");
  const SampleMatrix m = readSonarCsv(path);
  ASSERT_EQ(m.rows(), 2);
  EXPECT_EQ(m(0, 0), 1.0);
  EXPECT_EQ(m(0, 6), 2.5);
  EXPECT_TRUE(std::isnan(m(1, 0)));
  EXPECT_TRUE(std::isinf(m(1, 1)) && m(1, 1) > 0);
  EXPECT_TRUE(std::isinf(m(1, 2)) && m(1, 2) < 0);
  EXPECT_DOUBLE_EQ(m(1, 5), 0.3);

  const std::string out = dir.file("w.csv");
  writeSonarCsv(out, m);
  const SampleMatrix back = readSonarCsv(out);
  EXPECT_EQ(readAll(out).substr(0, 21), "d0,d1,d2,d3,d4,d5,d6\n");
  ASSERT_EQ(back.rows(), 2);
  for (int c = 0; c < 7; ++c) {
    EXPECT_EQ(std::isnan(back(1, c)), std::isnan(m(1, c)));
    if (!std::isnan(m(1, c))) {
      EXPECT_EQ(back(1, c), m(1, c));
    }
    EXPECT_EQ(back(0, c), m(0, c));
  }
}

TEST(ExplorationRecorder, WritesWholeRowsContinuesItsOwnRecordingAndRefusesOthers) {
  TempDir dir;
  const std::string path = dir.file("rec.csv");
  using Open = ExplorationRecorder::Open;
  const double a[7] = {0.5, 1.25, 2.5, 0.1, 0.2, 0.3, 0.4};
  const float b[7] = {0.125f, 0.25f, 0.375f, 0.5f, 0.625f, 0.75f, 0.875f};
  {
    ExplorationRecorder r(path, 7, Open::kContinue);
    r.append(a);
    r.append(b);
    EXPECT_EQ(r.rows(), 2u);
    EXPECT_EQ(r.rowsBefore(), 0u);
  }
  EXPECT_EQ(readAll(path), "d0,d1,d2,d3,d4,d5,d6\n0.5,1.25,2.5,0.1,0.2,0.3,0.4\n0.125,0.25,0.375,0.5,0.625,0.75,0.875\n");
  // A writer killed mid-row: the incomplete row is removed and the recording continued after its 2 rows.
  writeRaw(path, readAll(path) + "0.7,0.8");
  {
    ExplorationRecorder r(path, 7, Open::kContinue);
    EXPECT_EQ(r.rowsBefore(), 2u);
    EXPECT_EQ(r.trimmedBytes(), 7u);
    r.append(a);
  }
  EXPECT_EQ(readSonarCsv(path).rows(), 3);
  // Another file is refused and left as it is; kNew starts afresh, here with 3 significant digits.
  const std::string other = dir.file("other.csv");
  writeRaw(other, "time,x,y\n0,1,2\n");
  EXPECT_THROW(ExplorationRecorder(other, 7, Open::kContinue), DataError);
  EXPECT_EQ(readAll(other), "time,x,y\n0,1,2\n");
  {
    ExplorationRecorder r(path, 2, Open::kNew, 3);
    const double c[2] = {1.23456, 2.0};
    r.append(c);
  }
  EXPECT_EQ(readAll(path), "d0,d1\n1.23,2\n");
  // A file that cannot be written: refused at once, naming it.
  try {
    ExplorationRecorder r("/dev/full", 7, Open::kContinue);
    ADD_FAILURE() << "/dev/full accepted";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write '/dev/full'"), std::string::npos) << e.what();
  }
}

TEST(ExplorationCsv, RefusesMalformedFilesWithTheLine) {
  TempDir dir;
  const std::string path = dir.file("bad.csv");
  auto err = [&](const std::string& text) {
    writeRaw(path, text);
    try {
      readSonarCsv(path);
    } catch (const DataError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err("d0,d1,d2,d3,d4,d5,d6\n1,2,3,4,5,6\n").find("line 2 has 6 fields"), std::string::npos);
  EXPECT_NE(err("d0,d1,d2,d3,d4,d5,d6\n1,2,3,4,5,6,7\n1,2,x,4,5,6,7\n").find("line 3, column d2: 'x'"),
            std::string::npos);
  EXPECT_NE(err("1,2,3,4,5,6,7\n").find("expected a header"), std::string::npos);
  EXPECT_NE(err("").find("empty"), std::string::npos);
  EXPECT_NE(err("a,b,c\n1,2,3\n").find("no columns d0 .. d6"), std::string::npos);
  EXPECT_THROW(readSonarCsv(dir.file("none.csv")), DataError);
  EXPECT_NE(err("d0,d1,d2,d3,d4,d5,d6\n1,2,3,4,5,6,7\n1,2,3").find("line 3 has 3 fields, the header has 7 (the last line, "
                                                                   "without a newline: cut short?)"),
            std::string::npos);
}

TEST(ExplorationCsv, LeavesOutARowCutShortAtTheEndWhenAsked) {
  TempDir dir;
  const std::string path = dir.file("cut.csv");
  bool cut = true;
  writeRaw(path, "d0,d1,d2,d3,d4,d5,d6\n1,2,3,4,5,6,7\n1,2,3");  // killed mid-row
  SampleMatrix m = readSonarCsv(path, &cut);
  EXPECT_TRUE(cut);
  ASSERT_EQ(m.rows(), 1);
  EXPECT_EQ(m(0, 6), 7.0);
  writeRaw(path, "d0,d1,d2,d3,d4,d5,d6\n1,2,3,4,5,6,7\n1,2,3,4,5,6,0.");  // cut inside 0.5: it would parse, as 0
  m = readSonarCsv(path, &cut);
  EXPECT_TRUE(cut);
  EXPECT_EQ(m.rows(), 1);
  writeRaw(path, "d0,d1,d2,d3,d4,d5,d6\n1,2,3,4,5,6,7\n1,2,3,4,5,6,0.");  // without the flag: read as it is
  m = readSonarCsv(path);
  ASSERT_EQ(m.rows(), 2);
  EXPECT_EQ(m(1, 6), 0.0);
  writeRaw(path, "d0,d1,d2,d3,d4,d5,d6\n1,2,3,4,5,6,7\n1,2,3,4,5,6,7\n");  // complete
  m = readSonarCsv(path, &cut);
  EXPECT_FALSE(cut);
  EXPECT_EQ(m.rows(), 2);
  writeRaw(path, "d0,d1,d2,d3,d4,d5,d6\n1,2,3\n1,2,3,4,5,6,7\n");  // a short row inside is still an error
  EXPECT_THROW(readSonarCsv(path, &cut), DataError);
  writeRaw(path, "d0,d1,d2,d3,d4,d5,d6\n1,2,3,4,5,6,7\n1,2,3\n");  // a short last row with its newline too
  EXPECT_THROW(readSonarCsv(path, &cut), DataError);
}
