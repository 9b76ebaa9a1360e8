// Config directories with profiles laid over them (common/config_profile.h), and the shipped profiles.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "yamabico_rl/common/config_profile.h"
#include "yamabico_rl/common/yaml_params.h"
#include "yamabico_rl/learning/train_setup.h"
#include "yamabico_rl/sim/sim_config.h"

using namespace yamabico_rl;

namespace {

/** A scratch config directory with a sim.yaml and a train-like file, removed at the end. */
class Scratch {
 public:
  Scratch() {
    char tmpl[] = "/tmp/yamabico_profile_XXXXXX";
    dir_ = mkdtemp(tmpl);
    write("sim.yaml", "max_steps: 300\nsonar:\n  max_incidence_deg: 20.0\n  rays: 7\n");
    write("other.yaml", "a: 1\n");
  }
  ~Scratch() { std::system(("rm -rf '" + dir_ + "'").c_str()); }
  void write(const std::string& rel, const std::string& text) {
    const auto slash = rel.rfind('/');
    if (slash != std::string::npos) std::system(("mkdir -p '" + dir_ + "/" + rel.substr(0, slash) + "'").c_str());
    std::ofstream(dir_ + "/" + rel) << text;
  }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
};

}  // namespace

TEST(ConfigProfile, WithoutAProfileTheFileAlone) {
  Scratch s;
  const ConfigSet c(s.dir());
  sim::SimConfig sim;
  c.load("sim.yaml", sim);
  EXPECT_DOUBLE_EQ(sim.sonar.max_incidence_deg, 20.0);
  EXPECT_TRUE(c.overlays("sim.yaml").empty());
  EXPECT_EQ(c.profiles(), "");
}

TEST(ConfigProfile, AnOverlayChangesOnlyItsKeys) {
  Scratch s;
  s.write("profiles/p/sim.yaml", "sonar:\n  max_incidence_deg: 90.0\n");
  const ConfigSet c(s.dir(), "p");
  sim::SimConfig sim;
  sim.max_steps = 17;
  c.load("sim.yaml", sim);
  EXPECT_DOUBLE_EQ(sim.sonar.max_incidence_deg, 90.0);  // the overlay's
  EXPECT_EQ(sim.sonar.rays, 7);                         // the file's
  EXPECT_EQ(sim.max_steps, 300);
  ASSERT_EQ(c.overlays("sim.yaml").size(), 1u);
  EXPECT_TRUE(c.overlays("other.yaml").empty());  // a profile need not overlay every file
}

TEST(ConfigProfile, ProfilesApplyInTheOrderGivenOverAnotherBase) {
  Scratch s;
  s.write("profiles/p/sim.yaml", "sonar:\n  max_incidence_deg: 90.0\n  rays: 9\n");
  s.write("profiles/q/sim.yaml", "sonar:\n  rays: 3\n");
  s.write("profiles/empty/sim.yaml", "# nothing\n{}\n");
  s.write("copy.yaml", "max_steps: 50\n");
  sim::SimConfig a;
  ConfigSet(s.dir(), "p,q").load("sim.yaml", a);
  EXPECT_EQ(a.sonar.rays, 3);
  sim::SimConfig b;
  ConfigSet(s.dir(), "q,p").load("sim.yaml", b);
  EXPECT_EQ(b.sonar.rays, 9);
  sim::SimConfig e;
  ConfigSet(s.dir(), "empty").load("sim.yaml", e, false, s.dir() + "/copy.yaml");
  EXPECT_EQ(e.max_steps, 50);  // the base given instead of sim.yaml, an empty overlay
  // a profile given by its path
  sim::SimConfig d;
  ConfigSet(s.dir(), s.dir() + "/profiles/q").load("sim.yaml", d);
  EXPECT_EQ(d.sonar.rays, 3);
}

