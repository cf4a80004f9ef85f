schema_version: 1
name: paper-fig2
description: 'Fig 2a, linear hunt and gather: uncrossed inhibitory targets (-1.05),
  crossed inhibitory obstacles, stronger to the right motor (-1.2 vs -1.0): right-handed'
units: linear
inputs: [obstacle_left, obstacle_right, target_left, target_right]
recurrent: false
weights:
  - [0.0, -1.0, -1.05, 0.0]
  - [-1.2, 0.0, 0.0, -1.05]
bias: [1.0, 1.0]
motors:
  - [1.0, 0.0]
  - [0.0, 1.0]
