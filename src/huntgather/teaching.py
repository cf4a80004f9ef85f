"""Teaching by demonstration (paper §3.2): a teacher drives, the network learns online.

At each learning step the network sees the sensor inputs, its output V is compared with the
teacher's targets zeta, and the rule updates the weights. The robot moves by the teacher's
command, not the network's: it is driven, not driving. Every sample can be written to a
recording as it happens.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from huntgather.commands import command_table, targets_for
from huntgather.config import StartConfig
from huntgather.engine import Event, Simulator, due
from huntgather.learning import RULES, Perceptron, WidrowHoff
from huntgather.network import Network
from huntgather.recording import RecordingWriter, make_header
from huntgather.robot import DT, Robot
from huntgather.scene import Scene
from huntgather.teachers import Teacher
from huntgather.world import World

F64 = NDArray[np.float64]
INITS = ("zero", "random", "network")


def learner_for(network: Network, rule: str, eta: float, init: str, rng: np.random.Generator):
    """A learner of the rule's kind, starting from zero, small random or the network's weights."""
    if rule not in RULES:
        raise ValueError(f"unknown rule {rule!r}; known rules: {', '.join(RULES)}")
    if init not in INITS:
        raise ValueError(f"unknown init {init!r}; known: {', '.join(INITS)}")
    units, variant = RULES[rule]
    if network.units != units:
        raise ValueError(f"rule {rule!r} trains {units} units; the network has {network.units}")
    start: str | Network = network if init == "network" else init
    if units == "linear":
        learner = WidrowHoff(eta=eta, init=start, random_state=rng, mask=network.mask)
    else:
        learner = Perceptron(eta=eta, init=start, random_state=rng, mask=network.mask, rule=variant)
    learner.partial_fit(np.zeros((0, network.weights.shape[1])), np.zeros((0, network.n_units)))
    return learner


def input_names(network: Network) -> list[str]:
    """Names of every column of the weights: the sensors, then previous outputs if recurrent."""
    extra = [f"previous_V{i}" for i in range(network.n_units)] if network.recurrent else []
    return [*network.inputs, *extra]


@dataclass
class TeachingSession:
    """What one teaching session showed and what the network learned from it.

    Attributes:
        world: the concrete world taught in.
        initial, network: the network before and after.
        rule, eta, seed: how it was taught.
        path: the axle pose at every simulation step, (steps + 1, 3).
        t, pose: time and pose of every learning sample, (n,) and (n, 3).
        x: the unit inputs of every sample, (n, columns).
        commands: the teacher's command at every sample.
        zeta, v: targets and outputs before each update, (n, units).
        weights, bias: after 0, 1, ..., n updates, (n + 1, units, columns) and (n + 1, units).
        events: collisions and gathers while driven.
    """

    world: World
    initial: Network
    network: Network
    rule: str
    eta: float
    seed: int
    path: F64
    t: F64
    pose: F64
    x: F64
    commands: list[str]
    zeta: F64
    v: F64
    weights: F64
    bias: F64
    events: list[Event] = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.t)

    @property
    def errors(self) -> F64:
        """The error zeta - V of every sample, before its update."""
        return self.zeta - self.v

    def network_at(self, n: int, name: str | None = None) -> Network:
        """The network as it was after n updates: training stopped at sample n."""
        if not 0 <= n <= len(self):
            raise ValueError(f"a session of {len(self)} samples has no sample {n}")
        net = self.network.copy()
        net.weights, net.bias = self.weights[n].copy(), self.bias[n].copy()
        net.name = name or f"{self.network.name or 'taught'}@{n}"
        return net


def with_start(world: World, pose: tuple[float, float, float]) -> World:
    """The same world with another start pose (x, y, heading in radians)."""
    start = StartConfig(x=pose[0], y=pose[1], heading_deg=float(np.degrees(pose[2])))
    return World(world.config.model_copy(update={"start": start}))


def teach(
    world: World,
    robot: Robot,
    network: Network,
    teacher: Teacher,
    rule: str,
    eta: float,
    samples: int,
    seed: int = 0,
    init: str = "zero",
    record: str | os.PathLike[str] | None = None,
    max_seconds: float | None = None,
    tag: str | None = None,
) -> TeachingSession:
    """Drive the robot with a teacher for `samples` learning updates and learn online.

    Args:
        world: where to teach (random objects are placed from seed).
        robot: the robot driven; its `learning_rate_hz` sets how often a sample is taken.
        network: the shape (and, with init="network", the starting weights) to train.
        teacher: picks a command at every step.
        rule: "widrow-hoff" (linear units) or "perceptron" (threshold units).
        eta: learning rate, > 0.
        samples: learning updates to make (fewer if the teacher finishes first).
        seed: seeds the world's random objects, the initial weights and the teacher.
        init: "zero", "random" (small, from the seed) or "network" (continue its weights).
        record: a recording file to write as the session happens (must not exist).
        max_seconds: stop after this much simulated time even if samples remain.
        tag: a label written with every sample (e.g. "retrain").
    """
    if not np.isfinite(eta) or eta <= 0:
        raise ValueError(f"eta must be a finite number > 0, got {eta}")
    if samples < 0:
        raise ValueError(f"samples must be >= 0, got {samples}")
    rng = np.random.default_rng(seed)
    # Gathered targets come back elsewhere, so the teacher always has something to show.
    concrete = World(world.populate(rng).config.model_copy(update={"on_gather": "replace"}))
    learner = learner_for(network, rule, eta, init, rng)
    table = command_table(robot, network.n_units)
    index = np.array([robot.names.index(n) for n in network.inputs])
    sim = Simulator(Scene.from_worlds([concrete]), robot, [rng])
    teacher.reset(rng)
    initial = learner.to_network(network, name=network.name)
    writer = None
    if record is not None:
        header = make_header(
            rule=rule,
            eta=eta,
            inputs=input_names(network),
            units=network.units,
            initial_weights=initial.weights,
            initial_bias=initial.bias,
            mask=network.mask,
            world=concrete.config.model_dump(mode="json", by_alias=True),
            robot=robot.config.model_dump(mode="json"),
            seed=seed,
            notes={
                "teacher": type(teacher).__name__,
                "samples": samples,
                "motors": network.motors.tolist(),
            },
        )
        writer = RecordingWriter(record, header)
    log: dict[str, list] = {k: [] for k in ("t", "pose", "x", "cmd", "zeta", "v", "w", "b")}
    weights, bias = [initial.weights.copy()], [initial.bias.copy()]
    path = [sim.pose[0].copy()]
    previous = np.zeros(network.n_units)
    limit = np.inf if max_seconds is None else max_seconds
    try:
        while len(log["t"]) < samples and not teacher.done and not sim.done[0]:
            if sim.time >= limit - 1e-9:
                break
            x = sim.sense()[0, index]
            cmd = teacher.command(sim)
            zeta = targets_for(table, cmd)
            if due(sim.step_index, robot.config.learning_rate_hz):
                inputs = np.concatenate([x, previous]) if network.recurrent else x
                learner.partial_fit(inputs[None], zeta[None])
                v = zeta - learner.errors_[-1]
                sample = {
                    "t": sim.time,
                    "pose": sim.pose[0].copy(),
                    "x": inputs,
                    "cmd": cmd,
                    "zeta": zeta,
                    "v": v,
                    "w": learner.coef_.copy(),
                    "b": learner.intercept_.copy(),
                }
                for key, value in sample.items():
                    log[key].append(value)
                weights.append(sample["w"])
                bias.append(sample["b"])
                if writer is not None:
                    writer.write(
                        {
                            "i": len(log["t"]) - 1,
                            "t": sample["t"],
                            "pose": sample["pose"],
                            "x": inputs,
                            "command": cmd,
                            "zeta": zeta,
                            "v": v,
                            "w": sample["w"],
                            "b": sample["b"],
                            **({"tag": tag} if tag else {}),
                        }
                    )
            previous = zeta
            sim.step((network.motors @ zeta)[None])
            path.append(sim.pose[0].copy())
    finally:
        if writer is not None:
            writer.close()
    n_cols = network.weights.shape[1]
    return TeachingSession(
        world=concrete,
        initial=initial,
        network=learner.to_network(network, name=network.name),
        rule=rule,
        eta=eta,
        seed=seed,
        path=np.array(path),
        t=np.array(log["t"]),
        pose=np.array(log["pose"]).reshape(-1, 3),
        x=np.array(log["x"]).reshape(-1, n_cols),
        commands=log["cmd"],
        zeta=np.array(log["zeta"]).reshape(-1, network.n_units),
        v=np.array(log["v"]).reshape(-1, network.n_units),
        weights=np.array(weights),
        bias=np.array(bias),
        events=list(sim.events[0]),
    )


def session_seconds(session: TeachingSession) -> float:
    """Simulated seconds the session lasted."""
    return (len(session.path) - 1) * DT
