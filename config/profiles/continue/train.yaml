# Profile continue: learning continued from a learned policy, where it differs from config/train.yaml:
#   ./yamabico train --init DIR --profile continue --max-episodes N
#   ./yamabico robot emulate:=true mode:=learn policy:=DIR profile:=continue save_dir:=OUT max_episodes:=N
# docs/PAPER.md ("Learning continued") measures it against the defaults and against learning from scratch.

learning:
  boltzmann:
    # The states of a learned policy had cooled: each state's temperature falls from t_start by t_decay per
    # decision taken in it, to t_min, and most of a finished run's states were at t_min. A policy directory
    # keeps no decision counts, so the default t_start (0.1) explores every state as if it were new, and the
    # offline Sarsa(lambda) returns of those exploring episodes pull the table down: from the paper profile's
    # policy under the realistic sonar, 78.3 % of the held-out mixed scenarios before, 65.9 % after 200
    # episodes, 57.3 % after 1,000. Starting at 0.02 it keeps the policy and improves it (79.4 %, and 64.7
    # to 68.8 % in the way, after 1,000; seed 101, held-out sets of seed 777).
    t_start: 0.02
