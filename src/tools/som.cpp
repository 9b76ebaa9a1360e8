// yamabico_som: trains the sonar Kohonen map from exploration data, and draws a trained map.
//   yamabico som train --data FILE(.csv|.bag) --out MAP [--grid 12x8] [--seed S] [--epochs E] ...
//   yamabico som plot MAP --out PNG [--cell PX]
//   yamabico som synth --steps N --seed S --out FILE.csv   (geometric stand-in data, no simulator)
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "cli.h"
#include "yamabico_rl/SonarArray.h"
#include "yamabico_rl/common/atomic_file.h"
#include "yamabico_rl/sonar/exploration_data.h"
#include "yamabico_rl/sonar/som_file.h"
#include "yamabico_rl/sonar/som_training.h"
#include "yamabico_rl/sonar/sonar_state.h"
#include "yamabico_rl/sonar/synthetic_exploration.h"

using namespace yamabico_rl;
using namespace yamabico_rl::sonar;

static const char* kUsage =
    "usage: yamabico som train --data FILE(.csv|.bag) --out MAP [--grid COLSxROWS] [--seed S] [--epochs E]\n"
    "                          [--topology rectangular|hexagonal] [--config SOM_YAML] [--near-threshold D_T]\n"
    "                          [--max-range R] [--topic TOPIC] [--first-sonar I]\n"
    "         trains the map on the far-zone samples (all 7 front ranges > D_T) of the data\n"
    "       yamabico som plot MAP --out PNG [--cell PX]\n"
    "         draws every prototype as a polar sector plot of the 7 ranges, in its map position\n"
    "       yamabico som synth --steps N --seed S --out FILE.csv\n"
    "         geometric stand-in exploration data (no simulator), d0..d6 per row\n"
    "  CSV: a header row then the 7 front ranges [m] per row (columns d0..d6, as yamabico explore writes).\n"
    "  Bag: messages of type yamabico_rl/SonarArray (every such topic, or --topic); sonars I..I+6 are used.\n"
    "  The last line of stdout is one JSON object with the figures.\n";

namespace {

void parseGrid(const std::string& s, GridConfig& grid) {
  const auto x = s.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument(s);
    std::size_t n1 = 0, n2 = 0;
    const int c = std::stoi(s.substr(0, x), &n1);
    const int r = std::stoi(s.substr(x + 1), &n2);
    if (n1 != x || n2 != s.size() - x - 1) throw std::invalid_argument(s);
    grid.cols = c;
    grid.rows = r;
  } catch (const std::exception&) {
    throw cli::UsageError("--grid expects COLSxROWS such as 12x8, got '" + s + "'");
  }
}

// The zone-split keys of the node's YAML file (which holds node parameters too, such as map_file).
QuantizerConfig loadQuantizerConfig(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ParamError("cannot read config '" + path + "': " + e.what());
  }
  QuantizerConfig q;
  YAML::Node sub(YAML::NodeType::Map);
  if (root.IsMap())
    for (const char* key : {"near_threshold", "first_sonar"})
      if (root[key]) sub[key] = root[key];
  readYamlParams(sub, q, path);
  return q;
}

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

/** Ranges of every SonarArray in a bag; the max range the messages report (0 if none). */
SampleMatrix readBag(const std::string& path, const std::string& topic, int first, double& max_range,
                     std::size_t& messages) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw DataError("data '" + path + "': cannot open the bag: " + e.what());
  }
  rosbag::View view(bag);
  std::vector<double> values;
  std::size_t rows = 0, short_arrays = 0;
  max_range = 0.0;
  messages = 0;
  std::set<std::string> topics;
  for (const rosbag::MessageInstance& m : view) {
    if (m.getDataType() != "yamabico_rl/SonarArray") continue;
    if (!topic.empty() && m.getTopic() != topic && m.getTopic() != "/" + topic) continue;
    topics.insert(m.getTopic());
    SonarArray::ConstPtr msg = m.instantiate<SonarArray>();
    if (!msg)
      throw DataError("data '" + path + "': topic " + m.getTopic() +
                      " holds yamabico_rl/SonarArray of another definition (md5 " + m.getMD5Sum() + ")");
    ++messages;
    if (msg->ranges.size() < static_cast<std::size_t>(first + kFrontSonars)) {
      ++short_arrays;
      continue;
    }
    if (msg->max_range > 0.0f) max_range = msg->max_range;
    for (int i = 0; i < kFrontSonars; ++i) values.push_back(msg->ranges[static_cast<std::size_t>(first + i)]);
    ++rows;
  }
  bag.close();
  if (messages == 0)
    throw DataError("data '" + path + "': no yamabico_rl/SonarArray messages" +
                    (topic.empty() ? std::string() : " on topic " + topic));
  if (short_arrays)
    std::cerr << "som train: skipped " << short_arrays << " sonar arrays with fewer than " << first + kFrontSonars
              << " ranges\n";
  std::cerr << "som train: read " << rows << " sonar arrays from " << topics.size() << " topic(s) of " << path << "\n";
  SampleMatrix out(static_cast<Eigen::Index>(rows), kFrontSonars);
  for (std::size_t r = 0; r < rows; ++r)
    for (int c = 0; c < kFrontSonars; ++c) out(static_cast<Eigen::Index>(r), c) = values[r * kFrontSonars + c];
  return out;
}

