schema_version: 1
name: love
description: 'Fig 1, uncrossed inhibitory: turns towards the stimulus and comes to
  rest facing it (w_same = -1.1, bias 1.0)'
units: linear
inputs: [target_left, target_right]
recurrent: false
weights:
  - [-1.1, -0.0]
  - [-0.0, -1.1]
bias: [1.0, 1.0]
motors:
  - [1.0, 0.0]
  - [0.0, 1.0]
