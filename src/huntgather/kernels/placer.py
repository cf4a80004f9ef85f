"""Random disc obstacles and targets by rejection sampling, compiled (world.World.populate).

The kernel is the Python placer's algorithm step for step, drawing from each arena's PCG64
generator as it goes (kernels.pcg, numpy's stream word for word): a uniform draw on [lo, hi) is
lo + (hi - lo) * u for the next double u, exactly as numpy's Generator.uniform computes it, so
the same seed gives the same layout bit for bit, and the generator ends where numpy's would.
Distances go through hypot, as the Python placer's do. Arenas are laid out on the worker threads
(kernels.pool), each from its own generator, so the thread count changes nothing.
"""

from __future__ import annotations

import math

import numpy as np

from huntgather.kernels.jit import helper, loop
from huntgather.kernels.pcg import next_double
from huntgather.kernels.threads import chunks, pool

#: Relative band around a squared limit inside which distances are taken with hypot.
TIE = 1e-9
#: Outcomes of `place` (one kernel serves one arena and many, to keep compilation short).
PLACED, NO_ROOM, TOO_BIG = 0, 2, 3


@helper
def clear(
    x: float, y: float, radius: float, gap: float, taken: np.ndarray, n_taken: int,
    segs: np.ndarray,
) -> bool:  # fmt: skip
    """Whether a disc at (x, y) keeps the gap from the first n_taken discs and every segment.

    Squared distances settle all but near-ties, which hypot (as in the Python placer) decides.
    """
    for i in range(n_taken):
        dx, dy, lim = x - taken[i, 0], y - taken[i, 1], taken[i, 2] + radius + gap
        d2, lim2 = dx * dx + dy * dy, lim * lim
        if d2 < lim2 * (1.0 - TIE):
            return False
        if d2 <= lim2 * (1.0 + TIE) and not math.hypot(dx, dy) >= lim:
            return False
    for i in range(segs.shape[0]):
        ax, ay, bx, by = segs[i, 0], segs[i, 1], segs[i, 2], segs[i, 3]
        ex, ey = bx - ax, by - ay
        t = ((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey)
        t = min(max(t, 0.0), 1.0)
        if not math.hypot(ax + t * ex - x, ay + t * ey - y) >= radius + gap:
            return False
    return True


@loop
def place_range(
    lo: int, hi: int, gens: np.ndarray, width: float, height: float, fixed: np.ndarray,
    segs: np.ndarray, n_obstacles: int, r_lo: float, r_hi: float, n_targets: int,
    r_target: float, gap: float, tries: int, out: np.ndarray, result: np.ndarray,
    taken: np.ndarray,
) -> None:  # fmt: skip
    """Arenas lo .. hi - 1 of `place`, with taken (fixed + objects, 3) to work in."""
    for b in range(lo, hi):
        result[b, 0], result[b, 1] = place_one(
            gens[b], width, height, fixed, segs, n_obstacles, r_lo, r_hi, n_targets, r_target,
            gap, tries, out[b], taken,
        )  # fmt: skip


def place(
    gens: np.ndarray, width: float, height: float, fixed: np.ndarray, segs: np.ndarray,
    n_obstacles: int, r_lo: float, r_hi: float, n_targets: int, r_target: float, gap: float,
    tries: int, out: np.ndarray, result: np.ndarray,
) -> None:  # fmt: skip
    """Lay out B arenas: n_obstacles discs (radii uniform in [r_lo, r_hi)), then n_targets.

    Args:
        gens: (B, 4) uint64: each arena's PCG64 generator (kernels.pcg), advanced in place.
        width: the arenas' width (metres).
        height: the arenas' height.
        fixed: discs already there (x, y, radius): the start's clearance, fixed objects.
        segs: segment obstacles (ax, ay, bx, by).
        n_obstacles: how many random disc obstacles, placed first.
        r_lo: the smallest obstacle radius.
        r_hi: the bound the obstacle radii stay below.
        n_targets: how many targets, placed after the obstacles.
        r_target: the targets' radius.
        gap: the clearance every object keeps from the walls, the segments and the discs
            placed before it.
        tries: attempts per object before giving up.
        out: (B, n_obstacles + n_targets, 3): centres and radii, filled in order (the radius
            of an object that cannot be placed too).
        result: (B, 2): outcome, PLACED, NO_ROOM (no place found in tries) or TOO_BIG (the
            disc cannot fit in the arena), and the index of the object that failed.
    """
    args = (
        gens, width, height, fixed, segs, n_obstacles, r_lo, r_hi, n_targets, r_target, gap,
        tries, out, result,
    )  # fmt: skip
    parts = chunks(gens.shape[0])

    def place_part(part: tuple[int, int]) -> None:
        lo, hi = part
        place_range(lo, hi, *args, np.empty((fixed.shape[0] + out.shape[1], 3)))

    if len(parts) == 1:
        place_part(parts[0])
    else:
        list(pool().map(place_part, parts))


@helper
def place_one(
    gen: np.ndarray, width: float, height: float, fixed: np.ndarray, segs: np.ndarray,
    n_obstacles: int, r_lo: float, r_hi: float, n_targets: int, r_target: float, gap: float,
    tries: int, out: np.ndarray, taken: np.ndarray,
) -> tuple[int, int]:  # fmt: skip
    """One arena of `place`, with a scratch array for the discs taken so far."""
    n_fixed = fixed.shape[0]
    for i in range(n_fixed):
        taken[i, 0], taken[i, 1], taken[i, 2] = fixed[i, 0], fixed[i, 1], fixed[i, 2]
    for obj in range(n_obstacles + n_targets):
        radius = r_lo + (r_hi - r_lo) * next_double(gen) if obj < n_obstacles else r_target
        margin = radius + gap
        out[obj, 2] = radius
        if 2 * margin >= min(width, height):
            return TOO_BIG, obj
        found = False
        for _ in range(tries):
            x = margin + ((width - margin) - margin) * next_double(gen)
            y = margin + ((height - margin) - margin) * next_double(gen)
            if clear(x, y, radius, gap, taken, n_fixed + obj, segs):
                taken[n_fixed + obj, 0], taken[n_fixed + obj, 1] = x, y
                taken[n_fixed + obj, 2] = radius
                out[obj, 0], out[obj, 1] = x, y
                found = True
                break
        if not found:
            return NO_ROOM, obj
    return PLACED, -1
