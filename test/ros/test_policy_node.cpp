// rostest of the q_policy node (policy_node.test):
//  - execute mode against a fake state stream: a hand-made policy's greedy action comes out for
//    each state, with the state's stamp; status and marker published; a policy saved without the
//    reversing actions never sends one, and its status marks them;
//  - bad policies, bad parameters and a quantizer with another map are refused with a message;
//  - learn mode from launch/q_policy.launch: the update after a success, the table saved when done.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <visualization_msgs/Marker.h>

#include "test_common.h"
#include "yamabico_rl/EpisodeEvent.h"
#include "yamabico_rl/PolicyStatus.h"
#include "yamabico_rl/SonarState.h"
#include "yamabico_rl/TargetObservation.h"
#include "yamabico_rl/WheelCommand.h"
#include "yamabico_rl/learning/table_policy.h"
#include "yamabico_rl/learning/state_space.h"
#include "yamabico_rl/learning/train_setup.h"
#include "yamabico_rl/sonar/som_file.h"

extern char** environ;

using namespace yamabico_rl;
using yamabico_rl::test::waitFor;

namespace {

std::string tempDir(const std::string& name) {
  char tmpl[256];
  std::snprintf(tmpl, sizeof(tmpl), "/tmp/yamabico_%s_XXXXXX", name.c_str());
  const char* d = mkdtemp(tmpl);
  return d ? d : "";
}

std::string mapFile() {
  std::string m;
  ros::param::get("~map_file", m);
  return m;
}

/** A hand-made policy: in a few states one action is clearly best. */
struct HandMade {
  learning::StateSpace space{11, 224};
  learning::QTable q{11 * 224, 9};
  HandMade() {
    q.set(space.index(4, 10), 8, 0.9);   // centre_medium, far node 10: Fw/Fw
    q.set(space.index(0, 10), 3, 0.6);   // left_small: St/Bw
    q.set(space.index(8, 150), 0, 0.4);  // right_large, near code 54: Bw/Bw
    q.set(space.index(9, 20), 5, 0.7);   // lost_left: St/Fw
    q.set(space.index(9, 20), 2, 0.1);
  }
};

/** The hand-made policy, saved with a config.yaml that allows the paper's 9 actions (reverse_actions: true). */
std::string writeHandMade(const std::string& name) {
  const std::string dir = tempDir(name);
  const HandMade h;
  learning::TrainSetup setup;
  setup.train.learn.reverse_actions = true;
  learning::saveTable(dir, h.q, sonar::loadSomMap(mapFile()), 11, learning::trainSetupToYaml(setup), "");
  return dir;
}

/** Runs a command to its end; returns its exit status and output. */
int runCommand(const std::string& cmd, std::string& out) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[512];
  out.clear();
  while (fgets(buf, sizeof(buf), p)) out += buf;
  return pclose(p);
}

