# Profile paper: the trainer's parameters in which the paper's learning differs from config/train.yaml.
# None: the profile keeps the package's learner (offline Sarsa(lambda), no reversing actions), the one that
# passes the paper's stop rule ("The learning process ends if the success rate exceeds 95%.", section 5.1,
# as config/train.yaml has it) in the paper's simulation. The paper's own rule is the profile onestep:
# `--profile paper,onestep` is what the paper ran (docs/PAPER.md).
{}
