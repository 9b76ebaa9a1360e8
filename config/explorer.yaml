# Parameters of the exploration node (random wheel commands; optional recording of sonar data).
min_hold: 1             # fewest control periods one random command is held
max_hold: 8             # most control periods one random command is held
forward_bias: 0.5       # [-] probability of driving straight on rather than a uniformly drawn action
control_period: 0.2     # [s] real-time mode: period of the commands (match sim.yaml)
seed: 1                 # random seed
record_csv: ""          # when set, the front_sonars ranges of every sonar message are written here (row by row, flushed; an existing recording is continued)
front_sonars: 7         # sonars 0..n-1 are recorded
