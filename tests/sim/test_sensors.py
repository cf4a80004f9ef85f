"""Sensors against a slow, independent reference, and their symmetries (SPEC "Sensors").

The reference below is pure Python floats and `math`, one object and one sensor at a time, and
works by candidate enumeration rather than by the code's clipping: the closest point of a convex
object O inside the closed sector (apex m, axis phi, half-angle h <= 90 degrees, radius R) is one
of
  - the point of O closest to m, if it lies inside the sector;
  - an intersection of one of the two boundary rays with the boundary of O;
  - a vertex (polygon corner, segment end) of O inside the sector;
because the closest point of the convex set O ∩ wedge is either O's own closest point (wedge
constraint inactive) or lies on a boundary ray, where it must also lie on O's boundary (or be
a vertex, when an edge runs along the ray). Every candidate is a point of O inside the wedge,
so the minimum over them is exactly the closest distance. A mount point inside an object reads 1.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from huntgather import load_robot, load_world, sense

TOL = 1e-9
ANGLE_TOL = 1e-12


# ====================================================================== the reference
def _rot(x, y, a):
    c, s = math.cos(a), math.sin(a)
    return c * x - s * y, s * x + c * y


def _in_wedge(qx, qy, mx, my, phi, half):
    dx, dy = qx - mx, qy - my
    if dx == 0.0 and dy == 0.0:
        return True
    ux, uy = math.cos(phi), math.sin(phi)
    ang = math.atan2(ux * dy - uy * dx, ux * dx + uy * dy)
    return abs(ang) <= half + ANGLE_TOL


def _closest_on_segment(mx, my, ax, ay, bx, by):
    ex, ey = bx - ax, by - ay
    t = ((mx - ax) * ex + (my - ay) * ey) / (ex * ex + ey * ey)
    t = min(1.0, max(0.0, t))
    return ax + t * ex, ay + t * ey


def _ray_segment(mx, my, ux, uy, ax, ay, bx, by):
    """Distance along the ray m + t u (t >= 0) to its crossing with segment a-b, or None."""
    ex, ey = bx - ax, by - ay
    den = ux * ey - uy * ex
    if den == 0.0:
        return None  # parallel: the endpoints cover this case
    wx, wy = ax - mx, ay - my
    t = (wx * ey - wy * ex) / den
    s = (wx * uy - wy * ux) / den
    if t >= 0.0 and -1e-15 <= s <= 1.0 + 1e-15:
        return t
    return None


def _candidates_segment(mx, my, phi, half, ax, ay, bx, by):
    out = []
    qx, qy = _closest_on_segment(mx, my, ax, ay, bx, by)
    if _in_wedge(qx, qy, mx, my, phi, half):
        out.append(math.hypot(qx - mx, qy - my))
    for px, py in ((ax, ay), (bx, by)):
        if _in_wedge(px, py, mx, my, phi, half):
            out.append(math.hypot(px - mx, py - my))
    for side in (-1.0, 1.0):
        a = phi + side * half
        t = _ray_segment(mx, my, math.cos(a), math.sin(a), ax, ay, bx, by)
        if t is not None:
            out.append(t)
    return out


def _candidates_disc(mx, my, phi, half, cx, cy, r):
    dist = math.hypot(cx - mx, cy - my)
    if dist <= r:
        return [0.0]
    out = []
    k = 1.0 - r / dist
    qx, qy = mx + (cx - mx) * k, my + (cy - my) * k
    if _in_wedge(qx, qy, mx, my, phi, half):
        out.append(dist - r)
    for side in (-1.0, 1.0):
        a = phi + side * half
        ux, uy = math.cos(a), math.sin(a)
        b = ux * (cx - mx) + uy * (cy - my)
        disc = b * b - (dist * dist - r * r)
        if disc >= 0.0:
            for t in (b - math.sqrt(disc), b + math.sqrt(disc)):
                if t >= 0.0:
                    out.append(t)
    return out


def _inside_polygon(mx, my, pts):
    n = len(pts)
    crosses = []
    for i in range(n):
        (ax, ay), (bx, by) = pts[i], pts[(i + 1) % n]
        crosses.append((bx - ax) * (my - ay) - (by - ay) * (mx - ax))
    return all(c >= 0 for c in crosses) or all(c <= 0 for c in crosses)


def _candidates_polygon(mx, my, phi, half, pts):
    if _inside_polygon(mx, my, pts):
        return [0.0]
    out = []
    n = len(pts)
    for i in range(n):
        (ax, ay), (bx, by) = pts[i], pts[(i + 1) % n]
        out += _candidates_segment(mx, my, phi, half, ax, ay, bx, by)
    return out


def reference_readings(objects, sensors, pose):
    """Readings of every sensor for a plain description of the world.

    objects: {"discs": [(x, y, r)], "segments": [(ax, ay, bx, by)], "polygons": [[(x, y)]],
              "targets": [(x, y, r)], "walls": (w, h) or None}
    sensors: dicts with kind, direction (rad), beam (rad), range, mount, output.
    """
    x, y, th = (float(v) for v in pose)
    segments = list(objects["segments"])
    if objects["walls"] is not None:
        w, h = objects["walls"]
        segments += [(0, 0, w, 0), (w, 0, w, h), (w, h, 0, h), (0, h, 0, 0)]
    out = []
    for s in sensors:
        ox, oy = _rot(s["mount"][0], s["mount"][1], th)
        mx, my = x + ox, y + oy
        phi, half = th + s["direction"], s["beam"] / 2.0
        cands = []
        if s["kind"] == "obstacle":
            for cx, cy, r in objects["discs"]:
                cands += _candidates_disc(mx, my, phi, half, cx, cy, r)
            for seg in segments:
                cands += _candidates_segment(mx, my, phi, half, *seg)
            for pts in objects["polygons"]:
                cands += _candidates_polygon(mx, my, phi, half, pts)
            if objects["walls"] is not None:
                w, h = objects["walls"]
                if not (0 <= mx <= w and 0 <= my <= h):
                    cands.append(0.0)  # beyond a boundary wall is inside it
        else:
            for cx, cy, r in objects["targets"]:
                cands += _candidates_disc(mx, my, phi, half, cx, cy, r)
        d = min(cands, default=math.inf)
        if d <= s["range"]:
            out.append(1.0 if s["output"] == "presence" else 1.0 - d / s["range"])
        else:
            out.append(0.0)
    return out


# ====================================================================== random worlds
def random_polygon(rng, cx, cy, radius):
    n = int(rng.integers(3, 8))
    base = np.linspace(0.0, 2 * math.pi, n, endpoint=False)
    angles = base + rng.uniform(-0.3, 0.3, n) * (2 * math.pi / n) + rng.uniform(0, 2 * math.pi)
    scale = rng.uniform(0.5, 1.0)  # ellipse-ish, still convex
    pts = []
    for a in angles:
        px, py = _rot(radius * math.cos(a), scale * radius * math.sin(a), angles[0])
        pts.append((cx + px, cy + py))
    return pts


def random_objects(rng, width, height, walls):
    """A random set of discs, segments, convex polygons and targets inside the arena."""

    def centre(margin):
        return rng.uniform(margin, width - margin), rng.uniform(margin, height - margin)

    discs, segments, polygons, targets = [], [], [], []
    for _ in range(int(rng.integers(0, 5))):
        r = rng.uniform(0.05, 0.6)
        discs.append((*centre(r), r))
    for _ in range(int(rng.integers(0, 4))):
        ax, ay = centre(0.0)
        bx, by = centre(0.0)
        segments.append((ax, ay, bx, by))
    for _ in range(int(rng.integers(0, 4))):
        r = rng.uniform(0.1, 0.7)
        polygons.append(random_polygon(rng, *centre(r), r))
    for _ in range(int(rng.integers(0, 5))):
        r = rng.uniform(0.02, 0.3)
        targets.append((*centre(r), r))
    return {
        "discs": discs,
        "segments": segments,
        "polygons": polygons,
        "targets": targets,
        "walls": (width, height) if walls else None,
    }


def world_mapping(objects, width, height, start=None):
    """The world as a mapping for huntgather.load_world."""
    obstacles = [{"shape": "disc", "x": x, "y": y, "radius": r} for x, y, r in objects["discs"]]
    obstacles += [
        {"shape": "segment", "from": [ax, ay], "to": [bx, by]}
        for ax, ay, bx, by in objects["segments"]
    ]
    obstacles += [
        {"shape": "polygon", "points": [list(p) for p in pts]} for pts in objects["polygons"]
    ]
    sx, sy = start if start is not None else (width / 2, height / 2)
    return {
        "arena": {"width": width, "height": height},
        "obstacles": obstacles,
        "targets": [{"x": x, "y": y, "radius": r} for x, y, r in objects["targets"]],
        "walls": objects["walls"] is not None,
        "start": {"x": sx, "y": sy, "heading_deg": 0.0},
    }


def random_sensors(rng):
    sensors = []
    for i in range(int(rng.integers(1, 7))):
        beam = 180.0 if rng.random() < 0.15 else float(rng.uniform(1.0, 180.0))
        sensors.append(
            {
                "name": f"s{i}",
                "kind": "obstacle" if rng.random() < 0.6 else "target",
                "direction_deg": float(rng.uniform(-180.0, 180.0)),
                "beam_deg": beam,
                "range": float(rng.uniform(0.2, 3.0)),
                "mount": [float(rng.uniform(-0.2, 0.3)), float(rng.uniform(-0.15, 0.15))],
                "output": "presence" if rng.random() < 0.2 else "proximity",
            }
        )
    return sensors


def reference_sensors(robot_mapping):
    robot = load_robot(robot_mapping)
    return [
        {
            "kind": s.kind,
            "direction": s.direction,
            "beam": s.beam,
            "range": s.range,
            "mount": tuple(s.mount),
            "output": s.output,
        }
        for s in robot.config.sensors
    ]


def random_pose(rng, objects, width, height):
    """Anywhere in the arena, or close to some object (so that readings are often non-zero)."""
    anchors = [(x, y) for x, y, _ in objects["discs"] + objects["targets"]]
    anchors += [pts[0] for pts in objects["polygons"]]
    anchors += [(ax, ay) for ax, ay, _, _ in objects["segments"]]
    if anchors and rng.random() < 0.7:
        ax, ay = anchors[int(rng.integers(len(anchors)))]
        rad, ang = rng.uniform(0.0, 1.2), rng.uniform(0, 2 * math.pi)
        x = min(max(ax + rad * math.cos(ang), 0.01), width - 0.01)
        y = min(max(ay + rad * math.sin(ang), 0.01), height - 0.01)
    else:
        x, y = rng.uniform(0.01, width - 0.01), rng.uniform(0.01, height - 0.01)
    return (float(x), float(y), float(rng.uniform(-math.pi, 3 * math.pi)))


# ====================================================================== against the reference
@settings(max_examples=60)
@given(st.integers(0, 2**32 - 1), st.booleans())
def test_matches_reference_on_random_worlds(seed, walls):
    rng = np.random.default_rng(seed)
    width, height = float(rng.uniform(1.5, 6.0)), float(rng.uniform(1.5, 6.0))
    objects = random_objects(rng, width, height, walls)
    world = load_world(world_mapping(objects, width, height))
    robot_mapping = {"sensors": random_sensors(rng)}
    robot = load_robot(robot_mapping)
    ref_sensors = reference_sensors(robot_mapping)
    for _ in range(8):
        pose = random_pose(rng, objects, width, height)
        got = sense(world, robot, pose)
        want = reference_readings(objects, ref_sensors, pose)
        assert got.shape == (len(ref_sensors),)
        np.testing.assert_allclose(got, want, rtol=0, atol=TOL, err_msg=f"pose {pose}")


@pytest.mark.parametrize("seed", range(40))
def test_matches_reference_default_robot_seeded(seed):
    """The paper's sensor layout, many poses per world (seeded numpy, no hypothesis)."""
    rng = np.random.default_rng(1000 + seed)
    width, height = 4.0, 4.0
    objects = random_objects(rng, width, height, walls=bool(seed % 2))
    world = load_world(world_mapping(objects, width, height))
    robot = load_robot()
    ref_sensors = reference_sensors(None)
    poses = [random_pose(rng, objects, width, height) for _ in range(15)]
    for pose in poses:
        want = reference_readings(objects, ref_sensors, pose)
        np.testing.assert_allclose(sense(world, robot, pose), want, rtol=0, atol=TOL)


