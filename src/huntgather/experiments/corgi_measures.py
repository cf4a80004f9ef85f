"""The measures behind §4's statements about CORGI: turn shares, approaches to balls, collisions.

Each takes the episodes of autonomous runs (or the trained network) and returns plain numbers,
so that the report can set a number beside every sentence of the paper.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from huntgather.experiments.base import wrap_angle
from huntgather.sim.episode import Episode
from huntgather.sim.network import Network
from huntgather.sim.robot import DT, OBSTACLE, Robot

#: The last stretch of an approach to a ball that is measured (m, front of the body to its edge).
APPROACH = 0.5
#: Within this gap the robot counts as having reached the ball (SPEC gathering distance).
GATHER_GAP = 0.15


def turn_shares(episodes: Sequence[Episode], robot: Robot) -> dict[str, float]:
    """Share of left among left-or-right turning controller steps with an obstacle reported."""
    obst = np.flatnonzero(robot.kind == OBSTACLE)
    left = right = 0
    for ep in episodes:
        seen = ep.readings[:, obst].max(axis=1) > 0
        diff = ep.motors[:, 1] - ep.motors[:, 0]
        left += int(np.sum(seen & (diff > 0)))
        right += int(np.sum(seen & (diff < 0)))
    total = left + right
    return {"left": left, "right": right, "left_share": left / total if total else float("nan")}


def symmetric_response(net: Network) -> str:
    """What the network does with an obstacle on both outputs and no ball."""
    out = net.outputs(np.array([[1.0, 1.0, 0.0, 0.0]]))[0]
    lm, rm = net.motors @ out
    if lm < rm:
        return "turns left"
    if lm > rm:
        return "turns right"
    return {1: "forward", 0: "halts", -1: "backs up"}[int(np.sign(lm))]


def approaches(ep: Episode, robot: Robot) -> list[dict[str, float]]:
    """Every approach to a ball: from crossing APPROACH m until gathered, leaving or the end."""
    poses = ep.poses
    fx, fy = robot.front(poses)
    gathers = {e.index: round(e.time / DT) for e in ep.events_of("gather")}
    out = []
    for j, t in enumerate(ep.world.config.targets):
        gap = np.hypot(fx - t.x, fy - t.y) - t.radius
        end_all = gathers.get(j, len(poses) - 1)
        inside = gap[: end_all + 1] <= APPROACH
        k = 1
        while k <= end_all:
            if inside[k] and not inside[k - 1]:
                e = k
                while e < end_all and inside[e + 1]:
                    e += 1
                seg = slice(k, e + 1)
                p = poses[seg]
                if len(p) > 2:
                    bearing = np.arctan2(t.y - p[:, 1], t.x - p[:, 0])
                    err = np.array([wrap_angle(a) for a in p[:, 2] - bearing])
                    speed = np.hypot(*np.diff(p[:, :2], axis=0).T) / DT
                    out.append(
                        {
                            "heading_sd_deg": float(np.degrees(np.std(err))),
                            "speed_sd": float(np.std(speed)),
                            "speed_mean": float(np.mean(speed)),
                            "reached": bool(np.min(gap[seg]) <= GATHER_GAP),
                            "halted": bool(j in gathers and e == end_all),
                        }
                    )
                k = e + 1
            k += 1
    return out


def approach_summary(eps: Sequence[Episode], robot: Robot) -> dict[str, float]:
    """Medians of the per-approach spreads, and the share of approaches that ended halted."""
    rows = [a for ep in eps for a in approaches(ep, robot)]
    if not rows:
        nan = float("nan")
        return {
            "approaches": 0,
            "heading_sd_deg": nan,
            "speed_sd": nan,
            "speed_mean": nan,
            "reached": nan,
            "halted": nan,
        }
    return {
        "approaches": len(rows),
        "heading_sd_deg": float(np.median([a["heading_sd_deg"] for a in rows])),
        "speed_sd": float(np.median([a["speed_sd"] for a in rows])),
        "speed_mean": float(np.median([a["speed_mean"] for a in rows])),
        "reached": float(np.mean([a["reached"] for a in rows])),
        "halted": float(np.mean([a["halted"] for a in rows])),
    }


def cpm(eps: Sequence[Episode]) -> dict[str, float]:
    """Collisions per minute: mean and standard error over runs, and the collision-free share."""
    v = np.array([e.metrics["collisions_per_minute"] for e in eps])
    se = float(v.std(ddof=1) / np.sqrt(len(v))) if len(v) > 1 else float("nan")
    return {
        "mean": float(v.mean()),
        "se": se,
        "free": float(np.mean([e.metrics["collisions"] == 0 for e in eps])),
        "gathered_per_minute": float(np.mean([e.metrics["gathered_per_minute"] for e in eps])),
        "runs": len(v),
    }
