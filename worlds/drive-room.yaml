# The drive room: the small furnished room `huntgather drive` opens in by default (4 m x 4 m).
name: drive-room
arena: {width: 4.0, height: 4.0}
obstacles:
  - {shape: polygon, points: [[1.5, 1.7], [2.3, 1.7], [2.3, 2.3], [1.5, 2.3]]}  # table
  - {shape: disc, x: 3.3, y: 3.2, radius: 0.25}                               # plant
  - {shape: disc, x: 0.8, y: 3.0, radius: 0.15}                               # bin
  - {shape: segment, from: [2.8, 0.0], to: [2.8, 1.2]}                        # partition
targets:
  - {x: 3.4, y: 0.6}
  - {x: 1.8, y: 1.2}
start: {x: 0.5, y: 0.5, heading_deg: 45}
