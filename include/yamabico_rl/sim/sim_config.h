#pragma once
/**
 * @file sim_config.h
 * @brief Every parameter of the core simulator, with units, defaults (the paper's numbers where it
 * gives them) and allowed ranges. config/sim.yaml documents the same keys; the node reads them as
 * private parameters, the tools from the YAML file, both through visit().
 */
#include <cstdint>
#include <string>

namespace yamabico_rl {
namespace sim {

/** @brief The walled field and the objects in it. */
struct FieldConfig {
  double size = 3.0;             //!< [m] side of the square field (paper: 300 cm)
  double wall_thickness = 0.05;  //!< [m]
  double wall_height = 0.40;     //!< [m] (camera rendering)
  double target_diameter = 0.40; //!< [m] (paper: 40 cm)
  double target_height = 0.50;   //!< [m] (camera rendering)
  double obstacle_height = 0.50; //!< [m] (camera rendering)

  template <class V>
  void visit(V& v) {
    v("field/size", size, 1.0, 20.0, "[m] side of the square field");
    v("field/wall_thickness", wall_thickness, 0.01, 1.0, "[m] wall thickness");
    v("field/wall_height", wall_height, 0.05, 3.0, "[m] wall height");
    v("field/target_diameter", target_diameter, 0.05, 2.0, "[m] target cylinder diameter");
    v("field/target_height", target_height, 0.05, 3.0, "[m] target cylinder height");
    v("field/obstacle_height", obstacle_height, 0.05, 3.0, "[m] obstacle height");
  }
};

/** @brief The robot body and its power wheeled steering. */
struct RobotConfig {
  double width = 0.40;            //!< [m] body size across (paper: 40 cm)
  double length = 0.40;           //!< [m] body size along the heading (paper: 40 cm)
  double mass = 10.0;             //!< [kg]
  double wheel_track = 0.34;      //!< [m] distance between the two wheel contact points
  double wheel_speed = 0.20;      //!< [m/s] wheel surface speed at level +1 (level -1: minus this)
  double max_wheel_accel = 2.0;   //!< [m/s^2] bound on the change of each wheel's speed
  double max_traction_force = 60; //!< [N] longitudinal force one wheel can exert (stalls against walls)
  double lateral_friction = 0.8;  //!< [-] friction coefficient resisting sideways slip (traction)

  template <class V>
  void visit(V& v) {
    v("robot/width", width, 0.05, 2.0, "[m] body width");
    v("robot/length", length, 0.05, 2.0, "[m] body length");
    v("robot/mass", mass, 0.1, 1000.0, "[kg] body mass");
    v("robot/wheel_track", wheel_track, 0.02, 2.0, "[m] distance between wheels");
    v("robot/wheel_speed", wheel_speed, 0.001, 5.0, "[m/s] wheel speed at level 1");
    v("robot/max_wheel_accel", max_wheel_accel, 0.01, 100.0, "[m/s^2] wheel acceleration bound");
    v("robot/max_traction_force", max_traction_force, 0.1, 1e5, "[N] longitudinal force per wheel");
    v("robot/lateral_friction", lateral_friction, 0.0, 10.0, "[-] sideways friction coefficient");
  }
};

/** @brief The ring of ultrasonic sensors. */
struct SonarConfig {
  int count = 12;                //!< number of sonars; sonar i looks at angle_offset + i * spacing
  double spacing_deg = 30.0;     //!< [deg] angle between neighbouring sonars
  double first_angle_deg = -90;  //!< [deg] heading of sonar 0 relative to the robot (0..6 = front)
  double ring_radius = 0.20;     //!< [m] distance of each transducer from the robot centre
  double mount_height = 0.30;    //!< [m] height of the ring (tf only)
  double min_range = 0.0;        //!< [m] readings below are clamped (paper: 0 cm)
  double max_range = 2.50;       //!< [m] no echo reads this (paper: 250 cm)
  double fov_deg = 30.0;         //!< [deg] full cone angle (paper: about 30 deg)
  int rays = 7;                  //!< rays sampling each cone
  double max_incidence_deg = 20; //!< [deg] beyond this incidence a ray is reflected away (paper: 20 deg)
  /**
   * [m] concave corners (the field's: two faces meeting in front of the sonar) in the cone echo from any
   * direction inside them up to this range, as strongly as a normal face (a retro-reflector); 0: off
   */
  double corner_echo_range = 2.5;
  /**
   * [m] convex edges (a box's vertical edges) in the cone echo from any direction around them up to this
   * range: diffraction, weaker than a face (about 0.4 of its amplitude); 0: off
   */
  double edge_echo_range = 1.0;
  double noise_stddev = 0.0;     //!< [m] Gaussian noise on each reading (seeded); 0 = off
  double dropout_prob = 0.0;     //!< [-] probability that a reading is lost (reads max_range)

