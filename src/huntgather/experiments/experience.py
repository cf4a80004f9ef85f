"""The §1 claim, measured: how much experience does each way of training a single layer need?

The paper's case for teaching is that supervised learning from a teacher needs far less
experience than learning from reward or evolution. The same single layer (two units, four
sensors) is trained three ways and scored after each stretch of experience in the same unseen
random worlds:

- taught: a demonstrator drives the furnished room while the Perceptron (threshold units) or
  Widrow-Hoff (linear units) rule learns, at the paper's settings; and the tapping
  demonstrator teaches Widrow-Hoff in 30 s rounds (`huntgather.teach.tapping`); experience is the
  simulator steps driven;
- evolved: CMA-ES (the `cma` package) searches the ten weights of threshold units, each
  candidate scored by driving a few training worlds; experience is every step every candidate
  drove;
- reinforced: PPO (stable-baselines3, CPU) with a linear actor, whose deterministic policy is
  the same two threshold units, rewarded for gathering (and, shaped, for closing on a target)
  and penalised for collisions in random worlds; experience is every simulator step of every
  environment. Only when ``huntgather[rl]`` is installed.

The score is targets gathered minus collisions, per minute; the bar to reach is the hand-wired
`paper-fig2`'s score in the same worlds.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import cma
import numpy as np

from huntgather.experiments.base import Progress, Section, quiet, table
from huntgather.experiments.fig5 import ROOM
from huntgather.experiments.taught import evaluate, random_worlds
from huntgather.plots.experience_curves import plot_experience
from huntgather.sim.network import Network
from huntgather.sim.presets import INPUTS, load_controller
from huntgather.sim.robot import DT, load_robot
from huntgather.sim.world import load_world
from huntgather.teach.lesson import teach
from huntgather.teach.settings import TeachingSettings
from huntgather.teach.tapping import (
    LESSON_ETA,
    LESSON_HZ,
    LESSON_ROUNDS,
    TappingDemonstrator,
    taught_blank,
)
from huntgather.teach.teachers import Demonstrator, Teacher

KEY = "experience"
#: Rough seconds it takes here, so that the slowest experiments are started first.
COST = 270
TITLE = "§1 claim — experience needed: taught by demonstration, evolved, reinforced"
PAPER = (
    "The key to the approach is that the robot is trained by a teacher [...] rather than "
    "learning by trial and error: reinforcement learning and genetic algorithms require many "
    "trials, which is slow on a real robot."
)
#: Each taught method: rule, units, eta, initial weights, teacher, learning Hz (None: the
#: settings' `learn_hz`) and teaching rounds (s, None: one round).
TAUGHT = {
    "taught, Perceptron": ("perceptron", "threshold", 0.5, "zero", "demonstrator", None, None),
    "taught, Widrow-Hoff": ("widrow-hoff", "linear", 0.01, "random", "demonstrator", None, None),
    "taught by tapping, Widrow-Hoff": (
        "widrow-hoff",
        "linear",
        LESSON_ETA,
        "random",
        "tapping",
        LESSON_HZ,
        LESSON_ROUNDS,
    ),
}


@dataclass(frozen=True)
class Settings:
    """The budgets of each method and the evaluation worlds."""

    samples: int = 3000
    learn_hz: float = 25.0
    stops: tuple[int, ...] = (250, 500, 1000, 2000, 3000)
    seeds: tuple[int, ...] = (0, 1, 2)
    generations: int = 80
    popsize: int = 12
    sigma0: float = 1.0
    train_worlds: int = 10
    train_seconds: float = 30.0
    first_train_seed: int = 100
    checkpoint_every: int = 8
    ppo_envs: int = 32
    ppo_timesteps: int = 500_000
    ppo_seconds: float = 30.0
    ppo_checkpoint: int = 50_000
    ppo_shaping: float = 1.0
    worlds: int = 50
    world_seconds: float = 60.0
    first_world_seed: int = 9500
    obstacles: int = 6
    targets: int = 3


def score(metrics: dict[str, float]) -> float:
    """Targets gathered minus collisions, per minute."""
    return metrics["gathered_per_minute"] - metrics["collisions_per_minute"]


def network(x: np.ndarray, units: str = "threshold") -> Network:
    """Two units on the four default inputs from ten numbers: weights row by row, then biases."""
    return Network(units, INPUTS, np.reshape(x[:8], (2, 4)), x[8:10], name="evolved")


def evolve(s: Settings, seed: int, score_on) -> list[dict[str, float]]:
    """CMA-ES over the ten weights; the mean's score at every checkpoint, with its experience."""
    rng = np.random.default_rng(seed)
    opts = {
        "popsize": s.popsize,
        "verbose": -9,
        "randn": lambda *shape: rng.standard_normal(shape),
        "seed": np.nan,
    }
    es = cma.CMAEvolutionStrategy(np.zeros(10), s.sigma0, opts)
    worlds = random_worlds(s.obstacles, s.targets)
    train = list(range(s.first_train_seed, s.first_train_seed + s.train_worlds))
    robot = load_robot()
    steps, wall, curve = 0, 0.0, []
    for g in range(1, s.generations + 1):
        t0 = time.perf_counter()
        xs = es.ask()
        scores = evaluate(
            [network(np.asarray(x)) for x in xs], worlds, robot, s.train_seconds, train
        )
        es.tell(xs, [-score(m) for m in scores])
        wall += time.perf_counter() - t0
        steps += s.popsize * len(train) * round(s.train_seconds / DT)
        if g % s.checkpoint_every == 0 or g == s.generations:
            curve.append({"steps": steps, "wall": wall, "score": score_on(network(es.mean))})
    return curve


