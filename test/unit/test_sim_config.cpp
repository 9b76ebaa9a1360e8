// Simulator parameters: YAML reading, range checks, unknown keys.
#include <gtest/gtest.h>

#include "yamabico_rl/common/yaml_params.h"
#include "yamabico_rl/sim/sim_config.h"

using namespace yamabico_rl;

TEST(SimConfig, DefaultsAreThePapersAndValid) {
  sim::SimConfig c;
  EXPECT_NO_THROW(c.check());
  EXPECT_EQ(c.sonar.count, 12);
  EXPECT_DOUBLE_EQ(c.sonar.max_range, 2.5);
  EXPECT_DOUBLE_EQ(c.field.size, 3.0);
  EXPECT_DOUBLE_EQ(c.camera.hfov_deg, 60.0);
  EXPECT_DOUBLE_EQ(c.camera.tilt_deg, 10.0);
  EXPECT_EQ(c.physicsStepsPerControl(), 4);
}

TEST(SimConfig, ReadsNestedKeys) {
  sim::SimConfig c;
  readYamlParams(YAML::Load("control_period: 0.5\ncamera: {width: 320, height: 240}\nsonar: {rays: 5}\n"), c, "t");
  EXPECT_DOUBLE_EQ(c.control_period, 0.5);
  EXPECT_EQ(c.camera.width, 320);
  EXPECT_EQ(c.sonar.rays, 5);
  EXPECT_EQ(c.physicsStepsPerControl(), 10);
}

TEST(SimConfig, RefusesBadValuesNamingTheKey) {
  const char* cases[][2] = {
      {"camera: {width: 0}", "camera/width"},
      {"sonar: {max_range: -1}", "sonar/max_range"},
      {"sonar: {rays: many}", "sonar/rays"},
      {"camra: {width: 100}", "unknown parameter 'camra/width'"},
      {"physics_dt: .nan", "physics_dt"},
  };
  for (auto& c : cases) {
    sim::SimConfig cfg;
    try {
      readYamlParams(YAML::Load(c[0]), cfg, "t");
      ADD_FAILURE() << "accepted " << c[0];
    } catch (const ParamError& e) {
      EXPECT_NE(std::string(e.what()).find(c[1]), std::string::npos) << e.what();
    }
  }
  sim::SimConfig cfg;
  cfg.control_period = 0.13;
  EXPECT_THROW(cfg.check(), ParamError);  // not a multiple of physics_dt
}
