// kill -9 during a save: a child process saves a policy directory
// (learning::saveTable) and a Kohonen map file (sonar::saveSomMap) in a loop, alternating two
// contents A and B; the parent SIGKILLs it at seeded random moments (after 0, 1 or 2 whole saves, a
// seeded fraction of a save's duration into the next). After every kill both load, and each gives
// exactly A or B (the table with its own map, never a mixture, never a corrupt file);
// the temporary files the killed saves leave behind do not disturb a later load, and the next save
// removes them. config.yaml has a fixed name and is written before the table; the table names its
// hash, and a save that changes it keeps the previous one (config.prev.yaml) until its table is
// committed: every load comes with its table's own config. summary.json, also written before the table,
// names the table's hash: a load gives the table's own summary, or none when the file on disk is the
// other save's (summary_stale).
// Also: corrupt policy and map files are refused with a message naming the file.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>

#include "yamabico_rl/learning/table_policy.h"
#include "yamabico_rl/learning/q_table.h"
#include "yamabico_rl/sonar/som_file.h"

using namespace yamabico_rl;
namespace fs = std::filesystem;

namespace {

constexpr int kVision = 11;
constexpr int kKills = 50;
constexpr unsigned kSeed = 20261215;

struct TempDir {
  std::string path;
  TempDir() {
    char name[] = "/tmp/yamabico_atomic_kill_XXXXXX";
    path = mkdtemp(name);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

struct Content {
  learning::QTable q{1, 1};
  sonar::KohonenMap map{1, 1, sonar::Topology::kRectangular, 7, 2.5};
  std::string config;
  std::string summary;
};

/** A 12x8 map (the shipped size) and its 11 x 224 x 9 table, all drawn from @p seed. */
Content makeContent(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Content c;
  c.map = sonar::KohonenMap(12, 8, sonar::Topology::kRectangular, 7, 2.5);
  Eigen::MatrixXd w(96, 7);
  for (int i = 0; i < w.rows(); ++i)
    for (int j = 0; j < w.cols(); ++j) w(i, j) = u(rng);
  c.map.setWeights(w);
  c.q = learning::QTable(kVision * (96 + 128), learning::kNumActions);
  for (double& v : c.q.values()) v = u(rng) - 0.5;
  c.config = "content: " + std::to_string(seed) + "\n";
  c.summary = "{\"content\": " + std::to_string(seed) + "}\n";
  return c;
}

void saveBoth(const std::string& dir, const Content& c) {
  learning::saveTable(dir + "/policy", c.q, c.map, kVision, c.config, c.summary);
  sonar::saveSomMap(dir + "/map.som", c.map);
}

int countTemporaries(const std::string& dir) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().filename().string().find(".tmp.") != std::string::npos) ++n;
  }
  return n;
}

std::string readAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

void writeRaw(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << bytes;
}

}  // namespace

// The parameter: A and B share one config (as the policy node's periodic saves do: the config is then
// written once), or each has its own (a retraining into the same directory: every save changes it).
class AtomicKillSave : public ::testing::TestWithParam<bool> {};

