# Unseen office 2: a narrower room (6 m x 3 m) with a central row of desks.
name: office-2
arena: {width: 6.0, height: 3.0}
obstacles:
  - {shape: polygon, points: [[1.6, 1.2], [4.4, 1.2], [4.4, 1.8], [1.6, 1.8]]}   # desk row
  - {shape: disc, x: 2.4, y: 0.85, radius: 0.2}                                  # chair
  - {shape: disc, x: 3.6, y: 2.15, radius: 0.2}                                  # chair
  - {shape: polygon, points: [[5.5, 0.0], [6.0, 0.0], [6.0, 1.0], [5.5, 1.0]]}   # cabinet
  - {shape: disc, x: 0.4, y: 2.6, radius: 0.15}                                  # bin
targets:
  - {x: 1.0, y: 1.5, radius: 0.033}
  - {x: 5.0, y: 2.3, radius: 0.033}
  - {x: 3.0, y: 0.4, radius: 0.033}
  - {x: 4.8, y: 1.4, radius: 0.033}
start: {x: 0.5, y: 0.5, heading_deg: 20}
