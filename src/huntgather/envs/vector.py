"""Many HuntGather environments stepped together on the batched engine.

All worlds share one simulator, so a step costs one batched engine step, not B single ones.
Episodes in a batch start together: an environment that terminates stands still (reward 0) until
the whole batch is reset, which is Gymnasium's "disabled" autoreset mode; every environment is
truncated at the same time limit. World i of a batch reset with seed s is the single environment
reset with seed s + i, step for step.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from numpy.typing import NDArray

from huntgather.envs.hunt_gather import NOT_RESET, HuntGatherEnv, motor_commands, target_distance
from huntgather.sim.scene import Scene
from huntgather.sim.simulator import Simulator

PARTIAL_RESET = "this vector environment resets the whole batch: give no reset_mask, or all True"


class HuntGatherVectorEnv(VectorEnv):
    """num_envs robots, each in its own world, on one batched simulator.

    Args:
        num_envs: how many environments.
        **kwargs: the single environment's arguments (world, robot, action_type, motor_matrix,
            frame_skip, max_seconds, collision_penalty, shaping); rendering is not offered here.
    """

    metadata: ClassVar[dict[str, Any]] = {"autoreset_mode": AutoresetMode.DISABLED}

    def __init__(self, num_envs: int, **kwargs: Any) -> None:
        if num_envs < 1:
            raise ValueError(f"num_envs must be >= 1, got {num_envs}")
        self.template = HuntGatherEnv(**kwargs)
        self.num_envs = int(num_envs)
        self.single_observation_space = self.template.observation_space
        self.single_action_space = self.template.action_space
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.sim: Simulator | None = None

    def reset(
        self, *, seed: int | list[int] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.float32], dict[str, Any]]:
        """Place every world's random objects (world i from seed + i) and start together."""
        mask = (options or {}).get("reset_mask")
        if mask is not None and not np.all(mask):
            raise ValueError(PARTIAL_RESET)
        if seed is None:
            seeds = [int(s) for s in np.random.SeedSequence().generate_state(self.num_envs)]
        elif isinstance(seed, int):
            seeds = [seed + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
        if len(seeds) != self.num_envs:
            raise ValueError(
                f"one seed per environment is needed: {len(seeds)} for {self.num_envs}"
            )
        self.action_space.seed(seeds[0])
        rngs = [np.random.default_rng(s) for s in seeds]
        worlds = [self.template.world.populate(g) for g in rngs]
        self.sim = Simulator(Scene.from_worlds(worlds), self.template.robot, rngs)
        return self._observe(), {}

    def step(
        self, actions: Any
    ) -> tuple[
        NDArray[np.float32], NDArray[np.float64], NDArray[np.bool_], NDArray[np.bool_], dict
    ]:
        """Hold each environment's action for frame_skip engine steps, all together."""
        if self.sim is None:
            raise RuntimeError(NOT_RESET)
        motors = self.motors_for(actions)
        sim, t = self.sim, self.template
        gathered, collisions = sim.gathered.copy(), sim.collisions.copy()
        before = target_distance(sim) if t.shaping else 0.0
        for k in range(t.frame_skip):
            if sim.done.all() or sim.step_index >= t.max_steps:
                break
            if k > 0:
                sim.sense()
            sim.step(motors)
        rewards = (sim.gathered - gathered) - t.collision_penalty * (sim.collisions - collisions)
        if t.shaping:
            rewards = rewards + t.shaping * (before - target_distance(sim))
        terminated = sim.done.copy()
        truncated = ~terminated & (sim.step_index >= t.max_steps)
        info = {"gathered": sim.gathered.copy(), "collisions": sim.collisions.copy()}
        return self._observe(), rewards.astype(float), terminated, truncated, info

    def motors_for(self, actions: Any) -> NDArray[np.float64]:
        """Motor commands (B, 2) for a batch of actions, or a clear error for a bad one."""
        t = self.template
        units = None if t.action_type == "motors" else t.motor_matrix
        return motor_commands(actions, self.action_space.shape, units)

    def _observe(self) -> NDArray[np.float32]:
        return np.clip(self.sim.sense(), 0.0, 1.0).astype(np.float32)
