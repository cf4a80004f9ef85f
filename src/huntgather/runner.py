"""Autonomous runs: networks drive robots through the engine, and episodes come out.

Two paths share one copy of the physics (huntgather.kernels). The fused path runs whole
episodes of every robot inside one compiled, thread-parallel kernel (kernels.rollout); it is
used whenever it can be. The stepwise path drives the Simulator a step at a time from Python,
and is used for what the fused kernel cannot do: noisy presence sensors (reliability < 1; their
noise comes from each world's numpy Generator) and worlds with ``on_gather: replace`` (new places
come from the world's Python placer). Both give the same episodes, metrics and events.
Set the number of threads with huntgather.kernels.set_threads.
"""

from __future__ import annotations

from collections.abc import MutableSequence, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from huntgather.engine import Event, Simulator, due, schedule
from huntgather.episode import Episode, metrics_dict
from huntgather.kernels import constants as k
from huntgather.kernels import control, rollout
from huntgather.kernels.constants import EVENT_NAMES
from huntgather.kernels.layout import new_state
from huntgather.lazy_episodes import LazyEpisodes
from huntgather.network import Network
from huntgather.robot import DT, Robot
from huntgather.scene import Scene
from huntgather.sensors import frame, sense_scene
from huntgather.world import World

F64 = NDArray[np.float64]
#: What an episode run without recording holds for its logs (empty, shared, read-only).
_NONE1, _NONE2 = np.empty(0), np.empty((0, 0))
_NONE1.flags.writeable = _NONE2.flags.writeable = False


class ControllerBank:
    """Networks for a batch, stacked so that one kernel call serves every robot.

    All networks in a bank share recurrence and shape; weights and unit type may differ.
    """

    def __init__(self, networks: Sequence[Network], robot: Robot) -> None:
        first = networks[0]
        for net in {id(n): n for n in networks}.values():
            if (net.recurrent, net.weights.shape, net.motors.shape) != (
                first.recurrent,
                first.weights.shape,
                first.motors.shape,
            ):
                raise ValueError("every network in a batch must have the same shape and units")
        unknown = [n for n in first.inputs if n not in robot.names]
        if unknown:
            raise ValueError(
                f"controller input {unknown[0]!r} is not a sensor of this robot "
                f"(its sensors: {', '.join(robot.names)})"
            )
        self.index = np.array([robot.names.index(n) for n in first.inputs], dtype=np.int64)
        self.weights = _stack([n.weights for n in networks])
        self.bias = _stack([n.bias for n in networks])
        self.motors = _stack([n.motors for n in networks])
        self.threshold = np.array([n.threshold for n in networks], dtype=bool)
        self.recurrent = bool(first.recurrent)
        self.previous = np.zeros(self.bias.shape)
        self.arrays = control.Controllers(
            self.weights, self.bias, self.motors, self.threshold, self.index, self.recurrent
        )

    def act(self, readings: F64) -> tuple[F64, F64]:
        """Unit outputs (B, U) and motor commands (B, 2) for sensor readings (B, S)."""
        return control.act_batch(self.arrays, np.ascontiguousarray(readings), self.previous)


def _stack(arrays: list[F64]) -> F64:
    """Stack per-network arrays (cheaply when the batch repeats one network) into a new,
    writable array: the kernels are compiled for writable arrays, and a read-only one would
    need a second compilation."""
    if all(a is arrays[0] for a in arrays):
        return np.repeat(np.asarray(arrays[0], dtype=float)[None], len(arrays), axis=0)
    return np.stack(arrays).astype(float, copy=False)


def fusable(worlds: Sequence[World], robot: Robot) -> bool:
    """Whether the fused kernel can run these worlds (else run_batch steps the Simulator)."""
    noisy = bool(np.any(robot.reliability < 1.0))
    return not noisy and not any(w.config.on_gather == "replace" for w in worlds)


def run_batch(
    worlds: Sequence[World],
    robot: Robot,
    controllers: Network | Sequence[Network],
    seconds: float,
    seeds: Sequence[int],
    record: bool = True,
    fused: bool | None = None,
) -> MutableSequence[Episode]:
    """Run one robot per world, each with its own seed, all stepped together.

    World i with seed i gives the same episode whichever other worlds share the batch, and
    whichever path runs it. The result behaves as a list; the fused path's is a LazyEpisodes,
    which builds each Episode when first looked at and gives metrics without building any.

    Args:
        fused: True to require the fused kernel, False to step the Simulator, None (default)
            to use the fused kernel whenever `fusable` allows.
    """
    if len(worlds) != len(seeds):
        raise ValueError("one seed per world is needed")
    nets = [controllers] * len(worlds) if isinstance(controllers, Network) else list(controllers)
    if len(nets) != len(worlds):
        raise ValueError(f"one controller per world is needed: {len(nets)} for {len(worlds)}")
    can = fusable(worlds, robot)
    if fused and not can:
        raise ValueError("noisy sensors and on_gather: replace need the stepwise engine")
    steps = round(seconds / DT)
    if fused is False or not can:
        rngs = [np.random.default_rng(int(s)) for s in seeds]
        concrete = [w.populate(g) for w, g in zip(worlds, rngs, strict=True)]
        return _stepwise(concrete, robot, nets, steps, seeds, record, rngs)
    concrete = [
        w if w.concrete else w.populate(np.random.default_rng(int(s)))
        for w, s in zip(worlds, seeds, strict=True)
    ]
    return _fused(concrete, robot, nets, steps, seeds, record)