def reinforce(s: Settings, seed: int, score_on) -> list[dict[str, float]]:
    """PPO with a linear actor; its deterministic policy's score at every checkpoint."""
    from gymnasium.vector import AutoresetMode

    from huntgather.envs.vector import HuntGatherVectorEnv
    from huntgather.experiments.rl import policy_network, train_ppo

    env = HuntGatherVectorEnv(
        s.ppo_envs,
        autoreset_mode=AutoresetMode.SAME_STEP,
        world=random_worlds(s.obstacles, s.targets),
        action_type="units",
        max_seconds=s.ppo_seconds,
        shaping=s.ppo_shaping,
    )
    curve: list[dict[str, float]] = []
    clock = {"wall": 0.0, "since": time.perf_counter()}

    def checkpoint(model, n: int) -> None:
        clock["wall"] += time.perf_counter() - clock["since"]
        sc = score_on(policy_network(model))
        curve.append({"steps": n * env.template.frame_skip, "wall": clock["wall"], "score": sc})
        clock["since"] = time.perf_counter()

    train_ppo(env, s.ppo_timesteps, seed, s.ppo_checkpoint, checkpoint)
    return curve


def rl_available() -> bool:
    """Whether stable-baselines3 (the rl extra) is installed."""
    try:
        import huntgather.experiments.rl  # noqa: F401
    except ImportError:
        return False
    return True


def teach_curve(s: Settings, seed: int, how: tuple, score_many) -> list[dict[str, float]]:
    """One demonstration, its snapshots' scores, and the experience up to each."""
    rule, units, eta, init, teacher, hz, rounds = how
    robot = load_robot({"learning_rate_hz": hz or s.learn_hz})
    guide: Teacher
    if teacher == "tapping":
        blank, guide = taught_blank(units), TappingDemonstrator(robot)
    else:
        blank = Network(units, INPUTS, np.zeros((2, 4)), [0.0, 0.0], name=rule)
        guide = Demonstrator(robot)
    t0 = time.perf_counter()
    session = teach(
        load_world(ROOM),
        robot,
        blank,
        guide,
        TeachingSettings(rule=rule, eta=eta, init=init),
        s.samples,
        seed=seed,
        rounds=rounds,
    )
    wall = time.perf_counter() - t0
    steps_per_sample = (len(session.path) - 1) / max(1, len(session))
    scores = score_many([session.network_at(k) for k in s.stops])
    return [
        {"steps": k * steps_per_sample, "wall": wall * k / len(session), "score": sc}
        for k, sc in zip(s.stops, scores, strict=True)
    ]


def run(
    out_dir: Path, progress: Progress | None = None, settings: Settings = Settings()
) -> Section:
    """Train each way, score every checkpoint in the same worlds, and compare experience."""
    say, s = quiet(progress), settings
    robot, worlds = load_robot(), random_worlds(s.obstacles, s.targets)
    seeds = list(range(s.first_world_seed, s.first_world_seed + s.worlds))

    def score_many(nets: list[Network]) -> list[float]:
        return [score(m) for m in evaluate(nets, worlds, robot, s.world_seconds, seeds)]

    bar = score_many([load_controller("paper-fig2")])[0]
    methods = [*TAUGHT, "evolved, CMA-ES"] + (["reinforced, PPO"] if rl_available() else [])
    curves: dict[str, list[list[dict]]] = {name: [] for name in methods}
    for seed in s.seeds:
        for name, how in TAUGHT.items():
            say(f"{name}, seed {seed}")
            curves[name].append(teach_curve(s, seed, how, score_many))
        say(f"CMA-ES, seed {seed}: {s.generations} generations of {s.popsize}")
        curves["evolved, CMA-ES"].append(evolve(s, seed, lambda n: score_many([n])[0]))
        if "reinforced, PPO" in curves:
            say(f"PPO, seed {seed}: {s.ppo_timesteps} steps in {s.ppo_envs} worlds")
            curves["reinforced, PPO"].append(reinforce(s, seed, lambda n: score_many([n])[0]))
    plot_experience(curves, bar, out_dir / "experience.png")
    return Section(KEY, TITLE, PAPER, *_report(s, curves, bar, seeds))


