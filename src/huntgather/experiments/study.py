"""A study the paper could not make: performance against training length, for both rules.

One long demonstration per rule and teaching seed in the furnished room; the weights are frozen
at several sample counts, and every snapshot drives in the same random worlds. A rule with
stability keeps what it learned as training goes on (performance settles); one with only
plasticity swings with whatever it saw last (performance jumps between stop points). The same
runs answer whether a taught controller does as well as the hand-wired `paper-fig2`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from huntgather.experiments.base import Progress, Section, quiet, table
from huntgather.experiments.fig5 import ROOM
from huntgather.experiments.taught import curve_figure, evaluate, random_worlds
from huntgather.sim.network import Network
from huntgather.sim.presets import INPUTS, load_controller
from huntgather.sim.robot import load_robot
from huntgather.sim.world import load_world
from huntgather.teach.lesson import teach
from huntgather.teach.settings import TeachingSettings
from huntgather.teach.tapping import (
    INTENT_BIAS,
    INTENT_WEIGHTS,
    LESSON_ETA,
    LESSON_HZ,
    LESSON_ROUNDS,
    TappingDemonstrator,
    default_intent,
    taught_blank,
)
from huntgather.teach.teachers import Demonstrator

KEY = "study"
#: Rough seconds it takes here, so that the slowest experiments are started first.
COST = 200
TITLE = "Study — training length, where training stops, and taught against hand-wired"
PAPER = (
    "[Widrow-Hoff:] In the act of learning about the new region the changes made for the "
    "previous region are corrupted. This feature of machine learning is sometimes described as "
    "the stability-plasticity dilemma. [...] [CORGI, Perceptron:] The experiment also showed "
    "that aspects of the robot behaviour could be improved with additional training, without "
    "degrading the performance of other aspects of behaviour. This demonstrates that the "
    "Perceptron Learning Algorithm has both stability and plasticity when applied to the robot "
    "behaviour control problem."
)
RULES: dict[str, dict[str, Any]] = {
    "widrow-hoff": {"units": "linear", "eta": 0.01, "init": "random"},
    "perceptron": {"units": "threshold", "eta": 0.5, "init": "zero"},
}


@dataclass(frozen=True)
class Settings:
    """Demonstrations, stop points and the evaluation worlds."""

    samples: int = 3000
    learn_hz: float = 25.0
    teaching_seeds: tuple[int, ...] = (0, 1)
    stops: tuple[int, ...] = (250, 500, 1000, 1500, 2000, 3000)
    worlds: int = 50
    world_seconds: float = 45.0
    first_world_seed: int = 8000
    #: The taught-against-hand-wired comparison: the snapshot at `compare_at` samples.
    compare_at: int = 3000
    compare_worlds: int = 100
    compare_seconds: float = 60.0
    compare_first_seed: int = 9000
    obstacles: int = 6
    targets: int = 3
    #: The tapping demonstrator's lessons: one Widrow-Hoff pass over `samples` pairs each.
    tapping_seeds: tuple[int, ...] = tuple(range(16))
    tapping_hz: float = LESSON_HZ
    tapping_eta: float = LESSON_ETA
    tapping_rounds: float = LESSON_ROUNDS


def run(
    out_dir: Path, progress: Progress | None = None, settings: Settings = Settings()
) -> Section:
    """Teach, snapshot, evaluate every snapshot, and compare with the hand-wired presets."""
    say, s = quiet(progress), settings
    robot, teaching_robot = load_robot(), load_robot({"learning_rate_hz": s.learn_hz})
    room, worlds = load_world(ROOM), random_worlds(s.obstacles, s.targets)
    snapshots: dict[tuple[str, int], list[Network]] = {}
    for rule, cfg in RULES.items():
        for seed in s.teaching_seeds:
            say(f"{rule}: demonstration {seed} ({s.samples} samples)")
            blank = Network(cfg["units"], INPUTS, np.zeros((2, 4)), [0.0, 0.0], name=rule)
            session = teach(
                room,
                teaching_robot,
                blank,
                Demonstrator(teaching_robot),
                TeachingSettings(rule=rule, eta=cfg["eta"], init=cfg["init"]),
                s.samples,
                seed=seed,
            )
            snapshots[rule, seed] = [session.network_at(k) for k in s.stops]
    say(f"{sum(map(len, snapshots.values()))} snapshots in {s.worlds} random worlds")
    seeds = list(range(s.first_world_seed, s.first_world_seed + s.worlds))
    flat = [net for nets in snapshots.values() for net in nets]
    scores = evaluate(flat, worlds, robot, s.world_seconds, seeds)
    per: dict[tuple[str, int], list[dict]] = {}
    for i, key in enumerate(snapshots):
        per[key] = scores[i * len(s.stops) : (i + 1) * len(s.stops)]
    say(f"taught against hand-wired in {s.compare_worlds} unseen worlds")
    k = s.stops.index(s.compare_at)
    contenders = {
        f"taught {rule} (demonstration {seed})": snapshots[rule, seed][k]
        for rule, seed in snapshots
    }
    tapped = _tapping_lessons(s, room, say)
    contenders |= {f"tapping {seed}": net for seed, net in tapped.items()}
    contenders["tapping intent"] = default_intent()
    contenders |= {p: load_controller(p) for p in ("paper-fig2", "paper-fig4b")}
    cseeds = list(range(s.compare_first_seed, s.compare_first_seed + s.compare_worlds))
    compared = dict(
        zip(
            contenders,
            evaluate(list(contenders.values()), worlds, robot, s.compare_seconds, cseeds),
            strict=True,
        )
    )
    _figures(s, per, out_dir)
    return Section(KEY, TITLE, PAPER, *_report(s, per, compared, seeds, cseeds, tapped))


def _tapping_lessons(s: Settings, room, say) -> dict[int, Network]:
    """One lesson per seed by the tapping demonstrator, in rounds; the networks at the end."""
    robot = load_robot({"learning_rate_hz": s.tapping_hz})
    out = {}
    for seed in s.tapping_seeds:
        say(f"tapping demonstrator: lesson {seed} ({s.samples} samples)")
        session = teach(
            room,
            robot,
            taught_blank(),
            TappingDemonstrator(robot),
            TeachingSettings(rule="widrow-hoff", eta=s.tapping_eta, init="random"),
            s.samples,
            seed=seed,
            rounds=s.tapping_rounds,
        )
        out[seed] = session.network
    return out


def _shortfall(nets: dict[int, Network], good: set[int]) -> str:
    """Why the lessons that fall short do: each unit's target weight against its bias."""
    short = [seed for seed in nets if seed not in good]
    if not short:
        return ""
    ratios = "; ".join(
        f"lesson {seed}: {-nets[seed].weights[0, 2] / nets[seed].bias[0]:.2f} left, "
        f"{-nets[seed].weights[1, 3] / nets[seed].bias[1]:.2f} right"
        for seed in short
    )
    return (
        " A unit's output reaches 0 in front of a ball only if its target weight is at least "
        "its bias, and the robot is at rest only when both outputs are about 0 (the intent: "
        f"{-INTENT_WEIGHTS[0][2] / INTENT_BIAS[0]:.2f}). In the lessons that fall short that "
        f"ratio is {ratios}."
    )


