# Parameters of the deep Q-learner (`./yamabico train --learner deep`; `--set KEY=VALUE` overrides one, e.g.
# --set dqn/n_step=10). The simulator, the tracker and the quantizer come from sim.yaml, tracker.yaml and
# quantizer.yaml beside this file (with --profile, their profiles' overlays). docs/DEEP.md reports what each
# option did, measured on the validation sets; the values here are the configuration chosen there.
# Units in brackets; an unknown key or an out-of-range value stops the tool with a message naming it.

observation:                  # what the network sees: only the robot's own sensors
  sonar: true                 # the 7 front sonar ranges as read, / max range (no echo or a dropout reads 1)
  target: true                # the tracker's measures: visible, centre x/y, box width/height, area, size
                              # measure, lost left/right (the side the target was lost on)
  actions: true               # per frame, the action that led to it (one-hot over the 9)
  history: "1,2,4,8"          # [decisions] lags of the earlier frames stacked beside the current one ("": none)
  memory: true                # where the target was seen last (centre x, size), how long ago, seen yet
  memory_horizon: 60.0        # [decisions] "how long ago" reaches 1 after this many
  elapsed: false              # decisions so far / the episode's limit
  image: false                # a downsampled colour camera image (current frame), B, G, R / 255; a model with
                              # it runs in the trainer only (the decision loop's observations carry no image)
  image_width: 16             # [px]
  image_height: 12            # [px]

network:
  hidden: "128,128"           # hidden layer widths (ReLU), comma-separated
  dueling: false              # value and advantage heads (Wang et al. 2016)

dqn:
  gamma: 0.99                 # discount per control period (a decision of k periods: gamma^k)
  n_step: 20                  # multi-step returns over n decisions (1: one-step Q-learning)
  double_q: true              # double Q-learning: the online network picks the next action, the target values it
  target_update: 2000         # gradient steps between copies to the target network (0: soft updates with tau)
  tau: 0.005                  # soft target update rate (target_update 0)
  huber: true                 # Huber loss (false: squared error)
  huber_delta: 1.0            # Huber threshold
  lr: 0.0005                  # Adam learning rate
  lr_end: 0.0001              # < 0: lr throughout; else the rate falls linearly to lr_end over train/max_decisions
  adam_eps: 0.0001            # Adam epsilon
  grad_clip: 10.0             # largest gradient norm (0: no clipping)
  batch: 128                  # transitions per gradient step
  replay_capacity: 200000     # transitions kept (all environments)
  learning_starts: 5000       # decisions collected before the first gradient step
  train_every: 32.0           # decisions collected per gradient step
  prioritized: false          # prioritised replay (Schaul et al. 2016)
  per_alpha: 0.6              # its priority exponent
  per_beta: 0.4               # its importance-sampling exponent at the start (annealed to 1 at the end)
  per_eps: 0.001              # added to |TD error|
  exploration: epsilon        # epsilon (epsilon-greedy) or boltzmann (softmax over Q / temperature)
  eps_start: 1.0              # epsilon (or temperature) at the start
  eps_end: 0.02               # after the decay
  eps_decay: 150000           # [decisions] of the linear decay
  action_repeat: 1            # control periods one decision lasts (0.2 s each); the decision loop (evaluate,
                              # q_policy) runs only 1
  reverse_actions: false      # false: Bw/Bw, Bw/St, St/Bw are never chosen (as the table's learning/reverse_actions)
  timeout_terminal: true      # a timeout ends in a state of value 0 (as the table's learning/timeout_terminal)

train:
  seed: 1                     # seeds the network, the scenarios, exploration and the replay sampling
  envs: 8                     # simulated robots collecting in lockstep (the result depends on it)
  threads: 1                  # collector threads beside the learner's (0: one thread does both; the result
                              # does not depend on it)
  learner_threads: 1          # threads of one gradient step (2: the batch in halves on two threads; slower
                              # on a loaded 2-core machine, docs/DEEP.md)
  round_decisions: 16         # decisions per environment between two hand-overs of the weights
  max_decisions: 1600000      # stop after this many decisions (a count, not wall time, keeps a run reproducible)
  max_seconds: 1800.0         # [s] wall-time limit (a safety net: it makes the run depend on the machine)
  window: 100                 # episodes in the moving success window (progress, summary)
  between_share: -1.0         # share of training scenarios with the obstacle in the way (< 0: sim.yaml's)
  progress_interval: 2.0      # [s] between progress lines on stderr
  check_every: 100000         # [decisions] between greedy checks of the network on scenarios of its own
                              # stream (never an evaluation set); the best-checked network is kept (0: none,
                              # the last one is kept)
  check_from: 600000          # [decisions] before the first check
  check_episodes: 500         # scenarios of a check
  check_between_share: 0.7    # their share with the obstacle in the way (< 0: as training)
