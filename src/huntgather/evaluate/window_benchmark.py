"""The benchmark of the live window: its frame rate while a script drives it, headless.

`bench_window` draws the real window on SDL's dummy video driver (no window opens) while
WINDOW_SCRIPT holds keys and the live score runs in the background, and counts the frames a
second; `huntgather.evaluate.benchmarks.run_benchmarks` asks for it with ``window=True``. Its
own module, since it is the one measurement that needs the window (pygame) and the live session.
"""

from __future__ import annotations

import contextlib
import os
import time
from collections.abc import Iterator
from typing import Any

import numpy as np

from huntgather.evaluate.engine_benchmarks import per_second
from huntgather.sim.robot import load_robot

#: The window benchmark's scripted drive: the key held and for how many frames, in turn.
WINDOW_SCRIPT = (("up", 90), ("left", 20), ("up", 60), ("right", 30))
#: Simulated seconds the window benchmark drives for (quick: QUICK_WINDOW_SECONDS).
WINDOW_SECONDS, QUICK_WINDOW_SECONDS = 5.0, 1.0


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
        "fps": per_second(len(gaps), float(gaps.sum())) if len(gaps) else 0.0,
        "scoring_frames": int(busy.sum()),
        "scoring_fps": per_second(int(busy.sum()), float(gaps[busy].sum())) if busy.any() else None,
        "samples": session.samples,
        "cap": 60,
    }
