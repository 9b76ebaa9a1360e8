// rostest: the camera node end to end (camera.test; the first two tests also through robot.launch in
// robot_camera.test). Frames from a folder at the rate with their camera_info, tracked; when they stop
// (the camera killed), q_policy stops the robot and the camera's absence shows in the tracker's and the
// policy's diagnostics; a folder without loop ends with a WARN; bad sources and parameters stop the
// node with one message.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "test_common.h"
#include "yamabico_rl/SonarState.h"
#include "yamabico_rl/TargetObservation.h"
#include "yamabico_rl/WheelCommand.h"

using namespace yamabico_rl;
using yamabico_rl::test::waitFor;

namespace {

/** The last /diagnostics status (level, message, values) whose name contains `name`. */
class Diagnostics {
 public:
  explicit Diagnostics(const std::string& name) : name_(name) {
    sub_ = ros::NodeHandle().subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 50, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
          for (const auto& s : m->status) {
            if (s.name.find(name_) == std::string::npos || s.name.find("rate") != std::string::npos) continue;
            message = s.message;
            level = s.level;
            for (const auto& kv : s.values) values[kv.key] = kv.value;
          }
        });
  }
  double number(const std::string& key) const {
    const auto it = values.find(key);
    return it == values.end() ? -1.0 : std::stod(it->second);
  }
  std::string name_, message;
  int level = -1;
  std::map<std::string, std::string> values;

 private:
  ros::Subscriber sub_;
};

std::string run(const std::string& cmd, int* status) {
  FILE* p = popen(("timeout 30 " + cmd + " 2>&1").c_str(), "r");
  std::string out;
  char buf[512];
  while (p && fgets(buf, sizeof(buf), p)) out += buf;
  *status = p ? pclose(p) : -1;
  return out;
}

}  // namespace

TEST(CameraNode, FramesAtTheRateWithCameraInfoAreTracked) {
  ros::NodeHandle nh("cam");
  std::vector<sensor_msgs::Image::ConstPtr> images;
  std::vector<sensor_msgs::CameraInfo::ConstPtr> infos;
  std::vector<TargetObservation> obs;
  ros::Subscriber si = nh.subscribe<sensor_msgs::Image>("camera/image_raw", 50,
                                                        [&](const sensor_msgs::Image::ConstPtr& m) { images.push_back(m); });
  ros::Subscriber sc = nh.subscribe<sensor_msgs::CameraInfo>(
      "camera/camera_info", 50, [&](const sensor_msgs::CameraInfo::ConstPtr& m) { infos.push_back(m); });
  ros::Subscriber so = nh.subscribe<TargetObservation>("target/observation", 50,
                                                       [&](const TargetObservation::ConstPtr& m) { obs.push_back(*m); });
  ASSERT_TRUE(waitFor([&] { return images.size() >= 7 && infos.size() >= 7 && obs.size() >= 6; }, 30.0))
      << images.size() << " images, " << infos.size() << " camera_info, " << obs.size() << " observations";
  const sensor_msgs::Image& im = *images.back();
  EXPECT_EQ(im.encoding, "bgr8");
  EXPECT_EQ(im.width, 160u);
  EXPECT_EQ(im.height, 120u);
  EXPECT_EQ(im.header.frame_id, "camera_optical_frame");
  // 5 Hz: 0.2 s between stamps on average (a loaded machine may delay one).
  const double span = (images.back()->header.stamp - images[images.size() - 7]->header.stamp).toSec();
  EXPECT_NEAR(span / 6, 0.2, 0.06);
  // The nominal 60 degree pinhole: fx = 80 / tan(30 deg), principal point in the middle.
  const sensor_msgs::CameraInfo& ci = *infos.back();
  EXPECT_EQ(ci.width, 160u);
  EXPECT_NEAR(ci.K[0], 80.0 / std::tan(M_PI / 6), 1e-6);
  EXPECT_NEAR(ci.K[2], 80.0, 1e-9);
  EXPECT_NEAR(ci.K[5], 60.0, 1e-9);
  EXPECT_EQ(ci.header.stamp, infos.back()->header.stamp);
  // The folder's three frames, in name order, again and again: left, centre, right.
  std::map<std::string, int> positions;
  for (size_t i = obs.size() - 6; i < obs.size(); ++i) ++positions[obs[i].position];
  EXPECT_EQ(positions["left"], 2);
  EXPECT_EQ(positions["centre"], 2);
  EXPECT_EQ(positions["right"], 2);
  for (size_t i = obs.size() - 5; i < obs.size(); ++i) {
    const std::string before = obs[i - 1].position, now = obs[i].position;
    EXPECT_TRUE((before == "left" && now == "centre") || (before == "centre" && now == "right") ||
                (before == "right" && now == "left"))
        << before << " -> " << now;
  }
  Diagnostics camera("cam/camera");
  ASSERT_TRUE(waitFor([&] { return camera.level >= 0; }, 15.0));
  EXPECT_EQ(camera.level, diagnostic_msgs::DiagnosticStatus::OK) << camera.message;
  EXPECT_NE(camera.message.find("streaming folder"), std::string::npos) << camera.message;
  EXPECT_EQ(camera.values["camera_info"].find("nominal"), 0u) << camera.values["camera_info"];
}

