"""The robot's-eye view draws what testing every obstacle sample against the sectors draws."""

from __future__ import annotations

import math

import numpy as np
import pytest

from huntgather.evaluate.evaluation import random_world
from huntgather.experiments import robots_eye
from huntgather.experiments.robots_eye import CANDIDATES, RobotsEyeView, free_candidates, free_dirs
from huntgather.sim.world import load_world


def _every_sample(eye: RobotsEyeView, pose, balls, ball_r):
    """The view at pose found by testing every sample (no cells), as the view is specified."""
    x, y, th = pose
    c, s = math.cos(th), math.sin(th)
    dx, dy = eye.obst[:, 0] - x, eye.obst[:, 1] - y
    quick = (np.abs(dx) < 1.3) & (np.abs(dy) < 1.3)
    dx, dy = dx[quick], dy[quick]
    rx, ry = c * dx + s * dy, -s * dx + c * dy
    left, right = eye._sectors(rx, ry)
    m = left | right
    out_b = []
    if len(balls):
        bdx, bdy = balls[:, 0] - x, balls[:, 1] - y
        brx, bry = c * bdx + s * bdy, -s * bdx + c * bdy
        a = np.linspace(0, 2 * math.pi, 8, endpoint=False)
        px = np.concatenate([brx[:, None], brx[:, None] + ball_r * np.cos(a)[None]], 1)
        py = np.concatenate([bry[:, None], bry[:, None] + ball_r * np.sin(a)[None]], 1)
        bl, br = eye._sectors(px, py)
        bl, br = bl.any(1), br.any(1)
        for k in np.flatnonzero(bl | br):
            out_b.append((k, float(brx[k]), float(bry[k]), bool(bl[k]), bool(br[k])))
    side = np.where(left[m] & right[m], 0, np.where(left[m], 1, -1))
    return np.column_stack([rx[m], ry[m]]), side, out_b


def _free_as_specified(obst, rel):
    """How far the body centre goes along rel past obst, computed as the view is specified."""
    out = np.full(len(rel), robots_eye.RAY_LEN)
    if not len(obst):
        return out
    px, py = obst[:, 0] - robots_eye.OFFSET, obst[:, 1]
    ux, uy = np.cos(rel)[:, None], np.sin(rel)[:, None]
    along = px[None] * ux + py[None] * uy
    perp2 = (px * px + py * py)[None] - along * along
    r2 = (robots_eye.BODY + robots_eye.MARGIN) ** 2
    hit = np.where((perp2 < r2) & (along > 0), along - np.sqrt(np.maximum(r2 - perp2, 0.0)), np.inf)
    return np.clip(hit.min(axis=1), 0.0, robots_eye.RAY_LEN)


WORLDS = {
    "random": lambda: random_world(6, 4).populate(np.random.default_rng(3)).config,
    "shapes": lambda: load_world("office-1").config,
}


@pytest.mark.parametrize("name", sorted(WORLDS))
def test_the_view_draws_and_frees_exactly_what_testing_every_sample_does(name):
    cfg = WORLDS[name]()
    eye = RobotsEyeView(cfg)
    rng = np.random.default_rng(7)
    w, h = float(cfg.arena.width), float(cfg.arena.height)
    drawn = 0
    for i in range(600):
        if i % 3 == 0:  # on a cell's edge, where rounding picks the cell
            x, y = np.round(rng.uniform(-0.2, w + 0.2, 2) / robots_eye.CELL) * robots_eye.CELL
        else:
            x, y = rng.uniform(-0.2, w + 0.2), rng.uniform(-0.2, h + 0.2)
        pose = np.array([x, y, rng.uniform(-4.0, 4.0)])
        balls = np.column_stack([rng.uniform(0, w, 5), rng.uniform(0, h, 5)])[: i % 6]
        obst, side, out_b = eye.look(pose, balls, 0.04)
        want_obst, want_side, want_b = _every_sample(eye, pose, balls, 0.04)
        np.testing.assert_array_equal(obst, want_obst)
        np.testing.assert_array_equal(side, want_side)
        assert out_b == want_b
        want_free = _free_as_specified(obst, CANDIDATES)
        np.testing.assert_array_equal(free_dirs(obst, CANDIDATES), want_free)
        np.testing.assert_array_equal(free_dirs(obst, CANDIDATES + 0.0), want_free)
        np.testing.assert_array_equal(free_candidates(obst[:, 0], obst[:, 1]), want_free)
        drawn += len(obst)
    assert drawn > 1000  # the poses see obstacles
