# Parameters of the yamabico_sim node itself (the simulator's are in sim.yaml).
lockstep: false         # true: publish /clock and advance one control period per wheel command
sensor_rate: 10.0       # [Hz] real-time mode: sonar array, ranges, odometry, tf
camera_rate: 10.0       # [Hz] real-time mode: camera image (rendered only when someone subscribes)
cmd_timeout: 0.5        # [s] real-time mode: the wheels stop when no command came for this long
lockstep_kick: 1.0      # [s] lockstep mode: republish the sensors when no command came for this long
publish_camera: true    # render and publish camera/image_raw + camera/camera_info
scenario_file: ""       # scenario YAML to cycle through; empty: seeded random scenarios
auto_reset: true        # start the next episode when one ends
max_episodes: 0         # shut down after this many episodes (0: run forever)
start_held: false       # lockstep mode: take no step before ~start (std_srvs/Trigger) is called, so that a
                        # recorder or a test subscribes to /episode before the first episode can end
