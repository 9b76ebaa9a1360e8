#include "yamabico_rl/ros/conversions.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "yamabico_rl/ros/names.h"
#include "yamabico_rl/sim/scenario.h"
#include "yamabico_rl/vision/vision_state.h"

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

SonarState toMsg(const sonar::SonarState& s, const std::array<double, sonar::kFrontSonars>& used, int state_count,
                 const std_msgs::Header& header) {
  SonarState m;
  m.header = header;
  m.zone = s.zone == sonar::Zone::kFar ? SonarState::FAR : SonarState::NEAR;
  m.winner = static_cast<int16_t>(s.winner);
  m.code = s.code;
  m.state = static_cast<uint16_t>(s.state);
  m.state_count = static_cast<uint16_t>(state_count);
  m.quantization_distance = static_cast<float>(s.distance);
  m.invalid_mask = s.invalid_mask;
  m.clamped_mask = s.clamped_mask;
  for (int i = 0; i < sonar::kFrontSonars; ++i) m.ranges[i] = static_cast<float>(used[i]);
  return m;
}

bool frontRanges(const SonarArray& msg, int first_sonar, std::array<double, sonar::kFrontSonars>& out) {
  if (first_sonar < 0 || msg.ranges.size() < static_cast<std::size_t>(first_sonar + sonar::kFrontSonars)) return false;
  for (int i = 0; i < sonar::kFrontSonars; ++i) out[i] = msg.ranges[static_cast<std::size_t>(first_sonar + i)];
  return true;
}

TargetObservation toObservationMsg(const vision::Detection& d, int state, const std_msgs::Header& header) {
  TargetObservation m;
  m.header = header;
  m.visible = d.visible;
  m.image_width = static_cast<uint32_t>(d.image_width);
  m.image_height = static_cast<uint32_t>(d.image_height);
  m.cx = d.cx;
  m.cy = d.cy;
  m.bbox_x = d.bbox.x;
  m.bbox_y = d.bbox.y;
  m.bbox_width = d.bbox.width;
  m.bbox_height = d.bbox.height;
  m.area = d.area;
  m.size_height = d.size_height;
  m.size_measure = d.size_measure;
  m.cx_norm = d.cx_norm;
  m.cy_norm = d.cy_norm;
  m.area_norm = d.area_norm;
  m.bbox_x_norm = d.bbox_norm.x;
  m.bbox_y_norm = d.bbox_norm.y;
  m.bbox_width_norm = d.bbox_norm.width;
  m.bbox_height_norm = d.bbox_norm.height;
  m.state = static_cast<uint8_t>(state);
  m.state_name = vision::stateName(state);
  if (vision::isSeenState(state)) {
    m.position = vision::positionName(vision::statePosition(state));
    m.size = vision::sizeName(vision::stateSize(state));
  }
  return m;
}

learning::VisionInput toVisionInput(const TargetObservation& m) {
  learning::VisionInput v;
  v.stamp = toStamp(m.header.stamp);
  v.visible = m.visible;
  v.cx_norm = m.cx_norm;
  v.size_measure = m.size_measure;
  v.state = m.state;
  vision::Detection& d = v.detection;
  d.visible = m.visible;
  d.image_width = static_cast<int>(m.image_width);
  d.image_height = static_cast<int>(m.image_height);
  d.cx = m.cx;
  d.cy = m.cy;
  d.bbox = cv::Rect(m.bbox_x, m.bbox_y, m.bbox_width, m.bbox_height);
  d.area = m.area;
  d.size_height = m.size_height;
  d.size_measure = m.size_measure;
  d.cx_norm = m.cx_norm;
  d.cy_norm = m.cy_norm;
  d.area_norm = m.area_norm;
  d.bbox_norm = cv::Rect2d(m.bbox_x_norm, m.bbox_y_norm, m.bbox_width_norm, m.bbox_height_norm);
  return v;
}

