"""Autonomous runs: networks drive robots through the engine, and episodes come out."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from huntgather.engine import Simulator, due
from huntgather.episode import Episode, metrics_dict
from huntgather.network import Network
from huntgather.robot import DT, Robot
from huntgather.scene import Scene
from huntgather.sensors import readings_from_distances, sensor_distances
from huntgather.world import World

F64 = NDArray[np.float64]


class ControllerBank:
    """Networks for a batch, stacked so that one matrix product serves every robot.

    All networks in a bank share recurrence and shape; weights and unit type may differ.
    """

    def __init__(self, networks: Sequence[Network], robot: Robot) -> None:
        first = networks[0]
        for net in networks:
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
        self.index = np.array([robot.names.index(n) for n in first.inputs])
        self.weights = np.stack([n.weights for n in networks])
        self.bias = np.stack([n.bias for n in networks])
        self.motors = np.stack([n.motors for n in networks])
        self.threshold = np.array([n.threshold for n in networks])[:, None]
        self.recurrent = first.recurrent
        self.previous = np.zeros(self.bias.shape)

    def act(self, readings: F64) -> tuple[F64, F64]:
        """Unit outputs (B, U) and motor commands (B, 2) for sensor readings (B, S)."""
        x = readings[:, self.index]
        if self.recurrent:
            x = np.concatenate([x, self.previous], axis=1)
        act = np.einsum("bui,bi->bu", self.weights, x) + self.bias
        out = np.where(self.threshold, (act > 0.0).astype(float), act)
        self.previous = out
        return out, np.einsum("bmu,bu->bm", self.motors, out)


def _generators(seeds: Sequence[int]) -> list[np.random.Generator]:
    return [np.random.default_rng(int(s)) for s in seeds]


def run_batch(
    worlds: Sequence[World],
    robot: Robot,
    controllers: Network | Sequence[Network],
    seconds: float,
    seeds: Sequence[int],
    record: bool = True,
) -> list[Episode]:
    """Run one robot per world, each with its own seed, all stepped together.

    World i with seed i gives the same episode whichever other worlds share the batch.
    """
    if len(worlds) != len(seeds):
        raise ValueError("one seed per world is needed")
    rngs = _generators(seeds)
    concrete = [w.populate(g) for w, g in zip(worlds, rngs, strict=True)]
    nets = [controllers] * len(worlds) if isinstance(controllers, Network) else list(controllers)
    if len(nets) != len(worlds):
        raise ValueError(f"one controller per world is needed: {len(nets)} for {len(worlds)}")
    scene = Scene.from_worlds(concrete)
    sim = Simulator(scene, robot, rngs)
    bank = ControllerBank(nets, robot)
    steps = round(seconds / DT)
    b, s, u = scene.size, robot.n_sensors, bank.bias.shape[1]
    poses = np.empty((steps + 1, b, 3)) if record else None
    readings = np.empty((steps, b, s)) if record else None
    outputs = np.empty((steps, b, u)) if record else None
    motors_log = np.empty((steps, b, 2)) if record else None
    resting = np.empty((steps, b)) if record else None
    if record:
        poses[0] = sim.pose
    rate = robot.config.controller_rate_hz
    out, motors = np.zeros((b, u)), np.zeros((b, 2))
    last = 0
    for k in range(steps):
        x = sim.sense()
        if due(k, rate):
            out, motors = bank.act(x)
        sim.step(motors)
        last = k + 1
        if record:
            poses[k + 1], readings[k], outputs[k], motors_log[k] = sim.pose, x, out, motors
            resting[k] = sim.rest_time
        if sim.done.all():
            break
    coverage = sim.coverage
    episodes = []
    for i in range(b):
        end = last if np.isnan(sim.end_time[i]) else round(sim.end_time[i] / DT)
        dur = end * DT
        metrics = metrics_dict(
            dur,
            sim.gathered[i],
            int(scene.targets.on[i].sum()),
            sim.first_gather[i],
            sim.collisions[i],
            sim.contact_time[i],
            sim.distance[i],
            coverage[i],
            sim.longest_stall[i],
        )
        empty = np.empty((0, 0))
        episodes.append(
            Episode(
                world=concrete[i],
                times=np.arange(end + 1) * DT,
                poses=poses[: end + 1, i].copy() if record else empty,
                readings=readings[:end, i].copy() if record else empty,
                outputs=outputs[:end, i].copy() if record else empty,
                motors=motors_log[:end, i].copy() if record else empty,
                rest_time=resting[:end, i].copy() if record else np.empty(0),
                events=sim.events[i],
                metrics=metrics,
                seed=int(seeds[i]),
                controller=nets[i].name,
            )
        )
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
    dist = sensor_distances(scene, robot, np.asarray(pose, dtype=float).reshape(1, 3))
    return readings_from_distances(robot, dist)[0]
