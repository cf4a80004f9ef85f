"""Reinforcement learning of the same single layer with PPO (stable-baselines3, CPU).

PPO's policy here has no hidden layer: the logits of two Bernoulli units are a linear map of the
four readings, so its deterministic policy (a unit fires when its logit is above 0) is exactly a
pair of threshold units, a `Network` that the engine runs like any taught or evolved one. The
environments are the batched vector environment in Gymnasium's same-step autoreset mode (the
convention stable-baselines3 follows), seen through a small adapter: an environment whose episode
ends starts its next one at once, from its own generator. Needs ``pip install 'huntgather[rl]'``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

try:
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.logger import Logger
    from stable_baselines3.common.vec_env import VecEnv
except ImportError as exc:  # pragma: no cover - depends on the install
    raise ImportError("PPO needs stable-baselines3: pip install 'huntgather[rl]'") from exc

from gymnasium.vector import AutoresetMode

from huntgather.envs.vector import HuntGatherVectorEnv
from huntgather.sim.network import Network
from huntgather.sim.presets import INPUTS


class BatchVecEnv(VecEnv):
    """stable-baselines3's view of a HuntGatherVectorEnv: one batched engine for every env."""

    def __init__(self, env: HuntGatherVectorEnv, seed: int) -> None:
        if env.autoreset_mode != AutoresetMode.SAME_STEP:
            raise ValueError("stable-baselines3 needs the same-step autoreset mode")
        self.env, self._seed, self._episode = env, seed, 0
        super().__init__(env.num_envs, env.single_observation_space, env.single_action_space)

    def reset(self) -> np.ndarray:
        """Start every env's next episode, each from its own seed; returns the observations.

        Env i of the k-th reset takes seed + k * num_envs + i, so no two episodes share a world.
        """
        seeds = [self._seed + self._episode * self.num_envs + i for i in range(self.num_envs)]
        self._episode += 1
        obs, _ = self.env.reset(seed=seeds)
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        """Keep the actions for `step_wait`, which steps every env at once in the batch."""
        self._actions = actions

    def step_wait(self):
        """Step every env with the kept actions: observations, rewards, dones and infos.

        An env whose episode ended has already started its next one; its info carries the last
        observation (terminal_observation) and whether time ran out, as stable-baselines3 expects.
        """
        obs, rewards, terminated, truncated, info = self.env.step(self._actions)
        done = terminated | truncated
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        for i in np.flatnonzero(done):
            infos[i] = {
                "terminal_observation": info["final_obs"][i],
                "TimeLimit.truncated": bool(truncated[i]),
            }
        return obs, rewards.astype(np.float32), done, infos

    def close(self) -> None:
        """Nothing to release: the batched engine holds no outside resources."""
        return None

    def get_attr(self, attr_name: str, indices=None) -> list:
        """The template environment's attribute, once per env: every env shares it."""
        return [getattr(self.env.template, attr_name)] * self.num_envs

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        """Set an attribute of the template environment, which every env shares."""
        setattr(self.env.template, attr_name, value)

    def env_method(self, method_name: str, *args, indices=None, **kwargs) -> list:
        """Call a method of the template environment once; its result stands for every env."""
        return [getattr(self.env.template, method_name)(*args, **kwargs)] * self.num_envs

    def env_is_wrapped(self, wrapper_class, indices=None) -> list[bool]:
        """False for every env: no Gymnasium wrapper stands between the batch and its envs."""
        return [False] * self.num_envs

    def seed(self, seed: int | None = None) -> list:
        """Seed the resets from now on (None: 0); returns the seed, once per env."""
        self._seed = 0 if seed is None else int(seed)
        return [self._seed] * self.num_envs


def policy_network(model: PPO, units: str = "threshold") -> Network:
    """The deterministic policy of a linear PPO actor as two threshold units."""
    layer: torch.nn.Linear = model.policy.action_net  # type: ignore[assignment]  # linear actor
    w = layer.weight.detach().cpu().numpy().astype(float)
    b = layer.bias.detach().cpu().numpy().astype(float)
    return Network(units, INPUTS, w, b, name="ppo")


class _Checkpoints(BaseCallback):
    def __init__(self, every: int, on_checkpoint: Callable[[int], None]) -> None:
        super().__init__()
        self.every, self.on_checkpoint, self.next = every, on_checkpoint, every

    def _on_step(self) -> bool:
        if self.num_timesteps >= self.next:
            self.next += self.every
            self.on_checkpoint(self.num_timesteps)
        return True


def train_ppo(
    env: HuntGatherVectorEnv,
    timesteps: int,
    seed: int,
    checkpoint_every: int,
    on_checkpoint: Callable[[PPO, int], None],
    threads: int = 1,
) -> PPO:
    """Train a linear-actor PPO for `timesteps` environment steps, calling back at checkpoints.

    torch runs on `threads` threads (this process-wide setting is left so): the networks are tiny,
    and more threads only spin against the simulator and the other experiments.
    """
    torch.set_num_threads(threads)
    vec = BatchVecEnv(env, seed=seed * 1_000_003)
    model = PPO(
        "MlpPolicy",
        vec,
        n_steps=max(16, 2048 // env.num_envs),
        batch_size=256,
        learning_rate=3e-3,
        ent_coef=0.01,
        policy_kwargs={"net_arch": {"pi": [], "vf": [32, 32]}},
        seed=seed,
        device="cpu",
        verbose=0,
    )
    # A logger that writes nowhere: the default one makes an empty SB3-<time> folder in the
    # temporary directory on every run.
    model.set_logger(Logger(folder=None, output_formats=[]))
    model.learn(
        timesteps, callback=_Checkpoints(checkpoint_every, lambda n: on_checkpoint(model, n))
    )
    return model
