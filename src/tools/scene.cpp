// yamabico_scene: for each scenario of a file, place the world, take one sensor snapshot without
// stepping, and print one JSON line: robot pose and the 12 sonar readings (and, with --out, save
// the camera image as PNG).
#include <opencv2/imgcodecs.hpp>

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
}  // namespace

static const char* kUsage =
    "usage: yamabico scene --scenarios FILE [--out DIR] [--noise 0|1] [--config SIM_YAML] [--map MAP]\n"
    "  --scenarios FILE  scenario YAML (see README, Scenario files)\n"
    "  --out DIR         also write the camera image of scenario i as DIR/scene_<i>.png\n"
    "  --noise 0|1       0: noise-free sensors; 1: the noise configured in the sim config (default 1)\n"
    "  --map MAP         Kohonen map for sonar_state (default: the shipped policy's map, else\n"
    "                    config/maps/default_12x8.map)\n"
    "  each line: robot, sonar (12 readings), vision (the tracker on the camera image, config/tracker.yaml)\n"
    "  and sonar_state (the quantizer, config/quantizer.yaml)\n";

int main(int argc, char** argv) {
  return cli::run(kUsage, [&] {
    const cli::Args args(argc, argv, {"scenarios", "out", "noise", "config", "map"});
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
    vision::TrackerConfig tracker_config;
    loadYamlParams(cli::configPath("tracker.yaml"), tracker_config);
    vision::BlobTracker tracker(tracker_config);
    sonar::QuantizerConfig quantizer_config;
    loadYamlParams(cli::configPath("quantizer.yaml"), quantizer_config, /*allow_unknown=*/true);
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
        arr.push_back({{"index", r.index}, {"angle", r.angle}, {"range", r.range}, {"pose", {r.pose.x, r.pose.y, r.pose.theta}}});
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
      }
      std::cout << line.dump() << "\n";
    }
    std::cerr << "scene: " << scenarios.size() << " scenarios\n";
    return 0;
  });
}
