# Unseen office 1 (CORGI generalisation, paper §4): 5 m x 4 m, desks along both long walls.
name: office-1
arena: {width: 5.0, height: 4.0}
obstacles:
  - {shape: polygon, points: [[1.0, 0.0], [2.6, 0.0], [2.6, 0.7], [1.0, 0.7]]}   # desk
  - {shape: polygon, points: [[2.4, 3.3], [4.0, 3.3], [4.0, 4.0], [2.4, 4.0]]}   # desk
  - {shape: disc, x: 1.8, y: 1.05, radius: 0.22}                                 # chair
  - {shape: disc, x: 3.2, y: 2.95, radius: 0.22}                                 # chair
  - {shape: polygon, points: [[0.0, 2.6], [0.45, 2.6], [0.45, 3.8], [0.0, 3.8]]} # cabinets
  - {shape: disc, x: 4.4, y: 1.0, radius: 0.3}                                   # plant
targets:
  - {x: 3.4, y: 1.0, radius: 0.033}
  - {x: 1.5, y: 2.6, radius: 0.033}
  - {x: 4.4, y: 2.4, radius: 0.033}
  - {x: 0.8, y: 1.6, radius: 0.033}
start: {x: 0.5, y: 0.9, heading_deg: 0}
