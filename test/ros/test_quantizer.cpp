// rostest of the sonar_quantizer node (test/ros/quantizer.test): arrays in, states out with the
// same stamps; the reading rules of docs/SOM.md end to end; diagnostics; bad maps refused.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <mutex>

#include "yamabico_rl/SonarArray.h"
#include "yamabico_rl/SonarState.h"
#include "yamabico_rl/ros/quantizer_ros.h"
#include "yamabico_rl/sonar/som_file.h"

using namespace yamabico_rl;

namespace {

bool waitFor(const std::function<bool()>& done, double timeout_s) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && ros::WallTime::now() < end) {
    if (done()) return true;
    ros::WallDuration(0.005).sleep();
  }
  return done();
}

class QuantizerNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::NodeHandle nh_priv("~");
    ASSERT_TRUE(nh_priv.getParam("map_file", map_file_));
    quantizer_ = std::make_unique<sonar::SonarQuantizer>(sonar::loadSomMap(map_file_));
    pub_ = nh_.advertise<SonarArray>("sonar", 50);
    sub_ = nh_.subscribe<SonarState>("sonar/state", 50, [this](const SonarState::ConstPtr& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      states_[m->header.stamp.toNSec()] = *m;
      order_.push_back(m->header.stamp.toNSec());
    });
    diag_sub_ = nh_.subscribe<diagnostic_msgs::DiagnosticArray>("/diagnostics", 50,
                                                                [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
                                                                  std::lock_guard<std::mutex> lock(mutex_);
                                                                  for (const auto& s : m->status) diag_[s.name] = s;
                                                                });
    ASSERT_TRUE(waitFor([&] { return pub_.getNumSubscribers() > 0 && sub_.getNumPublishers() > 0; }, 20.0))
        << "the sonar_quantizer node did not connect";
  }

  SonarArray array(std::uint32_t sec, const std::array<float, 7>& front) {
    SonarArray a;
    a.header.stamp = ros::Time(sec, 250000000);
    a.header.frame_id = "base_link";
    a.ranges.assign(12, 2.5f);
    for (int i = 0; i < 7; ++i) a.ranges[i] = front[i];
    for (int i = 0; i < 12; ++i) a.angles.push_back(static_cast<float>((-90 + 30 * i) * M_PI / 180.0));
    a.min_range = 0.0f;
    a.max_range = 2.5f;
    a.field_of_view = static_cast<float>(30 * M_PI / 180.0);
    return a;
  }

  /** Publishes an array and waits for the state with its stamp. */
  SonarState roundTrip(const SonarArray& a) {
    pub_.publish(a);
    const std::uint64_t key = a.header.stamp.toNSec();
    EXPECT_TRUE(waitFor([&] {
      std::lock_guard<std::mutex> lock(mutex_);
      return states_.count(key) > 0;
    }, 5.0)) << "no state for stamp " << a.header.stamp;
    std::lock_guard<std::mutex> lock(mutex_);
    return states_[key];
  }

  sonar::SonarState expected(const std::array<float, 7>& front) {
    std::array<double, 7> d;
    for (int i = 0; i < 7; ++i) d[i] = front[i];
    return quantizer_->quantize(d);
  }

  ros::NodeHandle nh_;
  std::string map_file_;
  std::unique_ptr<sonar::SonarQuantizer> quantizer_;
  ros::Publisher pub_;
  ros::Subscriber sub_, diag_sub_;
  std::mutex mutex_;
  std::map<std::uint64_t, SonarState> states_;
  std::vector<std::uint64_t> order_;
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> diag_;
};

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

}  // namespace

TEST_F(QuantizerNodeTest, StatesCarryTheStampsAndTheCoreResults) {
  const std::vector<std::array<float, 7>> cases = {
      {1.0f, 1.2f, 2.0f, 2.5f, 2.1f, 0.8f, 0.6f},     // far
      {0.3f, 0.25f, 0.4f, 0.9f, 1.5f, 2.4f, 2.5f},    // far, close to D_T
      {1.0f, 1.0f, 0.1f, 0.05f, 1.0f, 1.0f, 1.0f},    // near: sonars 2 and 3
      {0.01f, 0.01f, 0.01f, 0.01f, 0.01f, 0.01f, 0.01f},  // near: everything
  };
  std::uint32_t sec = 100;
  for (const auto& c : cases) {
    const SonarArray a = array(sec++, c);
    const SonarState m = roundTrip(a);
    const sonar::SonarState e = expected(c);
    EXPECT_EQ(m.header.stamp, a.header.stamp);
    EXPECT_EQ(m.header.frame_id, "base_link");
    EXPECT_EQ(m.state, e.state);
    EXPECT_EQ(m.zone, e.zone == sonar::Zone::kFar ? SonarState::FAR : SonarState::NEAR);
    EXPECT_EQ(m.winner, e.winner);
    EXPECT_EQ(m.code, e.code);
    EXPECT_EQ(m.state_count, 224);
    if (e.zone == sonar::Zone::kFar) {
      EXPECT_NEAR(m.quantization_distance, e.distance, 1e-6);
      EXPECT_LT(m.state, 96);
    } else {
      EXPECT_TRUE(std::isnan(m.quantization_distance));
      EXPECT_GE(m.state, 97);
    }
    for (int i = 0; i < 7; ++i) EXPECT_FLOAT_EQ(m.ranges[i], c[i]);
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    EXPECT_EQ(states_.at(ros::Time(102, 250000000).toNSec()).code, 0b0001100);
    EXPECT_EQ(states_.at(ros::Time(103, 250000000).toNSec()).state, 223);
  }
}

