# Node q_policy (launch/q_policy.launch loads this into its private namespace; in learn mode it
# loads config/train.yaml too, for seed, max_episodes, window, target_success and learning/...).
# include/yamabico_rl/ros/policy_ros.h documents the topics and the ordering rules.
mode: execute              # execute: greedy over the table; learn: Boltzmann sampling + the learning/* update
policy: ""                 # policy directory (./yamabico train --out DIR); empty: an all-zero table (learn mode only)
map_file: ""               # the sonar_quantizer's Kohonen map: required without a policy; with one, it must be the policy's map
save_dir: ""               # learn mode: the policy directory the table is written to (required in learn mode)
save_period: 60.0          # [s] wall time between saves while learning; 0: only when done and at shutdown
tracker_config: ""         # the tracker.yaml the target_tracker runs (its default_lost_side); empty: the policy's record
config_dir: ""             # sim.yaml, quantizer.yaml, som.yaml recorded in a saved policy learned from zero
profile: ""                # profiles laid over config_dir's files and sim_config (config/profiles/, docs/PAPER.md)
sim_config: ""             # learn mode: the simulator the node learns in (with the profile), recorded in the saved
                           # policy's config.yaml; empty: the start policy's record (or config_dir's sim.yaml)
execute_temperature: 0.0   # execute mode: 0 greedy (ties broken by the seeded rng); > 0 Boltzmann sampling, no learning
sync_tolerance: 0.0        # [s] 0: pair observation and sonar state by identical stamps (the simulator, lockstep);
                           #     > 0: the newest of each within this of each other (real time, hardware)
resend_after: 0.5          # [s] wall time after which the same stamp again (the simulator's idle republication)
                           #     re-sends the last command; keep below the simulator's lockstep_kick
shutdown_when_done: true   # learn mode: save and shut down at max_episodes or above target_success
min_rate: 1.0              # [Hz] a state rate below this is a diagnostics warning
max_rate: 10000.0          # [Hz] a state rate above this is a diagnostics warning
marker_height: 0.8         # [m] height of the rviz text above base_link
# Real time only (sync_tolerance > 0); lockstep has no deadline: the simulator waits for the command.
control_period: 0.0        # [s] the decision period; a period without a fresh paired state is a missed deadline;
                           #     0: the policy's own (the control_period of the sim.yaml it was trained under)
on_missing_state: stop     # a missed period: stop (send 0/0) or hold (re-send the last command)
max_hold_periods: 5        # hold: stop anyway after this many missed periods in a row (0: hold forever)
latency_window: 1000       # commands over which the camera-stamp -> command latency p50/p99 are taken (/diagnostics)
max_state_age: 1.0         # [s] a state half older than this by the node's clock is stale and dropped (0: any age)
clock_jump_threshold: 0.0  # [s] simulated time: /clock going back by more than this restarts the pairing
