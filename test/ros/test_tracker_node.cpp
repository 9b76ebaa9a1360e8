// rostest: the target_tracker node end to end.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <std_srvs/Empty.h>
#include <std_srvs/Trigger.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "test_common.h"
#include "yamabico_rl/EpisodeEvent.h"
#include "yamabico_rl/TargetObservation.h"
#include "yamabico_rl/common/yaml_params.h"
#include "yamabico_rl/vision/synthetic_scene.h"
#include "yamabico_rl/vision/tracker_config.h"
#include "yamabico_rl/vision/vision_state.h"

using yamabico_rl::TargetObservation;
using yamabico_rl::test::waitFor;
namespace vision = yamabico_rl::vision;

namespace {

sensor_msgs::ImagePtr makeImage(const vision::SyntheticScene& s, const ros::Time& stamp,
                                const std::string& encoding = "bgr8", int width = 320, int height = 240) {
  cv::Mat bgr;
  vision::renderSyntheticScene(s, width, height, bgr);
  sensor_msgs::ImagePtr m(new sensor_msgs::Image);
  m->header.stamp = stamp;
  m->header.frame_id = "camera_optical_frame";
  m->width = width;
  m->height = height;
  m->encoding = encoding;
  m->step = 3 * width;
  m->data.assign(bgr.data, bgr.data + bgr.total() * 3);
  if (encoding == "rgb8") {
    for (size_t i = 0; i < m->data.size(); i += 3) std::swap(m->data[i], m->data[i + 2]);
  }
  return m;
}

vision::SyntheticScene target(double cx, double height) {
  vision::SyntheticScene s;
  s.target_cx = cx;
  s.target_height = height;
  s.target_width = 0.6 * height;
  s.target_bottom = std::min(1.2, 0.45 + 0.5 * height);
  return s;
}

vision::SyntheticScene empty() {
  vision::SyntheticScene s;
  s.target_present = false;
  return s;
}

class TrackerNode : public ::testing::Test {
 protected:
  void SetUp() override {
    image_pub_ = nh_.advertise<sensor_msgs::Image>("camera/image_raw", 20);
    obs_sub_ = nh_.subscribe<TargetObservation>("target/observation", 100,
                                                [this](const TargetObservation::ConstPtr& m) {
                                                  by_stamp_[m->header.stamp.toNSec()] = *m;
                                                  order_.push_back(m->header.stamp);
                                                });
    ASSERT_TRUE(waitFor([&] { return image_pub_.getNumSubscribers() > 0 && obs_sub_.getNumPublishers() > 0; }, 20.0))
        << "target_tracker did not come up";
  }

  ros::Time nextStamp() { return ros::Time(1000 + (++counter_), 5000); }

  /** Publishes an image and waits for its observation. */
  TargetObservation observe(const vision::SyntheticScene& s, const std::string& encoding = "bgr8") {
    const ros::Time t = nextStamp();
    image_pub_.publish(makeImage(s, t, encoding));
    EXPECT_TRUE(waitFor([&] { return by_stamp_.count(t.toNSec()) > 0; })) << "no observation for stamp " << t;
    return by_stamp_.count(t.toNSec()) ? by_stamp_[t.toNSec()] : TargetObservation();
  }

  bool setParams(const std::map<std::string, int>& ints, dynamic_reconfigure::Config* result = nullptr) {
    dynamic_reconfigure::Reconfigure srv;
    for (const auto& [name, value] : ints) {
      dynamic_reconfigure::IntParameter p;
      p.name = name;
      p.value = value;
      srv.request.config.ints.push_back(p);
    }
    const bool ok = ros::service::call("target_tracker/set_parameters", srv);
    if (result) *result = srv.response.config;
    return ok;
  }

  ros::NodeHandle nh_;
  ros::Publisher image_pub_;
  ros::Subscriber obs_sub_;
  std::map<uint64_t, TargetObservation> by_stamp_;
  std::vector<ros::Time> order_;
  static int counter_;
};
int TrackerNode::counter_ = 0;

}  // namespace

