# Kohonen map of the sonar quantizer: grid and training schedule (read by `./yamabico som train`;
# --grid, --topology, --seed and --epochs override). Map file format and rules: docs/SOM.md.
grid:
  cols: 12                  # nodes per row; the paper's map has 96 output nodes (12 x 8)
  rows: 8                   # rows of nodes
  topology: rectangular     # "rectangular" (4 neighbours) or "hexagonal" (6; odd rows shifted right)
  max_range: 2.5            # [m] inputs are clamp(D, 0, max_range) / max_range (paper: sonar range 250 cm)
train:
  epochs: 10                # passes over the far-zone samples; updates = epochs * samples
  seed: 1                   # seeds the initialisation ("samples", "random") and the sample order
  init: linear              # "linear" (mean + first two principal components, deterministic),
                            # "samples" (random training samples) or "random" (uniform in [0, 1]^7)
  shuffle: true             # a new seeded random sample order every epoch
  learning_rate_start: 0.5  # [-] at the first update
  learning_rate_end: 0.01   # [-] at the last update (unused by "asymptotic")
  learning_rate_decay: exponential  # "exponential" v0 (v1/v0)^(t/T), "linear", or "asymptotic" v0 / (1 + 2t/T)
  radius_start: 0.0         # [node spacings] Gaussian sigma at the first update; 0 = max(cols, rows) / 2
  radius_end: 0.5           # [node spacings] at the last update (unused by "asymptotic")
  radius_decay: exponential # as learning_rate_decay
  history_points: 10        # quantization error reported this many times during training
  history_samples: 2000     # on at most this many samples, evenly spaced in the data