/** A node process started by this test (and ended by it, by its pid). */
class Spawned {
 public:
  explicit Spawned(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (posix_spawnp(&pid_, argv[0], nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~Spawned() { stop(); }
  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      exit_status_ = status;
      pid_ = -1;
      return false;
    }
    return true;
  }
  int exitStatus() const { return exit_status_; }
  void stop() {
    if (!running()) return;
    kill(pid_, SIGINT);
    for (int i = 0; i < 500 && running(); ++i) ros::WallDuration(0.01).sleep();
    if (running()) {
      kill(pid_, SIGKILL);
      waitpid(pid_, &exit_status_, 0);
      pid_ = -1;
    }
  }

 private:
  pid_t pid_ = -1;
  int exit_status_ = -1;
};

TargetObservation obs(double t, int state, bool visible, double cx) {
  TargetObservation m;
  m.header.stamp = ros::Time(t);
  m.state = static_cast<uint8_t>(state);
  m.visible = visible;
  m.cx_norm = cx;
  return m;
}

SonarState sonarState(double t, int state, int count = 224) {
  SonarState m;
  m.header.stamp = ros::Time(t);
  m.state = static_cast<uint16_t>(state);
  m.state_count = static_cast<uint16_t>(count);
  m.zone = state >= 96 ? SonarState::NEAR : SonarState::FAR;
  return m;
}

/** What a test sees of a q_policy node in one namespace: its wheel commands and status, recorded, and
 *  publishers of the two halves of its state. */
struct NodeIo {
  explicit NodeIo(ros::NodeHandle& nh)
      : c(nh.subscribe<WheelCommand>("wheel_cmd", 100, [this](const WheelCommand::ConstPtr& m) { cmds.push_back(*m); })),
        s(nh.subscribe<PolicyStatus>("q_policy/status", 100, [this](const PolicyStatus::ConstPtr& m) { status.push_back(*m); })),
        po(nh.advertise<TargetObservation>("target/observation", 10)),
        ps(nh.advertise<SonarState>("sonar/state", 10)) {}
  /** Both ways connected to the node. */
  bool connected() const {
    return po.getNumSubscribers() > 0 && ps.getNumSubscribers() > 0 && c.getNumPublishers() > 0 && s.getNumPublishers() > 0;
  }
  std::vector<WheelCommand> cmds;
  std::vector<PolicyStatus> status;
  ros::Subscriber c, s;
  ros::Publisher po, ps;
};

}  // namespace