def test_reference_finds_non_trivial_readings():
    """Guard the reference tests: the random cases do see things, inside and outside objects."""
    seen = inside = 0
    for seed in range(40):
        rng = np.random.default_rng(1000 + seed)
        objects = random_objects(rng, 4.0, 4.0, walls=bool(seed % 2))
        world = load_world(world_mapping(objects, 4.0, 4.0))
        for _ in range(15):
            r = sense(world, load_robot(), random_pose(rng, objects, 4.0, 4.0))
            seen += int(np.any((r > 0) & (r < 1)))
            inside += int(np.any(r == 1.0))
    assert seen > 200
    assert inside > 5


# ====================================================================== properties
@settings(max_examples=40)
@given(st.integers(0, 2**32 - 1))
def test_readings_lie_in_unit_interval(seed):
    rng = np.random.default_rng(seed)
    objects = random_objects(rng, 4.0, 4.0, walls=True)
    world = load_world(world_mapping(objects, 4.0, 4.0))
    robot = load_robot({"sensors": random_sensors(rng)})
    for _ in range(10):
        r = sense(world, robot, random_pose(rng, objects, 4.0, 4.0))
        assert np.all((r >= 0.0) & (r <= 1.0))
        presence = robot.output == 1
        assert np.all(np.isin(r[presence], [0.0, 1.0]))


