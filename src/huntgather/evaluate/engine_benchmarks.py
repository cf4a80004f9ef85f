"""The benchmark's measurements of the engine and the learners, and how much work each does.

Robot-steps per second of the fused kernel for batches of robots (``run_batch(record=False)``,
as evaluations run it), each robot in its own arena of 20 objects (12 random obstacles, 4
targets and the 4 walls) under a preset controller, on a given number of threads
(`kernels.set_threads`); learning updates per second, one sample at a time with
``partial_fit`` and batched (``huntgather.teach.batch``); and a cold start: the first ``run`` in
a fresh process with an empty kernel cache, as after installing. `BenchSettings` says how much
work each measurement does (`QUICK`, `FULL`); the arenas, the timing and the first call of
``run`` are shared with `huntgather.evaluate.benchmarks`, which makes every measurement and
reports them.
"""

from __future__ import annotations

import contextlib
import functools
import json
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from huntgather import kernels
from huntgather.evaluate.evaluation import random_world
from huntgather.kernels.rollout import drive
from huntgather.sim.network import Network
from huntgather.sim.robot import DT, Robot
from huntgather.sim.runner import run, run_layouts
from huntgather.sim.world import PlacementError, World, random_discs_of_seeds
from huntgather.teach.batch import batch_partial_fit
from huntgather.teach.rules import WidrowHoff

OBSTACLES, TARGETS = 12, 4
CONTROLLER = "paper-fig2"
T = TypeVar("T")
#: What the cold-start process runs: `short_run` (its first call), printed as JSON.
COLD_START = """
import json
import huntgather
from huntgather.evaluate.engine_benchmarks import CONTROLLER, layouts, short_run
from huntgather.sim.presets import load_controller
from huntgather.sim.robot import load_robot
seconds, compiled = short_run(layouts(1)[0], load_robot(), load_controller(CONTROLLER))
print(json.dumps({"seconds": seconds, "compiled": compiled, "package": huntgather.__file__}))
"""


@dataclass(frozen=True)
class BenchSettings:
    """How much work each measurement does."""

    batches: tuple[int, ...]
    robot_steps: int
    min_steps: int
    max_steps: int
    single_steps: int
    learn_single: int
    learn_networks: int
    learn_samples: int
    eval_worlds: int
    eval_steps: int
    repeats: int  # timings of the engine and evaluations: the best of this many runs


FULL = BenchSettings(
    batches=tuple(4**k for k in range(8)),
    robot_steps=1_000_000,
    min_steps=50,
    max_steps=1000,
    single_steps=1000,
    learn_single=20_000,
    learn_networks=4096,
    learn_samples=1000,
    eval_worlds=4096,
    eval_steps=1000,
    repeats=3,
)
QUICK = BenchSettings(
    batches=(1, 4, 16),
    robot_steps=400,
    min_steps=10,
    max_steps=50,
    single_steps=50,
    learn_single=200,
    learn_networks=16,
    learn_samples=50,
    eval_worlds=8,
    eval_steps=20,
    repeats=1,
)


def timed(fn: Callable[[], T]) -> tuple[float, T]:
    """The wall seconds fn takes, and its result."""
    start = time.perf_counter()
    out = fn()
    return time.perf_counter() - start, out


def layouts(count: int) -> list[World]:
    """Concrete arenas of 12 obstacles and 4 targets, count of them: the first seeds that fit."""
    world, seed = random_world(OBSTACLES, TARGETS), 0
    out: list[World] = []
    while len(out) < count:
        with contextlib.suppress(PlacementError):
            out.append(world.populate(np.random.default_rng(seed)))
        seed += 1
    return out


def place(seeds: range) -> int:
    """Lay out the arenas of seeds as an evaluation does (all at once, as arrays); how many fit."""
    _, fits = random_discs_of_seeds(random_world(OBSTACLES, TARGETS).config, list(seeds))
    return int(fits.sum())


def fastest_of(repeats: int, fn: Callable[[], T]) -> tuple[float, T]:
    """The shortest of repeats timed runs of fn, and its result.

    Other work on the machine only ever slows a run down, so the fastest is the closest to what the
    code costs.
    """
    runs = [timed(fn) for _ in range(max(1, repeats))]
    return min(runs, key=lambda r: r[0])


def per_second(work: int, seconds: float) -> float:
    """The work done in seconds, per second (infinite when no time was measured)."""
    return work / seconds if seconds > 0 else float("inf")


def distinct_layouts(count: int) -> tuple[World, NDArray[np.float64], list[int]]:
    """Different arenas, `count` of them, laid out as an evaluation lays them out.

    Each has 12 obstacles and 4 targets. Returns the random world, the layouts (count, 16, 3) and
    their seeds (the first that fit).

    Every robot of a batch gets its own arena and runs its own episode, as in an evaluation. The
    layouts go to the kernels as arrays (`run_layouts`), so the figures do not include building
    thousands of World objects (which `run_batch` of concrete worlds pays, some 35 µs a world).
    """
    world = random_world(OBSTACLES, TARGETS)
    n = count + count // 4 + 8
    while True:
        seeds = list(range(n))
        placed, fits = random_discs_of_seeds(world.config, seeds)
        if int(fits.sum()) >= count:
            keep = np.flatnonzero(fits)[:count]
            return world, placed[keep], [seeds[i] for i in keep]
        n *= 2