int train(const cli::Args& args) {
  if (!args.has("data") || !args.has("out")) throw cli::UsageError("som train needs --data and --out");
  SomConfig cfg;
  loadYamlParams(args.str("config", cli::configPath("som.yaml")), cfg);
  if (args.has("grid")) parseGrid(args.str("grid"), cfg.grid);
  if (args.has("topology")) cfg.grid.topology = args.str("topology");
  if (args.has("seed")) cfg.train.seed = args.integer("seed", 1);
  if (args.has("epochs")) cfg.train.epochs = static_cast<int>(args.integer("epochs", 10));
  const QuantizerConfig qfile = loadQuantizerConfig(args.str("quantizer-config", cli::configPath("quantizer.yaml")));
  QuantizerConfig qcfg = qfile;
  qcfg.near_threshold = args.number("near-threshold", qcfg.near_threshold);
  const int first = static_cast<int>(args.integer("first-sonar", qcfg.first_sonar));
  if (first < 0 || first > 63) throw cli::UsageError("--first-sonar must be in [0, 63]");

  const std::string data = args.str("data");
  const std::string out = args.str("out");
  const std::string out_dir = out.find('/') == std::string::npos ? "." : out.substr(0, out.find_last_of('/') + 1);
  if (::access(out_dir.c_str(), W_OK) != 0)
    throw std::runtime_error("cannot write the map to '" + out + "': directory '" + out_dir + "' is missing or not writable");
  SampleMatrix ranges;
  if (endsWith(data, ".bag")) {
    double bag_range = 0.0;
    std::size_t messages = 0;
    ranges = readBag(data, args.str("topic"), first, bag_range, messages);
    if (bag_range > 0.0 && !args.has("max-range")) {
      if (std::abs(bag_range - cfg.grid.max_range) > 1e-6)
        std::cerr << "som train: the bag's sonars read up to " << bag_range << " m: normalising by that\n";
      cfg.grid.max_range = bag_range;
    }
  } else {
    if (args.has("topic")) throw cli::UsageError("--topic only applies to a .bag file");
    bool cut_short = false;
    ranges = readSonarCsv(data, &cut_short);
    if (cut_short)
      std::cerr << "som train: the last line of '" << data
                << "' ends without a newline, as a recording cut short mid-row does: that row is left out\n";
  }
  cfg.grid.max_range = args.number("max-range", cfg.grid.max_range);
  cfg.check();
  if (!(qcfg.near_threshold >= 0.0 && qcfg.near_threshold < cfg.grid.max_range))
    throw cli::UsageError("--near-threshold must be in [0, max range)");

  const FarZoneSamples far = selectFarZone(ranges, qcfg.near_threshold, cfg.grid.max_range);
  std::cerr << "som train: " << far.rows << " rows: " << far.normalised.rows() << " far zone, " << far.near
            << " near zone, " << far.invalid << " with invalid readings (left out)\n";
  if (far.normalised.rows() == 0)
    throw DataError("data '" + data + "': no far-zone samples (every row has a reading <= " +
                    std::to_string(qcfg.near_threshold) + " m or an invalid one)");

  KohonenMap map(cfg.grid);
  std::cerr << "som train: " << cfg.grid.cols << "x" << cfg.grid.rows << " " << cfg.grid.topology << ", "
            << cfg.train.epochs << " epochs, seed " << cfg.train.seed << "\n";
  const TrainResult res = trainOnline(map, far.normalised, cfg.train, [](int e, int n) {
    if (n <= 20 || e % (n / 10) == 0 || e == n) std::cerr << "som train: epoch " << e << " / " << n << "\n";
  });
  SomFileInfo info;
  info.samples = res.samples;
  info.updates = res.updates;
  info.seed = cfg.train.seed;
  info.epochs = cfg.train.epochs;
  info.near_threshold = qcfg.near_threshold;
  info.quantization_error = res.quantization_error;
  info.topographic_error = res.topographic_error;
  info.data = data.substr(data.find_last_of('/') + 1);
  saveSomMap(args.str("out"), map, info);

  nlohmann::json history = nlohmann::json::array();
  for (const auto& h : res.history) history.push_back({{"updates", h.updates}, {"quantization_error", h.quantization_error}});
  nlohmann::json j{{"samples", res.samples},
                   {"updates", res.updates},
                   {"quantization_error", res.quantization_error},
                   {"topographic_error", res.topographic_error},
                   {"seconds", res.seconds},
                   {"rows", far.rows},
                   {"near_rows", far.near},
                   {"invalid_rows", far.invalid},
                   {"clamped_rows", far.clamped},
                   {"grid", std::to_string(cfg.grid.cols) + "x" + std::to_string(cfg.grid.rows)},
                   {"topology", cfg.grid.topology},
                   {"nodes", map.nodeCount()},
                   {"sonar_states", map.nodeCount() + kNearCodes},
                   {"max_range", cfg.grid.max_range},
                   {"near_threshold", qcfg.near_threshold},
                   {"seed", cfg.train.seed},
                   {"epochs", cfg.train.epochs},
                   {"history", history},
                   {"map", args.str("out")},
                   {"data", data}};
  std::cout << j.dump() << "\n";
  return 0;
}

