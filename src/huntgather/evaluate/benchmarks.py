"""Benchmarks: how fast the engine, the learners and evaluations run on this machine.

Robot-steps per second for one robot (``huntgather.run``) and for batches of 1 to 16384 robots
(the fused kernel, as ``run_batch(record=False)`` and evaluations run it), each robot in its own
arena of 20 objects (12 random obstacles, 4 targets and the 4 walls), under a preset
controller; learning updates per second, one sample at a time with ``partial_fit`` and batched
(``huntgather.teach.batch``); evaluation episodes per second; and the first call
(compilation, or loading compiled code) against a warm call. Batches are measured on one
thread and on every thread (`kernels.set_threads`), and the full run also times a cold start:
the first ``run`` in a fresh process with an empty kernel cache, as after installing. Numbers
only: what they mean depends on the machine, which the result describes. Each timing of the
engine and of evaluations is the best of a few runs (`BenchSettings.repeats`). Asked to,
it also measures the live window's frame rate while a script drives it and the live score
runs in the background (`bench_window`, headless).
"""

from __future__ import annotations

import contextlib
import functools
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from huntgather import kernels
from huntgather.evaluate.evaluation import evaluate_controller, random_world
from huntgather.kernels.rollout import drive
from huntgather.sim.network import Network
from huntgather.sim.presets import load_controller
from huntgather.sim.robot import DT, Robot, load_robot
from huntgather.sim.runner import run, run_layouts
from huntgather.sim.world import PlacementError, World, random_discs_of_seeds
from huntgather.teach.batch import batch_partial_fit
from huntgather.teach.rules import WidrowHoff
from huntgather.version import __version__

#: Version of the benchmark JSON layout; bump when a field changes meaning.
BENCH_SCHEMA_VERSION = 4
OBSTACLES, TARGETS = 12, 4
CONTROLLER = "paper-fig2"
T = TypeVar("T")
#: The window benchmark's scripted drive: the key held and for how many frames, in turn.
WINDOW_SCRIPT = (("up", 90), ("left", 20), ("up", 60), ("right", 30))
#: Simulated seconds the window benchmark drives for (quick: QUICK_WINDOW_SECONDS).
WINDOW_SECONDS, QUICK_WINDOW_SECONDS = 5.0, 1.0
#: What the cold-start process runs: `short_run` (its first call), printed as JSON.
COLD_START = """
import json
from huntgather.evaluate.benchmarks import CONTROLLER, layouts, short_run
from huntgather.sim.presets import load_controller
from huntgather.sim.robot import load_robot
seconds, compiled = short_run(layouts(1)[0], load_robot(), load_controller(CONTROLLER))
print(json.dumps({"seconds": seconds, "compiled": compiled}))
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


def _timed(fn: Callable[[], T]) -> tuple[float, T]:
    start = time.perf_counter()
    out = fn()
    return time.perf_counter() - start, out


def _cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def machine() -> dict[str, Any]:
    """The CPU, core count, numba's thread count (if numba imports) and versions."""
    try:
        import numba

        threads, numba_version = numba.get_num_threads(), numba.__version__
    except ImportError:
        threads, numba_version = None, None
    return {
        "cpu": _cpu_model(),
        "cores": os.cpu_count(),
        "numba_threads": threads,
        "platform": platform.platform(),
        "versions": {
            "python": platform.python_version(),
            "numpy": np.__version__,
            "numba": numba_version,
            "huntgather": __version__,
        },
    }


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


def _best(repeats: int, fn: Callable[[], T]) -> tuple[float, T]:
    """The shortest of repeats timed runs of fn, and its result.

    Other work on the machine only ever slows a run down, so the fastest is the closest to what the
    code costs.
    """
    runs = [_timed(fn) for _ in range(max(1, repeats))]
    return min(runs, key=lambda r: r[0])


def _rate(work: int, seconds: float) -> float:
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
    seconds, _ = _timed(lambda: run(arena, robot, net, 5 * DT, 0))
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
            seconds, eps = _best(s.repeats, batch)
        ran = sum(round(m["seconds"] / DT) for m in eps.metrics_list())
        out.append(
            {
                "threads": threads,
                "robots": size,
                "steps": steps,
                "robot_steps": ran,
                "seconds": seconds,
                "robot_steps_per_second": _rate(ran, seconds),
            }
        )
    return out


