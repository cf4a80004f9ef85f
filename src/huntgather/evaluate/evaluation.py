"""Evaluation at scale: one controller on many seeded random worlds, with confidence intervals.

World i of an evaluation is the random arena with seed K + i, run exactly as ``huntgather.run``
would run it alone; worlds go through ``run_batch`` in chunks (optionally in parallel processes),
which changes nothing but speed. Aggregates are means with a two-sided Student-t interval
(``confidence_interval``, from huntgather.evaluate.intervals); a proportion
(``collision_free``) takes the Wilson score interval instead (``wilson_interval``), which stays
in [0, 1] and keeps its width when every world or none counts.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

from huntgather.config.limits import check, check_int, check_seed
from huntgather.evaluate.arena import RANDOM_OBSTACLES, RANDOM_TARGETS
from huntgather.evaluate.intervals import confidence_interval, t_quantile, wilson_interval
from huntgather.sim.episode import Episode
from huntgather.sim.network import Network
from huntgather.sim.robot import Robot
from huntgather.sim.runner import fusable, run_batch, run_layouts
from huntgather.sim.world import PlacementError, World, load_world, random_discs_of_seeds
from huntgather.version import __version__

#: Version of the evaluation JSON layout; bump when a field changes meaning.
EVALUATION_SCHEMA_VERSION = 2
#: Metrics aggregated over worlds: the episode metrics, and whether a run had no collision.
AGGREGATED = (
    "gathered",
    "gathered_per_minute",
    "first_gather_time",
    "collisions",
    "collisions_per_minute",
    "collision_free",
    "contact_time",
    "distance",
    "coverage",
    "longest_stall",
)
#: The interval the aggregates carry, for reports and JSON; and the one of the proportions.
INTERVAL_METHOD = "student-t"
PROPORTION_METHOD = "wilson"
#: The aggregated metrics that are proportions (a share of the worlds): Wilson intervals.
PROPORTIONS = ("collision_free",)
#: The least value an aggregated metric takes (each is a count, rate, time, distance or
#: share): where the t intervals' lower ends are cut.
FLOOR = 0.0
T = TypeVar("T")
__all__ = [
    "AGGREGATED",
    "EVALUATION_SCHEMA_VERSION",
    "FLOOR",
    "INTERVAL_METHOD",
    "PROPORTIONS",
    "PROPORTION_METHOD",
    "Evaluation",
    "MetricSummary",
    "chunks",
    "confidence_interval",
    "evaluate_controller",
    "interval_record",
    "metric_values",
    "random_world",
    "run_seeds",
    "summarise",
    "t_quantile",
    "wilson_interval",
    "with_threads",
    "worker_threads",
    "write_json",
]


def random_world(obstacles: int, targets: int) -> World:
    """The 4 m x 4 m walled arena of the teaching experiments, its objects placed by the seed."""
    return load_world(
        {
            "name": f"random-{obstacles}-obstacles-{targets}-targets",
            "arena": {"width": 4.0, "height": 4.0},
            "random": {"obstacles": obstacles, "targets": targets},
        }
    )


@dataclass(frozen=True)
class MetricSummary:
    """One metric over the worlds that had a value for it."""

    n: int
    mean: float
    std: float
    ci_low: float
    ci_high: float
    min: float
    max: float

    @classmethod
    def of(
        cls, values: Sequence[float], level: float = 0.95, proportion: bool = False,
        lowest: float = -math.inf,
    ) -> MetricSummary:  # fmt: skip
        """The summary of some values (NaN fields where there are too few).

        proportion: the values are 0 or 1 (True or False), and the interval is Wilson's.
        lowest: the least value the metric can take; the t interval's lower end is cut there
        (the mean of counts or times is never negative, though mean − t·s/√n can be).
        """
        x = np.asarray(values, dtype=float)
        if x.size == 0:
            return cls(0, *([math.nan] * 6))
        if proportion:
            low, high = wilson_interval(int(np.count_nonzero(x)), x.size, level)
        else:
            low, high = confidence_interval(x, level)
            low = max(low, lowest) if math.isfinite(low) else low
        std = float(x.std(ddof=1)) if x.size > 1 else math.nan
        return cls(x.size, float(x.mean()), std, low, high, float(x.min()), float(x.max()))


def metric_values(rows: Iterable[dict[str, Any]], name: str) -> list[float]:
    """The values of one aggregated metric over the placed worlds among rows (None skipped)."""
    return [float(v) for v in _values(_placed(rows), name)]


def _placed(rows: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """The metrics of the placed worlds among rows."""
    return [m for row in rows if (m := row["metrics"]) is not None]


def _values(placed: list[dict[str, Any]], name: str) -> list[float | int | bool]:
    """One aggregated metric's values over placed worlds' metrics, as they are held."""
    if name == "collision_free":
        return [m["collisions"] == 0 for m in placed]
    return [v for m in placed if (v := m[name]) is not None]


def summarise(rows: Sequence[dict[str, Any]], level: float = 0.95) -> dict[str, MetricSummary]:
    """Every aggregated metric over rows, by name.

    MetricSummary takes the values as floats; t intervals are cut at FLOOR.
    """
    placed = _placed(rows)
    return {
        name: MetricSummary.of(_values(placed, name), level, name in PROPORTIONS, FLOOR)
        for name in AGGREGATED
    }


def interval_record(level: float) -> dict[str, Any]:
    """How the aggregates' intervals are made, as evaluation and sweep JSON records say it."""
    return {
        "method": INTERVAL_METHOD,
        "level": level,
        "floor": FLOOR,
        "proportions": {"method": PROPORTION_METHOD, "metrics": list(PROPORTIONS)},
    }