// Image angle [deg] (clockwise from +x, y down) of a robot-frame heading a [deg] (0 ahead, + left),
// with the robot facing up.
double imageAngle(double a_deg) { return -90.0 - a_deg; }

cv::Point2d along(const cv::Point2d& c, double a_deg, double r) {
  const double a = a_deg * M_PI / 180.0;
  return {c.x - r * std::sin(a), c.y - r * std::cos(a)};
}

void drawPrototype(cv::Mat& img, const cv::Point2d& centre, double radius, const Eigen::VectorXd& w,
                   double max_range, double near_threshold, int node) {
  const cv::Scalar grid(200, 200, 200), text(90, 90, 90), fill(235, 206, 135), dot(140, 60, 20);
  const double half = 15.0;  // each sector spans +-15 deg around its sonar's heading
  std::vector<cv::Point> poly;
  poly.push_back(centre);
  for (int i = 0; i < kFrontSonars; ++i) {
    const double a = -90.0 + 30.0 * i;
    const double r = std::clamp(w[i], 0.0, 1.0) * radius;
    for (double s : {a - half, a + half}) poly.push_back(along(centre, s, r));
  }
  std::vector<std::vector<cv::Point>> polys{poly};
  cv::fillPoly(img, polys, fill, cv::LINE_AA);
  for (int i = 0; i < kFrontSonars; ++i) {
    const double a = -90.0 + 30.0 * i;
    // Sector outline at the full range, and the D_T arc.
    cv::line(img, centre, along(centre, a - half, radius), grid, 1, cv::LINE_AA);
    cv::line(img, centre, along(centre, a + half, radius), grid, 1, cv::LINE_AA);
    cv::ellipse(img, centre, cv::Size(static_cast<int>(radius), static_cast<int>(radius)), 0.0,
                imageAngle(a + half), imageAngle(a - half), grid, 1, cv::LINE_AA);
    const double rt = near_threshold / max_range * radius;
    if (rt >= 1.0)
      cv::ellipse(img, centre, cv::Size(static_cast<int>(rt), static_cast<int>(rt)), 0.0, imageAngle(a + half),
                  imageAngle(a - half), cv::Scalar(120, 120, 230), 1, cv::LINE_AA);
    cv::circle(img, along(centre, a, std::clamp(w[i], 0.0, 1.0) * radius), std::max(2, static_cast<int>(radius / 18)),
               dot, cv::FILLED, cv::LINE_AA);
  }
  const int s = std::max(2, static_cast<int>(radius / 14));
  cv::rectangle(img, cv::Point(static_cast<int>(centre.x) - s, static_cast<int>(centre.y) - s),
                cv::Point(static_cast<int>(centre.x) + s, static_cast<int>(centre.y) + s), cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(img, std::to_string(node), cv::Point(static_cast<int>(centre.x - radius), static_cast<int>(centre.y + radius * 0.28)),
              cv::FONT_HERSHEY_SIMPLEX, std::max(0.3, radius / 150.0), text, 1, cv::LINE_AA);
}

int plot(const cli::Args& args) {
  if (args.positional().size() != 2 || !args.has("out")) throw cli::UsageError("som plot needs MAP and --out PNG");
  const std::string path = args.positional()[1];
  SomFileInfo info;
  const KohonenMap map = loadSomMap(path, {}, &info);
  const int cell = static_cast<int>(args.integer("cell", 110));
  if (cell < 30 || cell > 1000) throw cli::UsageError("--cell must be in [30, 1000] pixels");
  const bool hex = map.topology() == Topology::kHexagonal;
  const double radius = 0.46 * cell;
  const int title = std::max(24, cell / 4);
  const int width = map.cols() * cell + (hex ? cell / 2 : 0);
  const int height = title + static_cast<int>(std::lround(map.rows() * cell * 0.62)) + cell / 6;
  if (static_cast<long long>(width) * height > 200000000LL) throw cli::UsageError("the image would be too large: lower --cell");
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  char head[256];
  std::snprintf(head, sizeof(head), "SOM %dx%d %s, max range %.2f m, D_T %.2f m, QE %.4f, TE %.3f", map.cols(),
                map.rows(), topologyName(map.topology()), map.maxRange(), info.near_threshold, info.quantization_error,
                info.topographic_error);
  cv::putText(img, head, cv::Point(6, title - 8), cv::FONT_HERSHEY_SIMPLEX, title / 40.0, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  const double row_step = cell * 0.62;  // the half-disc plots are about half as tall as wide
  for (int n = 0; n < map.nodeCount(); ++n) {
    const int r = map.row(n), c = map.col(n);
    const double x = (c + 0.5 + (hex && (r & 1) ? 0.5 : 0.0)) * cell;
    const double y = title + (r + 1) * row_step - cell * 0.04;
    drawPrototype(img, cv::Point2d(x, y), radius, map.weight(n), map.maxRange(),
                  info.near_threshold > 0.0 ? info.near_threshold : 0.20, n);
  }
  std::vector<uchar> png;
  if (!cv::imencode(".png", img, png)) throw std::runtime_error("PNG encoding failed");
  writeFileAtomically(args.str("out"), std::string(png.begin(), png.end()));
  nlohmann::json j{{"map", path},
                   {"out", args.str("out")},
                   {"nodes", map.nodeCount()},
                   {"grid", std::to_string(map.cols()) + "x" + std::to_string(map.rows())},
                   {"topology", topologyName(map.topology())},
                   {"width", width},
                   {"height", height}};
  std::cout << j.dump() << "\n";
  return 0;
}

int synth(const cli::Args& args) {
  if (!args.has("steps") || !args.has("out")) throw cli::UsageError("som synth needs --steps and --out");
  const long long steps = args.integer("steps", 0);
  if (steps < 1 || steps > 100000000) throw cli::UsageError("--steps must be in [1, 100000000]");
  const long long seed = args.integer("seed", 1);
  if (seed < 0) throw cli::UsageError("--seed must not be negative");
  const SampleMatrix d = syntheticExploration(static_cast<std::uint64_t>(steps), static_cast<std::uint64_t>(seed));
  writeSonarCsv(args.str("out"), d);
  const FarZoneSamples far = selectFarZone(d, 0.20, 2.5);
  nlohmann::json j{{"steps", steps},
                   {"near_zone_share", static_cast<double>(far.near) / static_cast<double>(steps)},
                   {"out", args.str("out")}};
  std::cout << j.dump() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::run(kUsage, [&] {
    const cli::Args args(argc, argv,
                         {"data", "out", "grid", "seed", "epochs", "topology", "config", "quantizer-config",
                          "near-threshold", "max-range", "topic", "first-sonar", "cell", "steps"});
    if (args.positional().empty()) throw cli::UsageError("a subcommand is needed: train, plot or synth");
    const std::string cmd = args.positional()[0];
    if (cmd == "train") {
      if (args.positional().size() != 1) throw cli::UsageError("som train takes no positional arguments");
      return train(args);
    }
    if (cmd == "plot") return plot(args);
    if (cmd == "synth") return synth(args);
    throw cli::UsageError("unknown subcommand '" + cmd + "' (train, plot, synth)");
  });
}
