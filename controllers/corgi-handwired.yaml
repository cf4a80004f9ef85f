schema_version: 1
name: corgi-handwired
description: 'Fig 7 hand-wired (§4 ''initial investigations''): an obstacle on one side spins
  CORGI away with the inner wheel reversed, on both it backs up; a ball on one side turns it
  that way, on both it halts'
units: threshold
inputs: [obstacle_left, obstacle_right, ball_left, ball_right]
recurrent: false
weights:
- [0.0, -2.0, -1.0, 0.0]
- [0.0, 1.0, 0.0, 0.0]
- [-2.0, 0.0, 0.0, -1.0]
- [1.0, 0.0, 0.0, 0.0]
bias: [0.5, -0.5, 0.5, -0.5]
motors:
- [1.0, -1.0, 0.0, 0.0]
- [0.0, 0.0, 1.0, -1.0]
