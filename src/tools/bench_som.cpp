// yamabico_bench_som: training time and winner search time of the sonar Kohonen map, side by side
// in one run with MiniSom (PyPI) on the same data, grid, initial weights, sample order, Gaussian
// neighbourhood, schedules and number of updates. Prints one JSON object as the last line of stdout.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>

#include "cli.h"
#include "yamabico_rl/sonar/exploration_data.h"
#include "yamabico_rl/sonar/som_training.h"
#include "yamabico_rl/sonar/sonar_state.h"
#include "yamabico_rl/sonar/synthetic_exploration.h"

using namespace yamabico_rl;
using namespace yamabico_rl::sonar;
namespace fs = std::filesystem;

static const char* kUsage =
    "usage: yamabico bench som [--data FILE.csv] [--samples N] [--grid COLSxROWS] [--topology rectangular|hexagonal]\n"
    "                          [--seed S] [--runs R] [--python PY] [--no-minisom]\n"
    "  exploration data: --data, else `yamabico_explore` next to this tool, else the geometric stand-in;\n"
    "  N far-zone samples (default 100000), one update each (one epoch), for both implementations.\n";

namespace {

std::string exeDir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return ".";
  const std::string exe(buf, static_cast<std::size_t>(n));
  return exe.substr(0, exe.rfind('/'));
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/** Runs a command, returns its exit status and its last non-empty stdout line; stderr passes through. */
int runCommand(const std::string& cmd, std::string& last_line) {
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return -1;
  std::array<char, 65536> buf;
  std::string out;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int status = ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  last_line = out.substr(out.find_last_of('\n') == std::string::npos ? 0 : out.find_last_of('\n') + 1);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void writeF64(const std::string& path, const double* data, std::size_t count) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(count * sizeof(double)));
  if (!out) throw std::runtime_error("cannot write " + path);
}