TEST_P(AtomicKillSave, SavesKilledAtRandomMomentsLeaveOneWholeContent) {
  const bool same_config = GetParam();
  TempDir tmp;
  const Content a = makeContent(1);
  Content b = makeContent(2);
  if (same_config) b.config = a.config;
  ASSERT_FALSE(a.q == b.q);
  ASSERT_FALSE(a.map == b.map);
  saveBoth(tmp.path, a);  // something to load even if the first kill comes before the first save

  // How long one save of both takes here (fsync: from a few to many ms, changing with the disk's load);
  // the estimate follows the child's own saves below.
  auto now = [] { return std::chrono::steady_clock::now(); };
  auto t0 = now();
  for (int i = 0; i < 4; ++i) saveBoth(tmp.path, i % 2 ? a : b);
  saveBoth(tmp.path, a);
  double cycle_us = std::chrono::duration<double, std::micro>(now() - t0).count() / 5.0;
  std::printf("one save of the policy and the map: %.0f us\n", cycle_us);

  // Each kill: after n = 0, 1 or 2 whole saves of the child, a random fraction into the next one.
  std::mt19937 rng(kSeed);
  std::uniform_int_distribution<int> whole(0, 2);
  std::uniform_real_distribution<double> fraction(0.0, 1.0);
  int seen_a = 0, seen_b = 0, kept_previous_config = 0, stale_summary = 0, max_tmp = 0;
  long long completed = 0, waited = 0;
  for (int k = 0; k < kKills; ++k) {
    const int n = whole(rng);
    const double f = fraction(rng);
    int fds[2];
    ASSERT_EQ(pipe(fds), 0);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {  // the child: save A, B, A, ... until killed; one byte on the pipe per finished save
      close(fds[0]);
      const char go = 'g';
      if (write(fds[1], &go, 1) != 1) _exit(3);
      for (long i = 0;; ++i) {
        try {
          saveBoth(tmp.path, (i + k) % 2 ? b : a);
        } catch (...) {
          _exit(2);
        }
        const char done = 's';
        if (write(fds[1], &done, 1) != 1) _exit(3);
      }
    }
    close(fds[1]);
    char c;
    ASSERT_EQ(read(fds[0], &c, 1), 1) << "the child did not start";
    t0 = now();
    for (int j = 0; j < n; ++j) {
      ASSERT_EQ(read(fds[0], &c, 1), 1) << "the child stopped saving";
      const auto t = now();
      cycle_us = 0.5 * cycle_us + 0.5 * std::chrono::duration<double, std::micro>(t - t0).count();
      t0 = t;
    }
    waited += n;
    std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long>(f * cycle_us)));
    ASSERT_EQ(kill(pid, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "the child ended by itself (status " << status << "): a save failed";
    fcntl(fds[0], F_SETFL, O_NONBLOCK);
    completed += n;
    while (read(fds[0], &c, 1) == 1) completed += c == 's';
    close(fds[0]);

    // Both load, and each is exactly A or B, with its own map and its own config.
    learning::TableFiles p;
    try {
      p = learning::loadTable(tmp.path + "/policy", {kVision, 96 + 128});
    } catch (const std::exception& e) {
      FAIL() << "kill " << k << ": the policy does not load: " << e.what();
    }
    const bool is_a = p.q == a.q, is_b = p.q == b.q;
    ASSERT_TRUE(is_a || is_b) << "kill " << k << ": the table is neither A nor B";
    const Content& own = is_a ? a : b;
    ASSERT_TRUE(p.map == own.map) << "kill " << k << ": the table came with the other content's map";
    ASSERT_EQ(p.config_yaml, own.config) << "kill " << k << ": the table came with the other content's config";
    kept_previous_config += readAll(tmp.path + "/policy/config.yaml") != own.config;
    const Content& other = is_a ? b : a;
    if (p.summary_stale) {
      ASSERT_TRUE(p.summary_json.empty()) << "kill " << k;
      ASSERT_NE(readAll(tmp.path + "/policy/summary.json").find(other.summary.substr(0, other.summary.size() - 2)),
                std::string::npos)
          << "kill " << k << ": a summary called stale that is not the other save's";
      ++stale_summary;
    } else {
      ASSERT_EQ(p.summary_json,
                learning::withTableHash(own.summary, learning::contentHash(readAll(tmp.path + "/policy/q_table.txt"))))
          << "kill " << k << ": the table came with another summary";
    }
    (is_a ? seen_a : seen_b)++;
    sonar::KohonenMap m{1, 1, sonar::Topology::kRectangular, 7, 2.5};
    try {
      m = sonar::loadSomMap(tmp.path + "/map.som");
    } catch (const std::exception& e) {
      FAIL() << "kill " << k << ": the map file does not load: " << e.what();
    }
    ASSERT_TRUE(m == a.map || m == b.map) << "kill " << k << ": the map file is neither A's nor B's";
    max_tmp = std::max(max_tmp, countTemporaries(tmp.path));
  }
  std::printf("%s: %d kills: policy A %d times, B %d times (its config from config.prev.yaml %d times); %lld "
              "saves completed; summary.json the other save's (and not given) %d times; up to %d leftover temporary files\n",
              same_config ? "one config" : "two configs", kKills, seen_a, seen_b, kept_previous_config, completed,
              stale_summary, max_tmp);
  // The kills fell across the alternation (else the test would not test anything).
  EXPECT_GE(completed, waited);
  EXPECT_GT(waited, 0);
  EXPECT_GT(seen_a, 0);
  EXPECT_GT(seen_b, 0);
  if (same_config) {
    EXPECT_EQ(kept_previous_config, 0) << "one config is never rewritten";
  }

  // The leftovers do not disturb a later save and load.
  saveBoth(tmp.path, b);
  const learning::TableFiles p = learning::loadTable(tmp.path + "/policy", {kVision, 96 + 128});
  EXPECT_TRUE(p.q == b.q);
  EXPECT_TRUE(p.map == b.map);
  EXPECT_TRUE(sonar::loadSomMap(tmp.path + "/map.som") == b.map);
  int maps = 0;
  for (const auto& e : fs::directory_iterator(tmp.path + "/policy")) {
    const std::string n = e.path().filename().string();
    maps += n.rfind("som_", 0) == 0 && n.size() > 4 && n.compare(n.size() - 4, 4, ".map") == 0;
  }
  EXPECT_EQ(maps, 1) << "the policy directory keeps exactly the map its table names";
  EXPECT_EQ(countTemporaries(tmp.path + "/policy"), 0) << "the save removes what the killed saves left";
}

