# Parameters of the core simulator (node yamabico_sim, ./yamabico scene/bench/explore/train).
# Units in brackets; defaults are the paper's numbers where it gives them. An unknown key or an
# out-of-range value stops the node (or the tool) with a message naming the key.

physics_dt: 0.05              # [s] fixed Box2D step
control_period: 0.2           # [s] how long one wheel command is held: one decision step (a multiple of physics_dt)
max_steps: 300                # control periods before an episode ends as a timeout
collision_ends_episode: true  # touching obstacle or wall ends the episode as a failure
velocity_iterations: 8        # Box2D solver iterations
position_iterations: 3
seed: 1                       # seeds the scenarios and the sensor noise

field:
  size: 3.0                   # [m] side of the square field (paper: 300 cm)
  wall_thickness: 0.05        # [m]
  wall_height: 0.4            # [m] as the camera sees them
  target_diameter: 0.4        # [m] yellow target cylinder (paper: 40 cm)
  target_height: 0.5          # [m]
  obstacle_height: 0.5        # [m]

robot:
  width: 0.4                  # [m] (paper: 40 cm)
  length: 0.4                 # [m] (paper: 40 cm)
  mass: 10.0                  # [kg]
  wheel_track: 0.34           # [m] distance between the wheels
  wheel_speed: 0.2            # [m/s] wheel speed at level +1 (paper's real robot: about 0.05)
  max_wheel_accel: 2.0        # [m/s^2] bound on each wheel's acceleration
  max_traction_force: 60.0    # [N] longitudinal force per wheel
  lateral_friction: 0.8       # [-] sideways friction coefficient (no sliding sideways)

sonar:
  count: 12                   # ring of 12 ...
  spacing_deg: 30.0           # [deg] ... at 30 degree spacing
  first_angle_deg: -90.0      # [deg] sonar 0 looks right; 0..6 are the 7 front ones (-90 ... +90)
  ring_radius: 0.2            # [m] transducers on a circle around the robot centre
  mount_height: 0.3           # [m] (tf only)
  min_range: 0.0              # [m] (paper: 0 cm)
  max_range: 2.5              # [m] reading without echo (paper: 250 cm)
  fov_deg: 30.0               # [deg] cone angle (paper: roughly 30 deg)
  rays: 7                     # rays sampling each cone
  # What a transducer hears (Kuc and Siegel 1987; Bozma and Kuc 1991; docs/PAPER.md). A reading is the range of
  # the nearest echo of any kind; `./yamabico scene` names the kind of each.
  max_incidence_deg: 20.0     # [deg] faces (walls, box sides, cylinders): a ray echoes only within this angle of
                              # the surface normal; beyond, the echo is reflected away (paper: accurate < 20 deg)
  corner_echo_range: 2.5      # [m] concave corners (the field's, two walls meeting in front of the sonar): a
                              # retro-reflector, it returns the pulse from any direction inside it, as strongly as a
                              # normal face (strength 1): heard in the cone, in line of sight, up to this range
                              # (2.5 = max_range: as far as a face); 0: off
  edge_echo_range: 1.0        # [m] convex edges (a box's four vertical edges): diffraction returns a weak echo
                              # from any direction around the edge, about 0.4 of a normal face's amplitude; a
                              # threshold that hears a face out to max_range hears it out to 0.4 x 2.5 m: heard in
                              # the cone, in line of sight, up to this range; 0: off
  noise_stddev: 0.0           # [m] Gaussian noise on echoes; 0 = off
  dropout_prob: 0.0           # [-] probability that a reading is lost (reads max_range)

camera:
  width: 160                  # [px] small for learning; 640x480 for viewing
  height: 120                 # [px]
  hfov_deg: 60.0              # [deg] visual angle (paper: 60 deg)
  tilt_deg: 10.0              # [deg] looks down (paper: about 10 deg)
  mount_height: 0.35          # [m] optical centre above the floor
  mount_x: 0.15               # [m] optical centre ahead of the robot centre
  noise_stddev: 0.0           # [-] Gaussian pixel noise (0..255 scale); 0 = off

scenarios:                    # the random scenario generator
  between_share: 0.5          # [-] share with the obstacle on the line from robot to target
  cylinder_share: 0.5         # [-] share of cylinder obstacles (the rest are boxes)
  obstacle_min_size: 0.2      # [m] obstacle side / diameter, lower bound
  obstacle_max_size: 0.5      # [m] upper bound
  min_clearance: 0.1          # [m] free gap between objects and walls
  min_target_distance: 0.6    # [m] robot centre to target centre at the start
  max_target_distance: 2.5    # [m]
  min_visible_share: 0.0      # [-] least share of the target width in line of sight from the start (0: any)
