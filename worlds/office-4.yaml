# Unseen office 4: an open-plan corner, 6 m x 5 m, with two desk islands and many chairs.
name: office-4
arena: {width: 6.0, height: 5.0}
obstacles:
  - {shape: polygon, points: [[1.2, 1.2], [2.6, 1.2], [2.6, 2.0], [1.2, 2.0]]}   # desk island
  - {shape: polygon, points: [[3.4, 2.8], [4.8, 2.8], [4.8, 3.6], [3.4, 3.6]]}   # desk island
  - {shape: disc, x: 1.6, y: 0.8, radius: 0.2}                                   # chairs
  - {shape: disc, x: 2.3, y: 2.4, radius: 0.2}
  - {shape: disc, x: 3.8, y: 2.4, radius: 0.2}
  - {shape: disc, x: 4.4, y: 4.0, radius: 0.2}
  - {shape: polygon, points: [[0.0, 4.2], [1.0, 4.2], [1.0, 5.0], [0.0, 5.0]]}   # cupboard
  - {shape: disc, x: 5.5, y: 0.5, radius: 0.25}                                  # plant
targets:
  - {x: 0.6, y: 2.8, radius: 0.033}
  - {x: 3.0, y: 1.0, radius: 0.033}
  - {x: 5.2, y: 2.0, radius: 0.033}
  - {x: 2.5, y: 4.2, radius: 0.033}
  - {x: 5.3, y: 4.4, radius: 0.033}
start: {x: 0.6, y: 0.6, heading_deg: 45}
