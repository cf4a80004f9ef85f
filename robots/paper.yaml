# The paper's simulated robot (SPEC defaults, written out in full).
# Lengths in metres (robot frame: x forward from the axle midpoint, y to the left),
# angles in degrees (left positive).
body_radius: 0.10
body_offset: 0.08          # body centre ahead of the axle
wheel_base: 0.20
max_wheel_speed: 0.30      # m/s at motor value 1
motor: {model: ideal, tau: 0.4}      # tau is used only by model: first_order
sensors:
  - {name: obstacle_left,  kind: obstacle, direction_deg: 15,  beam_deg: 60, range: 1.0, mount: [0.18, 0.0], output: proximity, reliability: 1.0, rate_hz: null}
  - {name: obstacle_right, kind: obstacle, direction_deg: -15, beam_deg: 60, range: 1.0, mount: [0.18, 0.0], output: proximity, reliability: 1.0, rate_hz: null}
  - {name: target_left,    kind: target,   direction_deg: 15,  beam_deg: 60, range: 1.0, mount: [0.18, 0.0], output: proximity, reliability: 1.0, rate_hz: null}
  - {name: target_right,   kind: target,   direction_deg: -15, beam_deg: 60, range: 1.0, mount: [0.18, 0.0], output: proximity, reliability: 1.0, rate_hz: null}
controller_rate_hz: null   # null: the controller runs every 10 ms step
