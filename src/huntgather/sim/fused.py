"""run_batch's fused path: a batch's scene through the rollout kernel, and episodes out.

ControllerBank stacks the batch's networks for the kernels; `fused_episodes` sets up the state,
schedule and logs, runs kernels.rollout and hands back a LazyEpisodes whose episodes are made
from the final state and event log when first looked at. `metric_args` and `episode_from` are
shared with the stepwise path.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from huntgather.kernels import constants as k
from huntgather.kernels import control, rollout
from huntgather.kernels.constants import EVENT_NAMES
from huntgather.kernels.layout import new_state
from huntgather.sim.episode import Episode, metrics_dict
from huntgather.sim.lazy_episodes import LazyEpisodes
from huntgather.sim.network import Network
from huntgather.sim.robot import DT, Robot
from huntgather.sim.scene import Scene
from huntgather.sim.simulator import Event, schedule
from huntgather.sim.world import World

F64 = NDArray[np.float64]
I64 = NDArray[np.int64]
#: What an episode run without recording holds for its logs (empty, shared, read-only).
_NONE1, _NONE2 = np.empty(0), np.empty((0, 0))
_NONE1.flags.writeable = _NONE2.flags.writeable = False


class ControllerBank:
    """Networks for a batch, stacked so that one kernel call serves every robot.

    All networks in a bank share recurrence and shape; weights and unit type may differ.
    """

    def __init__(self, networks: Sequence[Network], robot: Robot) -> None:
        first = networks[0]
        same = all(n is first for n in networks)
        for net in [first] if same else networks:
            if (net.recurrent, net.weights.shape, net.motors.shape) != (
                first.recurrent,
                first.weights.shape,
                first.motors.shape,
            ):
                raise ValueError("every network in a batch must have the same shape and units")
        robot.check_inputs(first.inputs, f"controller {first.name}" if first.name else "")
        self.index = np.array([robot.names.index(n) for n in first.inputs], dtype=np.uint64)
        nets = [first] if same else list(networks)
        b = len(networks)
        self.weights = _stack([n.weights for n in nets], b)
        self.bias = _stack([n.bias for n in nets], b)
        self.motors = _stack([n.motors for n in nets], b)
        self.threshold = np.resize(np.array([n.threshold for n in nets], dtype=bool), b)
        self.recurrent = bool(first.recurrent)
        self.previous = np.zeros(self.bias.shape)
        self.arrays = control.Controllers(
            self.weights, self.bias, self.motors, self.threshold, self.index, self.recurrent
        )

    def act(self, readings: F64) -> tuple[F64, F64]:
        """Unit outputs (B, U) and motor commands (B, 2) for sensor readings (B, S)."""
        return control.act_batch(self.arrays, np.ascontiguousarray(readings), self.previous)


def _stack(arrays: list[F64], b: int) -> F64:
    """Stack per-network arrays into a new, writable array for b networks.

    One array: the batch repeats one network. The kernels are compiled for writable arrays, and a
    read-only one would need a second compilation.
    """
    if len(arrays) == 1:
        return np.repeat(np.asarray(arrays[0], dtype=float)[None], b, axis=0)
    return np.stack(arrays).astype(float, copy=False)


def fused_episodes(
    scene: Scene,
    world_of: Callable[[int], World],
    robot: Robot,
    nets: list[Network],
    steps: int,
    seeds: Sequence[int],
    record: bool,
    cap: int | None = None,
    rows: NDArray[np.intp] | None = None,
) -> LazyEpisodes:
    """Whole episodes of robots in a scene's worlds in the fused kernel, up to `steps` steps.

    Robot i runs in world rows[i] of the scene (default: world i), so a batch of a few layouts
    packs each once; world_of(i) gives robot i's world as a concrete World (for its episode,
    and to run it again). Robots with more events than cap (default: 16 + steps / 64) run
    again with room for them all. The episodes are built when first looked at (see
    lazy_episodes).
    """
    rows = np.arange(scene.size) if rows is None else rows
    bank = ControllerBank(nets, robot)
    body = robot.body_table(DT)
    pose = scene.starts[rows]
    front = np.stack(robot.front(pose), 1)
    st = new_state(pose, scene.targets.on[rows], front, (0, 0))  # coverage: per thread
    rates = [s.rate_hz for s in robot.config.sensors]
    due_sensors = np.ascontiguousarray(np.stack([schedule(steps, r) for r in rates], axis=1))
    any_sensor: NDArray[np.bool_] = np.any(due_sensors, axis=1)
    timing = rollout.Schedule(
        due_sensors, any_sensor, schedule(steps, robot.config.controller_rate_hz)
    )
    b, s, u = len(rows), robot.n_sensors, bank.bias.shape[1]
    rec = rollout.new_record(record, b, steps, s, u)
    cap = 16 + steps // 64 if cap is None else cap
    log = rollout.new_events(b, cap)
    rollout.rollout(
        scene.arrays,
        scene.discs.arrays,
        scene.targets.arrays,
        robot.sensor_table,
        body,
        bank.arrays,
        timing,
        st,
        rec,
        log,
        steps,
        DT,
        rows,
    )
    over: list[int] = np.flatnonzero(log.count > cap).tolist()
    again: dict[int, Episode] = {}
    if over:
        worlds = [world_of(i) for i in over]
        again_scene, again_rows = Scene.distinct(worlds)
        redo = fused_episodes(
            again_scene,
            worlds.__getitem__,
            robot,
            [nets[i] for i in over],
            steps,
            [seeds[i] for i in over],
            record,
            int(log.count.max()),
            again_rows,
        )
        again = dict(zip(over, redo, strict=True))
    end_step = st.si[:, k.END_STEP]
    last = steps if np.any(end_step < 0) else int(end_step.max(initial=0))
    ends = np.where(end_step >= 0, end_step, last)
    wi = scene.arrays.wi
    table: list[tuple[Any, ...]] = []

    def metrics(i: int) -> dict[str, Any]:
        if i in again:
            return again[i].metrics
        if not table:  # every robot's numbers at once, when the first is asked for
            table.extend(metric_args(st.sf, st.si, wi[rows], ends))
        return metrics_dict(*table[i])

    def build(i: int) -> Episode:
        if i in again:
            return again[i]
        end, count = int(ends[i]), int(log.count[i])
        events = [
            Event(round(step * DT, 9), EVENT_NAMES[kind], x, y, index)
            for kind, step, index, (x, y) in zip(
                log.kind[i, :count].tolist(),
                log.step[i, :count].tolist(),
                log.index[i, :count].tolist(),
                log.xy[i, :count].tolist(),
                strict=True,
            )
        ]
        logs: tuple[F64, ...] | None = None
        if record:
            logs = (rec.poses[i, : end + 1], rec.readings[i, :end], rec.outputs[i, :end])
            logs += (rec.motors[i, :end], rec.rest[i, :end])
        return episode_from(world_of(i), metrics(i), end, events, logs, seeds[i], nets[i])

    return LazyEpisodes(b, build, metrics)


def metric_args(sf: F64, si: I64, wi: I64, ends: I64) -> list[tuple[Any, ...]]:
    """`metrics_dict`'s arguments, as Python numbers, for robots whose episodes ended at steps ends.

    ends is (B,); sf and si are their final state rows and wi their worlds' rows (B, ...).

    Taken column by column, which costs about 1.5 µs a robot less than row by row (an evaluation
    of 4096 worlds spends some 50 ms outside the kernels).
    """
    columns = (
        ends * DT,
        si[:, k.GATHERED],
        wi[:, k.W_TARGETS],
        sf[:, k.FIRST_GATHER],
        si[:, k.COLLISIONS],
        sf[:, k.CONTACT],
        sf[:, k.DIST],
        si[:, k.VISITED] / (wi[:, k.W_CELLS_X] * wi[:, k.W_CELLS_Y]),
        sf[:, k.STALL],
    )
    return list(zip(*(c.tolist() for c in columns), strict=True))


def episode_from(
    world: World,
    metrics: dict[str, Any],
    end: int,
    events: list[Event],
    logs: tuple[F64, ...] | None,
    seed: int,
    net: Network,
) -> Episode:
    """An episode that ended at step end.

    logs: poses, readings, outputs, motors and rest times, or None when not recorded.
    """
    if logs is None:
        poses, readings, outputs, motors, rest = _NONE2, _NONE2, _NONE2, _NONE2, _NONE1
    else:
        poses, readings, outputs, motors, rest = (np.array(a) for a in logs)
    return Episode(
        world=world,
        times=np.arange(end + 1, dtype=float) * DT,
        poses=poses,
        readings=readings,
        outputs=outputs,
        motors=motors,
        rest_time=rest,
        events=events,
        metrics=metrics,
        seed=int(seed),
        controller=net.name,
    )
