"""Many HuntGather environments stepped together on the batched engine.

Environments that started their episodes on the same step share one batched simulator (a
*cohort*), so a step costs one engine step per cohort, not one per environment: episodes that
all run to the time limit stay in one cohort for good. An environment that is reset leaves its
cohort (its row there is switched off) and joins a new one with the others reset on that step.

The three Gymnasium autoreset modes are offered (``metadata["autoreset_mode"]``, default
next-step, which ``RecordEpisodeStatistics`` and PPO loops expect), and ``reset(options=
{"reset_mask": m})`` resets only the environments in m. Every step and reset agrees with
``gymnasium.vector.SyncVectorEnv`` over the single environment, observation, reward, flags and
info (with its ``_`` masks) alike: environment i reset with seed s is the single environment
reset with seed s + i, and an autoreset continues that environment's generator, as
SyncVectorEnv's ``env.reset()`` does.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from gymnasium.envs.registration import EnvSpec
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from numpy.typing import NDArray

from huntgather.config.limits import check_seed
from huntgather.envs.hunt_gather import (
    NOT_RESET,
    HuntGatherEnv,
    episode_info,
    motor_commands,
    target_distance,
    with_limit,
)
from huntgather.kernels import constants as k
from huntgather.sim.scene import Scene
from huntgather.sim.simulator import Simulator

STEP_FINISHED = (
    "environments {envs} have finished their episodes: with autoreset disabled, reset them "
    "with options={{'reset_mask': ...}} before stepping again"
)
BAD_MODE = "autoreset_mode must be one of {known}, got {got!r}"


@dataclass
class _Cohort:
    """Environments reset on the same step, on one simulator; row r holds env members[r]."""

    sim: Simulator
    members: list[int]
    live: NDArray[np.bool_]
    path: list[NDArray[np.float64]]

    def drop(self, row: int) -> None:
        """Switch row off: it stands still and draws nothing from its environment's generator."""
        self.live[row] = False
        self.sim.state.si[row, k.DONE] = 1
        self.sim.rngs[row] = np.random.default_rng(0)