def bench_learning(s: BenchSettings, rng: np.random.Generator) -> dict[str, Any]:
    """Updates per second: WidrowHoff.partial_fit one sample at a time, and batched (best of 3)."""
    x, z = rng.uniform(0, 1, (s.learn_single, 4)), rng.uniform(-1, 1, (s.learn_single, 2))
    single, _ = _timed(lambda: WidrowHoff(eta=0.01).partial_fit(x, z))
    n, t = s.learn_networks, s.learn_samples
    xb, zb = rng.uniform(0, 1, (n, t, 4)), rng.uniform(-1, 1, (n, t, 2))
    w0, b0 = np.zeros((n, 2, 4)), np.zeros((n, 2))
    first, _ = _timed(lambda: batch_partial_fit(w0[:1], b0[:1], xb[:1, :1], zb[:1, :1]))
    warm, _ = _timed(lambda: batch_partial_fit(w0[:1], b0[:1], xb[:1, :1], zb[:1, :1]))
    batched = min(
        _timed(lambda: batch_partial_fit(w0, b0, xb, zb, "widrow-hoff", 0.01))[0] for _ in range(3)
    )
    return {
        "single": {
            "updates": s.learn_single,
            "seconds": single,
            "updates_per_second": _rate(s.learn_single, single),
        },
        "batched": {
            "networks": n,
            "samples": t,
            "updates": n * t,
            "seconds": batched,
            "updates_per_second": _rate(n * t, batched),
        },
        "first_call_seconds": first,
        "warm_call_seconds": warm,
    }


def cold_start(timeout: float = 900.0) -> dict[str, Any]:
    """The first `run` of a fresh Python process whose kernel cache is empty, as after installing.

    The cache is a temporary NUMBA_CACHE_DIR. Returns its seconds, the whole process's, and whether
    it compiled.
    """
    env = dict(os.environ)
    with tempfile.TemporaryDirectory(prefix="huntgather-cold-") as cache:
        env["NUMBA_CACHE_DIR"] = cache
        here = str(Path(__file__).resolve().parents[1])  # this huntgather, wherever it is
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
    return {
        "run_first_call_seconds": float(child["seconds"]),
        "process_seconds": process,
        "compiled": bool(child["compiled"]),
    }


@contextlib.contextmanager
def _headless() -> Iterator[None]:
    """SDL's dummy video driver while the block runs: no window opens, the drawing is real."""
    before = os.environ.get("SDL_VIDEODRIVER")
    os.environ["SDL_VIDEODRIVER"] = "dummy"
    try:
        yield
    finally:
        if before is None:
            os.environ.pop("SDL_VIDEODRIVER", None)
        else:
            os.environ["SDL_VIDEODRIVER"] = before


def bench_window(seconds: float = WINDOW_SECONDS) -> dict[str, Any]:
    """The live window's frames per second (capped at 60) while WINDOW_SCRIPT drives it, headless.

    The script drives in the drive room with the window's lesson and the live score on.

    The engine is compiled first (`warmup.warm_up`), so that the frames measure drawing,
    stepping and learning, not compilation; the live score's evaluations run in their
    background thread as they do in the window. ``fps`` counts the frames from the first to
    the last; ``scoring_fps`` only the frames drawn while an evaluation was running.
    """
    from huntgather.evaluate.warmup import warm_up
    from huntgather.live.controls import default_bindings
    from huntgather.live.render import Renderer
    from huntgather.live.session import LiveSession
    from huntgather.live.window import open_window, run_window
    from huntgather.sim.world import load_world
    from huntgather.teach.defaults import WINDOW_LESSON
    from huntgather.teach.rules import RULES
    from huntgather.teach.scripted import blank_network

    robot = load_robot()
    warm_up(robot)
    keys = [key for key, frames in WINDOW_SCRIPT for _ in range(frames)]
    stamps: list[tuple[float, bool]] = []
    rule = WINDOW_LESSON["rule"]
    with _headless():
        open_window(Renderer.DEFAULT_SIZE)
        session = LiveSession(
            load_world("drive-room"), robot, blank_network(RULES[rule][0]), rule,
            WINDOW_LESSON["eta"], init=WINDOW_LESSON["init"], delay=WINDOW_LESSON["delay"],
            rounds=WINDOW_LESSON["rounds"], score=True,
        )  # fmt: skip
        score = session.live_score

        def on_frame(frame: int, _session: Any, _surface: Any) -> None:
            stamps.append((time.perf_counter(), score is not None and score.busy))

        stats = run_window(
            session,
            default_bindings(),
            max_seconds=seconds,
            on_frame=on_frame,
            pressed=lambda: {keys[len(stamps) % len(keys)]},
            joystick=None,
        )
    times = np.array([t for t, _ in stamps])
    busy = np.array([b for _, b in stamps[1:]], dtype=bool)
    gaps = np.diff(times)
    return {
        "frames": len(stamps),
        "sim_seconds": stats["sim_seconds"],
        "seconds": float(times[-1] - times[0]) if len(times) > 1 else 0.0,
        "fps": _rate(len(gaps), float(gaps.sum())) if len(gaps) else 0.0,
        "scoring_frames": int(busy.sum()),
        "scoring_fps": _rate(int(busy.sum()), float(gaps[busy].sum())) if busy.any() else None,
        "samples": session.samples,
        "cap": 60,
    }


