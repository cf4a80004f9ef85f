"""Episodes: what one autonomous run produced — poses, events and metrics (SPEC public surface)."""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from huntgather.sim.simulator import Event
from huntgather.sim.world import World
from huntgather.version import __version__

#: Version of the episode JSON layout; bump when a field changes meaning.
EPISODE_SCHEMA_VERSION = 1


@dataclass
class Episode:
    """One run of one robot in one world.

    Attributes:
        world: the concrete world the run took place in (random objects placed).
        times: time of every recorded pose, (N,).
        poses: axle pose (x, y, heading) at every step, (N, 3); heading is not wrapped.
        readings: sensor readings the controller saw at every step, (N - 1, S).
        outputs: unit outputs at every step, (N - 1, U).
        motors: motor commands at every step, (N - 1, 2).
        rest_time: how long the robot had been at rest after every step (engine's clock), (N - 1,).
        events: collisions, gathered targets and the end, in time order.
        metrics: plain numbers that serialise to JSON.
        seed: the seed the run was made from.
        controller: the controller's name, if it has one.
    """

    world: World
    times: NDArray[np.float64]
    poses: NDArray[np.float64]
    readings: NDArray[np.float64]
    outputs: NDArray[np.float64]
    motors: NDArray[np.float64]
    events: list[Event]
    metrics: dict[str, Any]
    seed: int | None = None
    controller: str | None = None
    rest_time: NDArray[np.float64] | None = None
    extra: dict[str, Any] = field(default_factory=dict)

    def events_of(self, kind: str) -> list[Event]:
        """Events of one kind ("collision", "gather", or "end:..." prefixes)."""
        return [e for e in self.events if e.kind == kind or e.kind.startswith(kind + ":")]

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready record of the run, including the world it ran in."""
        return {
            "schema_version": EPISODE_SCHEMA_VERSION,
            "huntgather_version": __version__,
            "seed": self.seed,
            "controller": self.controller,
            "world": self.world.config.model_dump(mode="json", by_alias=True),
            "metrics": self.metrics,
            "events": [e.to_dict() for e in self.events],
            "times": self.times.tolist(),
            "poses": self.poses.tolist(),
        }

    def save_json(self, path: str | os.PathLike[str]) -> Path:
        """Write the episode as JSON, atomically (temporary file, then rename)."""
        path = Path(path)
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_text(json.dumps(self.to_dict(), allow_nan=False))
        os.replace(tmp, path)
        return path


def rounded(value: float) -> float:
    """The value rounded to 9 decimals, as round(value, 9) gives it.

    The times in the metrics are sums of 10 ms steps. A whole number (a run's seconds, and the zeros
    of most runs' contact and stall times) is its own rounding, which spares the decimal conversion
    (some 0.4 µs a call).
    """
    return value if value.is_integer() else round(value, 9)


def metrics_dict(
    seconds: float,
    gathered: int,
    targets: int,
    first_gather: float,
    collisions: int,
    contact_time: float,
    distance: float,
    coverage: float,
    longest_stall: float,
) -> dict[str, Any]:
    """The SPEC metrics as plain JSON-ready numbers."""
    minutes = seconds / 60.0 if seconds > 0 else math.nan
    return {
        "seconds": rounded(float(seconds)),
        "gathered": int(gathered),
        "targets": int(targets),
        "first_gather_time": None if math.isnan(first_gather) else rounded(float(first_gather)),
        "collisions": int(collisions),
        "contact_time": rounded(float(contact_time)),
        "distance": float(distance),
        "coverage": float(coverage),
        "longest_stall": rounded(float(longest_stall)),
        "gathered_per_minute": float(gathered / minutes) if minutes == minutes else 0.0,
        "collisions_per_minute": float(collisions / minutes) if minutes == minutes else 0.0,
    }