BIG = 100.0
CENTRE = (50.0, 50.0)


def local_objects(rng, box):
    """Objects around the origin; with box, four segments standing in for rotated walls."""
    objects = random_objects(rng, 6.0, 6.0, walls=False)

    def shift(x, y):
        return x - 3.0, y - 3.0

    out = {
        "discs": [(*shift(x, y), r) for x, y, r in objects["discs"]],
        "segments": [(*shift(ax, ay), *shift(bx, by)) for ax, ay, bx, by in objects["segments"]],
        "polygons": [[shift(*p) for p in pts] for pts in objects["polygons"]],
        "targets": [(*shift(x, y), r) for x, y, r in objects["targets"]],
        "walls": None,
    }
    if box:
        c = [(-3.0, -3.0), (3.0, -3.0), (3.0, 3.0), (-3.0, 3.0)]
        out["segments"] += [(*c[i], *c[(i + 1) % 4]) for i in range(4)]
    return out


def transform(objects, f):
    """Apply a point map f to every object (radii unchanged)."""
    return {
        "discs": [(*f(x, y), r) for x, y, r in objects["discs"]],
        "segments": [(*f(ax, ay), *f(bx, by)) for ax, ay, bx, by in objects["segments"]],
        "polygons": [[f(*p) for p in pts] for pts in objects["polygons"]],
        "targets": [(*f(x, y), r) for x, y, r in objects["targets"]],
        "walls": None,
    }


