- robot: [1, 1, 0]
  target: [2, 2]
  obstacle: {shape: cylinder, x: 2, y: 1, diameter: 0.3, size: [0.3, 0.5], theta: 1.2}