TEST(CameraNode, WhenTheFramesStopThePolicyStopsTheRobotAndDiagnosticsSayWhy) {
  ros::NodeHandle nh("cam");
  ros::Publisher sonar = nh.advertise<SonarState>("sonar/state", 10);
  std::vector<WheelCommand> cmds;
  std::vector<ros::WallTime> cmd_times;
  ros::Subscriber sw = nh.subscribe<WheelCommand>("wheel_cmd", 1000, [&](const WheelCommand::ConstPtr& m) {
    cmds.push_back(*m);
    cmd_times.push_back(ros::WallTime::now());
  });
  Diagnostics policy("cam/q_policy"), tracker("cam/target_tracker: tracker");
  ASSERT_TRUE(waitFor([&] { return sonar.getNumSubscribers() > 0 && sw.getNumPublishers() > 0; }, 30.0));
  // Sonar states at 10 Hz (stamped now, as the base driver stamps them): the policy pairs each camera
  // frame with one and drives. With ~feed_sonar false (robot_camera.test) they come from the base.
  const bool feed_sonar = ros::NodeHandle("~").param("feed_sonar", true);
  ros::WallTimer feed = nh.createWallTimer(ros::WallDuration(0.1), [&](const ros::WallTimerEvent&) {
    if (!feed_sonar) return;
    SonarState s;
    s.header.stamp = ros::Time::now();
    s.state = 10;
    s.state_count = 224;
    s.zone = SonarState::FAR;
    sonar.publish(s);
  });
  // Driving, not stopping for want of states: a command that moves a wheel.
  ASSERT_TRUE(waitFor([&] {
    for (const WheelCommand& c : cmds) {
      if (c.left != 0 || c.right != 0) return true;
    }
    return false;
  }, 30.0)) << "q_policy did not drive on the camera's frames (" << cmds.size() << " commands, all 0 / 0)";
  ASSERT_TRUE(waitFor([&] { return policy.values.count("deadline: periods stopped") > 0; }, 15.0));
  const double stopped_before = policy.number("deadline: periods stopped");
  // The camera dies (or is unplugged): no more frames.
  int status = 0;
  const std::string out = run("rosnode kill /cam/camera", &status);
  ASSERT_EQ(status, 0) << out;
  const ros::WallTime killed = ros::WallTime::now();
  // Within a second: stop commands (0 / 0), every control period.
  ASSERT_TRUE(waitFor([&] {
    int stops = 0;
    for (size_t i = 0; i < cmds.size(); ++i) stops += cmd_times[i] > killed + ros::WallDuration(0.4) && cmds[i].left == 0 && cmds[i].right == 0;
    return stops >= 3;
  }, 10.0)) << "the robot was not stopped";
  for (size_t i = 0; i < cmds.size(); ++i) {
    if (cmd_times[i] > killed + ros::WallDuration(0.6)) {
      EXPECT_EQ(cmds[i].left, 0) << i;
      EXPECT_EQ(cmds[i].right, 0) << i;
    }
  }
  // The policy says it stopped for want of states, the tracker that no image comes.
  EXPECT_TRUE(waitFor([&] { return policy.number("deadline: periods stopped") >= stopped_before + 3; }, 15.0));
  EXPECT_TRUE(waitFor([&] { return tracker.message.find("no image on") != std::string::npos; }, 15.0))
      << tracker.message;
  EXPECT_EQ(tracker.level, diagnostic_msgs::DiagnosticStatus::WARN);
  EXPECT_NE(tracker.message.find("camera/image_raw for"), std::string::npos) << tracker.message;
  feed.stop();
}

TEST(CameraNode, AFolderWithoutLoopEndsWithAWarning) {
  Diagnostics camera("end/camera");
  ASSERT_TRUE(waitFor([&] { return camera.message.find("end of folder") != std::string::npos; }, 30.0))
      << camera.message;
  EXPECT_EQ(camera.level, diagnostic_msgs::DiagnosticStatus::WARN);
  EXPECT_EQ(camera.number("frames published"), 3);
}

TEST(CameraNodeStartup, BadSourcesAndParametersAreRefusedWithOneMessage) {
  int status = 0;
  std::string out = run("rosrun yamabico_rl yamabico_camera __name:=bad_camera1 _source:=/nonexistent/frames", &status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("no such file or folder '/nonexistent/frames'"), std::string::npos) << out;
  out = run("rosrun yamabico_rl yamabico_camera __name:=bad_camera2 _source:=/tmp _encoding:=mono8", &status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("'encoding' = 'mono8' must be 'bgr8' or 'rgb8'"), std::string::npos) << out;
  out = run("rosrun yamabico_rl yamabico_camera __name:=bad_camera3 _rate:=0.0", &status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("rate"), std::string::npos) << out;
  out = run("rosrun yamabico_rl yamabico_camera __name:=bad_camera4 _sorce:=/dev/video0", &status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("unknown parameter '/bad_camera4/sorce'"), std::string::npos) << out;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_camera_node");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
