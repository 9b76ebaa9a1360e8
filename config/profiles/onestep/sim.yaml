# Profile onestep changes no simulator parameter: it is the paper's learning rule, for the paper's simulation
# with `--profile paper,onestep` (the launch files load a profile's sim.yaml and train.yaml).
{}
