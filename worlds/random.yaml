# An empty 4 m × 4 m arena; obstacles and targets are placed from the run's seed.
name: random
arena: {width: 4.0, height: 4.0}
start: {x: 0.5, y: 0.5, heading_deg: 45}
random: {obstacles: 6, targets: 3}
