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

`run_benchmarks` makes every measurement and reports them, with the machine (`machine`), as one
JSON-ready dict. The measurements of batches, of learning and of the cold start, and the
settings of how much work each does (`QUICK`, `FULL`), are in
`huntgather.evaluate.engine_benchmarks`; the window's is in `huntgather.evaluate.window_benchmark`.
"""

from __future__ import annotations

import os
import platform
from collections.abc import Callable, Sequence
from dataclasses import asdict, replace
from typing import Any

import numpy as np

from huntgather import kernels
from huntgather.evaluate.engine_benchmarks import (
    CONTROLLER,
    FULL,
    OBSTACLES,
    QUICK,
    TARGETS,
    bench_batches,
    bench_learning,
    cold_start,
    fastest_of,
    layouts,
    per_second,
    place,
    short_run,
    timed,
)
from huntgather.evaluate.evaluation import evaluate_controller
from huntgather.evaluate.window_benchmark import QUICK_WINDOW_SECONDS, WINDOW_SECONDS, bench_window
from huntgather.sim.presets import load_controller
from huntgather.sim.robot import DT, load_robot
from huntgather.sim.runner import run
from huntgather.version import __version__

#: Version of the benchmark JSON layout; bump when a field changes meaning.
BENCH_SCHEMA_VERSION = 4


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
    single, ep = fastest_of(s.repeats, lambda: run(arena, robot, net, s.single_steps * DT, 0))
    single_steps = round(ep.metrics["seconds"] / DT)
    batches = [row for n in counts for row in bench_batches(s, robot, net, note, n)]
    note("learning updates")
    learning = bench_learning(s, rng)
    note(f"evaluation: {s.eval_worlds} worlds")
    seconds = s.eval_steps * DT
    placing, _ = timed(lambda: place(range(s.eval_worlds)))
    evaluating, _ = fastest_of(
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
            "robot_steps_per_second": per_second(single_steps, single),
        },
        "batches": batches,
        "learning": learning,
        "evaluation": {
            "worlds": s.eval_worlds,
            "steps": s.eval_steps,
            "seconds": evaluating,
            "episodes_per_second": per_second(s.eval_worlds, evaluating),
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
