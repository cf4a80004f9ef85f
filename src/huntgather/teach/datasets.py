"""Teaching recordings as Minari datasets, for offline learning libraries.

A recording becomes one episode: the observations are the network inputs of every learning
sample, the actions the teacher's unit targets ζ (for the default robot, one unit per motor:
the motor commands), and the infos the pose and time of every sample and the index of the
teacher's command. Rewards are 0 (teaching has none). The dataset's environment spec is
HuntGather-v0 with the recording's world and robot and one environment step per learning
sample, so `dataset.recover_environment()` gives back the world the teacher drove in.
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path

import numpy as np
from gymnasium import spaces
from gymnasium.envs.registration import EnvSpec

from huntgather.sim.robot import DT
from huntgather.teach.commands import COMMANDS
from huntgather.teach.recording import Recording, load_recording

try:
    import minari
    from minari.data_collector.episode_buffer import EpisodeBuffer
except ImportError as exc:  # pragma: no cover - depends on the install
    raise ImportError(
        "Minari datasets need minari with HDF5: pip install 'huntgather[data]'"
    ) from exc

TOO_SHORT = "{path}: a dataset needs at least two samples, the recording has {n}"
NO_WORLD = "{path}: the recording does not say which world it was made in"


def _steps_per_sample(rec: Recording) -> int:
    if len(rec) < 2:
        return 1
    return max(1, round(float(np.median(np.diff(rec.t))) / DT))


def env_spec(rec: Recording) -> EnvSpec:
    """HuntGather-v0 in the recording's world, with one step per learning sample."""
    kwargs = {"world": rec.header["world"], "frame_skip": _steps_per_sample(rec)}
    if rec.header.get("robot") is not None:
        kwargs["robot"] = rec.header["robot"]
    return EnvSpec(
        id="huntgather/HuntGather-v0",
        entry_point="huntgather.envs.hunt_gather:HuntGatherEnv",
        kwargs=kwargs,
    )


def episode_buffer(rec: Recording, path: str = "recording") -> EpisodeBuffer:
    """The recording as one Minari episode (n samples: n observations, n - 1 actions)."""
    n = len(rec)
    if n < 2:
        raise ValueError(TOO_SHORT.format(path=path, n=n))
    command_index = np.array([COMMANDS.index(c) if c in COMMANDS else -1 for c in rec.command])
    return EpisodeBuffer(
        id=0,
        seed=rec.header.get("seed"),
        observations=rec.x.astype(np.float32),
        actions=rec.zeta[:-1].astype(np.float32),
        rewards=[0.0] * (n - 1),
        terminations=[False] * (n - 1),
        truncations=[False] * (n - 2) + [True],
        infos={"pose": rec.pose.copy(), "time": rec.t.copy(), "command": command_index},
    )


def export_minari(
    recording: str | os.PathLike[str], dataset_id: str, root: str | os.PathLike[str] | None = None
) -> minari.MinariDataset:
    """Write a recording as a Minari dataset (under root, else Minari's own folder)."""
    rec = load_recording(recording)
    if rec.header.get("world") is None:
        raise ValueError(NO_WORLD.format(path=recording))
    buffer = episode_buffer(rec, str(recording))
    # Readings lie in [0, 1]; fed-back outputs too, unless they are linear units'.
    bounded = not _recurrent(rec) or rec.header["units"] == "threshold"
    low, high = (0.0, 1.0) if bounded else (-np.inf, np.inf)
    obs_space = spaces.Box(low, high, rec.x.shape[1:], np.float32)
    act_space = spaces.Box(-1.0, 1.0, rec.zeta.shape[1:], np.float32)
    with _root(root), warnings.catch_warnings():
        # Minari asks for a contact address "for longevity"; a local export has none to give.
        warnings.filterwarnings("ignore", message=".*author_email.*", category=UserWarning)
        return minari.create_dataset_from_buffers(
            dataset_id,
            [buffer],
            env=env_spec(rec),
            eval_env=env_spec(rec),
            observation_space=obs_space,
            action_space=act_space,
            algorithm_name=f"teaching ({rec.header['rule']}, eta {rec.header['eta']})",
            author="huntgather",
            code_permalink="https://pypi.org/project/huntgather/",
            description=(
                f"A huntgather teaching session ({len(rec)} samples): observations are the "
                f"network inputs {rec.header['inputs']}, actions the teacher's unit targets, "
                f"infos the pose, time and command (index into {list(COMMANDS)})."
            ),
        )


def load_minari(dataset_id: str, root: str | os.PathLike[str] | None = None):
    """Load a dataset written by export_minari (or any local Minari dataset)."""
    with _root(root):
        return minari.load_dataset(dataset_id)


def _recurrent(rec: Recording) -> bool:
    return rec.x.shape[1] > len(rec.header["inputs"])


class _root:
    """Point Minari at a folder for the duration of a call."""

    def __init__(self, root: str | os.PathLike[str] | None) -> None:
        self.root = None if root is None else str(Path(root).resolve())

    def __enter__(self) -> None:
        self.saved = os.environ.get("MINARI_DATASETS_PATH")
        if self.root is not None:
            os.environ["MINARI_DATASETS_PATH"] = self.root

    def __exit__(self, *exc: object) -> None:
        if self.root is None:
            return
        if self.saved is None:
            os.environ.pop("MINARI_DATASETS_PATH", None)
        else:
            os.environ["MINARI_DATASETS_PATH"] = self.saved