learning::SonarInput toSonarInput(const SonarState& m) {
  learning::SonarInput s;
  s.stamp = toStamp(m.header.stamp);
  s.state = m.state;
  s.zone = m.zone;
  // The front ranges after the quantizer's rules; a reading it found invalid (NaN, negative) is NaN here, as
  // read (a deep policy takes it as no echo and counts it), not the 0 m the quantizer took it for.
  for (size_t i = 0; i < s.front_ranges.size(); ++i) {
    s.front_ranges[i] = ((m.invalid_mask >> i) & 1u) ? NAN : static_cast<double>(m.ranges[i]);
  }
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

namespace {
/** The action values of a step: the ones its decision used, else the policy's for its state. */
void stepActionValues(const learning::AgentStep& st, const learning::OnlineAgent& agent, double* q) {
  if (agent.lastActionValues(q)) return;
  learning::Observation obs;
  obs.vision = st.vision;
  obs.sonar = st.sonar;
  obs.state = st.state;
  agent.policy().actionValues(obs, q);
}
}  // namespace

PolicyStatus toStatusMsg(const learning::AgentStep& st, const learning::OnlineAgent& agent, const std::string& mode) {
  using Role = learning::AgentStep::Role;
  const learning::Policy& policy = agent.policy();
  double q[learning::kNumActions];
  stepActionValues(st, agent, q);
  const learning::EpisodeLog& log = agent.log();
  const learning::AgentCounters& c = agent.counters();
  PolicyStatus m;
  m.header.stamp = toRosTime(st.stamp);
  m.header.frame_id = names::kBaseFrame;
  m.mode = mode;
  m.role = learning::roleName(st.role);
  m.state = static_cast<uint16_t>(st.state);
  m.state_count = static_cast<uint16_t>(agent.space().size());
  m.vision_state = static_cast<uint8_t>(st.vision);
  m.vision_state_name = vision::stateName(st.vision);
  m.sonar_state = static_cast<uint16_t>(st.sonar);
  m.sonar_zone = static_cast<uint8_t>(st.sonar_zone);
  m.action = static_cast<int8_t>(st.action);
  m.action_name = st.action >= 0 ? learning::actionName(st.action) : "";
  m.periods = static_cast<uint16_t>(std::min(st.periods, 65535));
  for (int a = 0; a < learning::kNumActions; ++a) {
    m.q[a] = q[a];
    m.allowed[a] = (policy.actionMask() >> a) & 1u;
  }
  m.temperature = st.temperature;
  m.episode = st.episode;
  m.outcome = st.role == Role::kTerminal ? sim::outcomeName(st.outcome) : "";
  m.episodes = static_cast<uint32_t>(log.episodes());
  m.successes = static_cast<uint32_t>(log.successes());
  m.success_rate = log.windowSuccess();
  m.window = static_cast<uint32_t>(log.windowSize());
  const long long ended = log.episodes() - log.resets();
  m.success_rate_total = ended > 0 ? static_cast<double>(log.successes()) / static_cast<double>(ended) : 0.0;
  m.decisions = c.decisions;
  m.updates = c.updates;
  m.late_episode_events = static_cast<uint32_t>(c.late_events);
  return m;
}

visualization_msgs::Marker policyMarker(const learning::AgentStep& st, const learning::OnlineAgent& agent,
                                        const std::string& mode, double height) {
  using Role = learning::AgentStep::Role;
  const learning::Policy& policy = agent.policy();
  double q[learning::kNumActions];
  stepActionValues(st, agent, q);
  const unsigned allowed = policy.actionMask();
  visualization_msgs::Marker mk;
  mk.header.stamp = toRosTime(st.stamp);
  mk.header.frame_id = names::kBaseFrame;
  mk.ns = "q_policy";
  mk.id = 0;
  mk.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
  mk.action = visualization_msgs::Marker::ADD;
  mk.pose.position.z = height;
  mk.pose.orientation.w = 1.0;
  mk.scale.z = 0.12;
  mk.color.r = mk.color.g = mk.color.b = 1.0f;
  mk.color.a = 1.0f;
  std::ostringstream os;
  os.setf(std::ios::fixed);
  const int first_near = policy.map().nodeCount();
  os << vision::stateShortName(st.vision) << " | ";
  if (st.sonar < first_near) {
    os << "far " << st.sonar;
  } else {
    os << "near 0x" << std::hex << std::setw(2) << std::setfill('0') << (st.sonar - first_near) << std::dec
       << std::setfill(' ');
  }
  os << "\n";
  if (st.role == Role::kTerminal) {
    os << sim::outcomeName(st.outcome);
  } else if (st.action >= 0) {
    os << learning::actionName(st.action) << (st.role == Role::kHold ? " (held)" : "") << "  Q " << std::setprecision(3)
       << q[st.action];
  }
  os << "\nQ";  // the 9 values, in the action order of the legend; "-": masked
  for (int b = 0; b < learning::kNumActions; ++b) {
    if ((allowed >> b) & 1u) {
      os << " " << std::setprecision(2) << q[b];
    } else {
      os << " -";
    }
  }
  os << "\n" << mode << "  T " << std::setprecision(3) << st.temperature << "  ep " << st.episode << "  "
     << std::setprecision(0) << 100.0 * agent.log().windowSuccess() << " %";
  mk.text = os.str();
  return mk;
}

}  // namespace yamabico_rl
