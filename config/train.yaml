# Parameters of the trainer (./yamabico train) and of the policy node's learn mode (the learning/*
# keys). The simulator, tracker, quantizer and map parameters come from sim.yaml, tracker.yaml,
# quantizer.yaml and som.yaml beside this file.
seed: 1                       # seeds exploration, the map, scenarios and action sampling
workers: 1                    # parallel episode workers (1: every decision updates the table at once)
exploration_steps: 60000      # random-exploration control periods whose far-zone readings train the map
max_episodes: 200000          # limit
max_seconds: 600.0            # [s] wall-time limit
window: 100                   # full-task trials in the moving success window (the stop rule)
target_success: 0.95          # stop when the window's success rate exceeds this (paper: 95 %)
progress_interval: 1.0        # [s] between progress lines on stderr

lem:                          # Learning from Easy Missions (Asada et al.)
  enabled: true
  start_distance: 0.55        # [m] robot centre to target centre at the first level
  distance_step: 0.25         # [m] added per level; past scenarios/max_target_distance: the full task
  advance_rate: 0.8           # success rate over the level window that moves to the next level
  window: 40                  # episodes per level window
  start_heading_deg: 20.0     # [deg] heading spread around the target bearing at the first level (180 at the full task)

learning:
  alpha: 0.2                  # learning rate
  gamma: 0.98                 # discount
  discount_per_period: true   # a decision lasting k control periods is discounted gamma^k
  repeat_until_change: true   # hold an action until the state changes (Asada's action repetition)
  max_repeat: 20              # most control periods one decision lasts
  collision_reward: 0.0       # the paper: 0 (reward 1 at the target only)
  step_reward: 0.0            # reward per control period; < 0 is a cost of time (the paper: 0)
  initial_q: 0.0              # initial value of every Q(s, a); > 0 is optimistic (drives exploration)
  boltzmann:
    t_start: 0.5              # temperature at episode 0
    t_decay: 0.999            # per episode
    t_min: 0.005              # lowest temperature
    spread_scaled: false      # scale the temperature by the spread of the state's Q values
    t_floor: 0.0001           # added to a spread-scaled temperature
