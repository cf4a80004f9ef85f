"""The one table of ranges every number entering the engine must fit, and the checks that use it.

A number from a file, a CLI option, the Python API or the Gymnasium environment reaches compiled
kernels that trust it: NaN or 1e308 in a weight overflows, a sensor range of 1e300 or a rate of
1e-300 Hz makes a loop that never ends, and a count of 1e11 asks for memory no machine has. So
every such number is checked here, once, against a documented range (docs/limits.md is this
table in words; the tests check every bound from both sides). The config models use
:func:`bounded` and :func:`bounded_int` as field types, so a file names its field; the CLI and
the Python API call :func:`check`, :func:`check_int`, :func:`check_array` and
:func:`check_memory`, so an option or argument names itself.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import numpy as np
    from pydantic.fields import FieldInfo

__all__ = [
    "LIMITS",
    "MAX_DEPTH",
    "MAX_FILE_BYTES",
    "MEMORY_BUDGET",
    "Limit",
    "LimitError",
    "bounded",
    "bounded_int",
    "check",
    "check_array",
    "check_int",
    "check_memory",
    "check_seed",
]


@dataclass(frozen=True)
class Limit:
    """One documented range: ``low < value <= high`` when ``open_low``, else ``low <= value``.

    Attributes:
        low: The smallest value (or the bound it must exceed when ``open_low``).
        high: The largest value.
        unit: The unit, for messages and docs ("m", "Hz", "" for a count).
        what: What the range applies to, for docs/limits.md.
        open_low: Whether ``low`` itself is excluded.
        integer: Whether the value must be a whole number.
    """

    low: float
    high: float
    unit: str
    what: str
    open_low: bool = False
    integer: bool = False

    def describe(self) -> str:
        """The range in words, e.g. ``"a number > 0 and <= 1000 (m)"``."""
        kind = "a whole number" if self.integer else "a finite number"
        low, high = (int(self.low), int(self.high)) if self.integer else (self.low, self.high)
        low_text = (
            f"> {low:g}" if self.open_low else f">= {low:g}" if not self.integer else f">= {low}"
        )
        unit = f" ({self.unit})" if self.unit else ""
        high_text = f"{high}" if self.integer else f"{high:g}"
        return f"{kind} {low_text} and <= {high_text}{unit}"

    def holds(self, value: float) -> bool:
        """Whether a finite value lies in the range."""
        above = value > self.low if self.open_low else value >= self.low
        return above and value <= self.high


def _real(low: float, high: float, unit: str, what: str, open_low: bool = False) -> Limit:
    return Limit(low, high, unit, what, open_low=open_low)


def _count(low: int, high: int, what: str) -> Limit:
    return Limit(low, high, "", what, integer=True)


#: Every range, by name. docs/limits.md lists the same table; tests check both sides of each.
LIMITS: dict[str, Limit] = {
    # Sizes (m).
    "arena": _real(0.0, 1000.0, "m", "arena width and height", open_low=True),
    "coordinate": _real(-1000.0, 1000.0, "m", "x, y of points, mounts and body offsets"),
    "object_radius": _real(0.0, 100.0, "m", "obstacle and target radii", open_low=True),
    "clearance": _real(0.0, 100.0, "m", "random placement clearance"),
    "body_radius": _real(0.0, 10.0, "m", "robot body radius", open_low=True),
    "wheel_base": _real(0.01, 10.0, "m", "distance between the wheels"),
    "sensor_range": _real(0.0, 100.0, "m", "sensor range", open_low=True),
    # Speeds and times.
    "speed": _real(0.0, 100.0, "m/s", "speeds of objects following waypoints", open_low=True),
    "velocity": _real(-100.0, 100.0, "m/s", "velocity components of moving objects"),
    "wheel_speed": _real(0.0, 10.0, "m/s", "max_wheel_speed", open_low=True),
    "tau": _real(0.001, 1000.0, "s", "motor time constant"),
    "rate": _real(0.01, 1000.0, "Hz", "controller, learning and sensor rates"),
    "seconds": _real(0.01, 100_000.0, "s", "simulated time of a run (at least one 10 ms step)"),
    "angle": _real(-36_000.0, 36_000.0, "deg", "headings and sensor directions"),
    # Learning.
    "weight": _real(-1e6, 1e6, "", "weights, biases, motor matrix entries and unit targets"),
    "eta": _real(0.0, 1000.0, "", "learning rate", open_low=True),
    "power_t": _real(0.0, 100.0, "", "the exponent of a decaying learning rate (invscaling)"),
    "delay": _real(0.0, 2.0, "s", "a teacher's reaction delay"),
    "obstacle_weight": _real(
        0.0, 1000.0, "", "how much more a least-squares sample counts beside an obstacle"
    ),
    "reward": _real(-1e6, 1e6, "", "reward terms of the environments: collision penalty, shaping"),
    # Counts.
    "sensors": _count(1, 64, "sensors per robot"),
    "units": _count(1, 64, "units per controller"),
    "random_objects": _count(0, 10_000, "random obstacles or targets per world"),
    "worlds": _count(1, 10_000_000, "worlds of an evaluation or sweep"),
    "seed": _count(0, 2**63 - 1, "random seeds"),
    "passes": _count(1, 100_000, "replay passes"),
    "rounds": _count(1, 1_000_000, "teaching rounds"),
    "samples": _count(1, 100_000_000, "teaching samples"),
    "jobs": _count(1, 1024, "worker processes or threads"),
    "frame_skip": _count(1, 10_000, "simulation steps per environment step"),
    "port": _count(1, 65_535, "UDP ports of the robot board"),
    "local_port": _count(0, 65_535, "local UDP port (0: any free one)"),
    "baud": _count(50, 10_000_000, "serial baud rates"),
    "link_period": _real(0.01, 60.0, "s", "robot link watchdog timeout and heartbeat period"),
    "repeats": _count(1, 10_000, "benchmark repeats"),
    "axis": _count(0, 63, "joystick axis and button indices"),
    "dead_zone": _real(0.0, 0.99, "", "joystick dead zone (a fraction of full deflection)"),
}

#: The largest file a loader reads (bytes): configuration files and recordings alike.
MAX_FILE_BYTES = 256 * 1024**2
#: The deepest nesting of lists and mappings a loader accepts (YAML and JSON alike).
MAX_DEPTH = 32

#: The most memory (bytes) a run may plan to allocate; larger plans are refused before allocating.
MEMORY_BUDGET = 2 * 1024**3


class LimitError(ValueError):
    """A number outside its documented range; the message is one line naming where it came from."""


def _where(where: str) -> str:
    return f"{where}: " if where else ""


def check(name: str, value: Any, where: str = "") -> float:
    """Check one number against ``LIMITS[name]`` and return it as a float.

    Args:
        name: The key in :data:`LIMITS`.
        value: The number (a bool, a string or a non-finite float is refused).
        where: The option, argument or field, for the message (e.g. ``"--seconds"``).

    Returns:
        ``float(value)`` (an ``int`` for an integer limit).

    Raises:
        LimitError: The value is not a finite number in range.
    """
    limit = LIMITS[name]
    ok = isinstance(value, numbers.Real) and not isinstance(value, bool)
    if ok and limit.integer and isinstance(value, numbers.Integral):
        if not int(limit.low) <= int(value) <= int(limit.high):
            raise LimitError(f"{_where(where)}expected {limit.describe()}, got {_show(value)}")
        return int(value)
    if ok:
        try:
            number = float(value)
        except OverflowError:
            ok = False
        else:
            ok = math.isfinite(number) and limit.holds(number)
            if ok and limit.integer:
                ok = number == int(number) and float(int(value)) == number
    if not ok:
        raise LimitError(f"{_where(where)}expected {limit.describe()}, got {_show(value)}")
    return int(value) if limit.integer else number


def check_int(name: str, value: Any, where: str = "") -> int:
    """Like :func:`check` for an integer limit; ``2.5`` is refused rather than truncated."""
    return int(check(name, value, where))


def check_seed(value: Any, where: str = "seed") -> int:
    """A random seed: a whole number in ``LIMITS["seed"]`` (0 to 2**63 - 1), returned as an int.

    The one check of seeds: the CLI's ``--seed`` (through its option's range), ``run``,
    ``run_batch``, the Gymnasium environments' ``reset``, ``evaluate_controller`` and
    ``run_sweep`` all use it, so a negative, fractional or huge seed is the same line everywhere
    (``seed: expected a whole number >= 0 and <= 9223372036854775807, got -1``).

    Raises:
        LimitError: The seed is not such a number (``2.5`` is refused, not truncated).
    """
    return check_int("seed", value, where)


def check_array(name: str, values: Any, where: str = "") -> np.ndarray:
    """Check every entry of an array against ``LIMITS[name]``; return it as float64.

    Raises:
        LimitError: An entry is NaN, infinite or out of range (the first such entry is named).
    """
    import numpy as np

    limit = LIMITS[name]
    array = np.asarray(values, dtype=float)
    low_ok = array > limit.low if limit.open_low else array >= limit.low
    bad = ~(np.isfinite(array) & low_ok & (array <= limit.high))
    if bad.any():
        index = tuple(int(i) for i in np.argwhere(bad)[0])
        at = "".join(f"[{i}]" for i in index)
        raise LimitError(
            f"{_where(where + at)}expected {limit.describe()}, got {_show(array[index])}"
        )
    return array


def check_memory(nbytes: float, what: str) -> None:
    """Refuse a plan that would allocate more than :data:`MEMORY_BUDGET` bytes.

    Args:
        nbytes: The estimated allocation.
        what: The options that set it, for the message (e.g. ``"--worlds 1e11"``).

    Raises:
        LimitError: The estimate is above the budget.
    """
    if not nbytes <= MEMORY_BUDGET:
        raise LimitError(
            f"{what}: needs about {nbytes / 1024**3:.3g} GiB, more than the "
            f"{MEMORY_BUDGET / 1024**3:g} GiB limit; ask for less"
        )


def _show(value: Any) -> str:
    if isinstance(value, numbers.Real) and not isinstance(value, numbers.Integral):
        return f"{float(value):g}"
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) > 10**30:
        return f"an integer of {len(str(abs(value)))} digits"
    return repr(value)


def bounded(name: str) -> FieldInfo:
    """The pydantic field of a float in ``LIMITS[name]`` (strict: no bools or strings).

    Written ``Annotated[float, bounded(name)]``, so that a type checker sees the float and
    pydantic checks the range.
    """
    limit = LIMITS[name]
    low, high = limit.low, limit.high
    gt, ge = (low, None) if limit.open_low else (None, low)
    from pydantic import Field  # deferred: --help reads the table without pydantic

    field: FieldInfo = Field(strict=True, allow_inf_nan=False, gt=gt, ge=ge, le=high)
    return field


def bounded_int(name: str) -> FieldInfo:
    """The pydantic field of an integer in ``LIMITS[name]`` (strict: ``2.5`` is refused).

    Written ``Annotated[int, bounded_int(name)]``, as `bounded` is.
    """
    limit = LIMITS[name]
    from pydantic import Field  # deferred: --help reads the table without pydantic

    field: FieldInfo = Field(strict=True, ge=int(limit.low), le=int(limit.high))
    return field