TEST_F(TrackerNode, ObservationsCarryTheImageStampsAndStates) {
  ASSERT_TRUE(ros::service::waitForService("target_tracker/reset_memory", 10000));
  std_srvs::Empty e;
  ASSERT_TRUE(ros::service::call("target_tracker/reset_memory", e));
  const struct {
    vision::SyntheticScene scene;
    const char* state;
  } cases[] = {
      {target(0.15, 0.5), "left_medium"},   {target(0.5, 0.2), "centre_small"}, {target(0.85, 0.85), "right_large"},
      {empty(), "lost_right"},              {target(0.3, 0.5), "left_medium"},  {empty(), "lost_left"},
  };
  // One image at a time: the tracker keeps only the latest `queue_size` (5) images, and a burst
  // would lose the oldest on a loaded machine.
  std::vector<ros::Time> sent;
  for (const auto& c : cases) {
    observe(c.scene);
    sent.push_back(ros::Time(1000 + counter_, 5000));
  }
  ASSERT_EQ(by_stamp_.size(), sent.size());
  for (size_t i = 0; i < sent.size(); ++i) {
    const TargetObservation& o = by_stamp_[sent[i].toNSec()];
    EXPECT_EQ(o.header.stamp, sent[i]);
    EXPECT_EQ(o.header.frame_id, "camera_optical_frame");
    EXPECT_EQ(o.state_name, cases[i].state) << "image " << i;
    EXPECT_EQ(o.state, vision::parseState(cases[i].state));
    EXPECT_EQ(o.image_width, 320u);
    EXPECT_EQ(o.image_height, 240u);
    EXPECT_GE(o.processing_time, 0.0f);
    if (o.visible) {
      EXPECT_GT(o.area, 0);
      EXPECT_NEAR(o.size_measure, o.size_height / 240.0, 1e-9);
      EXPECT_EQ(o.size_height, o.bbox_height);  // clean image: no stray rows
      EXPECT_NEAR(o.cx_norm, (o.cx + 0.5) / 320.0, 1e-9);
      EXPECT_FALSE(o.position.empty());
    } else {
      EXPECT_EQ(o.area, 0);
      EXPECT_TRUE(o.position.empty());
      EXPECT_TRUE(o.size.empty());
    }
  }
  // In the order they were sent.
  ASSERT_GE(order_.size(), sent.size());
  EXPECT_TRUE(std::equal(sent.begin(), sent.end(), order_.end() - sent.size()));
}

TEST_F(TrackerNode, DebugImageOnlyOnDemand) {
  std::vector<sensor_msgs::Image::ConstPtr> debug;
  ros::Subscriber sub = nh_.subscribe<sensor_msgs::Image>(
      "target/debug_image", 10, [&](const sensor_msgs::Image::ConstPtr& m) { debug.push_back(m); });
  ASSERT_TRUE(waitFor([&] { return sub.getNumPublishers() > 0; }));
  const ros::Time t = nextStamp();
  image_pub_.publish(makeImage(target(0.5, 0.5), t));
  ASSERT_TRUE(waitFor([&] { return !debug.empty() && debug.back()->header.stamp == t; }));
  EXPECT_EQ(debug.back()->encoding, "bgr8");
  EXPECT_EQ(debug.back()->width, 320u);
  EXPECT_EQ(debug.back()->height, 240u);
  // The state label's black box in the top-left corner.
  EXPECT_EQ(debug.back()->data[3 * (2 * 320 + 2)], 0);
  sub.shutdown();
  // Still observing without a debug subscriber.
  EXPECT_TRUE(observe(target(0.5, 0.5)).visible);
}

TEST_F(TrackerNode, WrongEncodingIsDroppedAndTheNodeGoesOn) {
  const ros::Time bad = nextStamp();
  sensor_msgs::ImagePtr mono = makeImage(target(0.5, 0.5), bad);
  mono->encoding = "mono8";
  image_pub_.publish(mono);
  const ros::Time malformed = nextStamp();
  sensor_msgs::ImagePtr cut = makeImage(target(0.5, 0.5), malformed);
  cut->data.resize(cut->data.size() / 2);  // claims 320x240 but holds half of it
  image_pub_.publish(cut);
  // The next good images are answered (rgb8 too), the bad ones are not.
  const TargetObservation good = observe(target(0.8, 0.5));
  EXPECT_TRUE(good.visible);
  EXPECT_EQ(good.position, "right");
  const TargetObservation rgb = observe(target(0.2, 0.5), "rgb8");
  EXPECT_TRUE(rgb.visible);
  EXPECT_EQ(rgb.position, "left");
  EXPECT_EQ(by_stamp_.count(bad.toNSec()), 0u);
  EXPECT_EQ(by_stamp_.count(malformed.toNSec()), 0u);
}

