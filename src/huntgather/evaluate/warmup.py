"""Compile the engine ahead: every compiled path a command can take, run once on tiny inputs.

The kernels compile on first use and are cached on disk for this machine's CPU
(`huntgather.kernels`). Running each path once, at installation (`make setup` runs
``huntgather compile``) or before a demonstration, moves that wait out of the first real run.
Each part reports how long it took and how many functions numba compiled for it (0: all of it
came from the cache).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numba.core import event

from huntgather.evaluate.evaluation import evaluate_controller, random_world
from huntgather.kernels import drop_stale_cache
from huntgather.sim.presets import load_controller
from huntgather.sim.robot import DT, Robot, integrate, load_robot
from huntgather.sim.runner import run, run_batch
from huntgather.sim.sensors import readings_from_distances
from huntgather.sim.simulator import rest_update
from huntgather.sim.world import load_world
from huntgather.teach.batch import batch_partial_fit
from huntgather.teach.least_squares import RecursiveLeastSquares

#: A small world with every kind of object, a moving disc and a moving target among them, for
#: the step-by-step path.
EVERY_KIND = {
    "name": "warm-up",
    "arena": {"width": 2.0, "height": 2.0},
    "obstacles": [
        {"shape": "disc", "x": 1.5, "y": 1.5, "radius": 0.1, "velocity": [0.05, 0.0]},
        {"shape": "polygon", "points": [[0.2, 1.4], [0.5, 1.4], [0.5, 1.7]]},
        {"shape": "segment", "from": [1.0, 0.0], "to": [1.0, 0.4]},
    ],
    "targets": [{"x": 1.6, "y": 0.5, "speed": 0.05, "waypoints": [[1.6, 1.0]]}],
    "start": {"x": 0.5, "y": 0.5, "heading_deg": 0},
}


@dataclass(frozen=True)
class Part:
    """One compiled path: what uses it, and a tiny call that compiles (or loads) it."""

    name: str
    used_by: str
    call: Callable[[Robot], object]


@dataclass(frozen=True)
class Warmed:
    """What warming one part took."""

    name: str
    used_by: str
    seconds: float
    compiled: int  # the package's functions numba compiled (0: all came from the cache)


def _ours(record: tuple[float, event.Event]) -> bool:
    """Whether a recorded event starts compiling one of the package's own functions."""
    _, e = record
    func = getattr(e.data.get("dispatcher"), "py_func", None) if e.data else None
    return e.is_start and getattr(func, "__module__", "").startswith("huntgather")


def _episodes(robot: Robot) -> object:
    world = random_world(6, 3).populate(np.random.default_rng(0))
    return run(world, robot, load_controller("paper-fig2"), 5 * DT, 0)


def _evaluation(robot: Robot) -> object:
    return evaluate_controller(load_controller("paper-fig2"), robot, 2, 5 * DT, 0)


def _stepwise(robot: Robot) -> object:
    world = load_world(EVERY_KIND)
    return run_batch([world], robot, [load_controller("paper-fig2")], 5 * DT, [0], fused=False)


def _helpers(robot: Robot) -> object:
    """The small kernels behind the robot's and the sensors' numpy-facing functions."""
    pose = np.zeros((2, 3))
    readings_from_distances(robot, np.ones((1, robot.n_sensors)))
    robot.motor_response(np.zeros(2), np.ones(2))
    integrate(pose, np.ones(2), np.ones(2), robot.config.wheel_base, DT)
    return rest_update(np.ones(1, dtype=bool), np.zeros((1, 2)), np.zeros((1, 2)), np.zeros(1), DT)


def _learning(robot: Robot) -> object:
    n, units = robot.n_sensors, 2
    for rule in ("widrow-hoff", "perceptron"):
        batch_partial_fit(
            np.zeros((1, units, n)), np.zeros((1, units)), np.zeros((1, 1, n)),
            np.zeros((1, 1, units)), rule,
        )  # fmt: skip
    RecursiveLeastSquares().fit(np.zeros((1, n)), np.zeros((1, units)))
    return None


#: Every compiled path, in the order they are warmed.
PARTS = (
    Part("episodes", "run, run_batch, eval, sweep, reproduce", _episodes),
    Part("evaluation layouts", "eval, sweep, reproduce", _evaluation),
    Part("step by step", "teach, drive, robot, noisy sensors, the Gymnasium env", _stepwise),
    Part("robot and sensor helpers", "teachers, analysis, integrate, motor_response", _helpers),
    Part("learning", "batch_partial_fit, least squares, the window, experiments", _learning),
)


def warm_up(robot: Robot | None = None, note: Callable[[Part], None] | None = None) -> list[Warmed]:
    """Compile (or load from the cache) every part of the engine, in order.

    robot: the robot to compile for (default: the paper's; the kernels' types do not depend on
    it). note: called with each part before it is warmed (a progress display). First the
    on-disk cache is emptied if any kernel source changed since it was compiled
    (`kernels.drop_stale_cache`): a cached kernel inlines the ones it calls.
    """
    drop_stale_cache()
    robot = load_robot() if robot is None else robot
    out = []
    for part in PARTS:
        if note is not None:
            note(part)
        start = time.perf_counter()
        with event.install_recorder("numba:compile") as seen:
            part.call(robot)
        compiled = sum(1 for r in seen.buffer if _ours(r))
        out.append(Warmed(part.name, part.used_by, time.perf_counter() - start, compiled))
    return out


__all__ = ["EVERY_KIND", "PARTS", "Part", "Warmed", "warm_up"]
