// yamabico_scene: for each scenario of a file, place the world, take one sensor snapshot without
// stepping, and print one JSON line: robot pose and the 12 sonar readings with what each echoed from
// (and, with --out, save the camera image and a top view of the sonar echoes as PNG).
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <iomanip>
#include <sstream>
#include <sys/stat.h>

#include "cli.h"
#include "yamabico_rl/learning/policy.h"
#include "yamabico_rl/sim/scenario.h"
#include "yamabico_rl/sim/world.h"
#include "yamabico_rl/sonar/som_file.h"
#include "yamabico_rl/sonar/sonar_state.h"
#include "yamabico_rl/vision/blob_tracker.h"

using namespace yamabico_rl;
using nlohmann::json;

namespace {
std::array<double, sonar::kFrontSonars> ranges(const std::vector<sim::SonarReading>& r, int first) {
  std::array<double, sonar::kFrontSonars> out{};
  for (int i = 0; i < sonar::kFrontSonars; ++i) out[i] = r.at(static_cast<size_t>(first + i)).range;
  return out;
}

/** BGR colour of an echo kind in the top view. */
cv::Scalar echoColour(sim::Echo e) {
  switch (e) {
    case sim::Echo::Face: return {60, 170, 40};     // green
    case sim::Echo::Corner: return {200, 40, 200};  // magenta
    case sim::Echo::Edge: return {0, 140, 255};     // orange
    case sim::Echo::None: break;
  }
  return {170, 170, 170};
}

/**
 * The field from above (x right, y up): walls, target, obstacle, the robot and each sonar's cone, with its
 * reading drawn as an arc in the colour of its echo kind (face, corner, edge; grey cone: no echo).
 */
cv::Mat topView(const sim::SimConfig& c, const sim::Scenario& s, const sim::Pose2D& robot,
                const std::vector<sim::SonarReading>& sonar, int first_front) {
  const double scale = 200.0, margin = 30.0;  // [px/m], [px]
  const int size = static_cast<int>(std::lround(c.field.size * scale + 2 * margin));
  cv::Mat img(size + 40, size, CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(margin + x * scale)), static_cast<int>(std::lround(margin + (c.field.size - y) * scale)));
  };
  const int shift_r = static_cast<int>(std::lround(scale));
  cv::rectangle(img, px(0, c.field.size), px(c.field.size, 0), cv::Scalar(60, 60, 60), 3);
  cv::circle(img, px(s.target_x, s.target_y), static_cast<int>(c.field.target_diameter / 2 * shift_r), cv::Scalar(0, 220, 255), cv::FILLED);
  if (s.obstacle.shape == sim::Obstacle::Shape::Box) {
    std::vector<cv::Point> pts;
    for (const auto& v : sim::boxCorners(s.obstacle)) pts.push_back(px(v[0], v[1]));
    cv::fillConvexPoly(img, pts, cv::Scalar(200, 120, 40));
  } else if (s.obstacle.shape == sim::Obstacle::Shape::Cylinder) {
    cv::circle(img, px(s.obstacle.x, s.obstacle.y), static_cast<int>(s.obstacle.width / 2 * shift_r), cv::Scalar(200, 120, 40), cv::FILLED);
  }
  sim::Obstacle body;  // the robot's footprint, drawn as a box
  body.shape = sim::Obstacle::Shape::Box;
  body.x = robot.x;
  body.y = robot.y;
  body.theta = robot.theta;
  body.width = c.robot.length;
  body.height = c.robot.width;
  std::vector<cv::Point> rp;
  for (const auto& v : sim::boxCorners(body)) rp.push_back(px(v[0], v[1]));
  cv::polylines(img, rp, true, cv::Scalar(40, 40, 40), 2);
  cv::line(img, px(robot.x, robot.y), px(robot.x + 0.25 * std::cos(robot.theta), robot.y + 0.25 * std::sin(robot.theta)),
           cv::Scalar(40, 40, 40), 2);
  const double half = sim::deg2rad(c.sonar.fov_deg) / 2;
  for (const auto& r : sonar) {
    const bool front = r.index >= first_front && r.index < first_front + sonar::kFrontSonars;
    const cv::Scalar col = echoColour(r.echo);
    for (double side : {-half, half}) {
      const double a = r.pose.theta + side;
      cv::line(img, px(r.pose.x, r.pose.y), px(r.pose.x + r.range * std::cos(a), r.pose.y + r.range * std::sin(a)),
               front ? cv::Scalar(150, 150, 150) : cv::Scalar(215, 215, 215), 1);
    }
    if (r.echo != sim::Echo::None) {
      std::vector<cv::Point> arc;
      for (int k = 0; k <= 12; ++k) {
        const double a = r.pose.theta - half + 2 * half * k / 12;
        arc.push_back(px(r.pose.x + r.range * std::cos(a), r.pose.y + r.range * std::sin(a)));
      }
      cv::polylines(img, arc, false, col, front ? 3 : 2);
    }
    const double lr = std::min(r.range, 0.35) + 0.06;
    cv::putText(img, std::to_string(r.index), px(r.pose.x + lr * std::cos(r.pose.theta), r.pose.y + lr * std::sin(r.pose.theta)) + cv::Point(-5, 4),
                cv::FONT_HERSHEY_SIMPLEX, 0.35, front ? cv::Scalar(0, 0, 0) : cv::Scalar(150, 150, 150), 1);
  }
  int x = 10;
  for (sim::Echo e : {sim::Echo::Face, sim::Echo::Corner, sim::Echo::Edge, sim::Echo::None}) {
    cv::line(img, cv::Point(x, size + 20), cv::Point(x + 30, size + 20), echoColour(e), 3);
    cv::putText(img, e == sim::Echo::None ? "no echo" : sim::echoName(e), cv::Point(x + 36, size + 25), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(0, 0, 0), 1);
    x += 140;
  }
  return img;
}
}  // namespace