@settings(max_examples=40)
@given(
    st.integers(0, 2**32 - 1),
    st.floats(-math.pi, math.pi),
    st.floats(-20.0, 20.0),
    st.floats(-20.0, 20.0),
    st.booleans(),
)
def test_moving_and_rotating_everything_leaves_readings_unchanged(seed, angle, dx, dy, box):
    rng = np.random.default_rng(seed)
    local = local_objects(rng, box)
    base = transform(local, lambda x, y: (CENTRE[0] + x, CENTRE[1] + y))

    def moved(x, y):
        rx, ry = _rot(x, y, angle)
        return CENTRE[0] + dx + rx, CENTRE[1] + dy + ry

    other = transform(local, moved)
    w1 = load_world(world_mapping(base, BIG, BIG))
    w2 = load_world(world_mapping(other, BIG, BIG))
    robot = load_robot({"sensors": random_sensors(rng)})
    for _ in range(8):
        lx, ly = rng.uniform(-3.0, 3.0, 2)
        th = float(rng.uniform(-math.pi, math.pi))
        r1 = sense(w1, robot, (CENTRE[0] + lx, CENTRE[1] + ly, th))
        r2 = sense(w2, robot, (*moved(lx, ly), th + angle))
        np.testing.assert_allclose(r1, r2, rtol=0, atol=TOL)