TEST(PolicyNode, ExecuteModeSendsTheGreedyActionWithTheStatesStamp) {
  const std::string dir = writeHandMade("handmade");
  Spawned node({"rosrun", "yamabico_rl", "q_policy", "__name:=q_policy", "__ns:=handmade", "_policy:=" + dir,
                "_mode:=execute", "_seed:=1"});
  ros::NodeHandle nh("handmade");
  NodeIo io(nh);
  std::vector<visualization_msgs::Marker> markers;
  ros::Subscriber k = nh.subscribe<visualization_msgs::Marker>("q_policy/marker", 100,
                                                               [&](const visualization_msgs::Marker::ConstPtr& m) { markers.push_back(*m); });
  ASSERT_TRUE(waitFor([&] {
    return io.connected() && k.getNumPublishers() > 0;
  }, 30)) << "the node did not come up";

  struct Case {
    int vision;       // what the tracker says
    bool visible;
    double cx;
    int sonar;
    int action;       // the hand-made policy's greedy action
    int state_vision; // the vision state the node uses
  };
  const Case cases[] = {{4, true, 0.5, 10, 8, 4},  {0, true, 0.1, 10, 3, 0}, {8, true, 0.9, 150, 0, 8},
                        {10, false, 0, 150, -1, 10},  // lost on the right (last seen at x 0.9): unvisited, any action
                        {0, true, 0.2, 10, 3, 0},  {10, false, 0, 20, 5, 9}};  // lost: the node remembers the left side
  const HandMade h;
  double t = 10.0;
  for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); ++i, t += 0.2) {
    const Case& cs = cases[i];
    const size_t n = io.cmds.size();
    if (i % 2) {  // either half may come first
      io.ps.publish(sonarState(t, cs.sonar));
      io.po.publish(obs(t, cs.vision, cs.visible, cs.cx));
    } else {
      io.po.publish(obs(t, cs.vision, cs.visible, cs.cx));
      io.ps.publish(sonarState(t, cs.sonar));
    }
    ASSERT_TRUE(waitFor([&] { return io.cmds.size() > n && io.status.size() > n; }, 10)) << "no command for state " << i;
    const WheelCommand& cmd = io.cmds.back();
    EXPECT_EQ(cmd.header.stamp, ros::Time(t)) << "state " << i;
    const int a = learning::actionIndex({cmd.left, cmd.right});
    if (cs.action >= 0) {
      EXPECT_EQ(a, cs.action) << "state " << i;
    }
    const PolicyStatus& st = io.status.back();
    EXPECT_EQ(st.header.stamp, ros::Time(t));
    EXPECT_EQ(st.vision_state, cs.state_vision) << "state " << i;
    EXPECT_EQ(st.sonar_state, cs.sonar);
    EXPECT_EQ(st.state, h.space.index(cs.state_vision, cs.sonar));
    EXPECT_EQ(st.action, a);
    EXPECT_EQ(st.action_name, learning::actionName(a));
    EXPECT_EQ(st.mode, "execute");
    for (int b = 0; b < 9; ++b) EXPECT_EQ(st.q[b], h.q.q(st.state, b));
    for (int b = 0; b < 9; ++b) EXPECT_TRUE(st.allowed[b]);  // its config.yaml: the paper's 9 actions
    EXPECT_EQ(st.temperature, 0.0);
  }
  ASSERT_TRUE(waitFor([&] { return !markers.empty(); }, 5));
  EXPECT_EQ(markers.back().header.frame_id, "base_link");
  EXPECT_EQ(markers.back().type, visualization_msgs::Marker::TEXT_VIEW_FACING);
  EXPECT_NE(markers.back().text.find("Lost-Lt"), std::string::npos) << markers.back().text;
  EXPECT_NE(markers.back().text.find("St/Fw"), std::string::npos) << markers.back().text;

  // A half without its partner gives nothing; an old stamp is ignored.
  const size_t n = io.cmds.size();
  io.po.publish(obs(t + 1.0, 4, true, 0.5));
  io.ps.publish(sonarState(t - 1.0, 10));
  EXPECT_FALSE(waitFor([&] { return io.cmds.size() > n; }, 0.5));

  // A quantizer running another map: the node stops, naming both state counts.
  io.ps.publish(sonarState(t + 2.0, 10, 140));
  ASSERT_TRUE(waitFor([&] { return !node.running(); }, 10)) << "the node kept running";
  EXPECT_NE(node.exitStatus(), 0);
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(PolicyNode, APolicyWithoutReversingActionsNeverSendsOne) {
  // The hand-made table saved without a config.yaml runs the package's defaults (config/train.yaml:
  // reverse_actions false): in right_large + near code 54 its best value is Bw/Bw's, which the node must
  // not send; the status marks the three as masked.
  const std::string dir = tempDir("masked");
  const HandMade h;
  learning::saveTable(dir, h.q, sonar::loadSomMap(mapFile()), 11, "", "");
  Spawned node({"rosrun", "yamabico_rl", "q_policy", "__name:=q_policy", "__ns:=masked", "_policy:=" + dir,
                "_mode:=execute", "_seed:=1"});
  ros::NodeHandle nh("masked");
  NodeIo io(nh);
  ASSERT_TRUE(waitFor([&] { return io.connected(); }, 30)) << "the node did not come up";
  io.po.publish(obs(10.0, 8, true, 0.9));
  io.ps.publish(sonarState(10.0, 150));
  ASSERT_TRUE(waitFor([&] { return !io.cmds.empty() && !io.status.empty(); }, 10)) << "no command";
  const int a = learning::actionIndex({io.cmds.back().left, io.cmds.back().right});
  const PolicyStatus& st = io.status.back();
  EXPECT_EQ(st.state, h.space.index(8, 150));
  EXPECT_EQ(st.action, a);
  for (int b : {0, 1, 3}) {  // Bw/Bw, Bw/St, St/Bw
    EXPECT_FALSE(st.allowed[b]) << learning::actionName(b);
    EXPECT_NE(a, b) << "sent the masked " << learning::actionName(b);
  }
  for (int b : {2, 4, 5, 6, 7, 8}) EXPECT_TRUE(st.allowed[b]) << learning::actionName(b);
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(PolicyNode, BadPoliciesAndParametersAreRefused) {
  std::string out;
  // No policy there.
  EXPECT_NE(runCommand("rosrun yamabico_rl q_policy __name:=bad1 _policy:=/nonexistent/policy", out), 0);
  EXPECT_NE(out.find("no policy at '/nonexistent/policy'"), std::string::npos) << out;
  // A corrupt table.
  const std::string dir = writeHandMade("corrupt");
  {
    std::ofstream f(dir + "/q_table.txt");
    f << "yamabico_q_table 1\nvision_states 11\nsonar_states 224\nactions 9\nmap x.map\nvalues\n0 0 0\n";
  }
  EXPECT_NE(runCommand("rosrun yamabico_rl q_policy __name:=bad2 _policy:=" + dir, out), 0);
  EXPECT_NE(out.find(dir + "/q_table.txt"), std::string::npos) << out;
  // A policy whose map is not the quantizer's.
  const std::string good = writeHandMade("mismatch");
  sonar::KohonenMap other = sonar::loadSomMap(mapFile());
  Eigen::MatrixXd w = other.weights();
  w(0, 0) += 0.01;
  other.setWeights(w);
  sonar::saveSomMap(good + "/other.map", other);
  EXPECT_NE(runCommand("rosrun yamabico_rl q_policy __name:=bad3 _policy:=" + good + " _map_file:=" + good + "/other.map", out), 0);
  EXPECT_NE(out.find("is not the map the policy"), std::string::npos) << out;
  // Execute mode needs a policy; learn mode needs a save_dir, a batch of 1 and no easy missions.
  EXPECT_NE(runCommand("rosrun yamabico_rl q_policy __name:=bad4", out), 0);
  EXPECT_NE(out.find("/bad4/policy' is empty"), std::string::npos) << out;
  EXPECT_NE(runCommand("rosrun yamabico_rl q_policy __name:=bad5 _mode:=learn _map_file:=" + mapFile(), out), 0);
  EXPECT_NE(out.find("/bad5/save_dir' is empty"), std::string::npos) << out;
  EXPECT_NE(runCommand("rosrun yamabico_rl q_policy __name:=bad6 _mode:=learn _save_dir:=" + good + " _policy:=" + good +
                           " _lem/enabled:=true", out), 0);
  EXPECT_NE(out.find("/bad6/lem/enabled' is true"), std::string::npos) << out;
  EXPECT_NE(runCommand("rosrun yamabico_rl q_policy __name:=bad10 _mode:=learn _save_dir:=" + good + " _policy:=" + good +
                           " _batch:=4", out), 0);
  EXPECT_NE(out.find("/bad10/batch' = 4 with"), std::string::npos) << out;
  EXPECT_NE(runCommand("rosrun yamabico_rl q_policy __name:=bad7 _mode:=greedy _policy:=" + good, out), 0);
  EXPECT_NE(out.find("/bad7/mode' = 'greedy'"), std::string::npos) << out;
  EXPECT_NE(runCommand("rosrun yamabico_rl q_policy __name:=bad8 _policy:=" + good + " _learning/alfa:=0.1", out), 0);
  EXPECT_NE(out.find("unknown parameter '/bad8/learning/alfa'"), std::string::npos) << out;
  EXPECT_NE(runCommand("rosrun yamabico_rl q_policy __name:=bad9 _policy:=" + good + " _learning/alpha:=1.5", out), 0);
  EXPECT_NE(out.find("'/bad9/learning/alpha' = 1.5 is outside its allowed range"), std::string::npos) << out;
  std::system(("rm -rf '" + dir + "' '" + good + "'").c_str());
}

TEST(PolicyNode, LearnModeFromTheLaunchFileUpdatesAndSavesWhenDone) {
  // launch/q_policy.launch runs q_policy in learn mode from zero (policy_node.test), max_episodes 2.
  ros::NodeHandle nh;
  NodeIo io(nh);
  std::string save_dir;
  ASSERT_TRUE(ros::param::get("/q_policy/save_dir", save_dir));
  double alpha = 0, step_reward = 0, collision_reward = 0;
  ASSERT_TRUE(ros::param::get("/q_policy/learning/alpha", alpha));
  ASSERT_TRUE(ros::param::get("/q_policy/learning/step_reward", step_reward));
  ASSERT_TRUE(ros::param::get("/q_policy/learning/collision_reward", collision_reward));
  ros::Publisher pe = nh.advertise<EpisodeEvent>("episode", 10);
  // The node's diagnostics count the episode events it received: the test waits for each event to
  // be in before it sends the states of that stamp (they come on other connections).
  long long events_in = -1;
  ros::Subscriber d = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 100, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
        for (const auto& st : m->status) {
          if (st.name != "q_policy: q_policy") continue;
          for (const auto& kv : st.values) {
            if (kv.key == "episode events received") events_in = std::atoll(kv.value.c_str());
          }
        }
      });
  ASSERT_TRUE(waitFor([&] {
    return io.connected() && pe.getNumSubscribers() > 0;
  }, 30));
  const learning::StateSpace space(11, 224);
  auto state = [&](double t, int v, int so) {
    const size_t n = io.status.size();
    io.po.publish(obs(t, v, v < 9, v < 9 ? 0.5 : 0.0));
    io.ps.publish(sonarState(t, so));
    EXPECT_TRUE(waitFor([&] { return io.status.size() > n; }, 10)) << "no answer at " << t;
  };
  auto end = [&](double t, uint32_t episode, uint8_t outcome) {
    EpisodeEvent e;
    e.header.stamp = ros::Time(t);
    e.episode = episode;
    e.outcome = outcome;
    pe.publish(e);
    EXPECT_TRUE(waitFor([&] { return events_in >= static_cast<long long>(episode) + 1; }, 10))
        << "the node did not report episode event " << episode;
  };
  // Episode 0: one decision, then success (the event first, then the terminal state and the next
  // episode's first state at the same stamp).
  state(1.0, 4, 10);
  ASSERT_EQ(io.status.back().role, "decide");
  const int a0 = io.status.back().action;
  EXPECT_GT(io.status.back().temperature, 0.0);
  end(1.2, 0, EpisodeEvent::SUCCESS);
  state(1.2, 5, 10);
  EXPECT_EQ(io.status.back().role, "terminal");
  EXPECT_EQ(io.status.back().outcome, "success");
  const double expect = alpha * (1.0 + step_reward);
  EXPECT_DOUBLE_EQ(io.status.back().q[0], 0.0);
  state(1.2, 4, 10);  // episode 1's first state: the updated entry shows in its Q values
  EXPECT_EQ(io.status.back().role, "decide");
  EXPECT_EQ(io.status.back().episode, 1u);
  EXPECT_DOUBLE_EQ(io.status.back().q[a0], expect);
  EXPECT_EQ(io.status.back().episodes, 1u);
  EXPECT_DOUBLE_EQ(io.status.back().success_rate, 1.0);
  const int a1 = io.status.back().action;
  // Episode 1 ends in a collision after one period: the second episode, so the node saves and stops.
  // When it sampled a0 again, that entry takes the collision's terminal update too.
  const double saved = a1 == a0 ? (1.0 - alpha) * expect + alpha * (collision_reward + step_reward) : expect;
  end(1.4, 1, EpisodeEvent::COLLISION);
  state(1.4, 9, 200);
  EXPECT_EQ(io.status.back().outcome, "collision");
  ASSERT_TRUE(waitFor([&] {
    struct stat st;
    return stat((save_dir + "/q_table.txt").c_str(), &st) == 0;
  }, 10)) << "nothing saved to " << save_dir;
  const learning::TableFiles p = learning::loadTable(save_dir);
  EXPECT_DOUBLE_EQ(p.q.q(space.index(4, 10), a0), saved);
  if (a1 != a0) {
    EXPECT_DOUBLE_EQ(p.q.q(space.index(4, 10), a1), alpha * (collision_reward + step_reward));
  }
  EXPECT_FALSE(p.config_yaml.empty());
  EXPECT_NE(p.summary_json.find("\"episodes\": 2"), std::string::npos) << p.summary_json;
  std::ifstream curve(save_dir + "/learning_curve.csv");
  std::string header, row;
  std::getline(curve, header);
  EXPECT_EQ(header.rfind("episode,full_task,start_distance,outcome", 0), 0u);
  int rows = 0;
  while (std::getline(curve, row)) ++rows;
  EXPECT_EQ(rows, 2);
  std::system(("rm -rf '" + save_dir + "'").c_str());
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_policy_node");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
