"""HuntGather as a Gymnasium environment: the robot's sensors in, motor commands out.

The environment reads the engine's state and steps it; it owns no physics. One environment step
holds the action for `frame_skip` simulator steps of 10 ms (default 10: a 10 Hz controller), and
its reward is what happened over them:

    reward = gathered - collision_penalty * collisions started
             + shaping * (distance to the nearest target before - after)

The last term is off by default (shaping 0). It is potential-based shaping (Ng, Harada and
Russell, 1999) with the distance to the nearest target still there as the potential, so over an
episode it adds only the start distance minus the end distance, and the best policies stay the
best. It gives a learner from reward a signal before its first target is found.

An episode is *terminated* when every target is gathered (worlds whose targets are removed) or at
the first collision in a world that ends on collision, and *truncated* at `max_seconds`. The
environment truncates by itself, so `env.spec.max_episode_steps` is set from `max_seconds` and
`frame_skip` (no `TimeLimit` wrapper is needed or added).
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING, Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.envs.registration import EnvSpec
from numpy.typing import NDArray

from huntgather.config.limits import check, check_array, check_int, check_seed
from huntgather.evaluate.arena import RANDOM_OBSTACLES, RANDOM_TARGETS
from huntgather.sim.network import Network
from huntgather.sim.robot import DT, Robot, load_robot
from huntgather.sim.scene import Scene
from huntgather.sim.simulator import Simulator
from huntgather.sim.world import World, load_world

if TYPE_CHECKING:
    from huntgather.envs.view import ArenaView

#: The default world: a 4 m x 4 m walled arena with the random obstacles and targets that
#: `huntgather eval` places by default (`evaluate.arena`: 6 and 4), placed per episode.
RANDOM_WORLD = {
    "name": "random",
    "arena": {"width": 4.0, "height": 4.0},
    "start": {"x": 0.5, "y": 0.5, "heading_deg": 45},
    "random": {"obstacles": RANDOM_OBSTACLES, "targets": RANDOM_TARGETS},
}
ACTION_TYPES = ("motors", "units")
#: Reward lost for each collision started, unless the environment is given another.
COLLISION_PENALTY = 1.0
BAD_ACTION_SHAPE = "action must have shape {expected}, got {got}"
BAD_ACTION_VALUE = "action must be finite numbers, got {action!r}"
BAD_UNIT_ACTION = "a unit action (MultiBinary) must hold only 0 and 1, got {action!r}"
BAD_ACTION_TYPE = "action_type must be one of {known}, got {got!r}"
NOT_RESET = "call reset() before step()"
NO_RENDER_MODE = "render() needs a render_mode: 'human' or 'rgb_array'"


class HuntGatherEnv(gym.Env):
    """One robot hunting and gathering in a world whose random objects each reset places.

    Args:
        world: a world file, mapping or World (default: a random 4 m arena, 6 obstacles, 4 targets).
        robot: a robot file, mapping or Robot (default: the paper's robot).
        action_type: "motors" (Box [-1, 1] per motor) or "units" (MultiBinary: threshold unit
            outputs, driving the motors through `motor_matrix`).
        motor_matrix: motors x units for action_type "units" (default: one unit per motor).
        frame_skip: simulator steps per environment step.
        max_seconds: time limit of an episode (truncation).
        collision_penalty: reward lost for each collision started.
        shaping: reward per metre closed on the nearest target (potential-based; 0 turns it off).
        render_mode: None, "human" (a pygame window) or "rgb_array".
    """

    # Declared as gymnasium's Env declares it (an instance attribute with a class default).
    metadata: dict[str, Any] = {  # noqa: RUF012
        "render_modes": ["human", "rgb_array"],
        "render_fps": 10,
    }

    def __init__(
        self,
        world: Any = None,
        robot: Any = None,
        action_type: str = "motors",
        motor_matrix: Any = None,
        frame_skip: int = 10,
        max_seconds: float = 60.0,
        collision_penalty: float = COLLISION_PENALTY,
        shaping: float = 0.0,
        render_mode: str | None = None,
    ) -> None:
        if action_type not in ACTION_TYPES:
            raise ValueError(BAD_ACTION_TYPE.format(known=", ".join(ACTION_TYPES), got=action_type))
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be 'human', 'rgb_array' or None, got {render_mode!r}"
            )
        check_int("frame_skip", frame_skip, "frame_skip")  # 2.5 is refused, not truncated
        check("seconds", max_seconds, "max_seconds")
        check("reward", collision_penalty, "collision_penalty")
        check("reward", shaping, "shaping")
        self.world: World = load_world(RANDOM_WORLD if world is None else world)
        self.robot: Robot = robot if isinstance(robot, Robot) else load_robot(robot)
        self.action_type, self.frame_skip = action_type, int(frame_skip)
        self.max_steps = round(max_seconds / DT)
        self.collision_penalty, self.shaping = float(collision_penalty), float(shaping)
        self.render_mode = render_mode
        n = self.robot.n_sensors
        self.observation_space = spaces.Box(0.0, 1.0, shape=(n,), dtype=np.float32)
        if action_type == "motors":
            self.motor_matrix = np.eye(2)
            self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        else:
            m = np.eye(2) if motor_matrix is None else np.asarray(motor_matrix, dtype=float)
            if m.ndim != 2 or m.shape[0] != 2:
                raise ValueError(f"motor_matrix must be 2 x units, got shape {m.shape}")
            self.motor_matrix = check_array("weight", m, "motor_matrix")
            self.action_space = spaces.MultiBinary(m.shape[1])
        self.sim: Simulator | None = None
        self._spec: EnvSpec | None = None
        self._last = np.zeros(self.robot.n_sensors)
        self.path: list[NDArray[np.float64]] = []
        self._renderer: ArenaView | None = None
        self._window = None

    @property
    def episode_steps(self) -> int:
        """Environment steps in an episode that runs to the time limit."""
        return math.ceil(self.max_steps / self.frame_skip)

    @property
    def spec(self) -> EnvSpec | None:
        """The spec gymnasium.make gave, with max_episode_steps this environment's own limit."""
        return self._spec

    @spec.setter
    def spec(self, value: EnvSpec | None) -> None:
        self._spec = None if value is None else with_limit(value, self.episode_steps)

    # ------------------------------------------------------------------- the Env contract
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.float32], dict[str, Any]]:
        """Place the world's random objects from the episode's generator and start again."""
        super().reset(seed=None if seed is None else check_seed(seed))
        concrete = self.world.populate(self.np_random)
        self.sim = Simulator(Scene.from_worlds([concrete]), self.robot, [self.np_random])
        self.path = [self.sim.pose[0].copy()]
        obs = self._observe()
        if self.render_mode == "human":
            self.render()
        return obs, self._info()

    def step(self, action: Any) -> tuple[NDArray[np.float32], float, bool, bool, dict[str, Any]]:
        """Hold the action for frame_skip simulator steps; reward what happened meanwhile."""
        if self.sim is None:
            raise RuntimeError(NOT_RESET)
        motors = self.motors_for(action)
        sim = self.sim
        gathered, collisions = int(sim.gathered[0]), int(sim.collisions[0])
        before = target_distance(sim)[0] if self.shaping else 0.0
        for k in range(self.frame_skip):
            if sim.done[0] or sim.step_index >= self.max_steps:
                break
            if k > 0:
                sim.sense()  # sample-and-hold sensors sample once per simulator step
            sim.step(motors[None, :])
            self.path.append(sim.pose[0].copy())
        reward = (sim.gathered[0] - gathered) - self.collision_penalty * (
            sim.collisions[0] - collisions
        )
        if self.shaping:
            reward += self.shaping * (before - target_distance(sim)[0])
        terminated = bool(sim.done[0])
        truncated = not terminated and sim.step_index >= self.max_steps
        obs = self._observe()
        if self.render_mode == "human":
            self.render()
        return obs, float(reward), terminated, bool(truncated), self._info()

    def motors_for(self, action: Any) -> NDArray[np.float64]:
        """Motor commands (2,) for an action, or a clear error for a bad one."""
        units = None if self.action_type == "motors" else self.motor_matrix
        shape = self.action_space.shape
        assert shape is not None  # a Box or a MultiBinary: shaped
        return motor_commands(action, shape, units)

    def render(self) -> NDArray[np.uint8] | None:
        """An RGB frame (rgb_array) or a window update (human) of the arena as it is now."""
        if self.render_mode is None:
            gym.logger.warn(NO_RENDER_MODE)
            return None
        from huntgather.envs.view import ArenaView

        if self._renderer is None:
            self._renderer = ArenaView(self.robot, human=self.render_mode == "human")
        frame = self._renderer.draw(self.sim, np.array(self.path), self._last)
        if self.render_mode == "rgb_array":
            return frame
        self._renderer.show(self.metadata["render_fps"])
        return None

    def close(self) -> None:
        """Close the window, if one was opened."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # ------------------------------------------------------------------- helpers
    def _observe(self) -> NDArray[np.float32]:
        # Sensed once per simulator step: drawing again (to render) would use up noise draws.
        assert self.sim is not None  # reset made it
        self._last = self.sim.sense()[0].copy()
        return np.clip(self._last, 0.0, 1.0).astype(np.float32)

    def _info(self) -> dict[str, Any]:
        assert self.sim is not None  # reset made it
        return episode_info(self.sim, 0)


def episode_info(sim: Simulator, row: int) -> dict[str, Any]:
    """The info of an environment step: time, gathered and collisions so far, and the pose."""
    return {
        "time": sim.time,
        "gathered": int(sim.gathered[row]),
        "collisions": int(sim.collisions[row]),
        "pose": sim.pose[row].copy(),
    }


def with_limit(spec: EnvSpec, steps: int) -> EnvSpec:
    """A copy of spec whose max_episode_steps is steps."""
    return dataclasses.replace(spec, max_episode_steps=steps)


def motor_commands(
    action: Any, shape: tuple[int, ...], motor_matrix: NDArray[np.float64] | None
) -> NDArray[np.float64]:
    """Motor commands for one action or a batch, or a clear error for a bad one.

    Args:
        action: motor values in [-1, 1] (clipped), or unit outputs: each 0 or 1, as the
            MultiBinary space holds (anything else is refused, not rounded).
        shape: the shape the action space expects.
        motor_matrix: motors x units for unit actions; None when the action is motors already.
    """
    a = np.asarray(action, dtype=float)
    if a.shape != shape:
        raise ValueError(BAD_ACTION_SHAPE.format(expected=shape, got=a.shape))
    if not np.all(np.isfinite(a)):
        raise ValueError(BAD_ACTION_VALUE.format(action=action))
    if motor_matrix is None:
        return np.clip(a, -1.0, 1.0)
    if not np.all((a == 0.0) | (a == 1.0)):
        raise ValueError(BAD_UNIT_ACTION.format(action=action))
    return a @ motor_matrix.T


def target_distance(sim: Simulator) -> NDArray[np.float64]:
    """Distance (m) from each robot's centre to the nearest target still there; 0 if none, (B,)."""
    tx, ty = sim.targets.positions(sim.time, sim.scene.width, sim.scene.height)
    pose = sim.pose
    d = np.hypot(tx - pose[:, :1], ty - pose[:, 1:2])
    d = np.where(sim.present, d, np.inf).min(axis=1, initial=np.inf)
    return np.where(np.isfinite(d), d, 0.0)


def network_policy(network: Network, env: HuntGatherEnv) -> Any:
    """A function obs -> action that drives env with a network (for trying a controller)."""
    names = env.robot.names
    index = [names.index(n) for n in network.inputs]
    state = {"previous": np.zeros(network.n_units)}

    def act(obs: NDArray[np.float32]) -> NDArray[np.float32]:
        out = network.outputs(np.asarray(obs, dtype=float)[index], state["previous"])
        state["previous"] = out
        if env.action_type == "units":
            return (out > 0.5).astype(np.int8)
        return np.clip(network.motor_values(out), -1.0, 1.0).astype(np.float32)

    return act