def _fused(
    concrete: list[World],
    robot: Robot,
    nets: list[Network],
    steps: int,
    seeds: Sequence[int],
    record: bool,
    cap: int | None = None,
) -> LazyEpisodes:
    """Whole episodes in the fused kernel; robots with more events than cap run again.

    The episodes are built when first looked at (see lazy_episodes).
    """
    scene = Scene.from_worlds(concrete)
    bank = ControllerBank(nets, robot)
    body = robot.body_table(DT)
    pose = scene.starts
    front = np.stack(robot.front(pose), 1)
    st = new_state(pose, scene.targets.on, front, (0, 0))  # coverage: per thread
    rates = [s.rate_hz for s in robot.config.sensors]
    due_sensors = np.ascontiguousarray(np.stack([schedule(steps, r) for r in rates], axis=1))
    timing = rollout.Schedule(
        due_sensors, due_sensors.any(axis=1), schedule(steps, robot.config.controller_rate_hz)
    )
    b, s, u = scene.size, robot.n_sensors, bank.bias.shape[1]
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
    )
    over = np.flatnonzero(log.count > cap)
    again: dict[int, Episode] = {}
    if over.size:
        redo = _fused(
            [concrete[i] for i in over],
            robot,
            [nets[i] for i in over],
            steps,
            [seeds[i] for i in over],
            record,
            int(log.count.max()),
        )
        again = dict(zip(over.tolist(), redo, strict=True))
    end_step = st.si[:, k.END_STEP]
    last = steps if np.any(end_step < 0) else int(end_step.max(initial=0))
    ends = np.where(end_step >= 0, end_step, last)
    wi = scene.arrays.wi

    def metrics(i: int) -> dict[str, Any]:
        if i in again:
            return again[i].metrics
        return _metrics(st.sf[i].tolist(), st.si[i].tolist(), wi[i].tolist(), int(ends[i]))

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
        logs = None
        if record:
            logs = (rec.poses[i, : end + 1], rec.readings[i, :end], rec.outputs[i, :end])
            logs += (rec.motors[i, :end], rec.rest[i, :end])
        return _episode(concrete[i], metrics(i), end, events, logs, seeds[i], nets[i])

    return LazyEpisodes(b, build, metrics)


def _metrics(sf: list[float], si: list[int], wi: list[int], end: int) -> dict[str, Any]:
    """The metrics of a robot whose episode ended at step end, from its final state rows."""
    return metrics_dict(
        end * DT,
        si[k.GATHERED],
        wi[k.W_TARGETS],
        sf[k.FIRST_GATHER],
        si[k.COLLISIONS],
        sf[k.CONTACT],
        sf[k.DIST],
        si[k.VISITED] / (wi[k.W_CELLS_X] * wi[k.W_CELLS_Y]),
        sf[k.STALL],
    )


def _episode(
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
        times=np.arange(end + 1) * DT,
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


def _stepwise(
    concrete: list[World],
    robot: Robot,
    nets: list[Network],
    steps: int,
    seeds: Sequence[int],
    record: bool,
    rngs: list[np.random.Generator],
) -> list[Episode]:
    """Episodes by stepping the Simulator from Python (noise and re-placed targets)."""
    scene = Scene.from_worlds(concrete)
    sim = Simulator(scene, robot, rngs)
    bank = ControllerBank(nets, robot)
    b, s, u = scene.size, robot.n_sensors, bank.bias.shape[1]
    kept = steps if record else 0
    poses, readings = np.empty((kept + 1, b, 3)), np.empty((kept, b, s))
    outputs, motors_log, resting = (
        np.empty((kept, b, u)),
        np.empty((kept, b, 2)),
        np.empty((kept, b)),
    )
    if record:
        poses[0] = sim.pose
    rate = robot.config.controller_rate_hz
    out, motors = np.zeros((b, u)), np.zeros((b, 2))
    last = 0
    for n in range(steps):
        x = sim.sense()
        if due(n, rate):
            out, motors = bank.act(x)
        sim.step(motors)
        last = n + 1
        if record:
            poses[n + 1], readings[n], outputs[n], motors_log[n] = sim.pose, x, out, motors
            resting[n] = sim.rest_time
        if sim.done.all():
            break
    episodes = []
    sf, si, wi = sim.state.sf.tolist(), sim.state.si.tolist(), scene.arrays.wi.tolist()
    for i in range(b):
        end = int(sim.state.si[i, k.END_STEP]) if sim.done[i] else last
        logs = None
        if record:
            logs = (poses[: end + 1, i], readings[:end, i], outputs[:end, i])
            logs += (motors_log[:end, i], resting[:end, i])
        metrics = _metrics(sf[i], si[i], wi[i], end)
        episodes.append(_episode(concrete[i], metrics, end, sim.events[i], logs, seeds[i], nets[i]))
    return episodes


def run(world: World, robot: Robot, controller: Network, seconds: float, seed: int = 0) -> Episode:
    """One autonomous run of a network driving a robot in a world (SPEC public surface)."""
    return run_batch([world], robot, controller, seconds, [seed])[0]


def sense(world: World, robot: Robot, pose: Sequence[float], seed: int = 0) -> F64:
    """Noise-free readings, in the robot's sensor order, for a pose at the world's time 0.

    Random objects, if the world asks for any, are placed from seed.
    """
    concrete = world.populate(np.random.default_rng(seed))
    scene = Scene.from_worlds([concrete])
    where = frame(np.asarray(pose, dtype=float).reshape(1, 3))
    return sense_scene(scene, robot, where, 0.0, scene.targets, scene.targets.on, True)[0]
