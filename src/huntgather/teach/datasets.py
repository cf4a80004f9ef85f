"""Teaching recordings as Minari datasets, for offline learning libraries.

Each round of a recording becomes one episode (a recording taught in rounds of R seconds is cut
where `Lesson.new_round` put the robot down; a sample's ``round`` field, where there is one, says
it directly), and several recordings go into one dataset. The observations are the network
inputs of every learning sample, the actions the teacher's unit targets ζ (for the default robot,
one unit per motor: the motor commands), and the infos the pose and time of every sample and the
index of the teacher's command. The reward of a step is the environment's over the time between
two samples: targets gathered minus the collision penalty times collisions started, from the
counts the recording keeps with every sample (recordings made before it kept them get rewards 0,
and the dataset's description says so). The dataset's environment spec is HuntGather-v0 with the
recording's world and robot and one environment step per learning sample, so
`dataset.recover_environment()` gives back the world the teacher drove in.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from gymnasium import spaces
from gymnasium.envs.registration import EnvSpec
from numpy.typing import NDArray

from huntgather.envs.hunt_gather import COLLISION_PENALTY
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
MISMATCH = "{path}: {field} differs from the first recording's ({first}); one dataset, one set-up"
EXISTS = "{dataset_id}: the dataset already exists (pass force=True / --force to replace it)"
#: Where the project's code lives, if it has a public home; None: no code_permalink is written.
CODE_PERMALINK: str | None = None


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


def rounds(rec: Recording) -> NDArray[np.int64]:
    """The round of every sample.

    Its ``round`` field (schema 2), else from the header's round length (schema 1 files have no
    field).
    """
    if rec.header.get("schema_version", 1) >= 2:
        return np.asarray(rec.round, dtype=np.int64)
    seconds = (rec.header.get("notes") or {}).get("rounds")
    if not seconds:
        return np.zeros(len(rec), dtype=np.int64)
    every = max(1, round(float(seconds) / DT))
    return np.rint(rec.t / DT).astype(np.int64) // every


def rewards(rec: Recording, penalty: float = COLLISION_PENALTY) -> NDArray[np.float64]:
    """The reward over the time from each sample to the next, (n - 1,); 0 without counts."""
    if "gathered" not in rec.extra or "collisions" not in rec.extra:
        return np.zeros(max(len(rec) - 1, 0))
    return np.diff(rec.extra["gathered"]) - penalty * np.diff(rec.extra["collisions"])


def episode_buffers(
    rec: Recording, path: str = "recording", first_id: int = 0
) -> list[EpisodeBuffer]:
    """The recording as Minari episodes, one a round (k samples: k observations, k - 1 actions)."""
    n = len(rec)
    if n < 2:
        raise ValueError(TOO_SHORT.format(path=path, n=n))
    command_index = np.array([COMMANDS.index(c) if c in COMMANDS else -1 for c in rec.command])
    reward, which = rewards(rec), rounds(rec)
    buffers: list[EpisodeBuffer] = []
    for r in np.unique(which):
        rows = np.flatnonzero(which == r)
        if len(rows) < 2:
            continue  # a round with one sample has no step
        a, b = int(rows[0]), int(rows[-1]) + 1
        k = b - a
        buffers.append(
            EpisodeBuffer(
                id=first_id + len(buffers),
                seed=rec.header.get("seed") if a == 0 else None,
                observations=rec.x[a:b].astype(np.float32),
                actions=rec.zeta[a : b - 1].astype(np.float32),
                rewards=reward[a : b - 1].tolist(),
                terminations=[False] * (k - 1),
                truncations=[False] * (k - 2) + [True],
                infos={
                    "pose": rec.pose[a:b].copy(),
                    "time": rec.t[a:b].copy(),
                    "command": command_index[a:b],
                },
            )
        )
    return buffers


def export_minari(
    recordings: str | os.PathLike[str] | Sequence[str | os.PathLike[str]],
    dataset_id: str,
    root: str | os.PathLike[str] | None = None,
    force: bool = False,
) -> minari.MinariDataset:
    """Write recordings as one Minari dataset (under root, else Minari's own folder).

    Every recording must share the first one's world, robot, inputs and units. An existing
    dataset of that id is replaced only with force.
    """
    paths = [recordings] if isinstance(recordings, (str, os.PathLike)) else list(recordings)
    recs = [load_recording(p) for p in paths]
    rec = recs[0]
    buffers: list[EpisodeBuffer] = []
    for path, other in zip(paths, recs, strict=True):
        if other.header.get("world") is None:
            raise ValueError(NO_WORLD.format(path=path))
        for key in ("world", "robot", "inputs", "units"):
            if other.header.get(key) != rec.header.get(key):
                raise ValueError(MISMATCH.format(path=path, field=key, first=paths[0]))
        buffers += episode_buffers(other, str(path), len(buffers))
    # Readings lie in [0, 1]; fed-back outputs too, unless they are linear units'.
    bounded = not _recurrent(rec) or rec.header["units"] == "threshold"
    low, high = (0.0, 1.0) if bounded else (-np.inf, np.inf)
    obs_space = spaces.Box(low, high, rec.x.shape[1:], np.float32)
    act_space = spaces.Box(-1.0, 1.0, rec.zeta.shape[1:], np.float32)
    counted = all("gathered" in r.extra and "collisions" in r.extra for r in recs)
    samples = sum(len(r) for r in recs)
    with _root(root), warnings.catch_warnings():
        if dataset_id in minari.list_local_datasets():
            if not force:
                raise FileExistsError(EXISTS.format(dataset_id=dataset_id))
            minari.delete_dataset(dataset_id)
        # Minari asks for a contact address "for longevity"; a local export has none to give.
        warnings.filterwarnings("ignore", message=".*author_email.*", category=UserWarning)
        warnings.filterwarnings("ignore", message=".*code_permalink.*", category=UserWarning)
        return minari.create_dataset_from_buffers(
            dataset_id,
            buffers,
            env=env_spec(rec),
            eval_env=env_spec(rec),
            observation_space=obs_space,
            action_space=act_space,
            algorithm_name=f"teaching ({rec.header['rule']}, eta {rec.header['eta']})",
            author="huntgather",
            code_permalink=CODE_PERMALINK,
            description=(
                f"huntgather teaching ({len(recs)} recording(s), {samples} samples, one episode "
                f"a round): observations are the network inputs {rec.header['inputs']}, actions "
                f"the teacher's unit targets, infos the pose, time and command (index into "
                f"{list(COMMANDS)}); rewards "
                + (
                    f"targets gathered minus {COLLISION_PENALTY} per collision between samples."
                    if counted
                    else "0: the recordings keep no gathered counts."
                )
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
