# Node yamabico_base_emulator: a Yamabico base on a pseudo-terminal (docs/PROTOCOL.md), driving the
# core simulator's robot in real time. launch/base_emulator.launch loads this file and config/sim.yaml
# (the simulated world: robot, sonar, camera, seed) into the node's private namespace.

link: /tmp/yamabico_base  # symlink made to the pty slave: the driver's `port` (printed at start)
odom_rate: 20.0           # [Hz] ODOMETRY frames
sonar_rate: 10.0          # [Hz] SONAR frames
status_rate: 2.0          # [Hz] STATUS frames (also at once when a flag changes)
default_watchdog: 0.5     # [s] motor watchdog when the host's HELLO asks for 0
host_timeout: 1.0         # [s] no valid frame from the host for this long: motors stop, the session ends
ticks_per_metre: 10000    # encoder counts per metre of wheel travel (reported in VERSION)
max_wheel_speed: 0.5      # [m/s] faster commands are refused (ERROR BAD_VALUE, motors stop)
battery_voltage: 24.0     # [V] reported in STATUS
frame_timeout: 0.02       # [s] inter-byte timeout of the base's receiver
scenario_file: ""         # scenarios to cycle through (./yamabico scenarios); empty: seeded random ones
auto_reset: true          # place the next scenario when an episode ends (target touched, collision, timeout)

faults:                   # injected only while a session is open; switch with ~set_faults (std_srvs/SetBool)
  enabled: false
  garbage_prob: 0.0       # [-] per frame: a burst of garbage bytes before it (never 0xAA)
  garbage_max_bytes: 16   # a burst is 1 .. this many bytes
  drop_prob: 0.0          # [-] per frame: not sent
  bad_crc_prob: 0.0       # [-] per frame: sent with a wrong CRC
  truncate_prob: 0.0      # [-] per frame: cut short (drop + bad_crc + truncate <= 1)

# the node itself
publish_camera: true      # the simulated camera on camera/image_raw (rendered only when subscribed)
camera_rate: 10.0         # [Hz]
truth_rate: 10.0          # [Hz] ground_truth (map frame)
publish_map_odom: true    # tf map -> odom from the ground truth and the driver's odom (a perfect localiser)
start_connected: true     # open the pty at start (~set_connected false/true unplugs and replugs it)