class HuntGatherVectorEnv(VectorEnv):
    """num_envs robots, each in its own world, on batched simulators.

    Args:
        num_envs: how many environments.
        autoreset_mode: Gymnasium's AutoresetMode (or its value): next-step (default),
            same-step or disabled.
        render_mode: None or "rgb_array" (render() gives one frame per environment).
        **kwargs: the single environment's arguments (world, robot, action_type, motor_matrix,
            frame_skip, max_seconds, collision_penalty, shaping).
    """

    # Declared as gymnasium's VectorEnv declares it; each instance sets its own (autoreset_mode).
    metadata: dict[str, Any] = {  # noqa: RUF012
        "autoreset_mode": AutoresetMode.NEXT_STEP,
        "render_modes": ["rgb_array"],
        "render_fps": HuntGatherEnv.metadata["render_fps"],
    }

    def __init__(
        self,
        num_envs: int,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        render_mode: str | None = None,
        **kwargs: Any,
    ) -> None:
        self._spec: EnvSpec | None = None
        if num_envs < 1:
            raise ValueError(f"num_envs must be >= 1, got {num_envs}")
        try:
            mode = AutoresetMode(autoreset_mode)
        except ValueError:
            known = ", ".join(m.value for m in AutoresetMode)
            raise ValueError(BAD_MODE.format(known=known, got=autoreset_mode)) from None
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be 'rgb_array' or None, got {render_mode!r}")
        self.metadata = {**self.metadata, "autoreset_mode": mode}
        self.autoreset_mode, self.render_mode = mode, render_mode
        self.template = HuntGatherEnv(**kwargs)
        self.num_envs = int(num_envs)
        self.single_observation_space = self.template.observation_space
        self.single_action_space = self.template.action_space
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.rngs: list[np.random.Generator | None] = [None] * self.num_envs
        self.cohorts: list[_Cohort] = []
        self.place: list[tuple[_Cohort, int] | None] = [None] * self.num_envs
        self._obs = np.zeros((self.num_envs, self.template.robot.n_sensors), dtype=np.float32)
        self._finished = np.zeros(self.num_envs, dtype=bool)
        self._views: list[Any] = [None] * self.num_envs

    @property
    def spec(self) -> Any:
        """The spec gymnasium.make_vec gave, with max_episode_steps the environments' own limit."""
        return self._spec

    @spec.setter
    def spec(self, value: Any) -> None:
        self._spec = None if value is None else with_limit(value, self.template.episode_steps)

    @property
    def sim(self) -> Simulator | None:
        """The simulator of environment 0's episode (every environment's, until one resets)."""
        return None if self.place[0] is None else self.place[0][0].sim

    # ------------------------------------------------------------------ the VectorEnv contract
    def reset(
        self,
        *,
        seed: int | Sequence[int | None] | None = None,
        options: dict[str, Any] | None = None,
    ) -> tuple[NDArray[np.float32], dict[str, Any]]:
        """Start new episodes: every environment, or those in options["reset_mask"]."""
        if seed is None:
            seeds: list[int | None] = [None] * self.num_envs
        elif isinstance(seed, int):
            seeds = [seed + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
        if len(seeds) != self.num_envs:
            raise ValueError(
                f"one seed per environment is needed: {len(seeds)} for {self.num_envs}"
            )
        where = "seed" if isinstance(seed, int) else "seed[{}]"
        seeds = [s if s is None else check_seed(s, where.format(i)) for i, s in enumerate(seeds)]
        mask = np.ones(self.num_envs, dtype=bool)
        if options and options.get("reset_mask") is not None:
            mask = np.asarray(options["reset_mask"])
            if mask.shape != (self.num_envs,) or mask.dtype != np.bool_ or not mask.any():
                raise ValueError(
                    f"options['reset_mask'] must be a bool array of shape ({self.num_envs},) "
                    f"with a True in it, got {mask!r}"
                )
        envs = [int(i) for i in np.flatnonzero(mask)]
        if seed is not None and envs[0] == 0 and seeds[0] is not None:
            self.action_space.seed(seeds[0])
        for i in envs:
            if seeds[i] is not None or self.rngs[i] is None:
                self.rngs[i] = np.random.default_rng(seeds[i])
        self._finished[mask] = False
        infos = self._start(envs)
        return self._obs.copy(), infos

    def step(
        self, actions: Any
    ) -> tuple[
        NDArray[np.float32], NDArray[np.float64], NDArray[np.bool_], NDArray[np.bool_], dict
    ]:
        """Hold each environment's action for frame_skip engine steps, cohort by cohort."""
        if any(p is None for p in self.place):
            raise RuntimeError(NOT_RESET)
        motors = self.motors_for(actions)
        mode = self.autoreset_mode
        if mode == AutoresetMode.DISABLED and self._finished.any():
            raise RuntimeError(STEP_FINISHED.format(envs=np.flatnonzero(self._finished).tolist()))
        resetting = self._finished.copy() if mode == AutoresetMode.NEXT_STEP else None
        n = self.num_envs
        rewards = np.zeros(n)
        terminated, truncated = np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
        infos: dict[str, Any] = {}
        for cohort in list(self.cohorts):
            rows = [r for r, i in enumerate(cohort.members) if cohort.live[r]]
            if resetting is not None:
                rows = [r for r in rows if not resetting[cohort.members[r]]]
            if rows:
                self._advance(cohort, rows, motors, rewards, terminated, truncated)
        self._finished = terminated | truncated
        if resetting is not None and resetting.any():
            infos = self._start([int(i) for i in np.flatnonzero(resetting)])
        for i in range(n):
            if resetting is None or not resetting[i]:
                infos = self._add_info(infos, self._env_info(i), i)
        if mode == AutoresetMode.SAME_STEP and self._finished.any():
            done = [int(i) for i in np.flatnonzero(self._finished)]
            for i in done:
                final = {"final_obs": self._obs[i].copy(), "final_info": self._env_info(i)}
                infos = self._add_info(infos, final, i)
            for i, value in self._start(done, add=False).items():
                infos = self._add_info(infos, value, i)
            self._finished[:] = False
        return self._obs.copy(), rewards, terminated, truncated, infos

    def motors_for(self, actions: Any) -> NDArray[np.float64]:
        """Motor commands (B, 2) for a batch of actions, or a clear error for a bad one."""
        t = self.template
        units = None if t.action_type == "motors" else t.motor_matrix
        shape = self.action_space.shape
        assert shape is not None  # a batched Box or MultiBinary: shaped
        return motor_commands(actions, shape, units)

    def render(self) -> tuple[NDArray[np.uint8], ...] | None:
        """One RGB frame per environment (rgb_array), as the single environment draws it."""
        if self.render_mode is None:
            return None
        from huntgather.envs.view import ArenaView, row_view

        frames = []
        for i, (cohort, row) in enumerate(p for p in self.place if p is not None):
            if self._views[i] is None:
                self._views[i] = ArenaView(self.template.robot)
            path = np.array([pose[row] for pose in cohort.path])
            sim = row_view(cohort.sim, row)
            frames.append(self._views[i].draw(sim, path, cohort.sim.readings[row]))
        return tuple(frames)

    def close_extras(self, **kwargs: Any) -> None:
        """Drop the frame drawers."""
        self._views = [None] * self.num_envs

    # ------------------------------------------------------------------ helpers
    def _start(self, envs: list[int], add: bool = True) -> dict[Any, Any]:
        """New episodes for envs on one new simulator; their reset infos (batched if add)."""
        for i in envs:
            placed = self.place[i]
            if placed is not None:
                cohort, row = placed
                cohort.drop(row)
        self.cohorts = [c for c in self.cohorts if c.live.any()]
        rngs = [g for g in (self.rngs[i] for i in envs) if g is not None]
        assert len(rngs) == len(envs)  # reset gave every environment its generator
        worlds = [self.template.world.populate(g) for g in rngs]
        sim = Simulator(Scene.from_worlds(worlds), self.template.robot, rngs)
        cohort = _Cohort(sim, list(envs), np.ones(len(envs), dtype=bool), [sim.pose.copy()])
        self.cohorts.append(cohort)
        obs = np.clip(sim.sense(), 0.0, 1.0).astype(np.float32)
        for row, i in enumerate(envs):
            self.place[i] = (cohort, row)
            self._obs[i] = obs[row]
        if not add:
            return {i: self._env_info(i) for i in envs}
        infos: dict[str, Any] = {}
        for i in envs:
            infos = self._add_info(infos, self._env_info(i), i)
        return infos

    def _advance(
        self,
        cohort: _Cohort,
        rows: list[int],
        motors: NDArray[np.float64],
        rewards: NDArray[np.float64],
        terminated: NDArray[np.bool_],
        truncated: NDArray[np.bool_],
    ) -> None:
        """One environment step of a cohort's rows; others stand still."""
        sim, t = cohort.sim, self.template
        envs = [cohort.members[r] for r in rows]
        for r in np.flatnonzero(cohort.live):
            if r not in rows:  # an environment about to be reset: it leaves the cohort now
                cohort.drop(int(r))
        m = np.zeros((sim.scene.size, 2))
        m[rows] = motors[envs]
        gathered, collisions = sim.gathered.copy(), sim.collisions.copy()
        before = target_distance(sim) if t.shaping else 0.0
        for step in range(t.frame_skip):
            if sim.done.all() or sim.step_index >= t.max_steps:
                break
            if step > 0:
                sim.sense()
            sim.step(m)
            if self.render_mode is not None:
                cohort.path.append(sim.pose.copy())
        r = (sim.gathered - gathered) - t.collision_penalty * (sim.collisions - collisions)
        if t.shaping:
            r = r + t.shaping * (before - target_distance(sim))
        obs = np.clip(sim.sense(), 0.0, 1.0).astype(np.float32)
        done = sim.done
        self._obs[envs] = obs[rows]
        rewards[envs] = r[rows]
        terminated[envs] = done[rows]
        truncated[envs] = ~done[rows] & (sim.step_index >= t.max_steps)

    def _env_info(self, i: int) -> dict[str, Any]:
        """Environment i's info, as the single environment gives it."""
        placed = self.place[i]
        assert placed is not None  # environment i has been reset
        cohort, row = placed
        return episode_info(cohort.sim, row)
