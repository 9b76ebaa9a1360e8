# Short episodes for test/ros/base_learn.test: the target 0.9-1.1 m ahead or a little to the side, the
# obstacle out of the way behind the robot.
- robot: [1.0, 1.5, 0.0]
  target: [2.1, 1.5]
  obstacle: {shape: cylinder, x: 0.4, y: 2.6, diameter: 0.3}
- robot: [1.2, 1.0, 0.3]
  target: [2.2, 1.5]
  obstacle: {shape: box, x: 0.4, y: 0.4, size: [0.3, 0.3], theta: 0.0}
- robot: [1.5, 1.0, 1.57]
  target: [1.6, 2.0]
  obstacle: {shape: cylinder, x: 2.6, y: 0.4, diameter: 0.3}
