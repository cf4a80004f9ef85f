schema_version: 1
name: explorer
description: 'Fig 1, crossed inhibitory: slows near the stimulus, turns away and speeds
  off (w_cross = -1.1, bias 1.0)'
units: linear
inputs: [target_left, target_right]
recurrent: false
weights:
  - [-0.0, -1.1]
  - [-1.1, -0.0]
bias: [1.0, 1.0]
motors:
  - [1.0, 0.0]
  - [0.0, 1.0]