def run_benchmarks(
    quick: bool = False,
    note: Callable[[str], None] | None = None,
    threads: Sequence[int] | None = None,
    cold: bool | None = None,
    repeats: int | None = None,
    window: bool = False,
) -> dict:
    """Every measurement, as a JSON-ready dict; note is told what is being measured.

    threads: the thread counts batches are measured on (default: 1 and all of them); cold:
    whether to time a cold start too (default: not when quick); repeats: how many runs each
    timing of the engine and of evaluations is the best of (default: the settings'); window:
    whether to measure the live window's frame rate too (`bench_window`; None in the result
    when not).
    """
    s = QUICK if quick else FULL
    if repeats is not None:
        if repeats < 1:
            raise ValueError(f"repeats must be at least 1, not {repeats}")
        s = replace(s, repeats=repeats)
    note = note or (lambda _: None)
    counts = sorted(set(threads or (1, kernels.threads())))
    if counts[0] < 1:
        raise ValueError(f"thread counts must be at least 1, not {counts[0]}")
    robot, net = load_robot(), load_controller(CONTROLLER)
    rng = np.random.default_rng(0)
    note("an arena")
    arena = layouts(1)[0]  # for the one-robot figures; batches lay out their own
    note("first call of run")
    first, compiled = short_run(arena, robot, net)
    warm, _ = short_run(arena, robot, net)
    note("run: one robot")
    single, ep = _best(s.repeats, lambda: run(arena, robot, net, s.single_steps * DT, 0))
    single_steps = round(ep.metrics["seconds"] / DT)
    batches = [row for n in counts for row in bench_batches(s, robot, net, note, n)]
    note("learning updates")
    learning = bench_learning(s, rng)
    note(f"evaluation: {s.eval_worlds} worlds")
    seconds = s.eval_steps * DT
    placing, _ = _timed(lambda: place(range(s.eval_worlds)))
    evaluating, _ = _best(
        s.repeats,
        lambda: evaluate_controller(net, robot, s.eval_worlds, seconds, 0, OBSTACLES, TARGETS),
    )
    if not quick if cold is None else cold:
        note("cold start: the first run in a fresh process with an empty cache")
        started = cold_start()
    else:
        started = None
    shown = None
    if window:
        note("the live window, with the live score running")
        shown = bench_window(QUICK_WINDOW_SECONDS if quick else WINDOW_SECONDS)
    return {
        "schema_version": BENCH_SCHEMA_VERSION,
        "huntgather_version": __version__,
        "quick": quick,
        "settings": asdict(s) | {"controller": CONTROLLER, "obstacles": OBSTACLES},
        "machine": machine(),
        "single": {
            "steps": single_steps,
            "seconds": single,
            "robot_steps_per_second": _rate(single_steps, single),
        },
        "batches": batches,
        "learning": learning,
        "evaluation": {
            "worlds": s.eval_worlds,
            "steps": s.eval_steps,
            "seconds": evaluating,
            "episodes_per_second": _rate(s.eval_worlds, evaluating),
            "threads": kernels.threads(),
            "placement_seconds": placing,
        },
        "compile": {
            "run_first_call_seconds": first,
            "run_first_call_compiled": compiled,
            "run_warm_call_seconds": warm,
            "cold_start": started,
            "learning_first_call_seconds": learning["first_call_seconds"],
            "learning_warm_call_seconds": learning["warm_call_seconds"],
        },
        "window": shown,
    }
