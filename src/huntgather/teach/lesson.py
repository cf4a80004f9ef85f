"""Teaching by demonstration (paper §3.2): a teacher drives, the network learns online.

At each learning step the network sees the sensor inputs, its output V is compared with the
teacher's targets zeta, and the rule updates the weights. The robot moves by the teacher's
command, not the network's: it is driven, not driving. Every sample can be written to a
recording as it happens.
"""

from __future__ import annotations

import os
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from huntgather.config import StartConfig
from huntgather.config.limits import check
from huntgather.sim.network import Network
from huntgather.sim.robot import DT, Robot
from huntgather.sim.scene import Scene
from huntgather.sim.simulator import Event, Simulator, due
from huntgather.sim.world import World
from huntgather.teach.commands import targets_for, targets_from_wheels
from huntgather.teach.online import Learning
from huntgather.teach.settings import TeachingSettings
from huntgather.teach.teachers import Teacher

F64 = NDArray[np.float64]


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
    return World(world.config.model_copy(update={"start": start}), world.source)


class Lesson(Learning):
    """A teaching session in the simulator that advances one 10 ms step at a time.

    `teach` drives it with a scripted teacher; the live window drives it with a person's keys.
    A learning step is taken at settings.learn_hz (None: the robot file's learning_rate_hz;
    both None: every 10 ms step), by `simulator.due`.
    Each `step` moves the robot by the given command (or, with command None, by the network's
    own output: watching, not teaching) and, on learning steps, updates the weights online.
    """

    def __init__(
        self,
        world: World,
        robot: Robot,
        network: Network,
        settings: TeachingSettings,
        seed: int = 0,
        record: str | os.PathLike[str] | None = None,
        notes: dict | None = None,
    ) -> None:
        delay = settings.delay
        self.rng = np.random.default_rng(seed)
        # Gathered targets come back elsewhere, so the teacher always has something to show.
        cfg = world.populate(self.rng).config.model_copy(update={"on_gather": "replace"})
        self.world, self.seed = World(cfg, world.source), seed
        super().__init__(
            robot,
            network,
            settings,
            self.rng,
            record,
            world_json=self.world.config.model_dump(mode="json", by_alias=True),
            seed=seed,
            notes={**(notes or {}), **({"delay": delay} if delay else {})},
        )
        #: Steps between what the teacher saw and what they did (a person's reaction time):
        #: each target is learned with the inputs of that many steps before it.
        self.delay_steps = round(delay / DT)
        self._seen: deque[NDArray[np.float64]] = deque(maxlen=self.delay_steps + 1)
        self.sim = Simulator(Scene.from_worlds([self.world]), robot, [self.rng])
        self.path = [self.sim.pose[0].copy()]
        hz = settings.learn_hz
        self.learn_hz = robot.config.learning_rate_hz if hz is None else hz
        self.previous = np.zeros(network.n_units)
        self.outputs = np.zeros(network.n_units)
        #: The round being taught (`new_round` counts them) and the targets of the last step
        #: taught (None: the network drove it).
        self.round = 0
        self.taught: NDArray[np.float64] | None = None

    def step(self, command: str | NDArray[np.float64] | None, tag: str | None = None) -> bool:
        """Advance 10 ms: teach with a command or graded wheel targets, or let the network drive.

        With None the network drives. A command is one of the robot's teacher commands
        ("forward", "left", ...); graded wheel targets are one number in [-1, 1] per motor,
        turned into unit targets by `targets_from_wheels` and recorded as command "graded".
        Returns whether a learning sample was taken.
        """
        sim = self.sim
        x = sim.sense()[0, self.index]
        inputs = np.concatenate([x, self.previous]) if self.template.recurrent else x
        self._seen.append(inputs)
        learned = False
        if command is None:
            out = self.unit_outputs(inputs)
            self.taught = None
        else:
            wheels = None
            if isinstance(command, str):
                out = targets_for(self.table, command)
            else:
                wheels = np.minimum(np.maximum(np.asarray(command, dtype=float), -1.0), 1.0)
                out = targets_from_wheels(self.template.motors, self.template.threshold, wheels)
                command = "graded"
            self.taught = out
            seen = len(self._seen) == self._seen.maxlen
            if seen and due(sim.step_index, self.learn_hz):
                pose = sim.pose[0].copy()
                shown = self._seen[0]  # what the teacher saw delay_steps ago
                # The counts so far let a dataset give each sample the environment's reward.
                counts = {"gathered": int(sim.gathered[0]), "collisions": int(sim.collisions[0])}
                self.learn(sim.time, pose, shown, command, out, tag, self.round, wheels, counts)
                learned = True
        self.previous = self.outputs = out
        sim.step((self.template.motors @ out)[None])
        self.path.append(sim.pose[0].copy())
        return learned

    def new_round(self) -> None:
        """Put the robot down at a random free pose and scatter the targets anew.

        A person teaching in short rounds does this, so that one session shows the robot
        many places and many approaches, not one loop through the room.
        """
        reach = self.robot.config.body_offset + self.robot.config.body_radius
        x, y = self.world.random_target_position(self.rng, reach + 0.02, [])
        self.sim.put_down(0, (x, y, float(self.rng.uniform(-np.pi, np.pi))))
        self.sim.scatter(0)
        self.round += 1
        self._seen.clear()  # what was seen before the robot was moved does not count

    def hold_still(self) -> None:
        """A step with the motors off and no sample (a person touching no control).

        The readings still count as seen, for the reaction delay.
        """
        sim = self.sim
        x = sim.sense()[0, self.index]
        stop = np.zeros(self.template.n_units)
        self._seen.append(np.concatenate([x, self.previous]) if self.template.recurrent else x)
        self.previous = self.outputs = stop
        self.taught = None
        sim.step(np.zeros((1, len(self.template.motors))))
        self.path.append(sim.pose[0].copy())

    # A lesson undoes by simulated time; Learning.undo, which it overrides, by sample index.
    def undo(self, seconds: float) -> int:  # type: ignore[override]
        """Withdraw the samples of the last `seconds` of simulated time and put the weights back.

        The weights go back to before those samples (`Learning.undo`); the robot stays where it is.
        Returns how many samples were withdrawn.
        """
        if not (np.isfinite(seconds) and seconds >= 0):
            raise ValueError(f"undo: seconds must be a finite number >= 0, got {seconds}")
        # Whole steps, so that "the last second" is the last 100 steps' samples exactly.
        first = self.sim.step_index - round(seconds / DT)
        steps = np.rint(np.asarray(self.log["t"], dtype=float) / DT)
        keep = int(np.searchsorted(steps, first))
        return super().undo(keep, self.sim.time)

    def session(self) -> TeachingSession:
        """Everything shown and learned so far."""
        cols, units = self.template.weights.shape[1], self.template.n_units
        return TeachingSession(
            world=self.world,
            initial=self.initial,
            network=self.network,
            rule=self.rule,
            eta=self.eta,
            seed=self.seed,
            path=np.array(self.path),
            t=np.array(self.log["t"]),
            pose=np.array(self.log["pose"]).reshape(-1, 3),
            x=np.array(self.log["x"]).reshape(-1, cols),
            commands=list(self.log["cmd"]),
            zeta=np.array(self.log["zeta"]).reshape(-1, units),
            v=np.array(self.log["v"]).reshape(-1, units),
            weights=np.array(self.weights),
            bias=np.array(self.bias),
            events=list(self.sim.events[0]),
        )


