# Profile paper: the simulation the paper learned in, where it differs from config/sim.yaml (the realistic
# simulator). Laid over config/sim.yaml by `--profile paper` (train, evaluate, scenarios, scene, explore,
# bench) and `profile:=paper` (sim.launch, train.launch); docs/PAPER.md reports what it does.

sonar:
  # "Our robot sometimes fails, because we still have a gap between the computer simulation and the real
  # system. For example, in real world, if a sonar reading contains a error due to specular reflection of
  # ultrasonic wave, our robot could not discriminate the state correctly and would collide with the
  # obstacle." (section 6): the simulated sonar did not lose oblique echoes; every ray echoes from the
  # first surface it meets, at any incidence (the realistic sonar: only within 20 deg of the normal).
  max_incidence_deg: 90.0
  # (the same sentence) nor did it hear anything the real transducer hears besides the specular echo: with
  # every face echoing, a ray reads the nearest surface it meets, and the corner and edge echoes of the
  # realistic sonar are off.
  corner_echo_range: 0.0
  edge_echo_range: 0.0
