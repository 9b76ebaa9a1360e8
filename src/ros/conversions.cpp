#include "yamabico_rl/ros/conversions.h"

#include <cmath>

#include "yamabico_rl/ros/names.h"
#include "yamabico_rl/sim/scenario.h"

namespace yamabico_rl {

Scenario toMsg(const sim::Scenario& s) {
  Scenario m;
  m.robot.x = s.robot.x;
  m.robot.y = s.robot.y;
  m.robot.theta = s.robot.theta;
  m.target_x = s.target_x;
  m.target_y = s.target_y;
  m.obstacle_shape = sim::shapeName(s.obstacle.shape);
  m.obstacle_x = s.obstacle.x;
  m.obstacle_y = s.obstacle.y;
  m.obstacle_theta = s.obstacle.theta;
  m.obstacle_width = s.obstacle.width;
  m.obstacle_height = s.obstacle.height;
  return m;
}

sim::Scenario fromMsg(const Scenario& m) {
  sim::Scenario s;
  s.robot = sim::Pose2D{m.robot.x, m.robot.y, m.robot.theta};
  s.target_x = m.target_x;
  s.target_y = m.target_y;
  s.obstacle.shape = sim::parseShape(m.obstacle_shape);
  s.obstacle.x = m.obstacle_x;
  s.obstacle.y = m.obstacle_y;
  s.obstacle.theta = m.obstacle_theta;
  s.obstacle.width = m.obstacle_width;
  s.obstacle.height = s.obstacle.shape == sim::Obstacle::Shape::Cylinder ? m.obstacle_width : m.obstacle_height;
  return s;
}

bool scenarioFromRequest(const Scenario& m, const sim::SimConfig& config, sim::Scenario& out, std::string& error) {
  try {
    out = fromMsg(m);
  } catch (const std::exception& e) {
    error = e.what();
    return false;
  }
  const std::string err = sim::validateScenario(out, config);
  if (!err.empty()) {
    error = "scenario refused: " + err;
    return false;
  }
  return true;
}

sensor_msgs::CameraInfo cameraInfo(const sim::CameraIntrinsics& k, const std_msgs::Header& header) {
  sensor_msgs::CameraInfo info;
  info.header = header;
  info.width = static_cast<uint32_t>(k.width);
  info.height = static_cast<uint32_t>(k.height);
  info.distortion_model = "plumb_bob";
  info.D.assign(5, 0.0);
  info.K = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0};
  return info;
}

visualization_msgs::MarkerArray worldMarkers(const sim::SimConfig& c, const sim::Scenario& s, const ros::Time& t) {
  visualization_msgs::MarkerArray arr;
  visualization_msgs::Marker m;
  m.header.frame_id = names::kMapFrame;
  m.header.stamp = t;
  m.ns = "field";
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.frame_locked = true;

  auto color = [](visualization_msgs::Marker& mk, float r, float g, float b, float a) {
    mk.color.r = r;
    mk.color.g = g;
    mk.color.b = b;
    mk.color.a = a;
  };
  const double size = c.field.size, th = c.field.wall_thickness, wh = c.field.wall_height;
  // Floor
  m.id = 0;
  m.type = visualization_msgs::Marker::CUBE;
  m.pose.position.x = size / 2;
  m.pose.position.y = size / 2;
  m.pose.position.z = -0.005;
  m.scale.x = size;
  m.scale.y = size;
  m.scale.z = 0.01;
  color(m, 0.43f, 0.39f, 0.35f, 1.0f);
  arr.markers.push_back(m);
  // Walls
  const double walls[4][4] = {{size / 2, -th / 2, size + 2 * th, th},
                              {size / 2, size + th / 2, size + 2 * th, th},
                              {-th / 2, size / 2, th, size},
                              {size + th / 2, size / 2, th, size}};
  for (int i = 0; i < 4; ++i) {
    m.id = 1 + i;
    m.pose.position.x = walls[i][0];
    m.pose.position.y = walls[i][1];
    m.pose.position.z = wh / 2;
    m.scale.x = walls[i][2];
    m.scale.y = walls[i][3];
    m.scale.z = wh;
    color(m, 0.92f, 0.92f, 0.92f, 1.0f);
    arr.markers.push_back(m);
  }
  // Target
  m.ns = "target";
  m.id = 0;
  m.type = visualization_msgs::Marker::CYLINDER;
  m.pose.position.x = s.target_x;
  m.pose.position.y = s.target_y;
  m.pose.position.z = c.field.target_height / 2;
  m.scale.x = m.scale.y = c.field.target_diameter;
  m.scale.z = c.field.target_height;
  color(m, 0.94f, 0.86f, 0.0f, 1.0f);
  arr.markers.push_back(m);
  // Obstacle (deleted when there is none)
  m.ns = "obstacle";
  m.id = 0;
  if (s.obstacle.shape == sim::Obstacle::Shape::None) {
    m.action = visualization_msgs::Marker::DELETE;
  } else {
    m.type = s.obstacle.shape == sim::Obstacle::Shape::Box ? visualization_msgs::Marker::CUBE
                                                           : visualization_msgs::Marker::CYLINDER;
    m.pose.position.x = s.obstacle.x;
    m.pose.position.y = s.obstacle.y;
    m.pose.position.z = c.field.obstacle_height / 2;
    m.pose.orientation.z = std::sin(s.obstacle.theta / 2);
    m.pose.orientation.w = std::cos(s.obstacle.theta / 2);
    m.scale.x = s.obstacle.width;
    m.scale.y = s.obstacle.height;
    m.scale.z = c.field.obstacle_height;
    color(m, 0.16f, 0.27f, 0.63f, 1.0f);
  }
  arr.markers.push_back(m);
  return arr;
}

learning::VisionInput toVisionInput(const TargetObservation& m) {
  learning::VisionInput v;
  v.stamp = toStamp(m.header.stamp);
  v.visible = m.visible;
  v.cx_norm = m.cx_norm;
  v.size_measure = m.size_measure;
  v.state = m.state;
  return v;
}

learning::SonarInput toSonarInput(const SonarState& m) {
  learning::SonarInput s;
  s.stamp = toStamp(m.header.stamp);
  s.state = m.state;
  s.zone = m.zone;
  return s;
}

learning::EpisodeInput toEpisodeInput(const EpisodeEvent& m) {
  learning::EpisodeInput e;
  e.stamp = toStamp(m.header.stamp);
  e.episode = m.episode;
  e.outcome = static_cast<sim::Outcome>(m.outcome);
  e.steps = static_cast<int>(m.steps);
  e.start_distance = std::hypot(m.scenario.target_x - m.scenario.robot.x, m.scenario.target_y - m.scenario.robot.y);
  return e;
}

visualization_msgs::Marker motorsMarker(bool enabled, const std::string& frame, const ros::Time& t) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame;
  m.header.stamp = t;
  m.ns = "motors";
  m.id = 0;
  m.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
  m.action = enabled ? visualization_msgs::Marker::DELETE : visualization_msgs::Marker::ADD;
  m.text = "MOTORS OFF";
  m.pose.position.z = 0.6;
  m.pose.orientation.w = 1.0;
  m.scale.z = 0.25;
  m.color.r = 1.0f;
  m.color.g = 0.1f;
  m.color.b = 0.1f;
  m.color.a = 1.0f;
  return m;
}

}  // namespace yamabico_rl