def _reached(curve: list[dict], bar: float) -> dict | None:
    return next((c for c in curve if c["score"] >= bar), None)


def _report(s: Settings, curves: dict, bar: float, seeds: list[int]):
    rows = []
    for name, runs in curves.items():
        for seed, curve in zip(s.seeds, runs, strict=True):
            hit = _reached(curve, bar)
            best = max(curve, key=lambda c: c["score"])
            rows.append(
                [
                    name,
                    seed,
                    f"{best['score']:.2f}",
                    f"{curve[-1]['steps']:,.0f}",
                    f"{curve[-1]['steps'] * DT / 3600:.2f}",
                    f"{curve[-1]['wall']:.1f}",
                    "not reached" if hit is None else f"{hit['steps']:,.0f}",
                    "—" if hit is None else f"{hit['wall']:.1f}",
                ]
            )
    body = "\n".join(
        [
            f"Scores are gathered minus collisions per minute over {s.worlds} unseen random "
            f"worlds ({s.obstacles} obstacles, {s.targets} targets, seeds {seeds[0]}–"
            f"{seeds[-1]}, {s.world_seconds:.0f} s each). The bar is `paper-fig2`'s score there: "
            f"**{bar:.2f}**. Taught: one demonstration of {s.samples} samples per seed at "
            f"{s.learn_hz:g} Hz (the tapping demonstrator: {LESSON_HZ:g} Hz, in "
            f"{LESSON_ROUNDS:g} s rounds), scored at {', '.join(map(str, s.stops))} samples. "
            "Evolved: CMA-ES "
            f"from zero weights (σ0 = {s.sigma0}), {s.generations} generations of "
            f"{s.popsize} candidates, each scored on {s.train_worlds} training worlds of "
            f"{s.train_seconds:.0f} s; the distribution's mean scored every "
            f"{s.checkpoint_every} generations. Experience counts 10 ms simulator steps; wall "
            "time is this machine's, learning only (scoring checkpoints excluded); driving "
            "hours are what the steps would take a real robot (10 ms each).",
            "",
            table(
                [
                    "method",
                    "seed",
                    "best score",
                    "steps used",
                    "driving hours used",
                    "wall s used",
                    "steps to reach the bar",
                    "wall s to reach the bar",
                ],
                rows,
            ),
            "",
            _summary(curves, bar),
            "",
            _ppo_note(s, curves),
        ]
    )
    metrics = {"bar": bar, "curves": curves}
    return body, ["experience.png"], metrics


def _summary(curves: dict, bar: float) -> str:
    """One sentence per method: its mean best score, the experience it took, and the bar."""
    parts = []
    for name, runs in curves.items():
        bests = [max(curve, key=lambda c: c["score"]) for curve in runs]
        hits = [h for h in (_reached(curve, bar) for curve in runs) if h is not None]
        reached = (
            f"reached the bar in {len(hits)} of {len(runs)} seeds (first after "
            f"{min(h['steps'] for h in hits):,.0f} steps)"
            if hits
            else f"did not reach the bar in any of {len(runs)} seeds"
        )
        parts.append(
            f"{name}: best score {np.mean([b['score'] for b in bests]):.2f} on average, after "
            f"{np.mean([b['steps'] for b in bests]):,.0f} steps; {reached}."
        )
    return "**What the runs show.** " + " ".join(parts)


def _ppo_note(s: Settings, curves: dict) -> str:
    if "reinforced, PPO" not in curves:
        return (
            "Reinforcement learning (PPO) is left out here: stable-baselines3 is not installed "
            "(`pip install 'huntgather[rl]'` brings it, with torch; `make setup` installs it)."
        )
    return (
        f"PPO: {s.ppo_envs} random worlds at a time, episodes of {s.ppo_seconds:.0f} s, one action "
        "every 10 simulator steps, reward = gathered − collisions + "
        f"{s.ppo_shaping:g} × metres closed on the nearest target (potential-based shaping: "
        "without it PPO learns to stand still, which never collides); the linear actor's "
        f"deterministic policy scored every {s.ppo_checkpoint:,} environment steps."
    )
