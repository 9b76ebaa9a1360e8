# Hand-placed scenes of the sonar's echo model (test/unit/test_sonar_echoes.cpp; docs/PAPER.md):
#   ./yamabico scene --scenarios test/data/sonar_echo_scenes.yaml --out /tmp/echoes
# 0: a 0.3 m box corner-on to the sonar 60 deg left of the heading, its near edge 0.6 m away: the edge echoes
# 1: the sonar ahead looks into the field's corner (3, 3) from 1.2 m, 5 deg off its axis: the corner echoes
# 2: the sonar ahead meets the right wall at 45 deg: silent
- robot: [1.0, 0.8, 0.0]
  target: [2.6, 2.6]
  obstacle: {shape: box, x: 1.5060660171779823, y: 1.676532053736289, size: [0.3, 0.3], theta: 1.8325957145940461}
- robot: [2.022914340638835, 1.9982629739523472, 0.87266462599716477]
  target: [0.5, 0.5]
- robot: [2.0, 1.4, 0.78539816339744828]
  target: [2.6, 2.6]