def teach(
    world: World,
    robot: Robot,
    network: Network,
    teacher: Teacher,
    settings: TeachingSettings,
    samples: int,
    seed: int = 0,
    record: str | os.PathLike[str] | None = None,
    max_seconds: float | None = None,
    tag: str | None = None,
    rounds: float | None = None,
    progress: Callable[[int], None] | None = None,
) -> TeachingSession:
    """Drive the robot with a teacher for `samples` learning updates and learn online.

    Args:
        world: where to teach (random objects are placed from seed).
        robot: the robot driven; its `learning_rate_hz` sets how often a sample is taken,
            unless settings.learn_hz does.
        network: the shape (and, with init "network", the starting weights) to train.
        teacher: picks a command at every step.
        settings: the rule, η, where the weights start and the learning options.
        samples: learning updates to make (fewer if the teacher finishes first).
        seed: seeds the world's random objects, random initial weights and the teacher.
        record: a recording file to write as the session happens (must not exist).
        max_seconds: stop after this much simulated time even if samples remain.
        tag: a label written with every sample (e.g. "retrain").
        rounds: every this many simulated seconds, put the robot down somewhere else and
            scatter the targets (`Lesson.new_round`); None: one round from the start pose.
        progress: called with the number of samples learned so far after each one (a
            progress bar).
    """
    check("samples", samples, "samples")
    if rounds is not None:
        check("seconds", rounds, "rounds")
    lesson = Lesson(
        world,
        robot,
        network,
        settings,
        seed,
        record,
        notes={"teacher": type(teacher).__name__, "samples": samples, "rounds": rounds},
    )
    teacher.reset(lesson.rng)
    limit = np.inf if max_seconds is None else max_seconds
    every = 0 if rounds is None else max(1, round(rounds / DT))
    try:
        while len(lesson) < samples and not teacher.done and not lesson.sim.done[0]:
            if lesson.sim.time >= limit - 1e-9:
                break
            if every and lesson.sim.step_index and lesson.sim.step_index % every == 0:
                lesson.new_round()
            if lesson.step(teacher.command(lesson.sim), tag) and progress is not None:
                progress(len(lesson))
    finally:
        lesson.close()
    return lesson.session()


def session_seconds(session: TeachingSession) -> float:
    """Simulated seconds the session lasted."""
    return (len(session.path) - 1) * DT