def _row(seed: int, episode: Episode | None) -> dict[str, Any]:
    metrics = None if episode is None else episode.metrics
    return {"seed": seed, "placed": episode is not None, "metrics": metrics}


def _placeable(world: World, seed: int) -> bool:
    try:
        world.populate(np.random.default_rng(seed))
    except PlacementError:
        return False
    return True


def run_seeds(
    world: World,
    robot: Robot,
    controller: Network | Sequence[Network],
    seconds: float,
    seeds: Sequence[int],
) -> list[dict[str, Any]]:
    """One row per seed: its episode metrics, or ``placed: False`` if its objects do not fit.

    A crowded arena cannot always be laid out (rejection sampling gives up); such a seed is kept
    as a row without metrics rather than ending the whole evaluation. Given several controllers,
    each runs on every seed, all in one batch (which changes no episode): the rows are the first
    controller's seeds, then the second's, and so on.
    """
    seeds = [check_seed(s, f"seeds[{i}]") for i, s in enumerate(seeds)]
    nets = [controller] if isinstance(controller, Network) else list(controller)
    spec = world.config.random
    if spec is not None and not spec.polygons and fusable([world], robot):
        return _run_layouts(world, robot, nets, seconds, seeds)
    try:
        episodes = run_batch(
            [world] * len(seeds) * len(nets), robot, _each(nets, seeds), seconds,
            seeds * len(nets), record=False,
        )  # fmt: skip
    except PlacementError:
        placed = [s for s in seeds if _placeable(world, s)]
        found = run_batch(
            [world] * len(placed) * len(nets), robot, _each(nets, placed), seconds,
            placed * len(nets), record=False,
        )  # fmt: skip
        n, rows = len(placed), []
        for k in range(len(nets)):
            by_seed = dict(zip(placed, [found[i] for i in range(k * n, (k + 1) * n)], strict=True))
            rows += [_row(s, by_seed.get(s)) for s in seeds]
        return rows
    return [_row(s, e) for s, e in zip(seeds * len(nets), episodes, strict=True)]


def _each(nets: list[Network], seeds: Sequence[int]) -> list[Network]:
    """Each controller once for every seed, in order: the controllers of a batch of them."""
    return [net for net in nets for _ in seeds]


def _run_layouts(
    world: World, robot: Robot, nets: list[Network], seconds: float, seeds: list[int]
) -> list[dict[str, Any]]:
    """`run_seeds` for a world of random discs, without World or Episode objects.

    The layouts go to the kernels as arrays, and the rows take the episodes' metrics without any
    World or Episode object being made.
    """
    layouts, fits = random_discs_of_seeds(world.config, seeds)
    ok = [s for s, f in zip(seeds, fits.tolist(), strict=True) if f]
    if not ok:
        return [_row(s, None) for _ in nets for s in seeds]
    placed = np.concatenate([layouts[fits]] * len(nets))
    episodes = run_layouts(world, placed, robot, _each(nets, ok), seconds, ok * len(nets))
    metrics = episodes.metrics_list()
    rows = []
    for k in range(len(nets)):
        found = dict(zip(ok, metrics[k * len(ok) : (k + 1) * len(ok)], strict=True))
        rows += [{"seed": s, "placed": s in found, "metrics": found.get(s)} for s in seeds]
    return rows


def with_threads(threads: int, fn: Callable[..., T], *args: Any) -> T:
    """fn(*args) with numba (if present) limited to threads: parallel workers share the cores."""
    with contextlib.suppress(ImportError):
        import numba

        from huntgather.kernels.threads import numba_threads

        numba.set_num_threads(max(1, min(threads, numba_threads())))
    return fn(*args)


