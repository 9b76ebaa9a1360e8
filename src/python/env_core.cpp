#include "env_core.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace yamabico_rl {
namespace python {

EnvCore::EnvCore(const CoreSetup& s, bool decisions)
    : world_(s.setup.sim),
      perception_(s.setup.tracker, sonar::SonarQuantizer(s.map, s.setup.quantizer)),
      learn_(s.setup.train.learn),
      decisions_(decisions) {
  learn_.check();
}

void EnvCore::observe() {
  // Perception::observe(world) is exactly this (render, read the ring, track and quantize); the image is
  // kept here for the image observation and render().
  world_.render(image_);
  world_.sonarRanges(ranges_);
  perception_.observe(image_, ranges_);
}

void EnvCore::reset(const sim::Scenario& scenario, uint64_t noise_seed) {
  running_ = false;
  world_.reset(scenario);
  world_.seedNoise(noise_seed);
  perception_.reset();
  observe();
  running_ = true;
}

EnvStep EnvCore::step(int action) {
  if (action < 0 || action >= learning::kNumActions) {
    throw std::out_of_range("action " + std::to_string(action) + " is outside 0..8");
  }
  if (!running_) throw std::logic_error("the episode is over (or never started): call reset() first");
  const sim::WheelLevels levels = learning::actionLevels(action);
  const int decision_state = perception_.last().state;
  EnvStep st;
  while (true) {
    const sim::StepResult r = world_.step(levels);
    ++st.periods;
    observe();
    if (r.outcome != sim::Outcome::None) {
      st.outcome = r.outcome;
      st.touched_wall = r.touched_wall;
      st.touched_obstacle = r.touched_obstacle;
      running_ = false;
      break;
    }
    if (!decisions_ || !learning::decisionHolds(learn_, perception_.space(), decision_state,
                                                perception_.last().state, st.periods)) {
      break;
    }
  }
  st.reward = learning::decisionReward(learn_, st.outcome, st.periods);
  return st;
}

void EnvCore::raw(float* out) const {
  const learning::Observation& o = perception_.last();
  const int first = perception_.quantizer().config().first_sonar;
  for (int i = 0; i < sonar::kFrontSonars; ++i) out[i] = static_cast<float>(o.ranges[static_cast<size_t>(first + i)]);
  const vision::Detection& d = o.detection;
  float* t = out + sonar::kFrontSonars;
  t[0] = d.visible ? 1.0f : 0.0f;
  t[1] = static_cast<float>(d.cx_norm);
  t[2] = static_cast<float>(d.cy_norm);
  t[3] = static_cast<float>(d.size_measure);
  t[4] = static_cast<float>(d.area_norm);
}

void EnvCore::topView(cv::Mat& out, int size) const {
  std::vector<sim::SonarReading> sonars;
  world_.sonarExact(sonars);
  drawTopView(world_.config(), world_.scenario(), world_.robotPose(), sonars,
              perception_.quantizer().config().first_sonar, out, size);
}

void drawTopView(const sim::SimConfig& c, const sim::Scenario& sc, const sim::Pose2D& robot,
                 const std::vector<sim::SonarReading>& sonars, int first_front, cv::Mat& out, int size) {
  if (size < 32 || size > 4096) throw std::invalid_argument("top view size " + std::to_string(size) + " is outside 32..4096");
  const double wall = c.field.wall_thickness;
  const double span = c.field.size + 2 * wall;
  const double k = size / span;
  auto px = [&](double x, double y) { return cv::Point2d((x + wall) * k, size - (y + wall) * k); };
  auto ipx = [&](double x, double y) {
    const cv::Point2d p = px(x, y);
    return cv::Point(static_cast<int>(std::lround(p.x * 16)), static_cast<int>(std::lround(p.y * 16)));
  };
  constexpr int kShift = 4;  // sub-pixel drawing (16ths of a pixel)
  out.create(size, size, CV_8UC3);
  out.setTo(cv::Scalar(120, 120, 120));  // walls (RGB)
  cv::rectangle(out, px(0, c.field.size), px(c.field.size, 0), cv::Scalar(235, 235, 225), cv::FILLED);
  const cv::Scalar yellow(240, 210, 20), blue(40, 80, 220), robot_fill(90, 90, 90), beam(255, 140, 0);
  const int line = std::max(1, size / 300);

  cv::circle(out, ipx(sc.target_x, sc.target_y), static_cast<int>(std::lround(c.field.target_diameter / 2 * k * 16)), yellow,
             cv::FILLED, cv::LINE_AA, kShift);
  const sim::Obstacle& ob = sc.obstacle;
  if (ob.shape == sim::Obstacle::Shape::Box && ob.width > 0) {
    std::vector<cv::Point> poly;
    for (const auto& q : sim::boxCorners(ob)) poly.push_back(ipx(q[0], q[1]));
    cv::fillConvexPoly(out, poly, blue, cv::LINE_AA, kShift);
  } else if (ob.shape == sim::Obstacle::Shape::Cylinder && ob.width > 0) {
    cv::circle(out, ipx(ob.x, ob.y), static_cast<int>(std::lround(ob.width / 2 * k * 16)), blue, cv::FILLED, cv::LINE_AA, kShift);
  }
  for (int i = first_front; i < first_front + sonar::kFrontSonars && i < static_cast<int>(sonars.size()); ++i) {
    const sim::SonarReading& r = sonars[static_cast<size_t>(i)];
    const double ex = r.pose.x + r.range * std::cos(r.pose.theta), ey = r.pose.y + r.range * std::sin(r.pose.theta);
    cv::line(out, ipx(r.pose.x, r.pose.y), ipx(ex, ey), beam, line, cv::LINE_AA, kShift);
  }
  const double ct = std::cos(robot.theta), st = std::sin(robot.theta);
  const double hl = c.robot.length / 2, hw = c.robot.width / 2;
  std::vector<cv::Point> body;
  for (const auto& q : {std::make_pair(hl, hw), std::make_pair(-hl, hw), std::make_pair(-hl, -hw), std::make_pair(hl, -hw)}) {
    body.push_back(ipx(robot.x + q.first * ct - q.second * st, robot.y + q.first * st + q.second * ct));
  }
  cv::fillConvexPoly(out, body, robot_fill, cv::LINE_AA, kShift);
  cv::line(out, ipx(robot.x, robot.y), ipx(robot.x + hl * ct, robot.y + hl * st), cv::Scalar(255, 255, 255), 2 * line,
           cv::LINE_AA, kShift);
}

}  // namespace python
}  // namespace yamabico_rl
