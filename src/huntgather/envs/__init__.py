"""Gymnasium environments, registered as huntgather/... when gymnasium is installed.

`import huntgather` registers them, so `gymnasium.make("huntgather/HuntGather-v0")` works:

- ``HuntGather-v0``: the paper's robot in random 4 m arenas (6 obstacles, 3 targets).
- ``HuntGatherArena-v0``: the paper's robot in the furnished room of worlds/paper-arena.yaml.
- ``HuntGatherCorgi-v0``: the real robot's profile (robots/corgi.yaml: vision presence sensors
  with their measured reliabilities) in random arenas, driven by unit commands through the
  Fig 7 motor matrix.

`gymnasium.make_vec(ID, num_envs=N, vectorization_mode="vector_entry_point")` gives the batched
vector environment of `huntgather.envs.vector`, stepped by one engine.
"""

from __future__ import annotations

from typing import Any

from huntgather.files import shipped

IDS = ("huntgather/HuntGather-v0", "huntgather/HuntGatherArena-v0", "huntgather/HuntGatherCorgi-v0")
#: Fig 7: units [left forward, left reverse, right forward, right reverse] drive two motors.
CORGI_MOTORS = [[1.0, -1.0, 0.0, 0.0], [0.0, 0.0, 1.0, -1.0]]


def register_envs() -> None:
    """Register the environments with Gymnasium (nothing happens without gymnasium)."""
    try:
        from gymnasium.envs.registration import register, registry
    except ImportError:
        return
    entry = "huntgather.envs.hunt_gather:HuntGatherEnv"
    vector = "huntgather.envs.vector:HuntGatherVectorEnv"
    kwargs: dict[str, dict[str, Any]] = {
        IDS[0]: {},
        IDS[1]: {"world": str(shipped("worlds", "paper-arena"))},
        IDS[2]: {
            "robot": str(shipped("robots", "corgi")),
            "action_type": "units",
            "motor_matrix": CORGI_MOTORS,
        },
    }
    for env_id, kw in kwargs.items():
        if env_id not in registry:
            register(id=env_id, entry_point=entry, vector_entry_point=vector, kwargs=kw)