@settings(max_examples=40)
@given(st.integers(0, 2**32 - 1), st.booleans())
def test_mirroring_swaps_left_and_right(seed, walls):
    """Mirror about y = H/2 (the arena maps onto itself, walls included)."""
    rng = np.random.default_rng(seed)
    width, height = 4.0, 4.0
    objects = random_objects(rng, width, height, walls)

    def mirror(x, y):
        return x, height - y

    mirrored = transform(objects, mirror)
    mirrored["walls"] = objects["walls"]
    w1 = load_world(world_mapping(objects, width, height))
    w2 = load_world(world_mapping(mirrored, width, height))
    robot = load_robot()  # [obstacle_left, obstacle_right, target_left, target_right]
    swap = [1, 0, 3, 2]
    for _ in range(8):
        x, y, th = random_pose(rng, objects, width, height)
        r1 = sense(w1, robot, (x, y, th))
        r2 = sense(w2, robot, (x, height - y, -th))
        np.testing.assert_allclose(r2, r1[swap], rtol=0, atol=TOL)


# ====================================================================== hand-computed cases
def world(obstacles=(), targets=(), walls=True, **kw):
    return load_world(
        {
            "arena": {"width": 4.0, "height": 4.0},
            "obstacles": list(obstacles),
            "targets": list(targets),
            "walls": walls,
            **kw,
        }
    )


def one_sensor(kind="obstacle", direction=0.0, beam=60.0, rng=1.0, output="proximity"):
    return load_robot(
        {
            "sensors": [
                {
                    "name": "s",
                    "kind": kind,
                    "direction_deg": direction,
                    "beam_deg": beam,
                    "range": rng,
                    "output": output,
                }
            ]
        }
    )


def test_disc_straight_ahead():
    w = world([{"shape": "disc", "x": 2.0, "y": 2.0, "radius": 0.2}])
    # mount at x = 1.18; the disc's near edge at 1.8: d = 0.62
    r = sense(w, load_robot(), (1.0, 2.0, 0.0))
    np.testing.assert_allclose(r, [0.38, 0.38, 0.0, 0.0], atol=1e-12)


def test_disc_straight_ahead_rotated_heading():
    w = world([{"shape": "disc", "x": 2.0, "y": 2.5, "radius": 0.1}])
    # heading 90 degrees: mount at (2, 1.68), disc edge at y = 2.4: d = 0.72
    r = sense(w, load_robot(), (2.0, 1.5, math.pi / 2))
    np.testing.assert_allclose(r, [0.28, 0.28, 0.0, 0.0], atol=1e-12)


def test_wall_head_on():
    r = sense(world(), load_robot(), (3.5, 2.0, 0.0))
    np.testing.assert_allclose(r, [1 - 0.32, 1 - 0.32, 0.0, 0.0], atol=1e-12)


def test_wall_seen_along_the_beam_edge():
    # a sensor looking 50..70 degrees left at the wall x = 4 from x = 3.68: the nearest point in
    # the sector is on the 50 degree ray, 0.32 / cos(50 degrees) away
    r = sense(world(), one_sensor(direction=60.0, beam=20.0), (3.5, 2.0, 0.0))
    assert r[0] == pytest.approx(1 - 0.32 / math.cos(math.radians(50)), abs=1e-12)


def test_no_walls_no_reading():
    r = sense(world(walls=False), load_robot(), (3.5, 2.0, 0.0))
    np.testing.assert_array_equal(r, 0.0)


