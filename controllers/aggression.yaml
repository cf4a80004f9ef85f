schema_version: 1
name: aggression
description: 'Fig 1, crossed excitatory: turns towards the stimulus and accelerates
  into it (w_cross = +0.8, bias 0.2)'
units: linear
inputs: [target_left, target_right]
recurrent: false
weights:
  - [0.0, 0.8]
  - [0.8, 0.0]
bias: [0.2, 0.2]
motors:
  - [1.0, 0.0]
  - [0.0, 1.0]