def _figures(s: Settings, per: dict, out_dir: Path) -> None:
    for metric, name in (
        ("collisions_per_minute", "collisions"),
        ("gathered_per_minute", "gathered"),
    ):
        series = {
            f"{rule}, demonstration {seed}": [sc[metric] for sc in scores]
            for (rule, seed), scores in per.items()
        }
        curve_figure(
            list(s.stops),
            series,
            metric.replace("_", " "),
            out_dir / f"study_{name}.png",
            f"{metric.replace('_', ' ')} against training length (mean of {s.worlds} worlds)",
        )


def _swing(values: list[float], stops: tuple[int, ...], after: int = 1000) -> float:
    """Mean absolute change between successive stop points from `after` samples on."""
    late = [v for v, k in zip(values, stops, strict=True) if k >= after]
    return float(np.mean(np.abs(np.diff(late)))) if len(late) > 1 else 0.0


def _report(
    s: Settings,
    per: dict,
    compared: dict,
    seeds: list[int],
    cseeds: list[int],
    nets: dict[int, Network],
):
    rows: list[list[str]] = []
    metrics: dict[str, Any] = {"stops": list(s.stops), "curves": {}, "compare": compared}
    for (rule, seed), scores in per.items():
        coll = [sc["collisions_per_minute"] for sc in scores]
        gath = [sc["gathered_per_minute"] for sc in scores]
        rows.append(
            [
                f"{rule}, demonstration {seed}",
                " → ".join(f"{c:.2f}" for c in coll),
                " → ".join(f"{g:.2f}" for g in gath),
                f"{_swing(coll, s.stops):.2f}",
                f"{_swing(gath, s.stops):.2f}",
            ]
        )
        metrics["curves"][f"{rule}/{seed}"] = {
            "collisions_per_minute": coll,
            "gathered_per_minute": gath,
        }
    swings = {
        rule: np.mean(
            [
                _swing([sc["collisions_per_minute"] for sc in per[r, sd]], s.stops)
                for r, sd in per
                if r == rule
            ]
        )
        for rule in RULES
    }
    metrics["collision_swing"] = {k: float(v) for k, v in swings.items()}
    best = compared["paper-fig2"]

    def as_good(sc: dict) -> bool:
        return (
            sc["gathered_per_minute"] >= best["gathered_per_minute"]
            and sc["collisions_per_minute"] <= best["collisions_per_minute"]
        )

    tapped = {k: v for k, v in compared.items() if k.startswith("tapping ") and k[8:].isdigit()}
    shown = {k: v for k, v in compared.items() if k not in tapped}
    mean_tapped = {
        key: float(np.mean([sc[key] for sc in tapped.values()]))
        for key in ("gathered_per_minute", "collisions_per_minute", "coverage")
    }
    label = f"taught by tapping, Widrow-Hoff (mean of {len(tapped)} lessons)"
    shown = {label: mean_tapped, **shown}
    crow = [
        [
            name,
            f"{sc['gathered_per_minute']:.2f}",
            f"{sc['collisions_per_minute']:.2f}",
            f"{sc['coverage']:.1%}",
            "yes" if as_good(sc) else "no",
        ]
        for name, sc in shown.items()
    ]
    good = [int(k[8:]) for k, sc in tapped.items() if as_good(sc)]
    gath = [sc["gathered_per_minute"] for sc in tapped.values()]
    coll = [sc["collisions_per_minute"] for sc in tapped.values()]
    metrics["tapping"] = {
        "lessons": {k[8:]: v for k, v in tapped.items()},
        "as_good_as_paper_fig2": good,
        "mean": mean_tapped,
    }
    tapping_text = (
        f"**Taught by the tapping demonstrator** (`huntgather.teach.tapping`): {len(tapped)} "
        f"lessons in the furnished room, seeds {min(s.tapping_seeds)}–{max(s.tapping_seeds)}, each "
        f"{s.samples} pairs at {s.tapping_hz:g} Hz ({s.samples / s.tapping_hz / 60:.0f} minutes) "
        f"in rounds of {s.tapping_rounds:g} s (the robot put down elsewhere and the balls "
        f"scattered again), one Widrow-Hoff pass at η = {s.tapping_eta:g} from small random "
        "weights, on linear units with the uncrossed target connections of Fig 2a and all "
        f"obstacle connections. **{len(good)} of {len(tapped)}** lessons give a controller as "
        f"good as paper-fig2 on these worlds (gathered {min(gath):.2f}–{max(gath):.2f} a "
        f"minute against {best['gathered_per_minute']:.2f}; collisions {min(coll):.2f}–"
        f"{max(coll):.2f} against {best['collisions_per_minute']:.2f}). The demonstrator means "
        "graded wheel speeds (the 'tapping intent' row, driving itself) and gets them by tapping "
        "the four keys, so its keys average to a rule of the readings that one layer can learn. "
        "The keyboard demonstrator's turns and stops are not such a rule, and what the paper's "
        "settings learn from it falls short." + _shortfall(nets, set(good))
    )
    body = "\n".join(
        [
            f"For each rule, {len(s.teaching_seeds)} demonstrations of {s.samples} samples "
            f"({s.learn_hz:g} Hz) by the demonstrator in the furnished room; Widrow-Hoff at η = "
            f"{RULES['widrow-hoff']['eta']} from small random weights on linear units, "
            f"Perceptron at η = {RULES['perceptron']['eta']} from zero on threshold units, all "
            f"four sensors. Snapshots at {', '.join(map(str, s.stops))} samples each drove "
            f"{s.world_seconds:.0f} s in the same {s.worlds} random worlds ({s.obstacles} "
            f"obstacles, {s.targets} targets, seeds {seeds[0]}–{seeds[-1]}).",
            "",
            table(
                [
                    "rule",
                    "collisions/min at each stop point",
                    "gathered/min at each stop point",
                    "swing in collisions/min",
                    "swing in gathered/min",
                ],
                rows,
            ),
            "",
            "'Swing' is the mean absolute change between successive stop points from 1000 "
            "samples on: how much the behaviour still depends on where training stops once "
            "something has been learned. Mean collision swing: Widrow-Hoff "
            f"{swings['widrow-hoff']:.2f}, Perceptron {swings['perceptron']:.2f} a minute.",
            "",
            f"**Taught against hand-wired**, the {s.compare_at}-sample snapshots and two presets "
            f"in {len(cseeds)} unseen random worlds (seeds {cseeds[0]}–{cseeds[-1]}, "
            f"{s.compare_seconds:.0f} s each); 'as good as paper-fig2' needs at least its gather "
            "rate and at most its collision rate:",
            "",
            table(
                [
                    "controller",
                    "gathered/min",
                    "collisions/min",
                    "coverage",
                    "as good as paper-fig2",
                ],
                crow,
            ),
            "",
            tapping_text,
        ]
    )
    return body, [f"study_{n}.png" for n in ("collisions", "gathered")], metrics
