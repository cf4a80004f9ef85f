# CORGI, the paper's real robot (§4), as a simulated profile.
# Lengths in metres (robot frame: x forward from the axle midpoint, y to the left),
# angles in degrees (left positive).
#
# Body: the wheels sit "wheelchair fashion" either side of the body centre, so the axle
# midpoint is the body centre (body_offset 0) and the camera sits at the front edge.
# Motors: no velocity control and noticeable inertia: each wheel follows its command
# through a first-order lag (tau 0.4 s), so the robot keeps moving towards an obstacle
# for a while after a turn starts.
# Vision: two trained vision networks, each with a left and a right output that report
# *presence* (1/0). The left output covers -5°…+35° and the right one -35°…+5° (40° beams
# at ±15°): they overlap by 10° in the middle, so an object in the centre of the picture
# registers on both. Obstacles are reported over the floor in front out to 0.6 m (the
# camera looks down at the floor: farther away there is no telling an obstacle from the
# wall behind it); tennis balls are recognised out to 1.0 m. Each output tells the truth
# with probability 0.89 (obstacles) and 0.82 (balls), independently per perception frame
# (seeded); perception runs at 9 Hz (sample and hold).
# Control: the controller runs at 8 Hz and the learning loop samples at 8 Hz (paper: about
# 2000 iterations in four minutes).
name: corgi
body_radius: 0.15
body_offset: 0.0
wheel_base: 0.28
max_wheel_speed: 0.30      # m/s at motor value 1
motor: {model: first_order, tau: 0.4}
sensors:
  - {name: obstacle_left,  kind: obstacle, direction_deg: 15,  beam_deg: 40, range: 0.6, mount: [0.15, 0.0], output: presence, reliability: 0.89, rate_hz: 9}
  - {name: obstacle_right, kind: obstacle, direction_deg: -15, beam_deg: 40, range: 0.6, mount: [0.15, 0.0], output: presence, reliability: 0.89, rate_hz: 9}
  - {name: ball_left,      kind: target,   direction_deg: 15,  beam_deg: 40, range: 1.0, mount: [0.15, 0.0], output: presence, reliability: 0.82, rate_hz: 9}
  - {name: ball_right,     kind: target,   direction_deg: -15, beam_deg: 40, range: 1.0, mount: [0.15, 0.0], output: presence, reliability: 0.82, rate_hz: 9}
controller_rate_hz: 8
learning_rate_hz: 8
# Units: [left forward, left reverse, right forward, right reverse] (paper Fig 7; motors
# M = [[1, -1, 0, 0], [0, 0, 1, -1]]). A joystick pushed to one side spins the robot on the
# spot: the inner wheel reverses (the paper: "the motors had to be reversed to achieve a fast
# enough response"). Forward, stop and reverse are the defaults of huntgather.commands.
commands:
  forward: [1, 0, 1, 0]
  left:    [0, 1, 1, 0]
  right:   [1, 0, 0, 1]
  stop:    [0, 0, 0, 0]
  reverse: [0, 1, 0, 1]