// MiniSom node (i, j) sits at (i, j) on a rectangular lattice; on a hexagonal one MiniSom shifts the
// rows j with rows-1-j even left by half a spacing, which for an even row count is our lattice
// mirrored (we shift odd rows right): i = cols-1-col. Both keep every lattice distance.
int miniSomIndex(const KohonenMap& m, int node) {
  const int c = m.col(node), r = m.row(node);
  const int i = m.topology() == Topology::kHexagonal ? m.cols() - 1 - c : c;
  return i * m.rows() + r;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::run(kUsage, [&] {
    const cli::Args args(argc, argv, {"data", "samples", "grid", "topology", "seed", "runs", "python"}, {"no-minisom"});
    const long long want = args.integer("samples", 100000);
    if (want < 100 || want > 10000000) throw cli::UsageError("--samples must be in [100, 10000000]");
    const long long seed = args.integer("seed", 1);
    const int runs = static_cast<int>(args.integer("runs", 3));
    if (runs < 1 || runs > 100) throw cli::UsageError("--runs must be in [1, 100]");
    GridConfig grid;
    if (args.has("grid")) {
      const std::string g = args.str("grid");
      const auto x = g.find('x');
      if (x == std::string::npos) throw cli::UsageError("--grid expects COLSxROWS");
      grid.cols = std::atoi(g.substr(0, x).c_str());
      grid.rows = std::atoi(g.substr(x + 1).c_str());
    }
    grid.topology = args.str("topology", grid.topology);
    grid.check();
    KohonenMap map(grid);
    if (map.topology() == Topology::kHexagonal && map.rows() % 2 != 0)
      throw cli::UsageError("a hexagonal comparison with MiniSom needs an even number of rows");

    // --- data ---------------------------------------------------------------------------------
    char tmpl[] = "/tmp/yamabico_bench_som_XXXXXX";
    if (!::mkdtemp(tmpl)) throw std::runtime_error("cannot create a temporary directory");
    const std::string tmp = tmpl;
    struct Cleanup {
      std::string dir;
      ~Cleanup() {
        std::error_code ec;
        fs::remove_all(dir, ec);
      }
    } cleanup{tmp};

    std::string source;
    SampleMatrix ranges;
    if (args.has("data")) {
      source = args.str("data");
      ranges = readSonarCsv(source);
    } else {
      const std::string explore = exeDir() + "/yamabico_explore";
      // About two thirds of exploration steps are in the far zone: ask for enough steps.
      const long long steps = want * 2 + 10000;
      std::string line;
      if (::access(explore.c_str(), X_OK) == 0 &&
          runCommand(quote(explore) + " --steps " + std::to_string(steps) + " --seed " + std::to_string(seed) +
                         " --out " + quote(tmp + "/explore.csv"),
                     line) == 0) {
        source = "yamabico_explore --steps " + std::to_string(steps) + " --seed " + std::to_string(seed);
        ranges = readSonarCsv(tmp + "/explore.csv");
      } else {
        std::cerr << "bench som: yamabico_explore not available, using the geometric stand-in data\n";
        source = "synthetic (sonar/synthetic_exploration.h), seed " + std::to_string(seed);
        ranges = syntheticExploration(static_cast<std::uint64_t>(steps), static_cast<std::uint64_t>(seed));
      }
    }
    const QuantizerConfig qcfg;
    FarZoneSamples far = selectFarZone(ranges, qcfg.near_threshold, grid.max_range);
    const Eigen::Index n = std::min<Eigen::Index>(far.normalised.rows(), want);
    if (n < 100) throw std::runtime_error("fewer than 100 far-zone samples in the data");
    if (n < want) std::cerr << "bench som: only " << n << " far-zone samples in the data\n";
    // The training order (one seeded shuffle), applied to the data so both sides read it in sequence.
    std::vector<std::uint32_t> order(static_cast<std::size_t>(far.normalised.rows()));
    std::iota(order.begin(), order.end(), 0u);
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
    for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng() % i]);
    SampleMatrix data(n, kFrontSonars);
    for (Eigen::Index i = 0; i < n; ++i) data.row(i) = far.normalised.row(order[static_cast<std::size_t>(i)]);

    // --- our side -----------------------------------------------------------------------------
    SomTrainConfig tc;
    tc.learning_rate_start = 0.5;
    tc.learning_rate_decay = "asymptotic";  // MiniSom's decay_function="asymptotic_decay"
    tc.radius_start = std::max(grid.cols, grid.rows) / 2.0;
    tc.radius_decay = "asymptotic";
    map.initFromSamples(data, static_cast<std::uint64_t>(seed));
    const KohonenMap initial = map;
    std::vector<std::uint32_t> sequence(static_cast<std::size_t>(n));
    std::iota(sequence.begin(), sequence.end(), 0u);
    double best = 1e300;
    for (int r = 0; r < runs; ++r) {
      map = initial;
      const auto t0 = std::chrono::steady_clock::now();
      trainInOrder(map, data, sequence, tc);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cerr << "bench som: ours: run " << r + 1 << ": " << s << " s\n";
      best = std::min(best, s);
    }
    const double qe = map.quantizationError(data);
    const double te = map.topographicError(data);
    // Winner search and a whole quantize() (reading rules + winner) on raw ranges.
    const int searches = 2000000;
    long long sink = 0;
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < searches; ++i) sink += map.winner(data.row(i % n).data()).node;
    const double winner_ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / searches;
    const SonarQuantizer quantizer(map, qcfg);
    SampleMatrix metres = data * grid.max_range;
    t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < searches; ++i) sink += quantizer.quantize(metres.row(i % n).data()).state;
    const double quantize_ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / searches;

    // The project's default schedule (config/som.yaml: exponential decays, sigma down to 0.5) over the
    // same samples, order, initial weights and number of updates, for the quality the map ships with.
    SomTrainConfig dc;
    KohonenMap tuned = initial;
    const auto td0 = std::chrono::steady_clock::now();
    trainInOrder(tuned, data, sequence, dc);
    const double default_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - td0).count();

    nlohmann::json ours{{"train_seconds", best},
                        {"isa", KohonenMap::instructionSet()},
                        {"runs", runs},
                        {"ns_per_update", best / static_cast<double>(n) * 1e9},
                        {"ns_per_winner", winner_ns},
                        {"ns_per_quantize", quantize_ns},
                        {"quantization_error", qe},
                        {"topographic_error", te},
                        {"checksum", sink % 1000}};
    nlohmann::json j{{"samples", n},
                     {"updates", n},
                     {"data", source},
                     {"grid", std::to_string(grid.cols) + "x" + std::to_string(grid.rows)},
                     {"topology", grid.topology},
                     {"neighbourhood", "gaussian"},
                     {"learning_rate", {{"start", tc.learning_rate_start}, {"decay", "asymptotic"}}},
                     {"sigma", {{"start", tc.radius_start}, {"decay", "asymptotic"}}},
                     {"init", "the same random samples on both sides"},
                     {"ours", ours},
                     {"ours_default_schedule",
                      {{"learning_rate", {{"start", dc.learning_rate_start}, {"end", dc.learning_rate_end}, {"decay", dc.learning_rate_decay}}},
                       {"sigma", {{"start", startRadius(tuned, dc)}, {"end", dc.radius_end}, {"decay", dc.radius_decay}}},
                       {"train_seconds", default_seconds},
                       {"quantization_error", tuned.quantizationError(data)},
                       {"topographic_error", tuned.topographicError(data)}}}};

    // --- MiniSom --------------------------------------------------------------------------------
    if (args.has("no-minisom")) {
      std::cout << j.dump() << "\n";
      return 0;
    }
    std::string script = exeDir() + "/som_minisom_bench.py";
    if (::access(script.c_str(), R_OK) != 0) script = std::string(YAMABICO_SOURCE_DIR) + "/scripts/som_minisom_bench.py";
    writeF64(tmp + "/data.f64", data.data(), static_cast<std::size_t>(data.size()));
    std::vector<double> init(static_cast<std::size_t>(map.nodeCount() * kFrontSonars));
    const Eigen::MatrixXd w0 = initial.weights();
    for (int node = 0; node < map.nodeCount(); ++node)
      for (int d = 0; d < kFrontSonars; ++d) init[static_cast<std::size_t>(miniSomIndex(map, node) * kFrontSonars + d)] = w0(node, d);
    writeF64(tmp + "/init.f64", init.data(), init.size());
    const std::string python = args.str("python", "/usr/bin/python3");
    const std::string cmd = quote(python) + " " + quote(script) + " --data " + quote(tmp + "/data.f64") + " --init " +
                            quote(tmp + "/init.f64") + " --cols " + std::to_string(grid.cols) + " --rows " +
                            std::to_string(grid.rows) + " --topology " + grid.topology + " --sigma " +
                            std::to_string(tc.radius_start) + " --learning-rate " + std::to_string(tc.learning_rate_start) +
                            " --iterations " + std::to_string(n) + " --runs " + std::to_string(runs) + " --out-weights " +
                            quote(tmp + "/weights.f64");
    std::string line;
    const int status = runCommand(cmd, line);
    nlohmann::json ms;
    try {
      ms = nlohmann::json::parse(line);
    } catch (const std::exception&) {
      ms = {{"error", "the MiniSom script printed no JSON (exit status " + std::to_string(status) + "): " + line}};
    }
    j["minisom"] = ms;
    if (status != 0 || ms.contains("error")) {
      std::cout << j.dump() << "\n";
      return 1;
    }
    // Same algorithm, same inputs: the final weights should agree to rounding.
    std::ifstream in(tmp + "/weights.f64", std::ios::binary);
    std::vector<double> wm(init.size());
    in.read(reinterpret_cast<char*>(wm.data()), static_cast<std::streamsize>(wm.size() * sizeof(double)));
    double max_diff = std::numeric_limits<double>::quiet_NaN();
    if (in) {
      max_diff = 0.0;
      const Eigen::MatrixXd w = map.weights();
      for (int node = 0; node < map.nodeCount(); ++node)
        for (int d = 0; d < kFrontSonars; ++d)
          max_diff = std::max(max_diff, std::abs(w(node, d) - wm[static_cast<std::size_t>(miniSomIndex(map, node) * kFrontSonars + d)]));
    }
    const double speedup = ms["train_seconds"].get<double>() / best;
    const double qe_ratio = qe / ms["quantization_error"].get<double>();
    j["max_weight_difference"] = max_diff;
    j["training_speedup"] = speedup;
    j["winner_speedup"] = ms["us_per_winner"].get<double>() * 1000.0 / winner_ns;
    j["quantization_error_ratio"] = qe_ratio;
    j["aim"] = "training >= 30x faster than MiniSom with a quantization error no worse (ratio <= 1 + 1e-9)";
    j["aim_met"] = speedup >= 30.0 && qe_ratio <= 1.0 + 1e-9;
    std::cout << j.dump() << "\n";
    return 0;
  });
}
