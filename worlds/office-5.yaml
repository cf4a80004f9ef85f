# Unseen office 5: a small cluttered room, 4 m x 3.5 m, with a desk in the middle.
name: office-5
arena: {width: 4.0, height: 3.5}
obstacles:
  - {shape: polygon, points: [[1.5, 1.4], [2.5, 1.4], [2.5, 2.1], [1.5, 2.1]]}   # desk
  - {shape: disc, x: 2.0, y: 1.05, radius: 0.2}                                  # chair
  - {shape: polygon, points: [[3.5, 0.0], [4.0, 0.0], [4.0, 1.2], [3.5, 1.2]]}   # cabinet
  - {shape: disc, x: 0.4, y: 3.1, radius: 0.2}                                   # bin
  - {shape: segment, from: [2.8, 3.5], to: [2.8, 2.8]}                           # partition
targets:
  - {x: 0.8, y: 1.8, radius: 0.033}
  - {x: 3.3, y: 2.4, radius: 0.033}
  - {x: 2.0, y: 2.9, radius: 0.033}
  - {x: 3.0, y: 0.6, radius: 0.033}
start: {x: 0.6, y: 0.6, heading_deg: 45}
