# Published by the simulator once per finished episode.
uint8 SUCCESS = 0     # the robot touched the target
uint8 COLLISION = 1   # the robot touched the obstacle or a wall (when collisions end episodes)
uint8 TIMEOUT = 2     # the step limit was reached
uint8 RESET = 3       # ended by a reset service call

Header header
uint32 episode         # 0-based index of the episode that ended
uint8 outcome
string outcome_name    # "success", "collision", "timeout", "reset"
uint32 steps           # control periods in the episode
float64 duration       # [s] simulated time of the episode
yamabico_rl/Scenario scenario
