"""Compiled (numba) kernels: the one copy of the simulator's physics.

- `layout`: the small tables and named tuples of arrays the kernels read and write.
- `jit`: how kernels are compiled.
- `threads`: how many threads a batch runs on, and the pool of them.
- `learning`: online learning for many networks at once.
- `motion`: where moving discs are at a time.
- `kinematics`: motors and exact arcs.
- `sectors`: what one sensor's wedge sees of one disc, segment or arena box.
- `nearby`: each sensor's list of the objects it may see, kept from step to step.
- `sensing`: sector proximity sensors: every sensor of a robot, readings.
- `bodies`: body overlap, target gaps, the rest clock, coverage.
- `step`: one step of the engine's rules, per robot and per batch (the Simulator's path).
- `control`: single-layer network controllers.
- `rollout`: whole episodes of network-driven robots, in parallel (the fast path).
- `pcg`: numpy's default generator (SeedSequence, PCG64, Generator.random), compiled.
- `placer`: random arena layouts (world.World.populate), drawing from `pcg` generators.

Kernels are compiled on first use and cached on disk next to these files (numba `cache=True`);
later processes load them in well under a second. Numba checks a cached kernel against its own
source file only, not against the kernels it calls, so `drop_stale_cache` empties the cache
whenever any kernel source differs from the one it was compiled from. Importing this package
does nothing of the kind: `huntgather compile` (which `make setup` and `make demo` run) and the
test suite's start call it, so the upkeep happens where the kernels may have changed.
All kernels run in float64 without fast-math, so results do not depend on the machine's
vector width, and a batch gives every robot exactly what it would get alone.
"""

from __future__ import annotations

import hashlib
import itertools
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numba

from huntgather.kernels.threads import set_threads, threads

__all__ = ["compiled_on_disk", "drop_stale_cache", "on_disk", "set_threads", "threads"]


def drop_stale_cache(cache: Path | None = None, sources: Path | None = None) -> bool:
    """Empty the on-disk kernel cache if it was compiled from other kernel sources.

    A kernel inlines the kernels it calls, so a cached one goes stale when any of them changes,
    which numba alone would not notice. A stamp in the cache (the digest of numba's version and
    every kernel source) says what the cache was compiled from.

    Args:
        cache: the cache directory; None: the one numba uses for this package (found through
            numba's cache machinery, which is not a public interface).
        sources: the folder of the kernel sources; None: this package's.

    Returns:
        Whether the cache was emptied. Failures (a read-only install, another numba) leave the
        cache alone and return False.
    """
    try:
        if cache is None:
            from numba.core.caching import FunctionCache

            cache = Path(FunctionCache(set_threads)._cache_path)
        here = Path(__file__).resolve().parent if sources is None else sources
        digest = hashlib.sha256(numba.__version__.encode())
        for path in sorted(here.glob("*.py")):
            digest.update(path.name.encode() + path.read_bytes())
        stamp = cache / "huntgather-kernels.sha256"
        if stamp.is_file() and stamp.read_text() == digest.hexdigest():
            return False
        for old in itertools.chain(cache.glob("*.nbi"), cache.glob("*.nbc")):
            old.unlink(missing_ok=True)
        cache.mkdir(parents=True, exist_ok=True)
        stamp.write_text(digest.hexdigest())
        return True
    except Exception:  # a cache that cannot be checked is left as it is
        return False


def on_disk(dispatcher: Any) -> bool:
    """Whether the on-disk cache holds this compiled function for this machine's CPU.

    If so, a first call loads it instead of compiling. Reads numba's cache index, which is not a
    public interface: it may raise when numba changes.
    """
    from numba.core.registry import cpu_target

    magic = cpu_target.target_context.codegen().magic_tuple()
    return any(key[1] == magic for key in dispatcher._cache._cache_file._load_index())


def compiled_on_disk(fused: bool = True, stepwise: bool = False) -> bool | None:
    """Whether the engine's loops are `on_disk` (None: the cache cannot be read).

    If they are, a first call loads them instead of compiling.

    Args:
        fused: the whole-episode loop (`run`, `run_batch`, evaluations).
        stepwise: the Simulator's sensing and settling (teaching, the live window).
    """
    try:
        from huntgather.kernels import rollout, sensing, step

        loops: list[Callable[..., None]] = [rollout.drive] if fused else []
        loops += [sensing.sense_rows, step.settle_rows] if stepwise else []
        return all(on_disk(loop) for loop in loops)
    except Exception:  # numba's cache layout is not a public interface
        return None