TEST_F(QuantizerNodeTest, BadReadingsFollowTheDocumentedRules) {
  // Exactly at D_T: near.
  SonarState m = roundTrip(array(200, {1.0f, 1.0f, 1.0f, 0.20f, 1.0f, 1.0f, 1.0f}));
  EXPECT_EQ(m.zone, SonarState::NEAR);
  EXPECT_EQ(m.code, 1 << 3);
  // NaN: invalid, taken as occupied.
  m = roundTrip(array(201, {1.0f, kNan, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f}));
  EXPECT_EQ(m.zone, SonarState::NEAR);
  EXPECT_EQ(m.code, 1 << 1);
  EXPECT_EQ(m.state, 96 + 2);
  EXPECT_EQ(m.invalid_mask, 1 << 1);
  EXPECT_FLOAT_EQ(m.ranges[1], 0.0f);
  // Negative: the same.
  m = roundTrip(array(202, {1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, -0.5f}));
  EXPECT_EQ(m.code, 1 << 6);
  EXPECT_EQ(m.invalid_mask, 1 << 6);
  // +inf and beyond range: clamped to max_range, still far.
  const std::array<float, 7> far_inf = {kInf, 9.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f};
  m = roundTrip(array(203, far_inf));
  EXPECT_EQ(m.zone, SonarState::FAR);
  EXPECT_EQ(m.clamped_mask, 0b11);
  EXPECT_EQ(m.invalid_mask, 0);
  EXPECT_FLOAT_EQ(m.ranges[0], 2.5f);
  EXPECT_EQ(m.state, expected({2.5f, 2.5f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f}).state);
  // -inf: closer than the minimum range, occupied.
  m = roundTrip(array(204, {1.0f, 1.0f, -kInf, 1.0f, 1.0f, 1.0f, 1.0f}));
  EXPECT_EQ(m.code, 1 << 2);
  EXPECT_EQ(m.clamped_mask, 1 << 2);

  // A malformed array (too few ranges) is dropped: the next state is the next good array's.
  SonarArray short_array = array(205, {1, 1, 1, 1, 1, 1, 1});
  short_array.ranges.resize(5);
  pub_.publish(short_array);
  m = roundTrip(array(206, {1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f}));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    EXPECT_EQ(states_.count(ros::Time(205, 250000000).toNSec()), 0u);
  }

  // Health: the invalid readings and the dropped array are reported.
  auto value = [&](const std::string& key) -> std::string {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& kv : diag_)
      if (kv.first.find("sonar quantizer") != std::string::npos)
        for (const auto& v : kv.second.values)
          if (v.key == key) return v.value;
    return "";
  };
  EXPECT_TRUE(waitFor([&] {
    const std::string inv = value("invalid readings (total)"), dropped = value("dropped arrays (total)");
    return !inv.empty() && std::stoi(inv) >= 2 && !dropped.empty() && std::stoi(dropped) >= 1;
  }, 10.0)) << "invalid readings '" << value("invalid readings (total)") << "', dropped '"
            << value("dropped arrays (total)") << "'";
  EXPECT_TRUE(waitFor([&] {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& kv : diag_)
      if (kv.first.find("sonar input rate") != std::string::npos) return true;
    return false;
  }, 10.0));
}

TEST(QuantizerRosStartup, RefusesMissingCorruptOrMismatchedMaps) {
  ros::NodeHandle nh;
  auto start = [&](const std::string& ns, const std::map<std::string, std::string>& params) -> std::string {
    ros::NodeHandle priv(ns);
    for (const auto& kv : params) priv.setParam(kv.first, kv.second);
    try {
      QuantizerRos node(nh, priv);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  std::string err = start("q_missing", {{"map_file", "/nonexistent/som.txt"}});
  EXPECT_NE(err.find("cannot open"), std::string::npos) << err;
  EXPECT_NE(err.find("yamabico som train"), std::string::npos) << err;

  const std::string corrupt = "/tmp/yamabico_test_corrupt_map.txt";
  std::string good_map;
  ros::NodeHandle("~").getParam("map_file", good_map);
  {
    std::ifstream in(good_map);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(text.size(), 1000u);
    std::ofstream(corrupt) << text.substr(0, text.size() / 2);
  }
  err = start("q_corrupt", {{"map_file", corrupt}});
  EXPECT_NE(err.find("truncated"), std::string::npos) << err;
  EXPECT_NE(err.find("yamabico som train"), std::string::npos) << err;
  std::remove(corrupt.c_str());

  err = start("q_unset", {});
  EXPECT_NE(err.find("map_file"), std::string::npos) << err;
  EXPECT_NE(err.find("yamabico som train"), std::string::npos) << err;

  {
    ros::NodeHandle priv("q_nodes");
    priv.setParam("expected_nodes", 24);
  }
  err = start("q_nodes", {{"map_file", good_map}});
  EXPECT_NE(err.find("96 nodes (12x8), 24 are needed"), std::string::npos) << err;

  err = start("q_typo", {{"map_file", good_map}, {"near_treshold", "0.2"}});
  EXPECT_NE(err.find("unknown parameter"), std::string::npos) << err;

  err = start("q_good", {{"map_file", good_map}});
  EXPECT_EQ(err, "");

  // A policy directory instead of a map file: the node runs the map the policy names.
  const std::string policy = std::string(YAMABICO_SOURCE_DIR) + "/config/policies/default";
  err = start("q_policy_map", {{"policy", policy}});
  EXPECT_EQ(err, "");
  err = start("q_both", {{"policy", policy}, {"map_file", good_map}});
  EXPECT_NE(err.find("not both"), std::string::npos) << err;
  err = start("q_no_policy", {{"policy", "/nonexistent/policy"}});
  EXPECT_NE(err.find("no policy at '/nonexistent/policy'"), std::string::npos) << err;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_quantizer_ros");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return result;
}