def worker_threads(jobs: int) -> int:
    """Threads each of jobs parallel workers gets: a fair share of this machine's cores."""
    return max(1, (os.cpu_count() or 1) // jobs)


def chunks(seeds: Sequence[int], size: int) -> list[list[int]]:
    """The seeds split, in order, into lists of at most size."""
    return [list(seeds[i : i + size]) for i in range(0, len(seeds), size)]


def _clean(value: Any) -> Any:
    """The value with NaN and infinities (nested anywhere) as None, for strict JSON."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v) for v in value]
    return value


def write_json(path: str | os.PathLike[str], data: dict[str, Any]) -> Path:
    """Write data as strict JSON (NaN as null), atomically: a temporary name, then a rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        tmp.write_text(json.dumps(_clean(data), indent=1, allow_nan=False) + "\n")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


@dataclass
class Evaluation:
    """Per-world rows and their aggregates, with the settings that produced them."""

    settings: dict[str, Any]
    rows: list[dict[str, Any]]
    aggregates: dict[str, MetricSummary] = field(default_factory=dict)

    @property
    def unplaced(self) -> int:
        """How many worlds could not be laid out (no metrics)."""
        return sum(not r["placed"] for r in self.rows)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready record: schema and package versions, seed, settings, aggregates, rows."""
        return {
            "schema_version": EVALUATION_SCHEMA_VERSION,
            "huntgather_version": __version__,
            "seed": self.settings["seed"],
            "settings": self.settings,
            "interval": interval_record(self.settings["level"]),
            "unplaced": self.unplaced,
            "aggregates": {k: asdict(v) for k, v in self.aggregates.items()},
            "worlds": self.rows,
        }

    def save_json(self, path: str | os.PathLike[str]) -> Path:
        """Write ``to_dict()`` atomically."""
        return write_json(path, self.to_dict())


def evaluate_controller(
    controller: Network,
    robot: Robot,
    worlds: int,
    seconds: float,
    seed: int = 0,
    obstacles: int = RANDOM_OBSTACLES,
    targets: int = RANDOM_TARGETS,
    jobs: int = 1,
    chunk: int = 1024,
    level: float = 0.95,
    progress: Callable[[int], None] | None = None,
) -> Evaluation:
    """Run controller on worlds random arenas (seeds seed .. seed + worlds − 1) and summarise.

    Args:
        controller: the network to evaluate.
        robot: the robot it drives.
        worlds: how many arenas, >= 1.
        seconds: simulated seconds per run, finite and > 0.
        seed: seed of the first arena.
        obstacles: random obstacles in each arena.
        targets: random targets in each arena.
        jobs: processes (joblib's loky backend) to spread the chunks over; 1 runs in this one.
        chunk: most worlds per ``run_batch`` call (large, so that few calls start and drain
            the threads); smaller evaluations use smaller chunks (at least 64 worlds, about four
            per job) so that the jobs share them and progress shows.
        level: confidence level of the intervals.
        progress: called with the number of worlds finished after every chunk.
    """
    check_int("worlds", worlds, "worlds")
    check_int("jobs", jobs, "jobs")
    check("seconds", seconds, "seconds")
    check_int("random_objects", obstacles, "obstacles")
    check_int("random_objects", targets, "targets")
    check_seed(seed)
    check_seed(seed + worlds - 1, "seed + worlds - 1 (the last world's seed)")
    if chunk < 1:
        raise ValueError(f"chunk: expected a whole number >= 1, got {chunk}")
    world = random_world(obstacles, targets)
    seeds = list(range(seed, seed + worlds))
    size = min(chunk, max(64, math.ceil(worlds / (4 * jobs))))
    parts = chunks(seeds, size)
    if jobs == 1:
        results: Iterable[list[dict[str, Any]]] = (
            run_seeds(world, robot, controller, seconds, part) for part in parts
        )
    else:
        from joblib import Parallel, delayed

        pool = Parallel(n_jobs=jobs, backend="loky", return_as="generator")
        threads = worker_threads(jobs)
        results = pool(
            delayed(with_threads)(threads, run_seeds, world, robot, controller, seconds, p)
            for p in parts
        )
    rows: list[dict[str, Any]] = []
    for part in results:
        rows.extend(part)
        if progress is not None:
            progress(len(rows))
    settings = {
        "controller": controller.name,
        "worlds": worlds,
        "seconds": float(seconds),
        "seed": seed,
        "obstacles": obstacles,
        "targets": targets,
        "robot": robot.config.model_dump(mode="json"),
        "chunk": size,
        "jobs": jobs,
        "level": level,
    }
    return Evaluation(settings, rows, summarise(rows, level))
