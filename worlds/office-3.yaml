# Unseen office 3: a 4.5 m x 4.5 m room with an L-shaped desk, a sofa and a pillar.
name: office-3
arena: {width: 4.5, height: 4.5}
obstacles:
  - {shape: polygon, points: [[3.0, 3.8], [4.5, 3.8], [4.5, 4.5], [3.0, 4.5]]}   # desk
  - {shape: polygon, points: [[3.9, 2.3], [4.5, 2.3], [4.5, 3.8], [3.9, 3.8]]}   # desk return
  - {shape: disc, x: 3.4, y: 3.2, radius: 0.22}                                  # chair
  - {shape: polygon, points: [[0.0, 0.0], [1.6, 0.0], [1.6, 0.55], [0.0, 0.55]]} # sofa
  - {shape: disc, x: 2.2, y: 2.2, radius: 0.2}                                   # pillar
  - {shape: segment, from: [0.0, 3.0], to: [1.2, 3.0]}                           # bookshelf
targets:
  - {x: 0.6, y: 1.5, radius: 0.033}
  - {x: 3.2, y: 1.2, radius: 0.033}
  - {x: 1.5, y: 3.8, radius: 0.033}
  - {x: 2.6, y: 3.4, radius: 0.033}
start: {x: 2.2, y: 1.0, heading_deg: 90}
