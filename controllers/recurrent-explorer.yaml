schema_version: 1
name: recurrent-explorer
description: '§3.1.2 ''further experiments'': Fig 4b plus a third unit fed back the
  motor units'' previous outputs; it fires when both motors stopped away from a close
  target and drives the left wheel, so dead stops become right turns; covers more
  of the arena'
units: threshold
inputs: [obstacle_left, obstacle_right, target_left, target_right]
recurrent: true
weights:
  - [0.0, -1.0, -3.0, 1.9, 0.0, 0.0, 0.0]
  - [-1.2, 0.0, 1.9, -3.0, 0.0, 0.0, 0.0]
  - [0.0, 0.0, -2.0, -2.0, -4.0, -4.0, 0.0]
bias: [1.0, 1.0, 3.9]
motors:
  - [1.0, 0.0, 1.0]
  - [0.0, 1.0, 0.0]
