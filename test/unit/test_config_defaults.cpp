// One source for each default: every value the package runs with is in config/*.yaml, and a config struct's
// built-in default of a key is the shipped file's value. (A node or tool that runs without the file, a test
// that builds a struct in code, and the file all then run the same values.) A key the file leaves out keeps
// the struct's default; there is no second value to drift.
#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>

#include "yamabico_rl/common/yaml_params.h"
#include "yamabico_rl/learning/deep/deep_config.h"
#include "yamabico_rl/learning/trainer.h"
#include "yamabico_rl/ros/base_emulator_ros.h"
#include "yamabico_rl/ros/base_ros.h"
#include "yamabico_rl/ros/explorer_ros.h"
#include "yamabico_rl/ros/policy_ros.h"
#include "yamabico_rl/ros/quantizer_ros.h"
#include "yamabico_rl/ros/sim_ros.h"
#include "yamabico_rl/sonar/som_config.h"
#include "yamabico_rl/vision/tracker_config.h"

using namespace yamabico_rl;

namespace {

const std::string kConfig = std::string(YAMABICO_SOURCE_DIR) + "/config/";

/** Every field of a config as "name" -> its value as YAML text. */
struct Flatten {
  std::map<std::string, std::string> fields;
  template <class T>
  void operator()(const std::string& name, const T& value, double, double, const char*) {
    YAML::Emitter em;
    em.SetDoublePrecision(17);
    em << YAML::Node(value);
    fields[name] = em.c_str();
  }
};

template <class Config>
std::map<std::string, std::string> flatten(Config c) {
  Flatten f;
  c.visit(f);
  return f.fields;
}

/** The keys of @p file whose value differs from Config's built-in default, as "key: file vs code" lines. */
template <class Config>
std::string differences(const std::string& file) {
  Config loaded;
  loadYamlParams(kConfig + file, loaded, /*allow_unknown=*/true);
  const auto in_file = flatten(loaded), in_code = flatten(Config());
  std::ostringstream out;
  for (const auto& kv : in_file) {
    const std::string& code = in_code.at(kv.first);
    if (kv.second != code) out << "  " << file << ": " << kv.first << " is " << kv.second << ", the code's default " << code << "\n";
  }
  return out.str();
}

/** Composite node configs as their node loads them (the node's fields and the core's in one namespace). */
struct SimNode {
  SimRosConfig node;
  sim::SimConfig sim;
  template <class V>
  void visit(V& v) {
    node.visit(v);
    sim.visit(v);
  }
};
struct EmulatorNode {
  BaseEmulatorRosConfig node;
  base::EmulatorConfig base;
  template <class V>
  void visit(V& v) {
    node.visit(v);
    base.visit(v);
  }
};

}  // namespace

TEST(ConfigDefaults, TheCodesDefaultsAreTheShippedFilesValues) {
  const std::string all = differences<sim::SimConfig>("sim.yaml") + differences<SimNode>("sim_node.yaml") +
                          differences<vision::TrackerConfig>("tracker.yaml") +
                          differences<QuantizerRosConfig>("quantizer.yaml") + differences<sonar::SomConfig>("som.yaml") +
                          differences<learning::TrainConfig>("train.yaml") + differences<PolicyRosConfig>("policy.yaml") +
                          differences<BaseRosConfig>("base.yaml") + differences<EmulatorNode>("base_emulator.yaml") +
                          differences<ExplorerRosConfig>("explorer.yaml") +
                          differences<learning::deep::DeepConfig>("deep.yaml");
  EXPECT_EQ(all, "") << "the shipped files and the code disagree:\n" << all;
}

TEST(ConfigDefaults, TheCheckCatchesADifference) {
  // The comparison itself: a default that differs from a file is reported with its key.
  learning::TrainConfig c;
  c.learn.gamma = 0.5;
  const auto a = flatten(c), b = flatten(learning::TrainConfig());
  EXPECT_NE(a.at("learning/gamma"), b.at("learning/gamma"));
  EXPECT_EQ(a.at("learning/alpha"), b.at("learning/alpha"));
}
