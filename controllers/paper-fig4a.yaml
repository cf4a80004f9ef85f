schema_version: 1
name: paper-fig4a
description: 'Fig 4a, the Fig 2a weights on threshold units: the target response is
  too weak, so it turns towards targets but drives on through'
units: threshold
inputs: [obstacle_left, obstacle_right, target_left, target_right]
recurrent: false
weights:
  - [0.0, -1.0, -1.05, 0.0]
  - [-1.2, 0.0, 0.0, -1.05]
bias: [1.0, 1.0]
motors:
  - [1.0, 0.0]
  - [0.0, 1.0]
