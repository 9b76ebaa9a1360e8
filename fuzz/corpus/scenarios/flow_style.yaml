[{robot: [1.0, 1.5, 0.5], target: [2.5, 0.5], obstacle: {shape: box, x: 1.8, y: 1.0, size: [0.3, 0.3], theta: 0.2}}]
