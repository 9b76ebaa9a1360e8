# Node yamabico_base: the RS232C driver of the Yamabico's base (docs/PROTOCOL.md; topics in
# include/yamabico_rl/ros/base_ros.h). launch/base.launch loads this file into the node's private
# namespace. Units in brackets. An unknown key or an out-of-range value stops the node with a message
# naming the key.

# --- the serial link ---
port: /dev/ttyUSB0        # serial device; with the emulator, its symlink (base_emulator.yaml: link)
baud: 115200              # 8N1, no flow control: 9600 19200 38400 57600 115200 230400 460800 921600 (38400+ at the default rates)
cmd_timeout: 0.5          # [s] command watchdog: no wheel_cmd / cmd_vel for this long -> stop is sent at once
cmd_period: 0.05          # [s] the command in force is re-sent this often (a lost frame costs one period)
heartbeat_period: 0.5     # [s] HEARTBEAT (round-trip time in /diagnostics)
link_timeout: 0.5         # [s] no valid frame from the base for this long: link lost (stop sent, handshake again)
hello_period: 0.2         # [s] HELLO repeat while waiting for the base's VERSION
handshake_timeout: 2.0    # [s] no VERSION this long after opening the port: close and reopen it
reconnect_min: 0.1        # [s] first reopen delay after a failure ...
reconnect_max: 2.0        # [s] ... doubling up to this (bounded backoff)
base_watchdog: 0.3        # [s] motor watchdog asked of the base: it stops the motors when no WHEEL_CMD came for this long (0: its default)
frame_timeout: 0.02       # [s] a frame whose bytes stop for this long is abandoned (counted as truncated)
write_timeout: 0.05       # [s] a write the port does not take within this counts as a port failure

# --- the robot ---
wheel_speed: 0.2          # [m/s] wheel speed of level +-1; the policy learned with sim.yaml's robot/wheel_speed (paper's robot: about 0.05)
wheel_track: 0.34         # [m] distance between the wheels (odometry, cmd_vel mapping)
ticks_per_metre: 0        # encoder counts per metre of wheel travel; 0: the value the base reports in VERSION
publish_tf: true          # publish odom -> base_link (this node is the odometry authority); false when an EKF does
odom_frame: odom
base_frame: base_link
odom_rate_min: 5.0        # [Hz] odometry slower than this is a warning in /diagnostics
motors_enabled: true      # motors enabled at start; false: the wheels stay stopped until ~enable_motors
                          # (std_srvs/Trigger; ~disable_motors stops them again at any time)

# --- the sonar ring, as the simulator describes it (sim.yaml sonar/...) ---
sonar:
  first_angle_deg: -90.0  # [deg] heading of sonar 0 (0..6 are the 7 front ones, right to left)
  spacing_deg: 30.0       # [deg]
  min_range: 0.0          # [m]
  max_range: 2.5          # [m] published when the base reports no echo
  fov_deg: 30.0           # [deg] cone angle of sensor_msgs/Range