TEST(ConfigProfile, BadProfilesAreRefusedNamingWhatIsWrong) {
  Scratch s;
  try {
    ConfigSet(s.dir(), "missing");
    FAIL() << "a missing profile was accepted";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
  s.write("profiles/typo/sims.yaml", "sonar:\n  rays: 3\n");  // no sims.yaml in the config directory
  try {
    ConfigSet(s.dir(), "typo");
    FAIL() << "a misspelt overlay was accepted";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("sims.yaml"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ConfigSet(s.dir(), "p,,q"), ParamError);
  s.write("profiles/key/sim.yaml", "sonar:\n  max_incidenc_deg: 90.0\n");
  sim::SimConfig sim;
  try {
    ConfigSet(s.dir(), "key").load("sim.yaml", sim);
    FAIL() << "an unknown key was accepted";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("profiles/key/sim.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("max_incidenc_deg"), std::string::npos) << e.what();
  }
  s.write("profiles/range/sim.yaml", "sonar:\n  max_incidence_deg: 120.0\n");
  EXPECT_THROW(ConfigSet(s.dir(), "range").load("sim.yaml", sim), ParamError);
}

TEST(ConfigProfile, ThePaperProfileChangesTheSonarOnly) {
  // The shipped profile paper: the paper's simulated sonar (no specular loss, nothing else heard); every
  // other simulator key as config/sim.yaml has it.
  const std::string dir = std::string(YAMABICO_SOURCE_DIR) + "/config";
  sim::SimConfig shipped, paper;
  ConfigSet(dir).load("sim.yaml", shipped);
  ConfigSet(dir, "paper").load("sim.yaml", paper);
  EXPECT_DOUBLE_EQ(shipped.sonar.max_incidence_deg, 20.0);
  EXPECT_GT(shipped.sonar.corner_echo_range, 0.0);
  EXPECT_GT(shipped.sonar.edge_echo_range, 0.0);
  EXPECT_DOUBLE_EQ(paper.sonar.max_incidence_deg, 90.0);
  EXPECT_DOUBLE_EQ(paper.sonar.corner_echo_range, 0.0);
  EXPECT_DOUBLE_EQ(paper.sonar.edge_echo_range, 0.0);
  paper.sonar.max_incidence_deg = shipped.sonar.max_incidence_deg;
  paper.sonar.corner_echo_range = shipped.sonar.corner_echo_range;
  paper.sonar.edge_echo_range = shipped.sonar.edge_echo_range;
  YAML::Emitter a, b;
  a << configToYaml(shipped);
  b << configToYaml(paper);
  EXPECT_EQ(std::string(a.c_str()), std::string(b.c_str()));
}

TEST(ConfigProfile, OneStepIsThePapersLearningRule) {
  // `--profile paper,onestep`: the paper's simulation learned with the paper's rule; `paper` alone keeps
  // the package's learner.
  const std::string dir = std::string(YAMABICO_SOURCE_DIR) + "/config";
  learning::TrainSetup shipped = learning::loadTrainSetup(ConfigSet(dir));
  learning::TrainSetup paper = learning::loadTrainSetup(ConfigSet(dir, "paper"));
  const learning::TrainSetup literal = learning::loadTrainSetup(ConfigSet(dir, "paper,onestep"));
  EXPECT_GT(shipped.train.learn.lambda, 0.0);
  YAML::Emitter a, b;
  a << configToYaml(shipped.train);
  b << configToYaml(paper.train);
  EXPECT_EQ(std::string(a.c_str()), std::string(b.c_str()));  // the same trainer
  EXPECT_EQ(paper.train.learn.reverse_actions, shipped.train.learn.reverse_actions);
  EXPECT_DOUBLE_EQ(literal.train.learn.lambda, 0.0);
  EXPECT_FALSE(literal.train.learn.timeout_terminal);
  EXPECT_TRUE(literal.train.learn.reverse_actions);
  EXPECT_DOUBLE_EQ(literal.sim.sonar.max_incidence_deg, 90.0);
  EXPECT_EQ(literal.train.max_episodes, shipped.train.max_episodes);
}
