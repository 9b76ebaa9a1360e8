#pragma once
// Private to the simulator: the Box2D shapes of the scenario objects, shared by the world and by
// scenario validation so both agree on what "overlap" and "inside the field" mean.
#include <box2d/box2d.h>
#include <box2d/b2_distance.h>

#include "yamabico_rl/sim/sim_config.h"
#include "yamabico_rl/sim/types.h"

namespace yamabico_rl {
namespace sim {
namespace detail {

inline b2PolygonShape robotShape(const SimConfig& c) {
  b2PolygonShape s;
  s.SetAsBox(static_cast<float>(c.robot.length / 2), static_cast<float>(c.robot.width / 2));
  return s;
}

inline b2CircleShape targetShape(const SimConfig& c) {
  b2CircleShape s;
  s.m_radius = static_cast<float>(c.field.target_diameter / 2);
  return s;
}

/** Obstacle shape in its body frame; the caller owns the returned shape. */
struct ObstacleShape {
  b2PolygonShape box;
  b2CircleShape circle;
  const b2Shape* get(const Obstacle& o) const { return o.shape == Obstacle::Shape::Box ? static_cast<const b2Shape*>(&box) : &circle; }
};

inline ObstacleShape obstacleShape(const Obstacle& o) {
  ObstacleShape s;
  s.box.SetAsBox(static_cast<float>(o.width / 2), static_cast<float>(o.height / 2));
  s.circle.m_radius = static_cast<float>(o.width / 2);
  return s;
}

inline b2Transform transform(double x, double y, double theta) {
  return b2Transform(b2Vec2(static_cast<float>(x), static_cast<float>(y)), b2Rot(static_cast<float>(theta)));
}

/** Distance between two shapes [m]; negative values are reported as 0 (overlap). */
inline double shapeDistance(const b2Shape& a, const b2Transform& xa, const b2Shape& b, const b2Transform& xb) {
  b2DistanceInput in;
  in.proxyA.Set(&a, 0);
  in.proxyB.Set(&b, 0);
  in.transformA = xa;
  in.transformB = xb;
  in.useRadii = true;
  b2SimplexCache cache;
  cache.count = 0;
  b2DistanceOutput out;
  b2Distance(&out, &cache, &in);
  return out.distance;
}

/** Smallest gap between the shape and the inner faces of the walls (negative: it sticks out). */
inline double wallGap(const b2Shape& s, const b2Transform& x, double field_size) {
  b2AABB box;
  s.ComputeAABB(&box, x, 0);
  return std::min(std::min(box.lowerBound.x, box.lowerBound.y),
                  std::min(static_cast<float>(field_size) - box.upperBound.x,
                           static_cast<float>(field_size) - box.upperBound.y));
}

}  // namespace detail
}  // namespace sim
}  // namespace yamabico_rl
