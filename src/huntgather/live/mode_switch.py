"""What the live window's two sessions share: the modes, and the learning behind them.

`ModeSwitch` is the base of the simulated robot's session (`huntgather.live.session`) and the
real robot's (`huntgather.live.robot_session`): switching between teach and watch, what the
learning shows (the network, the targets, samples, the recording), saving the controller, and
starting again from a network, recorded to a new file. It has its own module so that each
session imports it without importing the other. The recording file names are here too: the
timestamped default, and the numbered file each new start goes to.
"""

from __future__ import annotations

import os
from abc import ABC, abstractmethod
from collections import deque
from collections.abc import Mapping
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from huntgather.config import dump_controller_config
from huntgather.sim.network import Network
from huntgather.teach.commands import targets_for, targets_from_wheels
from huntgather.teach.online import Learning
from huntgather.teach.settings import TeachingSettings

__all__ = [
    "ERROR_WINDOW",
    "MAX_CATCH_UP",
    "MODES",
    "TAKEOVER_TAG",
    "ModeSwitch",
    "default_recording_path",
]

MODES = ("teach", "watch")
#: Samples kept in the error trace.
ERROR_WINDOW = 600
#: Most simulated seconds one call of `advance` runs, so a stalled window does not run away.
MAX_CATCH_UP = 0.25
TAKEOVER_TAG = "takeover"


def default_recording_path(directory: str | os.PathLike[str] = ".") -> Path:
    """A timestamped recording file name: ``teaching-YYYYMMDDTHHMMSSZ.jsonl`` (UTC)."""
    stamp = datetime.now(UTC).strftime("%Y%m%dT%H%M%SZ")
    return Path(directory) / f"teaching-{stamp}.jsonl"


def _numbered(path: Path, n: int) -> Path:
    """``run.jsonl`` with n = 2 -> ``run-2.jsonl``."""
    return path.with_name(f"{path.stem}-{n}{path.suffix}")


class ModeSwitch(ABC):
    """What the simulated and the real robot's live sessions share.

    The modes, what the learning behind them shows (the network, the targets, samples, recording,
    saving), and starting again from a network, recorded to a new file.

    A session calls `_begin` first, and provides `_new_learning` and `_started_again`.
    """

    learning: Learning
    rule: str
    eta: float
    delay: float
    obstacle_weight: float
    #: More of the lesson's `TeachingSettings` (average, pocket, learning_rate, power_t,
    #: keep_rests).
    options: Mapping[str, Any]

    def _settings(self, init: str, learn_hz: float | None = None) -> TeachingSettings:
        """How the session learns: its rule, η, reaction delay, obstacle weight and options."""
        return TeachingSettings(
            rule=self.rule,
            eta=self.eta,
            init=init,
            delay=self.delay,
            learn_hz=learn_hz,
            obstacle_weight=self.obstacle_weight,
            **self.options,
        )

    def _begin(self, mode: str, record: str | os.PathLike[str] | None) -> Path | None:
        """Set the state every session starts in; returns where its first run is recorded."""
        self.set_mode(mode)
        self.paused = False
        self.speed = 1.0
        self.takeover = False
        self.command: str | None = None
        self.wheels: NDArray[np.float64] | None = None
        self.errors: deque[float] = deque(maxlen=ERROR_WINDOW)
        self._record_base = None if record is None else Path(record)
        self._recording = self._record_base
        return self._record_base

    @abstractmethod
    def _new_learning(
        self, network: Network, record: Path | None, init: str = "network"
    ) -> Learning:
        """A fresh learning, starting from the network's weights (or init's), recorded to record.

        The session's first, and each one it starts again with.
        """

    @abstractmethod
    def _started_again(self) -> None:
        """What else a session puts back when it starts again (time, clocks, paths)."""

    def _next_recording(self) -> Path | None:
        """Where the next run is recorded: the first free ``<name>-2.jsonl``, ``-3`` and so on.

        None when the session is not recorded.
        """
        if self._record_base is None:
            return None
        n = 2
        while _numbered(self._record_base, n).exists():
            n += 1
        return _numbered(self._record_base, n)

    def _restart(self, network: Network) -> None:
        """Start again from the network's weights, recorded to a new file.

        The new learning is made before the old one is closed: a network the rule cannot
        train raises and leaves the session as it was.
        """
        record = self._next_recording()
        learning = self._new_learning(network, record)
        self.learning.close()
        self.learning, self._recording = learning, record
        self.command = None
        self.wheels = None
        self.errors.clear()
        self._started_again()

    def _note_error(self) -> None:
        """Add the last sample's error, the sum of |zeta - v| over the units, to the trace."""
        zeta, v = self.learning.log["zeta"][-1], self.learning.log["v"][-1]
        self.errors.append(float(np.abs(zeta - v).sum()))

    def reset(self) -> None:
        """Start again, keeping the weights learned so far.

        When recording, the new run goes to a new file: ``<name>-2.jsonl``, ``-3``, ...
        """
        self._restart(self.network)

    @property
    def network(self) -> Network:
        """The network as it is now."""
        return self.learning.network

    @property
    def targets(self) -> NDArray[np.float64] | None:
        """The targets zeta of the command applied last; None when no command was."""
        if self.command is None:
            return None
        if self.wheels is not None:
            return targets_from_wheels(
                self.network.motors, self.network.threshold, np.asarray(self.wheels)
            )
        return targets_for(self.learning.table, self.command)

    @property
    def samples(self) -> int:
        """Learning samples taken so far."""
        return len(self.learning)

    @property
    def recording(self) -> Path | None:
        """The recording file being written, or None."""
        return self._recording

    def save_controller(self, path: str | os.PathLike[str]) -> Path:
        """Write the current network as a controller YAML file; returns its path."""
        target = Path(path)
        dump_controller_config(self.network.to_config(), target)
        return target

    def set_mode(self, mode: str) -> None:
        """Teach (the person drives and the network learns) or watch (the network drives)."""
        if mode not in MODES:
            raise ValueError(f"unknown mode {mode!r}; known: {', '.join(MODES)}")
        self.mode = mode

    def toggle_mode(self) -> str:
        """Switch teach <-> watch; returns the new mode."""
        self.set_mode("watch" if self.mode == "teach" else "teach")
        return self.mode
