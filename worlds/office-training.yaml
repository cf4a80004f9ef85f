# The office CORGI is taught in (paper §4): 5 m x 4 m, desks, chairs, filing cabinets,
# a bin, and five tennis balls (radius 0.033 m) on the floor. Metres from the lower-left
# corner; x to the right, y up.
name: office-training
arena: {width: 5.0, height: 4.0}      # walls along the boundary
obstacles:
  - {shape: polygon, points: [[0.0, 3.2], [1.6, 3.2], [1.6, 4.0], [0.0, 4.0]]}   # desk, top-left
  - {shape: disc, x: 1.0, y: 2.75, radius: 0.25}                                 # desk chair
  - {shape: polygon, points: [[4.5, 2.2], [5.0, 2.2], [5.0, 3.4], [4.5, 3.4]]}   # filing cabinets
  - {shape: polygon, points: [[2.2, 1.4], [3.2, 1.4], [3.2, 2.0], [2.2, 2.0]]}   # meeting table
  - {shape: disc, x: 2.7, y: 1.05, radius: 0.2}                                  # chair
  - {shape: disc, x: 4.7, y: 0.3, radius: 0.15}                                  # bin
  - {shape: segment, from: [3.6, 4.0], to: [3.6, 3.0]}                           # partition
targets:
  - {x: 1.2, y: 0.8, radius: 0.033}
  - {x: 4.1, y: 1.3, radius: 0.033}
  - {x: 2.6, y: 3.0, radius: 0.033}
  - {x: 0.5, y: 2.0, radius: 0.033}
  - {x: 4.2, y: 3.6, radius: 0.033}
start: {x: 0.6, y: 0.6, heading_deg: 30}
gather: rest
on_gather: remove
