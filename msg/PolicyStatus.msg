# What the q_policy node did with one state (topic q_policy/status), for monitoring.
# States and actions are numbered as in include/yamabico_rl/learning/state_space.h:
# state = vision_state * sonar states + sonar_state; action = (left + 1) * 3 + (right + 1).
Header header                 # stamp of the state (the camera image / sonar array it came from)
string mode                   # "execute" or "learn"
string role                   # "decide" (new decision), "hold" (held action re-sent), "terminal" (episode end, no command)
uint16 state                  # combined state 0 .. state_count - 1
uint16 state_count            # 11 x sonar states (2464 with the 96-node map)
uint8 vision_state            # 0..10 (lost side from the node's own memory)
string vision_state_name      # "left_small" ... "lost_right"
uint16 sonar_state            # 0 .. sonar states - 1 (far: map node; near: nodes + 7-bit code)
uint8 sonar_zone              # yamabico_rl/SonarState FAR (0) or NEAR (1)
int8 action                   # 0..8; -1 for a terminal state
string action_name            # "Fw/Fw" style (left/right), "" for a terminal state
uint16 periods                # control periods the current decision has lasted (action repetition)
float64[9] q                  # Q(state, a) for a = 0..8
bool[9] allowed               # false: action a is masked out (learning/reverse_actions: false) and never chosen
float64 temperature           # effective Boltzmann temperature of the decision (0: greedy)
uint32 episode                # episode in progress (terminal: the one that ended)
string outcome                # terminal: "success", "collision", "timeout", "reset"; else ""
uint32 episodes               # episodes finished since the node started
uint32 successes
float64 success_rate          # over the last `window` finished episodes (resets excluded)
uint32 window                 # episodes in that window so far
float64 success_rate_total    # since the node started (resets excluded)
uint64 decisions
uint64 updates                # Q updates (learn mode)
uint32 late_episode_events    # episode events that arrived after their terminal state was answered
