# A 4 m × 4 m room with some furniture, after the arena of the paper's Figs 2-6.
# Coordinates are metres from the lower-left corner; x to the right, y up.
name: paper-arena
arena: {width: 4.0, height: 4.0}      # walls along the boundary
obstacles:
  - {shape: polygon, points: [[1.5, 1.7], [2.3, 1.7], [2.3, 2.3], [1.5, 2.3]]}   # table
  - {shape: disc, x: 1.3, y: 2.0, radius: 0.12}                                  # chair
  - {shape: polygon, points: [[0.1, 3.0], [1.2, 3.0], [1.2, 3.5], [0.1, 3.5]]}   # sofa
  - {shape: disc, x: 3.3, y: 3.2, radius: 0.25}                                  # armchair
  - {shape: disc, x: 3.6, y: 1.9, radius: 0.10}                                  # plant pot
  - {shape: segment, from: [2.8, 0.0], to: [2.8, 1.2]}                           # partition
targets:
  - {x: 3.4, y: 0.6}                  # behind the partition; radius defaults to 0.04
  - {x: 1.8, y: 1.2}                  # in the open, in front of the table
start: {x: 0.5, y: 0.5, heading_deg: 45}
gather: rest                          # gathered when the robot stops next to it
on_gather: remove
