# The configuration this deep policy was trained under (written by ./yamabico train --learner deep).
sim:
  physics_dt: 0.050000000000000003
  control_period: 0.20000000000000001
  max_steps: 300
  collision_ends_episode: true
  velocity_iterations: 8
  position_iterations: 3
  seed: 1
  field:
    size: 3
    wall_thickness: 0.050000000000000003
    wall_height: 0.40000000000000002
    target_diameter: 0.40000000000000002
    target_height: 0.5
    obstacle_height: 0.5
  robot:
    width: 0.40000000000000002
    length: 0.40000000000000002
    mass: 10
    wheel_track: 0.34000000000000002
    wheel_speed: 0.20000000000000001
    max_wheel_accel: 2
    max_traction_force: 60
    lateral_friction: 0.80000000000000004
  sonar:
    count: 12
    spacing_deg: 30
    first_angle_deg: -90
    ring_radius: 0.20000000000000001
    mount_height: 0.29999999999999999
    min_range: 0
    max_range: 2.5
    fov_deg: 30
    rays: 7
    max_incidence_deg: 20
    corner_echo_range: 2.5
    edge_echo_range: 1
    noise_stddev: 0
    dropout_prob: 0
  camera:
    width: 160
    height: 120
    hfov_deg: 60
    tilt_deg: 10
    mount_height: 0.34999999999999998
    mount_x: 0.14999999999999999
    noise_stddev: 0
  scenarios:
    between_share: 0.5
    cylinder_share: 0.5
    obstacle_min_size: 0.20000000000000001
    obstacle_max_size: 0.5
    min_clearance: 0.10000000000000001
    min_target_distance: 0.59999999999999998
    max_target_distance: 2.5
    min_visible_share: 0
tracker:
  hue_min: 20
  hue_max: 35
  sat_min: 100
  sat_max: 255
  val_min: 70
  val_max: 255
  min_area: 0.00050000000000000001
  subsample: 0
  size_min_row_pixels: 2
  merge_gap: 0.29999999999999999
  merge_overlap: 0.59999999999999998
  position_left_max: 0.33333333333333331
  position_right_min: 0.66666666666666663
  size_medium_min: 0.35999999999999999
  size_large_min: 0.69999999999999996
  default_lost_side: left
quantizer:
  near_threshold: 0.20000000000000001
  first_sonar: 0
som:
  grid:
    cols: 12
    rows: 8
    topology: rectangular
    max_range: 2.5
  train:
    epochs: 10
    seed: 1
    init: linear
    shuffle: true
    learning_rate_start: 0.5
    learning_rate_end: 0.01
    learning_rate_decay: exponential
    radius_start: 0
    radius_end: 0.5
    radius_decay: exponential
    history_points: 10
    history_samples: 2000
train:
  seed: 3
  workers: 1
  batch: 0
  exploration_steps: 60000
  max_episodes: 24000
  max_seconds: 600
  window: 100
  target_success: 0.94999999999999996
  lem:
    enabled: false
    start_distance: 0.55000000000000004
    distance_step: 0.25
    advance_rate: 0.80000000000000004
    window: 40
    start_heading_deg: 20
  progress_interval: 1
  learning:
    alpha: 0.20000000000000001
    alpha_min: 0
    gamma: 0.98999999999999999
    discount_per_period: true
    repeat_until_change: false
    max_repeat: 1
    collision_reward: 0
    step_reward: 0
    initial_q: 0
    repeat_scope: vision_zone
    replay_episodes: 0
    lambda: 0
    timeout_terminal: true
    reverse_actions: false
    boltzmann:
      t_start: 0.10000000000000001
      t_decay: 0.98999999999999999
      t_min: 0.0050000000000000001
      spread_scaled: false
      t_floor: 0.0001
      schedule: visits
deep:
  observation:
    sonar: true
    target: true
    actions: true
    memory: true
    elapsed: false
    history: 1,2,4,8
    image: false
    image_width: 16
    image_height: 12
    memory_horizon: 60
  network:
    hidden: 128,128
    dueling: false
  dqn:
    gamma: 0.98999999999999999
    n_step: 20
    double_q: true
    target_update: 2000
    tau: 0.0050000000000000001
    huber: true
    huber_delta: 1
    lr: 0.00050000000000000001
    lr_end: 0.0001
    adam_eps: 0.0001
    grad_clip: 10
    batch: 128
    replay_capacity: 200000
    learning_starts: 5000
    train_every: 32
    prioritized: false
    per_alpha: 0.59999999999999998
    per_beta: 0.40000000000000002
    per_eps: 0.001
    exploration: epsilon
    eps_start: 1
    eps_end: 0.02
    eps_decay: 150000
    action_repeat: 1
    reverse_actions: false
    timeout_terminal: true
  train:
    seed: 3
    envs: 8
    threads: 1
    learner_threads: 1
    round_decisions: 16
    max_decisions: 1600000
    max_seconds: 1800
    window: 100
    between_share: -1
    progress_interval: 2
    check_every: 100000
    check_from: 600000
    check_episodes: 500
    check_between_share: 0.69999999999999996