def short_run(arena: World, robot: Robot, net: Network) -> tuple[float, bool]:
    """Seconds of a 5-step `run`, and whether it compiled the fused loop.

    Not compiled: it loaded the loop from the cache or found it loaded.
    """
    misses = _compilations(drive)
    seconds, _ = timed(lambda: run(arena, robot, net, 5 * DT, 0))
    return seconds, _compilations(drive) > misses


def _compilations(dispatcher: Any) -> int:
    """How often numba compiled a kernel in this process: its dispatcher's cache misses."""
    return sum(dispatcher.stats.cache_misses.values())


@contextlib.contextmanager
def threads_in_use(n: int) -> Iterator[int]:
    """Run batches on n threads inside the block, then on as many as before."""
    before = kernels.threads()
    try:
        yield kernels.set_threads(n)
    finally:
        kernels.set_threads(before)


def bench_batches(
    s: BenchSettings, robot: Robot, net: Network, note: Callable[[str], None], threads: int
) -> list[dict[str, Any]]:
    """Robot-steps per second of the batched engine on a number of threads, per batch size.

    One row for each batch size in s.batches, one robot per arena (`distinct_layouts`); laying
    arenas out is not timed.
    """
    out = []
    for size in s.batches:
        note(f"batch: {size} robots, {threads} thread" + ("s" if threads > 1 else ""))
        steps = max(s.min_steps, min(s.max_steps, s.robot_steps // size))
        world, placed, seeds = distinct_layouts(size)
        with threads_in_use(threads):
            batch = functools.partial(run_layouts, world, placed, robot, net, steps * DT, seeds)
            seconds, eps = fastest_of(s.repeats, batch)
        ran = sum(round(m["seconds"] / DT) for m in eps.metrics_list())
        out.append(
            {
                "threads": threads,
                "robots": size,
                "steps": steps,
                "robot_steps": ran,
                "seconds": seconds,
                "robot_steps_per_second": per_second(ran, seconds),
            }
        )
    return out


def bench_learning(s: BenchSettings, rng: np.random.Generator) -> dict[str, Any]:
    """Updates per second: WidrowHoff.partial_fit one sample at a time, and batched (best of 3)."""
    x, z = rng.uniform(0, 1, (s.learn_single, 4)), rng.uniform(-1, 1, (s.learn_single, 2))
    single, _ = timed(lambda: WidrowHoff(eta=0.01).partial_fit(x, z))
    n, t = s.learn_networks, s.learn_samples
    xb, zb = rng.uniform(0, 1, (n, t, 4)), rng.uniform(-1, 1, (n, t, 2))
    w0, b0 = np.zeros((n, 2, 4)), np.zeros((n, 2))
    first, _ = timed(lambda: batch_partial_fit(w0[:1], b0[:1], xb[:1, :1], zb[:1, :1]))
    warm, _ = timed(lambda: batch_partial_fit(w0[:1], b0[:1], xb[:1, :1], zb[:1, :1]))
    batched = min(
        timed(lambda: batch_partial_fit(w0, b0, xb, zb, "widrow-hoff", 0.01))[0] for _ in range(3)
    )
    return {
        "single": {
            "updates": s.learn_single,
            "seconds": single,
            "updates_per_second": per_second(s.learn_single, single),
        },
        "batched": {
            "networks": n,
            "samples": t,
            "updates": n * t,
            "seconds": batched,
            "updates_per_second": per_second(n * t, batched),
        },
        "first_call_seconds": first,
        "warm_call_seconds": warm,
    }


def cold_start(timeout: float = 900.0) -> dict[str, Any]:
    """The first `run` of a fresh Python process whose kernel cache is empty, as after installing.

    The cache is a temporary NUMBA_CACHE_DIR; the process imports this huntgather (checked: a
    RuntimeError if it found another). Returns its seconds, the whole process's, and whether
    it compiled.
    """
    env = dict(os.environ)
    with tempfile.TemporaryDirectory(prefix="huntgather-cold-") as cache:
        env["NUMBA_CACHE_DIR"] = cache
        package = Path(__file__).resolve().parents[1]  # this huntgather, wherever it is
        here = str(package.parent)  # the folder it is imported from
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [here, env.get("PYTHONPATH")]))
        start = time.perf_counter()
        done = subprocess.run(
            [sys.executable, "-c", COLD_START],
            env=env,
            capture_output=True,
            text=True,
            timeout=timeout,
            check=True,
        )
        process = time.perf_counter() - start
    child = json.loads(done.stdout.strip().splitlines()[-1])
    if Path(child["package"]).resolve().parent != package:
        raise RuntimeError(f"the cold start imported another huntgather: {child['package']}")
    return {
        "run_first_call_seconds": float(child["seconds"]),
        "process_seconds": process,
        "compiled": bool(child["compiled"]),
    }
