# Profile onestep: the paper's learning rule, where it differs from config/train.yaml. `--profile
# paper,onestep` is the paper's simulation learned with the paper's rule (docs/PAPER.md).

learning:
  # "As a method of learning for behavior acquisition, we use one step Q-learning [7], a most widely used
  # reinforcement learning method." (section 4): each decision's update at once, Q(s,a) <- (1 - alpha)
  # Q(s,a) + alpha (r + gamma max_a' Q(s',a')), no eligibility traces.
  lambda: 0.0
  # "Repeat forever: ... 4. Update Q(s, a)" (section 4.1): every update bootstraps from the next state's
  # value; an episode cut short by the time limit is not a terminal state worth 0.
  timeout_terminal: false
  # "In our experiment, we quantized each motor command into three levels which correspond to forward,
  # stop, and backward, respectively. Totally, the robot has 9 actions." (section 3)
  reverse_actions: true