static const char* kUsage =
    "usage: yamabico scene --scenarios FILE [--out DIR] [--noise 0|1] [--config SIM_YAML] [--map MAP]\n"
    "                      [--config-dir DIR] [--profile P]\n"
    "  --scenarios FILE  scenario YAML (see README, Scenario files)\n"
    "  --out DIR         also write the camera image of scenario i as DIR/scene_<i>.png and a top view of\n"
    "                    its sonar echoes as DIR/sonar_<i>.png (each reading an arc coloured by what it\n"
    "                    echoed from: face green, corner magenta, edge orange)\n"
    "  --noise 0|1       0: noise-free sensors; 1: the noise configured in the sim config (default 1)\n"
    "  --map MAP         Kohonen map for sonar_state (default: the shipped policy's map, else\n"
    "                    config/maps/default_12x8.map)\n"
    "  each line: robot, sonar (12 readings, each with echo: face, corner, edge or none), vision (the\n"
    "  tracker on the camera image, config/tracker.yaml)\n"
    "  and sonar_state (the quantizer, config/quantizer.yaml)\n"
    YAMABICO_CONFIG_SET_USAGE;

int main(int argc, char** argv) {
  return cli::run(kUsage, [&] {
    const cli::Args args(argc, argv, {"scenarios", "out", "noise", "config", "map", "config-dir", "profile"});
    if (!args.has("scenarios")) throw cli::UsageError("--scenarios FILE is required");
    sim::SimConfig config = cli::loadSimConfig(args);
    const long long noise = args.integer("noise", 1);
    if (noise != 0 && noise != 1) throw cli::UsageError("--noise takes 0 or 1");
    if (noise == 0) {
      config.sonar.noise_stddev = 0.0;
      config.sonar.dropout_prob = 0.0;
      config.camera.noise_stddev = 0.0;
    }
    const std::string out = args.str("out");
    if (!out.empty()) {
      mkdir(out.c_str(), 0755);
      struct stat st;
      if (stat(out.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) throw std::runtime_error("cannot create directory '" + out + "'");
    }
    const auto scenarios = sim::loadScenarios(args.str("scenarios"), config);
    const ConfigSet configs = cli::configSet(args);
    vision::TrackerConfig tracker_config;
    configs.load("tracker.yaml", tracker_config);
    tracker_config.check();
    vision::BlobTracker tracker(tracker_config);
    sonar::QuantizerConfig quantizer_config;
    configs.load("quantizer.yaml", quantizer_config, /*allow_unknown=*/true);
    std::unique_ptr<sonar::SonarQuantizer> quantizer;
    if (args.has("map")) {
      quantizer = std::make_unique<sonar::SonarQuantizer>(sonar::loadSomMap(args.str("map")), quantizer_config);
    } else {
      try {  // the shipped policy's map, else the shipped exploration map
        quantizer = std::make_unique<sonar::SonarQuantizer>(
            learning::loadPolicy(cli::configPath("policies/default")).policy->map(), quantizer_config);
      } catch (const std::exception&) {
        quantizer = std::make_unique<sonar::SonarQuantizer>(sonar::loadSomMap(cli::configPath("maps/default_12x8.map")),
                                                            quantizer_config);
      }
    }
    sim::World world(config);
    std::vector<sim::SonarReading> sonar;
    cv::Mat image;
    for (size_t i = 0; i < scenarios.size(); ++i) {
      world.reset(scenarios[i]);
      world.sonar(sonar);
      const sim::Pose2D p = world.robotPose();
      json line;
      line["scenario"] = i;
      line["robot"] = {p.x, p.y, p.theta};
      json arr = json::array();
      for (const auto& r : sonar) {
        arr.push_back({{"index", r.index}, {"angle", r.angle}, {"range", r.range}, {"echo", sim::echoName(r.echo)},
                       {"pose", {r.pose.x, r.pose.y, r.pose.theta}}});
      }
      line["sonar"] = arr;
      world.render(image);
      {
        vision::VisionState state(tracker_config.state);  // a snapshot: no memory of earlier frames
        const vision::Detection d = tracker.detect(image, vision::Encoding::Bgr8);
        const int v = state.update(d.visible, d.cx_norm, d.size_measure);
        json vis{{"visible", d.visible}, {"state", vision::stateName(v)}, {"state_index", v}};
        vis["position"] = d.visible ? json(vision::positionName(vision::statePosition(v))) : json(nullptr);
        vis["size"] = d.visible ? json(vision::sizeName(vision::stateSize(v))) : json(nullptr);
        vis["lost"] = d.visible ? json(nullptr) : json(vision::lostSideName(state.lostSide()));
        line["vision"] = vis;
      }
      if (quantizer) {
        const sonar::SonarState ss = quantizer->quantize(ranges(sonar, quantizer_config.first_sonar).data());
        line["sonar_state"] = {{"zone", sonar::zoneName(ss.zone)}, {"code", ss.zone == sonar::Zone::kNear ? ss.code : ss.winner},
                               {"state", ss.state}};
      }
      if (!out.empty()) {
        std::ostringstream name;
        name << out << "/scene_" << std::setw(3) << std::setfill('0') << i << ".png";
        if (!cv::imwrite(name.str(), image)) throw std::runtime_error("cannot write " + name.str());
        line["image"] = name.str();
        std::ostringstream top;
        top << out << "/sonar_" << std::setw(3) << std::setfill('0') << i << ".png";
        if (!cv::imwrite(top.str(), topView(config, scenarios[i], p, sonar, quantizer_config.first_sonar))) {
          throw std::runtime_error("cannot write " + top.str());
        }
        line["sonar_image"] = top.str();
      }
      std::cout << line.dump() << "\n";
    }
    std::cerr << "scene: " << scenarios.size() << " scenarios\n";
    return 0;
  });
}
