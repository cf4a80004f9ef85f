schema_version: 1
name: paper-fig4b
description: 'Fig 4b, threshold units with stronger inhibitory (-3.0) and added crossed
  excitatory (+1.9) target connections: turns to targets and stops'
units: threshold
inputs: [obstacle_left, obstacle_right, target_left, target_right]
recurrent: false
weights:
  - [0.0, -1.0, -3.0, 1.9]
  - [-1.2, 0.0, 1.9, -3.0]
bias: [1.0, 1.0]
motors:
  - [1.0, 0.0]
  - [0.0, 1.0]
