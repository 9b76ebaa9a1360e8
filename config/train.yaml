# Parameters of the trainer (./yamabico train) and of the policy node's learn mode (the learning/*
# keys). The simulator, tracker, quantizer and map parameters come from sim.yaml, tracker.yaml,
# quantizer.yaml and som.yaml beside this file. docs/LEARNING.md reports what each option does,
# measured; the paper's own setting of each is given in the comments.
seed: 1                       # seeds exploration, the map, scenarios and action sampling
workers: 1                    # threads that run a batch's episodes; the Q table does not depend on it
batch: 0                      # episodes per batch on a frozen table; 0: as many as workers; 1: every
                              # decision updates the table at once (the policy node's learn mode)
exploration_steps: 60000      # random-exploration control periods whose far-zone readings train the map
max_episodes: 24000           # limit; an episode count (not wall time) keeps a run deterministic
max_seconds: 600.0            # [s] wall-time limit (a safety net: on a loaded machine it would cut the run short)
window: 100                   # full-task trials in the moving success window (the stop rule)
target_success: 0.95          # stop when the window's success rate exceeds this (paper: 95 %)
progress_interval: 1.0        # [s] between progress lines on stderr

lem:                          # Learning from Easy Missions (Asada et al.); off: every trial is the full task
  enabled: false              # measured: no better than starting with the full task here (docs/LEARNING.md)
  start_distance: 0.55        # [m] robot centre to target centre at the first level
  distance_step: 0.25         # [m] added per level; past scenarios/max_target_distance: the full task
  advance_rate: 0.8           # success rate over the level window that moves to the next level
  window: 40                  # episodes per level window
  start_heading_deg: 20.0     # [deg] heading spread around the target bearing at the first level (180 at the full task)

learning:
  alpha: 0.2                  # learning rate (the largest one when alpha_min > 0)
  alpha_min: 0.0              # > 0: per-(s,a) sample-average rate max(alpha_min, min(alpha, 1/(n+1))); 0: constant alpha
  gamma: 0.9                  # discount, here per decision (see discount_per_period)
  discount_per_period: false  # false: a decision is discounted gamma whatever its length; true: gamma^k for k periods
  repeat_until_change: true   # hold an action until the state changes (Asada's action repetition)
  repeat_scope: vision_zone   # what ends a held action: state (any change) or vision_zone (a change of the
                              # vision state, of the sonar zone or of the near-zone code; far-zone map nodes do not)
  max_repeat: 20              # most control periods one decision lasts
  collision_reward: 0.0       # the paper: 0 (reward 1 at the target only)
  step_reward: 0.0            # reward per control period; < 0 is a cost of time (the paper: 0)
  initial_q: 0.0              # initial value of every Q(s, a) (the paper: e.g. all zeros); > 0 is optimistic
  replay_episodes: 0          # > 0: after each episode replay the last K episodes backwards (the paper: 0)
  lambda: 0.95                # > 0: at each episode end move every decision towards its lambda-return
                              # (offline Sarsa(lambda), Loch and Singh 1998); 0: one-step Q-learning online (the paper)
  timeout_terminal: true      # a timeout ends the episode in a state of value 0, like a collision; false: the
                              # state it stopped in keeps its value (bootstrap; the paper does not say)
  reverse_actions: false      # false: Bw/Bw, Bw/St and St/Bw are never chosen (the 7 front sonars see nothing
                              # behind); the turns in place stay; true: all 9 actions (the paper)
  boltzmann:
    schedule: visits          # visits: each state's temperature decays with the decisions taken in it;
                              # episodes: one temperature for all states, decaying per episode
    t_start: 0.1              # temperature of a new state (visits) or at episode 0 (episodes)
    t_decay: 0.99             # per decision taken in the state (visits) or per episode (episodes)
    t_min: 0.005              # lowest temperature
    spread_scaled: false      # scale the temperature by the spread of the state's Q values
    t_floor: 0.0001           # added to a spread-scaled temperature
