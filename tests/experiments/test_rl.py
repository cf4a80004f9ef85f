"""PPO on the same single layer (runs only where the rl extra is installed)."""

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from gymnasium.vector import AutoresetMode

from huntgather.envs.vector import HuntGatherVectorEnv
from huntgather.experiments.rl import policy_network, train_ppo
from huntgather.experiments.taught import random_worlds


def test_ppos_linear_actor_is_a_pair_of_threshold_units_and_checkpoints_count_steps():
    env = HuntGatherVectorEnv(
        4,
        autoreset_mode=AutoresetMode.SAME_STEP,
        world=random_worlds(3, 2),
        action_type="units",
        max_seconds=2.0,
    )
    seen = []
    model = train_ppo(
        env, 512, seed=0, checkpoint_every=256, on_checkpoint=lambda m, n: seen.append(n)
    )
    assert seen and seen[0] >= 256
    net = policy_network(model)
    assert net.units == "threshold" and net.weights.shape == (2, 4)
    obs = np.random.default_rng(0).uniform(0, 1, size=(16, 4)).astype(np.float32)
    act, _ = model.predict(obs, deterministic=True)
    np.testing.assert_array_equal(act, net.outputs(obs.astype(float)).astype(act.dtype))