def test_target_behind_obstacle_is_still_seen():
    w = world(
        [{"shape": "disc", "x": 1.5, "y": 2.0, "radius": 0.1}],
        [{"x": 2.0, "y": 2.0, "radius": 0.04}],
        walls=False,
    )
    r = sense(w, load_robot(), (1.0, 2.0, 0.0))
    np.testing.assert_allclose(r, [1 - 0.22, 1 - 0.22, 1 - 0.78, 1 - 0.78], atol=1e-12)


def test_sensors_see_only_their_own_kind():
    only_target = world(targets=[{"x": 1.6, "y": 2.0, "radius": 0.1}], walls=False)
    r = sense(only_target, load_robot(), (1.0, 2.0, 0.0))
    np.testing.assert_allclose(r, [0.0, 0.0, 1 - 0.32, 1 - 0.32], atol=1e-12)
    only_obstacles = world(
        [
            {"shape": "disc", "x": 1.6, "y": 2.0, "radius": 0.1},
            {"shape": "segment", "from": [1.5, 1.0], "to": [1.5, 3.0]},
            {"shape": "polygon", "points": [[1.4, 1.8], [1.6, 1.8], [1.5, 2.2]]},
        ]
    )
    r = sense(only_obstacles, load_robot(), (1.0, 2.0, 0.0))
    assert r[0] > 0 and r[1] > 0
    np.testing.assert_array_equal(r[2:], 0.0)


def test_object_just_outside_the_beam_reads_zero():
    # one sensor, axis straight ahead, +-30 degrees; a disc at distance D from the mount whose
    # edge just touches (or just misses) the 30 degree ray
    robot = one_sensor(direction=0.0, beam=60.0)
    mx, my, dist, rad = 1.18, 2.0, 0.6, 0.1
    tangent = math.radians(30.0) + math.asin(rad / dist)
    for eps, seen in ((1e-9, False), (-1e-9, True)):
        a = tangent + eps
        w = world(
            [
                {
                    "shape": "disc",
                    "x": mx + dist * math.cos(a),
                    "y": my + dist * math.sin(a),
                    "radius": rad,
                }
            ],
            walls=False,
        )
        r = sense(w, robot, (1.0, 2.0, 0.0))[0]
        if seen:
            # the ray grazes the disc at the foot of the perpendicular, D cos(asin(r/D)) away
            # (up to the chord, ~sqrt(2 r D eps) long)
            assert r == pytest.approx(1 - math.sqrt(dist**2 - rad**2), abs=1e-4)
        else:
            assert r == 0.0


def test_segment_just_outside_the_beam_reads_zero():
    robot = one_sensor(direction=0.0, beam=60.0)
    # segment endpoint at 31 degrees (outside) and at 29 degrees (inside)
    for deg, seen in ((31.0, False), (29.0, True)):
        a = math.radians(deg)
        end = [1.18 + 0.5 * math.cos(a), 2.0 + 0.5 * math.sin(a)]
        w = world([{"shape": "segment", "from": end, "to": [end[0], 3.9]}], walls=False)
        r = sense(w, robot, (1.0, 2.0, 0.0))[0]
        assert (r > 0) == seen
        if seen:
            assert r == pytest.approx(0.5, abs=1e-12)


def test_range_limit():
    robot = one_sensor(rng=0.5)
    for edge, expected in ((1.18 + 0.5 - 1e-9, 2e-9), (1.18 + 0.5 + 1e-9, 0.0)):
        w = world([{"shape": "disc", "x": edge + 0.1, "y": 2.0, "radius": 0.1}], walls=False)
        assert sense(w, robot, (1.0, 2.0, 0.0))[0] == pytest.approx(expected, abs=1e-12)


