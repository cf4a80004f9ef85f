# Moving objects: the paper's targets "may be static or dynamic".
name: dynamic
arena: {width: 4.0, height: 4.0}
obstacles:
  # drifts at constant velocity (m/s) and bounces off the arena walls
  - {shape: disc, x: 2.0, y: 1.2, radius: 0.15, velocity: [0.06, 0.04]}
  - {shape: polygon, points: [[0.9, 2.5], [1.4, 2.5], [1.4, 2.9], [0.9, 2.9]]}
targets:
  # loops (x, y) -> waypoints -> (x, y) at 0.05 m/s
  - {x: 3.2, y: 3.2, speed: 0.05, waypoints: [[3.2, 2.0], [2.2, 2.0], [2.2, 3.2]]}
  - {x: 0.6, y: 3.4}
start: {x: 0.5, y: 0.5, heading_deg: 45}
