// yamabico_scene: for each scenario of a file, place the world, take one sensor snapshot without
// stepping, and print one JSON line: robot pose and the 12 sonar readings (and, with --out, save
// the camera image as PNG).
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <iomanip>
#include <sstream>
#include <sys/stat.h>

#include "cli.h"
#include "yamabico_rl/sim/scenario.h"
#include "yamabico_rl/sim/world.h"

using namespace yamabico_rl;
using nlohmann::json;

static const char* kUsage =
    "usage: yamabico scene --scenarios FILE [--out DIR] [--noise 0|1] [--config SIM_YAML]\n"
    "  --scenarios FILE  scenario YAML (see README, Scenario files)\n"
    "  --out DIR         also write the camera image of scenario i as DIR/scene_<i>.png\n"
    "  --noise 0|1       0: noise-free sensors; 1: the noise configured in the sim config (default 1)\n";

int main(int argc, char** argv) {
  return cli::run(kUsage, [&] {
    const cli::Args args(argc, argv, {"scenarios", "out", "noise", "config"});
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
      if (!out.empty()) {
        world.render(image);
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