TEST_F(TrackerNode, YuvImagesAreConvertedAndMonoIsRefusedSayingWhy) {
  // A UYVY ("yuv422") image of a target on the left: converted, found on the left.
  cv::Mat bgr;
  vision::renderSyntheticScene(target(0.2, 0.5), 320, 240, bgr);
  sensor_msgs::ImagePtr yuv(new sensor_msgs::Image);
  yuv->header.stamp = nextStamp();
  yuv->width = 320;
  yuv->height = 240;
  yuv->encoding = "yuv422";
  yuv->step = 640;
  yuv->data.resize(640 * 240);
  for (int y = 0; y < 240; ++y) {
    for (int x = 0; x < 320; x += 2) {
      double yy[2], u = 0, v = 0;
      for (int i = 0; i < 2; ++i) {
        const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x + i);
        yy[i] = 16 + 0.257 * p[2] + 0.504 * p[1] + 0.098 * p[0];
        u += 0.5 * (128 - 0.148 * p[2] - 0.291 * p[1] + 0.439 * p[0]);
        v += 0.5 * (128 + 0.439 * p[2] - 0.368 * p[1] - 0.071 * p[0]);
      }
      uint8_t* o = &yuv->data[y * 640 + 2 * x];
      o[0] = cv::saturate_cast<uint8_t>(u), o[1] = cv::saturate_cast<uint8_t>(yy[0]);
      o[2] = cv::saturate_cast<uint8_t>(v), o[3] = cv::saturate_cast<uint8_t>(yy[1]);
    }
  }
  image_pub_.publish(yuv);
  ASSERT_TRUE(waitFor([&] { return by_stamp_.count(yuv->header.stamp.toNSec()) > 0; }));
  const TargetObservation& o = by_stamp_[yuv->header.stamp.toNSec()];
  EXPECT_TRUE(o.visible);
  EXPECT_EQ(o.position, "left");
  EXPECT_EQ(o.size, "medium");
  // mono8 is dropped, and the diagnostics say why.
  std::map<std::string, std::string> values;
  ros::Subscriber sub = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& a) {
        for (const auto& s : a->status) {
          if (s.name.find("target_tracker") == std::string::npos) continue;
          for (const auto& kv : s.values) values[kv.key] = kv.value;
        }
      });
  sensor_msgs::ImagePtr mono = makeImage(target(0.5, 0.5), nextStamp());
  mono->encoding = "mono8";
  mono->step = 320;
  mono->data.resize(320 * 240);
  image_pub_.publish(mono);
  EXPECT_TRUE(waitFor([&] { return values["last dropped image"].find("'mono8' has no colour") != std::string::npos; },
                      15.0))
      << values["last dropped image"];
  EXPECT_EQ(by_stamp_.count(mono->header.stamp.toNSec()), 0u);
}

TEST_F(TrackerNode, EpisodeEventResetsTheLostSide) {
  ros::Publisher episode = nh_.advertise<yamabico_rl::EpisodeEvent>("episode", 10, true);
  observe(target(0.9, 0.5));
  EXPECT_EQ(observe(empty()).state, vision::kStateLostRight);
  ASSERT_TRUE(waitFor([&] { return episode.getNumSubscribers() > 0; }));
  episode.publish(yamabico_rl::EpisodeEvent());
  // The event and the images travel on different connections: wait until the reset shows.
  EXPECT_TRUE(waitFor([&] { return observe(empty()).state == vision::kStateLostLeft; }, 10.0));
}

TEST_F(TrackerNode, ReconfigureChangesTheColourBoxAndRefusesBadValues) {
  ASSERT_TRUE(ros::service::waitForService("target_tracker/set_parameters", 10000));
  EXPECT_TRUE(observe(target(0.5, 0.5)).visible);
  ASSERT_TRUE(setParams({{"hue_min", 60}, {"hue_max", 90}}));  // green only
  EXPECT_FALSE(observe(target(0.5, 0.5)).visible);
  // hue_min > hue_max is refused: the previous box stays and is reported back.
  dynamic_reconfigure::Config back;
  ASSERT_TRUE(setParams({{"hue_min", 80}, {"hue_max", 70}}, &back));
  std::map<std::string, int> now;
  for (const auto& p : back.ints) now[p.name] = p.value;
  EXPECT_EQ(now["hue_min"], 60);
  EXPECT_EQ(now["hue_max"], 90);
  ASSERT_TRUE(setParams({{"hue_min", 20}, {"hue_max", 35}}));
  EXPECT_TRUE(observe(target(0.5, 0.5)).visible);
}