def test_mount_inside_objects_reads_one():
    robot = load_robot()
    disc = world([{"shape": "disc", "x": 1.2, "y": 2.0, "radius": 0.1}], walls=False)
    np.testing.assert_allclose(sense(disc, robot, (1.0, 2.0, 0.0)), [1, 1, 0, 0])
    poly = world(
        [{"shape": "polygon", "points": [[1.1, 1.9], [1.3, 1.9], [1.3, 2.1], [1.1, 2.1]]}],
        walls=False,
    )
    np.testing.assert_allclose(sense(poly, robot, (1.0, 2.0, 0.0)), [1, 1, 0, 0])
    target = world(targets=[{"x": 1.2, "y": 2.0, "radius": 0.05}], walls=False)
    np.testing.assert_allclose(sense(target, robot, (1.0, 2.0, 0.0)), [0, 0, 1, 1])
    # even a sensor looking backwards
    back = one_sensor(direction=180.0, beam=30.0)
    np.testing.assert_allclose(sense(disc, back, (1.0, 2.0, 0.0)), [1.0])


def test_presence_output():
    robot = load_robot(
        {
            "sensors": [
                {"name": "o", "kind": "obstacle", "output": "presence"},
                {"name": "t", "kind": "target", "output": "presence"},
                {"name": "o2", "kind": "obstacle", "output": "presence", "direction_deg": 180},
            ]
        }
    )
    w = world([{"shape": "disc", "x": 1.8, "y": 2.0, "radius": 0.1}], walls=False)
    np.testing.assert_array_equal(sense(w, robot, (1.0, 2.0, 0.0)), [1.0, 0.0, 0.0])
    w = world(targets=[{"x": 1.9, "y": 2.0}], walls=False)
    np.testing.assert_array_equal(sense(w, robot, (1.0, 2.0, 0.0)), [0.0, 1.0, 0.0])


def test_default_layout_left_and_right():
    """A disc off to the left (40 degrees) is seen by the left sensors only."""
    a = math.radians(40.0)
    w = world(
        [
            {
                "shape": "disc",
                "x": 1.18 + 0.5 * math.cos(a),
                "y": 2 + 0.5 * math.sin(a),
                "radius": 0.05,
            }
        ],
        [{"x": 1.18 + 0.5 * math.cos(-a), "y": 2 + 0.5 * math.sin(-a), "radius": 0.05}],
        walls=False,
    )
    r = sense(w, load_robot(), (1.0, 2.0, 0.0))
    np.testing.assert_allclose(r, [0.55, 0.0, 0.0, 0.55], atol=1e-12)


def test_closest_object_wins():
    w = world(
        [
            {"shape": "disc", "x": 1.8, "y": 2.0, "radius": 0.1},
            {"shape": "disc", "x": 1.5, "y": 2.0, "radius": 0.1},
        ],
        walls=False,
    )
    r = sense(w, load_robot(), (1.0, 2.0, 0.0))
    np.testing.assert_allclose(r[:2], 1 - 0.22, atol=1e-12)


@pytest.mark.filterwarnings("error")
def test_beam_edge_along_a_wall_raises_no_warning():
    """A beam edge exactly parallel to a horizontal wall (heading 15 degrees for the default
    layout: the left sensor's right edge is at exactly 0 rad) must not produce NaNs/warnings."""
    r = sense(world(), load_robot(), (1.0, 2.0, math.radians(15)))
    assert np.all((r >= 0) & (r <= 1))
    # a sensor covering 0..60 degrees: the wall x = 4 is 0.32 m away along its lower edge
    r = sense(world(), one_sensor(direction=30.0, beam=60.0), (3.5, 2.0, 0.0))
    assert r[0] == pytest.approx(0.68, abs=1e-12)


def test_a_mount_beyond_a_boundary_wall_reads_one():
    robot = load_robot()
    world = load_world({"arena": {"width": 4.0, "height": 4.0}})
    just_inside = sense(world, robot, (3.8, 2.0, 0.0))
    beyond = sense(world, robot, (3.83, 2.0, 0.0))
    assert just_inside[0] > 0.97
    assert beyond[0] == 1.0 and beyond[1] == 1.0
    open_field = load_world({"arena": {"width": 4.0, "height": 4.0}, "walls": False})
    assert sense(open_field, robot, (3.83, 2.0, 0.0))[0] == 0.0