INSTANTIATE_TEST_SUITE_P(Configs, AtomicKillSave, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& i) { return i.param ? "OneConfig" : "TwoConfigs"; });

// What test_learning and test_kohonen_io do not cover yet: the message names the file for every kind
// of damage (empty, binary garbage, cut anywhere, a missing map).
TEST(AtomicKill, CorruptFilesAreRefusedNamingTheFile) {
  TempDir tmp;
  const Content a = makeContent(3);
  const std::string dir = tmp.path + "/policy";
  learning::saveTable(dir, a.q, a.map, kVision, a.config, "{}\n");
  const std::string table = dir + "/q_table.txt";
  const std::string good = readAll(table);
  auto policyError = [&]() -> std::string {
    try {
      learning::loadTable(dir, {kVision, 96 + 128});
    } catch (const learning::PolicyError& e) {
      return e.what();
    }
    return "";
  };
  std::mt19937 rng(kSeed);
  std::string garbage(4096, '\0');
  for (char& c : garbage) c = static_cast<char>(rng());
  std::uniform_int_distribution<std::size_t> cut(1, good.size() - 2);
  std::vector<std::string> damaged = {"", garbage, good.substr(0, good.find("values")), good.substr(0, good.size() - 5)};
  for (int i = 0; i < 20; ++i) damaged.push_back(good.substr(0, cut(rng)));
  for (const std::string& d : damaged) {
    writeRaw(table, d);
    const std::string err = policyError();
    EXPECT_NE(err.find(table), std::string::npos) << "cut to " << d.size() << " bytes: '" << err << "'";
  }
  writeRaw(table, good);
  EXPECT_EQ(policyError(), "");
  // The table's map deleted, or cut.
  const std::string map_name = good.substr(good.find("map ") + 4, good.find(".map") + 4 - good.find("map ") - 4);
  const std::string map_path = dir + "/" + map_name;
  const std::string map_text = readAll(map_path);
  writeRaw(map_path, map_text.substr(0, map_text.size() / 3));
  EXPECT_NE(policyError().find(map_name), std::string::npos) << policyError();
  fs::remove(map_path);
  EXPECT_NE(policyError().find(map_name), std::string::npos) << policyError();

  // A map file: empty, garbage, cut anywhere.
  const std::string som = tmp.path + "/map.som";
  sonar::saveSomMap(som, a.map);
  const std::string som_good = readAll(som);
  std::uniform_int_distribution<std::size_t> som_cut(1, som_good.size() - 2);
  std::vector<std::string> som_damaged = {"", garbage};
  for (int i = 0; i < 20; ++i) som_damaged.push_back(som_good.substr(0, som_cut(rng)));
  for (const std::string& d : som_damaged) {
    writeRaw(som, d);
    try {
      sonar::loadSomMap(som);
      ADD_FAILURE() << "accepted a map cut to " << d.size() << " bytes";
    } catch (const sonar::SomFileError& e) {
      EXPECT_NE(std::string(e.what()).find(som), std::string::npos) << e.what();
    }
  }
}
