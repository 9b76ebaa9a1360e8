# One placement of the world, in the map frame (origin at the field's lower-left corner), the
# same content as one entry of a scenario YAML file (see README, "Scenario files").
geometry_msgs/Pose2D robot     # [m, m, rad]
float64 target_x               # [m] centre of the target cylinder
float64 target_y               # [m]
string obstacle_shape          # "box", "cylinder" or "none"
float64 obstacle_x             # [m] centre
float64 obstacle_y             # [m]
float64 obstacle_theta         # [rad] (boxes only)
float64 obstacle_width         # [m] box size along its own x (cylinder: diameter)
float64 obstacle_height        # [m] box size along its own y (cylinder: diameter)
