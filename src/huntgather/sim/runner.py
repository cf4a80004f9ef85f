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

import math
from collections.abc import MutableSequence, Sequence

import numpy as np
from numpy.typing import NDArray

from huntgather.config.limits import check, check_array, check_seed
from huntgather.kernels import constants as k
from huntgather.sim.episode import Episode, metrics_dict
from huntgather.sim.fused import ControllerBank, episode_from, fused_episodes, metric_args
from huntgather.sim.lazy_episodes import LazyEpisodes
from huntgather.sim.network import Network
from huntgather.sim.robot import DT, Robot
from huntgather.sim.scene import Scene
from huntgather.sim.sensors import frame, sense_scene
from huntgather.sim.simulator import Simulator, due
from huntgather.sim.world import World

F64 = NDArray[np.float64]
__all__ = ["ControllerBank", "fusable", "run", "run_batch", "run_layouts", "sense"]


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
        worlds: one robot runs in each (a world with random objects is laid out from its seed).
        robot: the robot every run drives.
        controllers: one network for every world, or one per world.
        seconds: simulated seconds of each run (a world may end its run sooner).
        seeds: one per world: its random objects and the noise of its sensors.
        record: keep each episode's logs (poses, readings, outputs, motors), not only its
            metrics and events.
        fused: True to require the fused kernel, False to step the Simulator, None (default)
            to use the fused kernel whenever `fusable` allows.
    """
    if len(worlds) != len(seeds):
        raise ValueError("one seed per world is needed")
    seeds = [check_seed(s, f"seeds[{i}]") for i, s in enumerate(seeds)]
    nets = [controllers] * len(worlds) if isinstance(controllers, Network) else list(controllers)
    if len(nets) != len(worlds):
        raise ValueError(f"one controller per world is needed: {len(nets)} for {len(worlds)}")
    distinct = list({id(w): w for w in worlds}.values())  # batches often repeat a few worlds
    for w in distinct:
        robot.check_fits(w.config.arena.width, w.config.arena.height)
    can = fusable(distinct, robot)
    if fused and not can:
        raise ValueError("noisy sensors and on_gather: replace need the stepwise engine")
    steps = round(seconds / DT)
    if fused is False or not can:
        rngs = [np.random.default_rng(int(s)) for s in seeds]
        concrete = [w.populate(g) for w, g in zip(worlds, rngs, strict=True)]
        return _stepwise(concrete, robot, nets, steps, seeds, record, rngs)
    abstract = {id(w) for w in distinct if not w.concrete}
    concrete = [
        w.populate(np.random.default_rng(int(s))) if id(w) in abstract else w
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
    """Whole episodes of concrete worlds in the fused kernel (see fused.fused_episodes)."""
    scene, rows = Scene.distinct(concrete)
    return fused_episodes(scene, concrete.__getitem__, robot, nets, steps, seeds, record, cap, rows)


def run_layouts(
    world: World,
    placed: NDArray[np.float64],
    robot: Robot,
    controller: Network | Sequence[Network],
    seconds: float,
    seeds: Sequence[int],
) -> LazyEpisodes:
    """run_batch of one random-disc world laid out by seeds, from its layouts' arrays.

    placed (B, n, 3) holds each seed's random discs, then targets (world.random_discs); the
    episodes are those run_batch gives for the same seeds, without recording, but no World
    object is made until an episode is looked at. The robot must be fusable. controller is one
    network for every layout, or one per layout.
    """
    scene = Scene.from_layouts(world, placed)
    nets = [controller] * len(seeds) if isinstance(controller, Network) else list(controller)
    if len(nets) != len(seeds):
        raise ValueError(f"one controller per layout is needed: {len(nets)} for {len(seeds)}")
    return fused_episodes(
        scene, lambda i: world.with_discs(placed[i]), robot, nets, round(seconds / DT), seeds,
        False,
    )  # fmt: skip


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
    ends = np.where(sim.done, sim.state.si[:, k.END_STEP], last)
    table = metric_args(sim.state.sf, sim.state.si, scene.arrays.wi, ends)
    for i in range(b):
        end = int(ends[i])
        logs: tuple[F64, ...] | None = None
        if record:
            logs = (poses[: end + 1, i], readings[:end, i], outputs[:end, i])
            logs += (motors_log[:end, i], resting[:end, i])
        metrics = metrics_dict(*table[i])
        episodes.append(
            episode_from(concrete[i], metrics, end, sim.events[i], logs, seeds[i], nets[i])
        )
    return episodes


def run(world: World, robot: Robot, controller: Network, seconds: float, seed: int = 0) -> Episode:
    """One autonomous run of a network driving a robot in a world (SPEC public surface)."""
    check("seconds", seconds, "seconds")
    check_seed(seed)
    return run_batch([world], robot, controller, seconds, [seed])[0]


def sense(world: World, robot: Robot, pose: Sequence[float], seed: int = 0) -> F64:
    """Noise-free readings, in the robot's sensor order, for a pose at the world's time 0.

    Random objects, if the world asks for any, are placed from seed.
    """
    where = np.asarray(pose, dtype=float).reshape(3)
    check_array("coordinate", where[:2], "pose")
    check("angle", math.degrees(where[2]), "pose[2] (heading, in degrees)")
    concrete = world.populate(np.random.default_rng(check_seed(seed)))
    scene = Scene.from_worlds([concrete])
    where = frame(where.reshape(1, 3))
    readings: F64 = sense_scene(scene, robot, where, 0.0, scene.targets, scene.targets.on, True)[0]
    return readings
