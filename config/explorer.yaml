# Parameters of the exploration node (random wheel commands; optional recording of sonar data).
min_hold: 1             # fewest control periods one random command is held
max_hold: 8             # most control periods one random command is held
forward_bias: 0.5       # [-] probability of driving straight on rather than a uniformly drawn action
sim_config: ""          # real-time mode: the simulator's sim.yaml, whose control_period paces the commands (launch files set it)
seed: 1                 # random seed
record_csv: ""          # when set, the front_sonars ranges of every sonar message are written here (row by row, flushed; an existing recording is continued)
front_sonars: 7         # sonars 0..n-1 are recorded
