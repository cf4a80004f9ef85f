schema_version: 1
name: fear
description: 'Fig 1, uncrossed excitatory: speeds up and turns away from the stimulus
  (w_same = +0.8, bias 0.2)'
units: linear
inputs: [target_left, target_right]
recurrent: false
weights:
  - [0.8, 0.0]
  - [0.0, 0.8]
bias: [0.2, 0.2]
motors:
  - [1.0, 0.0]
  - [0.0, 1.0]
