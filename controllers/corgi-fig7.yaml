schema_version: 1
name: corgi-fig7
description: 'Fig 7, the real robot CORGI: four threshold units (forward and reverse for each
  motor) on the four vision outputs, zero weights, ready to be taught with the Perceptron rule;
  motors [[1, -1, 0, 0], [0, 0, 1, -1]] are fixed'
units: threshold
inputs: [obstacle_left, obstacle_right, ball_left, ball_right]
recurrent: false
weights:
- [0.0, 0.0, 0.0, 0.0]
- [0.0, 0.0, 0.0, 0.0]
- [0.0, 0.0, 0.0, 0.0]
- [0.0, 0.0, 0.0, 0.0]
bias: [0.0, 0.0, 0.0, 0.0]
motors:
- [1.0, -1.0, 0.0, 0.0]
- [0.0, 0.0, 1.0, -1.0]