TEST_F(TrackerNode, SaveConfigWritesTheValuesInEffect) {
  // A colour box tuned at run time (dynamic_reconfigure), then kept: ~save_config writes a file that
  // loads as a tracker config with those values.
  ASSERT_TRUE(ros::service::waitForService("target_tracker/save_config", 10000));
  char tmpl[] = "/tmp/yamabico_tracker_save_XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::string file = std::string(tmpl) + "/tuned.yaml";
  ros::param::set("target_tracker/save_config_to", file);
  ASSERT_TRUE(setParams({{"hue_min", 22}, {"sat_min", 110}}));
  std_srvs::Trigger t;
  ASSERT_TRUE(ros::service::call("target_tracker/save_config", t));
  EXPECT_TRUE(t.response.success) << t.response.message;
  yamabico_rl::vision::TrackerConfig c;
  yamabico_rl::loadYamlParams(file, c);  // every key known, nothing else
  c.check();
  EXPECT_EQ(c.hue_min, 22);
  EXPECT_EQ(c.sat_min, 110);
  EXPECT_EQ(c.hue_max, 35);
  EXPECT_DOUBLE_EQ(c.merge_gap, yamabico_rl::vision::TrackerConfig().merge_gap);
  EXPECT_DOUBLE_EQ(c.state.position_left_max, 1.0 / 3.0);
  ASSERT_TRUE(setParams({{"hue_min", 20}, {"sat_min", 100}}));
  // Nowhere to write: refused, saying so.
  ros::param::set("target_tracker/save_config_to", std::string());
  ASSERT_TRUE(ros::service::call("target_tracker/save_config", t));
  EXPECT_FALSE(t.response.success);
  EXPECT_NE(t.response.message.find("save_config_to"), std::string::npos) << t.response.message;
  std::system(("rm -rf " + std::string(tmpl)).c_str());
}

TEST_F(TrackerNode, DiagnosticsReportRateTimeAndFramesWithoutTarget) {
  std::map<std::string, std::string> values;
  bool rate = false;
  ros::Subscriber sub = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& a) {
        for (const auto& s : a->status) {
          if (s.name.find("target_tracker") == std::string::npos) continue;
          if (s.name.find("input rate") != std::string::npos) rate = true;
          for (const auto& kv : s.values) values[kv.key] = kv.value;
        }
      });
  observe(empty());
  observe(target(0.5, 0.5));
  ASSERT_TRUE(waitFor([&] { return rate && values.count("mean processing time [ms]"); }, 15.0));
  EXPECT_TRUE(values.count("frames without target total"));
  EXPECT_GE(std::stoi(values["frames without target total"]), 1);
  EXPECT_TRUE(values.count("frames dropped total (encoding / malformed)"));
}

TEST(TrackerNodeStartup, BadParametersAreRefusedWithOneMessage) {
  auto run = [](const std::string& args, std::string& out) {
    FILE* p = popen(("timeout 30 rosrun yamabico_rl target_tracker " + args + " 2>&1").c_str(), "r");
    if (!p) return -1;
    char buf[512];
    while (fgets(buf, sizeof(buf), p)) out += buf;
    return pclose(p);
  };
  std::string out;
  EXPECT_NE(run("__name:=bad_tracker1 _hue_min:=50 _hue_max:=10", out), 0);
  EXPECT_NE(out.find("hue_min"), std::string::npos) << out;
  out.clear();
  EXPECT_NE(run("__name:=bad_tracker2 _size_large_min:=1.5", out), 0);
  EXPECT_NE(out.find("size_large_min"), std::string::npos) << out;
  out.clear();
  EXPECT_NE(run("__name:=bad_tracker3 _hue_minimum:=3", out), 0);
  EXPECT_NE(out.find("unknown parameter '/bad_tracker3/hue_minimum'"), std::string::npos) << out;
  out.clear();
  EXPECT_NE(run("__name:=bad_tracker4 _default_lost_side:=up", out), 0);
  EXPECT_NE(out.find("default_lost_side"), std::string::npos) << out;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_tracker_node");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