  template <class V>
  void visit(V& v) {
    v("sonar/count", count, 1, 64, "number of sonars");
    v("sonar/spacing_deg", spacing_deg, 1.0, 180.0, "[deg] spacing");
    v("sonar/first_angle_deg", first_angle_deg, -360.0, 360.0, "[deg] heading of sonar 0");
    v("sonar/ring_radius", ring_radius, 0.0, 2.0, "[m] ring radius");
    v("sonar/mount_height", mount_height, 0.0, 3.0, "[m] ring height");
    v("sonar/min_range", min_range, 0.0, 10.0, "[m] minimum range");
    v("sonar/max_range", max_range, 0.05, 50.0, "[m] maximum range");
    v("sonar/fov_deg", fov_deg, 0.0, 180.0, "[deg] cone angle");
    v("sonar/rays", rays, 1, 64, "rays per cone");
    v("sonar/max_incidence_deg", max_incidence_deg, 0.0, 90.0, "[deg] specular reflection limit");
    v("sonar/corner_echo_range", corner_echo_range, 0.0, 50.0, "[m] concave corner echoes up to this range (0: off)");
    v("sonar/edge_echo_range", edge_echo_range, 0.0, 50.0, "[m] convex edge echoes up to this range (0: off)");
    v("sonar/noise_stddev", noise_stddev, 0.0, 10.0, "[m] Gaussian noise");
    v("sonar/dropout_prob", dropout_prob, 0.0, 1.0, "[-] dropout probability");
  }
};

/** @brief The forward-looking colour camera (pinhole). */
struct CameraConfig {
  int width = 160;               //!< [px]
  int height = 120;              //!< [px]
  double hfov_deg = 60.0;        //!< [deg] horizontal field of view (paper: visual angle 60 deg)
  double tilt_deg = 10.0;        //!< [deg] downward tilt (paper: about 10 deg)
  double mount_height = 0.35;    //!< [m] height of the optical centre above the floor
  double mount_x = 0.15;         //!< [m] forward offset of the optical centre from the robot centre
  double noise_stddev = 0.0;     //!< [intensity 0..255] Gaussian pixel noise (seeded); 0 = off

  template <class V>
  void visit(V& v) {
    v("camera/width", width, 8, 4096, "[px] image width");
    v("camera/height", height, 8, 4096, "[px] image height");
    v("camera/hfov_deg", hfov_deg, 5.0, 170.0, "[deg] horizontal field of view");
    v("camera/tilt_deg", tilt_deg, -45.0, 80.0, "[deg] downward tilt");
    v("camera/mount_height", mount_height, 0.01, 3.0, "[m] optical centre height");
    v("camera/mount_x", mount_x, -1.0, 1.0, "[m] optical centre forward offset");
    v("camera/noise_stddev", noise_stddev, 0.0, 100.0, "[-] pixel noise");
  }
};

/** @brief Random scenario generation. */
struct ScenarioGenConfig {
  double between_share = 0.5;       //!< [-] share of scenarios with the obstacle between robot and target
  double cylinder_share = 0.5;      //!< [-] share of obstacles that are cylinders (the rest are boxes)
  double obstacle_min_size = 0.20;  //!< [m] smallest obstacle side / diameter
  double obstacle_max_size = 0.50;  //!< [m] largest obstacle side / diameter
  double min_clearance = 0.10;      //!< [m] smallest free gap between any two objects and the walls
  double min_target_distance = 0.6; //!< [m] smallest robot-centre to target-centre distance
  double max_target_distance = 2.5; //!< [m] largest robot-centre to target-centre distance
  double min_visible_share = 0.0;   //!< [-] least share of the target's width in line of sight from the start position (0: any)

  template <class V>
  void visit(V& v) {
    v("scenarios/between_share", between_share, 0.0, 1.0, "[-] obstacle-in-the-way share");
    v("scenarios/cylinder_share", cylinder_share, 0.0, 1.0, "[-] cylinder obstacle share");
    v("scenarios/obstacle_min_size", obstacle_min_size, 0.01, 2.0, "[m] obstacle size lower bound");
    v("scenarios/obstacle_max_size", obstacle_max_size, 0.01, 2.0, "[m] obstacle size upper bound");
    v("scenarios/min_clearance", min_clearance, 0.0, 1.0, "[m] free gap between objects");
    v("scenarios/min_target_distance", min_target_distance, 0.0, 30.0, "[m] start distance lower bound");
    v("scenarios/max_target_distance", max_target_distance, 0.0, 30.0, "[m] start distance upper bound");
    v("scenarios/min_visible_share", min_visible_share, 0.0, 1.0, "[-] least unoccluded share of the target's width seen from the start (0: any)");
  }
};

/** @brief The whole simulator. */
struct SimConfig {
  double physics_dt = 0.05;      //!< [s] fixed Box2D step
  double control_period = 0.20;  //!< [s] how long one wheel command is held (one decision step)
  int max_steps = 300;           //!< control periods before an episode times out
  bool collision_ends_episode = true; //!< a touch of obstacle or wall ends the episode as a failure
  int velocity_iterations = 8;   //!< Box2D solver iterations
  int position_iterations = 3;   //!< Box2D solver iterations
  int64_t seed = 1;              //!< seeds scenarios, sonar noise and camera noise
  FieldConfig field;
  RobotConfig robot;
  SonarConfig sonar;
  CameraConfig camera;
  ScenarioGenConfig scenarios;

  template <class V>
  void visit(V& v) {
    v("physics_dt", physics_dt, 1e-4, 0.2, "[s] physics step");
    v("control_period", control_period, 1e-3, 10.0, "[s] control period");
    v("max_steps", max_steps, 1, 10000000, "control periods per episode");
    v("collision_ends_episode", collision_ends_episode, 0, 1, "collision ends the episode");
    v("velocity_iterations", velocity_iterations, 1, 100, "Box2D velocity iterations");
    v("position_iterations", position_iterations, 1, 100, "Box2D position iterations");
    v("seed", seed, 0, 9.0e15, "random seed");
    field.visit(v);
    robot.visit(v);
    sonar.visit(v);
    camera.visit(v);
    scenarios.visit(v);
  }

  /** @brief Physics steps per control period (control_period / physics_dt, rounded, at least 1). */
  int physicsStepsPerControl() const;
  /** @brief Range checks of each field and the checks that relate fields; throws ParamError. */
  void check();
};

}  // namespace sim
}  // namespace yamabico_rl
