"""`huntgather compile`: every compiled path warmed, so that later processes compile nothing."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from huntgather.evaluate.warmup import PARTS

SRC = str(Path(__file__).resolve().parents[2] / "src")

#: Public paths a user takes after installing, each a different use of the kernels; prints the
#: package's functions numba compiled for them.
LATER = """
import json
from numba.core import event
import numpy as np
import huntgather as hg
from huntgather.evaluate.evaluation import evaluate_controller
from huntgather.sim.runner import run_batch
from huntgather.sim.scene import Scene
from huntgather.sim.sensors import sensor_distances
from huntgather.teach.teachers import Demonstrator
from huntgather.teach.lesson import teach
from huntgather.teach.settings import TeachingSettings
from huntgather.evaluate.warmup import EVERY_KIND

with event.install_recorder("numba:compile") as seen:
    robot, net = hg.load_robot(), hg.load_controller("paper-fig4b")
    room = hg.load_world(EVERY_KIND)
    hg.run(room, robot, net, 0.5, 1)
    hg.sense(room, robot, (0.5, 0.5, 0.3))
    sensor_distances(Scene.from_worlds([room]), robot, np.zeros((1, 3)))
    run_batch([room] * 3, robot, [net] * 3, 0.3, [1, 2, 3], record=True)
    evaluate_controller(net, robot, 4, 0.3, 0)
    teach(room, robot, hg.load_controller("paper-fig2"), Demonstrator(robot),
          TeachingSettings(rule="widrow-hoff", eta=0.01, init="network"), 3)
names = []
for _, e in seen.buffer:
    f = getattr(e.data.get("dispatcher"), "py_func", None) if e.data else None
    if e.is_start and f is not None and f.__module__.startswith("huntgather"):
        names.append(f.__module__ + "." + f.__qualname__)
print(json.dumps(names))
"""


#: Prints every entry point of the package's kernels (a compiled function callable from Python)
#: that the on-disk cache does not hold for this machine (kernels.on_disk).
UNCACHED = """
import importlib, json, pkgutil
from numba.core.registry import CPUDispatcher
import huntgather.kernels as kernels

names = [
    "huntgather.kernels." + m.name for m in pkgutil.iter_modules(kernels.__path__)
]
missing = set()
for name in names:
    for value in vars(importlib.import_module(name)).values():
        if isinstance(value, CPUDispatcher) and not value.targetoptions.get("no_cpython_wrapper"):
            if not kernels.on_disk(value):
                missing.add(value.py_func.__module__ + "." + value.py_func.__name__)
print(json.dumps(sorted(missing)))
"""
#: Entry points only the tests call (pcg.doubles checks the compiled generator against numpy's).
TESTS_ONLY = ["huntgather.kernels.pcg.doubles"]


def _env(cache: Path) -> dict[str, str]:
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache))
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [SRC, env.get("PYTHONPATH")]))
    return env


def _compile(env: dict[str, str]) -> str:
    done = subprocess.run(
        [sys.executable, "-m", "huntgather.cli", "compile"],
        env=env, capture_output=True, text=True, timeout=900, check=True,
    )  # fmt: skip
    return done.stdout


def _printed(script: str, env: dict[str, str]) -> list[str]:
    done = subprocess.run(
        [sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=900,
        check=True,
    )  # fmt: skip
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_compile_warms_every_path_a_later_process_takes(tmp_path: Path) -> None:
    env = _env(tmp_path / "cache")
    assert "huntgather.kernels.rollout.drive" in _printed(UNCACHED, env)  # nothing yet
    first = _compile(env)
    assert all(part.name in first for part in PARTS)
    assert "compiled " in first and "functions" in first
    assert _printed(UNCACHED, env) == TESTS_ONLY
    assert _printed(LATER, env) == []
    assert "everything was compiled already" in _compile(env)
