"""Model constants shared by the compiled kernels and the engine (SPEC "The world").

Numba freezes module globals into the compiled code, so these are true constants: change one and
the on-disk kernel cache must be cleared (delete ``kernels/__pycache__``).
"""

from __future__ import annotations

#: Object motions (motion.DiscArrays.kind).
STATIC, BOUNCE, WAYPOINTS = 0, 1, 2
#: Sensor kinds and outputs (robot.Robot.kind, robot.Robot.output).
OBSTACLE, TARGET = 0, 1
PROXIMITY, PRESENCE = 0, 1

#: At rest means both wheels slower than this (m/s) ...
REST_SPEED = 0.01
#: ... for this long (s), with the front of the body this close (m) to a target's edge.
REST_TIME = 0.5
#: A robot whose front stays this close (m) to where it settled is at rest too, even if its
#: wheels twitch back and forth (a linear unit dithering at a beam's edge does).
REST_RADIUS = REST_SPEED * REST_TIME
GATHER_DISTANCE = 0.15
#: Side of the square cells used for coverage (m).
COVERAGE_CELL = 0.1
#: Slack for comparisons of accumulated times.
EPS = 1e-9

#: Event codes, in the order events of one step happen; also the slots of a step's report
#: (step.settle), where the gather slot holds the target's index (or -1).
EV_COLLISION, EV_END_COLLISION, EV_GATHER, EV_END_GATHERED = 0, 1, 2, 3
EVENT_NAMES = ("collision", "end:collision", "gather", "end:all-gathered")

#: Columns of a robot's float state (layout.State.sf): pose, the heading's cosine and sine,
#: wheel speeds, clocks and distance, where coverage was last looked at (bodies.cover) and
#: where the body was last tested against the discs (bodies.body_overlaps).
X, Y, TH, COS, SIN, WL, WR, CONTACT, REST, ANCHOR_X, ANCHOR_Y = range(11)
STALL, FIRST_GATHER, DIST, SCAN_X, SCAN_Y, CLEARANCE = range(11, 17)
BODY_X, BODY_Y, BODY_CLEARANCE = range(17, 20)
N_FLOAT_STATE = 20
#: Columns of a robot's integer state (layout.State.si).
IN_CONTACT, COLLISIONS, GATHERED, DONE, END_STEP, VISITED = range(6)
N_INT_STATE = 6

#: Columns of a world's integer facts (layout.WorldArrays.wi).
W_WALLS, W_SEGS, W_POLYS, W_DISCS, W_TARGETS, W_CELLS_X, W_CELLS_Y = range(7)
W_END_ON_COLLISION, W_TOUCH, W_REPLACE, W_DISCS_MOVE, W_TARGETS_MOVE = range(7, 12)
N_WORLD_INTS = 12

#: Columns of the sensor table (layout.sensor_table): mount, right and left beam edges as unit
#: vectors in the robot frame, range, kind, output; then the right and left edges of a wedge
#: around every sensor of its group (consecutive sensors with its mount and kind), and the
#: slack of that wedge's test (infinite when the group spans more than half a turn).
S_MX, S_MY, S_RX, S_RY, S_LX, S_LY, S_RANGE, S_KIND, S_OUTPUT = range(9)
S_GRX, S_GRY, S_GLX, S_GLY, S_SLACK = range(9, 14)
N_SENSOR_COLUMNS = 14
#: Slack (m) of the group wedge's test, so that near-ties go to the exact per-sensor tests.
WEDGE_SLACK = 1e-9

#: Entries of the body table (layout.body_table).
B_RADIUS, B_OFFSET, B_REACH, B_WHEEL_BASE, B_MAX_SPEED, B_ALPHA, B_IDEAL, B_STENCIL = range(8)
N_BODY = 8
