"""Teaching by hand: scripted people teach in the window with its defaults; does the robot hunt?

The paper's thesis is that a robot is taught by being driven. Here the frozen scripted people
(`people`) drive the window's teaching session exactly as a person at the window would: every
frame they look at the robot's-eye view, decide, and hold keys or move the stick; the window's
own input code (`live.graded.DriveInput`) turns that into the session's drive, and the session
runs with the window's defaults (`teach.defaults.WINDOW_LESSON`). Ten lessons per device (plain
keys, graded keys, gamepad), each at most five simulated minutes in a random 4 m arena of its
own. Each taught controller (its final weights, and the best the live score kept) is then run
against paper-fig2 on the same unseen worlds of three families (`families`), paired by world.
"As good as paper-fig2" is at least 90 % of its gather rate and at most its collision rate plus
0.05 a minute. The same lessons at the paper's settings (Widrow-Hoff at η 0.01 from small random
weights, every step, no reaction delay) stand beside them, and lessons that demonstrate for two
minutes and then correct: the window in watch mode, the person taking over where the network
goes wrong (`people.Person.take_over`), as the window's "how to teach" card suggests. And the
same people teach a real robot's session, `robot --teach` over the simulated robot board
(`bridge_lessons`), with its defaults and with what it did before it took graded input. The
window's lessons are also re-learned with every sample counting the same (obstacle weight 0),
which is exactly what they teach at that setting, since the robot moves as the person drives.

The lessons run headless for speed (`window_lessons`); `tests/experiments/test_teaching_study.py`
checks that a lesson through the real window loop, under a fixed-step clock, records the same
samples. A lesson that corrects shares its first minutes with the demonstrating lesson of the
same person and seed, and is run on from a copy of it; every taught network is then tested in
one batch of the engine per family, each world laid out once.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from joblib import Parallel, delayed

from huntgather.evaluate.evaluation import FLOOR
from huntgather.evaluate.intervals import confidence_interval
from huntgather.evaluate.probes import BALL_GAP, wheels_at_a_ball
from huntgather.experiments.base import Progress, Section, quiet, table
from huntgather.experiments.bridge_lessons import ROBOT_LESSON, ROBOT_LESSON_BEFORE, bridge_lesson
from huntgather.experiments.families import FAMILIES, TEST_SEEDS, rates, rates_of
from huntgather.experiments.window_lessons import lesson_and_correcting, window_lesson
from huntgather.live.score import AS_GOOD
from huntgather.sim.network import Network
from huntgather.sim.presets import load_controller
from huntgather.sim.robot import load_robot
from huntgather.teach.defaults import WINDOW_LESSON

KEY = "teaching"
COST = 240
TITLE = "Teaching by hand — scripted people in the window, against paper-fig2"
PAPER = (
    "The human trainer drives the robot using the keyboard [...] while the robot records the "
    "sensor-actuator pairs and trains the network. [...] The useful hunting behaviour emerged "
    "after only a short period of training."
)
#: The paper's settings for linear units (§3.2), for the comparison rows.
PAPER_LESSON = {
    "rule": "widrow-hoff", "eta": 0.01, "init": "random", "delay": 0.0, "obstacle_weight": 0.0,
}  # fmt: skip
#: The label of the lessons that demonstrate, then correct, and of their samples re-learned
#: keeping the rests at a ball (what ``replay --keep-rests`` of their recordings gives).
CORRECTING = "window, then correcting"
CORRECTING_RESTS = "window, then correcting, replayed with rests kept"
#: The window's lessons with every sample counting the same (`obstacle_weight` 0).
ALIKE = "window, samples counted alike"
#: The window's lessons keeping the person's rests at a ball (`keep_rests`).
RESTS = "window, rests at a ball kept"
#: The lessons of the coached people (`devices.CoachedGradedKeysPerson`...), theirs alike,
#: and theirs keeping their rests at a ball.
COACHED = "window, coached"
COACHED_ALIKE = "window, coached, samples counted alike"
COACHED_RESTS = "window, coached, rests at a ball kept"
#: The labels of the lessons through the robot link, with its defaults and with its old ones.
ROBOT = "robot --teach"
ROBOT_BEFORE = "robot --teach, before graded input"
#: The lessons of each robot-link label.
ROBOT_LESSONS = {ROBOT: ROBOT_LESSON, ROBOT_BEFORE: ROBOT_LESSON_BEFORE}


@dataclass(frozen=True)
class Settings:
    """Lessons, their length and the test worlds."""

    people: tuple[str, ...] = ("plain-keys", "graded-keys", "gamepad")
    lessons: int = 10
    seconds: float = 300.0
    worlds: int = 200
    families: tuple[str, ...] = FAMILIES
    #: Simulated seconds between live scores in a lesson (the window scores by wall time).
    score_every: float = 30.0
    score_arenas: int = 16
    #: Lessons at the paper's settings, per device.
    paper_lessons: int = 3
    #: Lessons that demonstrate for correct_after simulated seconds, then correct (the window's
    #: watch mode with take-over, `people.Person.take_over`), per person in correcting_people.
    correct_lessons: int = 5
    correct_after: float = 120.0
    correcting_people: tuple[str, ...] = ("graded-keys", "gamepad")
    #: Lessons through the robot link (`robot --teach`'s session, 8 ticks a second, no rounds)
    #: with its defaults, per person, and with what it did before graded input (plain keys).
    robot_lessons: int = 3
    robot_people: tuple[str, ...] = ("plain-keys", "graded-keys", "gamepad")
    robot_before_people: tuple[str, ...] = ("plain-keys",)
    #: Lessons of the coached people, who follow the how-to-teach card and slow down for a
    #: ball from as far as it shows, per person.
    coached_lessons: int = 5
    coached_people: tuple[str, ...] = ("coached-graded-keys", "coached-gamepad")
    #: Processes the lessons are spread over (each lesson is a function of its seed alone).
    jobs: int = 2


def _task(
    s: Settings,
    label: str,
    lesson: dict[str, Any] | None,
    kind: str,
    seed: int,
    after: float | None,
    forks: set[tuple[str, int]],
) -> tuple[dict[str, Any], ...]:
    """The lessons of one task: one, or a window lesson and its correcting twin."""
    if label in ROBOT_LESSONS:
        return (bridge_lesson(kind, seed, s.seconds, ROBOT_LESSONS[label]),)
    if label == "window" and (kind, seed) in forks:
        return lesson_and_correcting(kind, seed, s, s.correct_after)
    return (window_lesson(kind, seed, s, lesson, after),)


def _key(net: Network) -> bytes:
    """What a taught network does: its weights and biases (every lesson's units are alike)."""
    return net.weights.tobytes() + net.bias.tobytes()


def _judge(r: np.ndarray, ref: np.ndarray) -> dict[str, Any]:
    ok = ~np.isnan(r[:, 0]) & ~np.isnan(ref[:, 0])
    g, c = float(r[ok, 0].mean()), float(r[ok, 1].mean())
    g2, c2 = float(ref[ok, 0].mean()), float(ref[ok, 1].mean())
    share, slack = AS_GOOD
    return {"gathered": g, "collisions": c, "good": bool(g >= share * g2 and c <= c2 + slack)}


def run(
    out_dir: Path, progress: Progress | None = None, settings: Settings | None = None
) -> Section:
    """Teach every lesson, test every taught network, and write the table."""
    s, say = settings or Settings(), quiet(progress)
    robot = load_robot()
    seeds = list(range(TEST_SEEDS, TEST_SEEDS + s.worlds))
    ref = {f: rates(load_controller("paper-fig2"), robot, f, seeds) for f in s.families}
    results: dict[str, Any] = {"settings": s.__dict__ | {"families": list(s.families)}}
    results["paper-fig2"] = {
        f: {"gathered": float(np.nanmean(r[:, 0])), "collisions": float(np.nanmean(r[:, 1]))}
        for f, r in ref.items()
    }
    results["paper-fig2"]["wheels_at_a_ball"] = wheels_at_a_ball(
        load_controller("paper-fig2"), robot
    ).tolist()
    # (label, lesson settings, lessons per person, people, seconds before correcting)
    plans = [
        ("window", None, s.lessons, s.people, None),
        (COACHED, None, s.coached_lessons, s.coached_people, None),
        (CORRECTING, None, s.correct_lessons, s.correcting_people, s.correct_after),
        ("paper", PAPER_LESSON, s.paper_lessons, s.people, None),
        (ROBOT, ROBOT_LESSON, s.robot_lessons, s.robot_people, None),
        (ROBOT_BEFORE, ROBOT_LESSON_BEFORE, s.robot_lessons, s.robot_before_people, None),
    ]
    # A lesson that corrects is its demonstrating lesson's start and then more: the two run
    # together (`window_lessons.lesson_and_correcting`) wherever both are planned.
    forks = {
        (kind, seed)
        for kind in s.correcting_people
        for seed in range(1, s.correct_lessons + 1)
        if kind in s.people and seed <= s.lessons
    }
    tasks = [
        (label, lesson, kind, seed, after)
        for label, lesson, count, people, after in plans
        for kind in people
        for seed in range(1, count + 1)
        if not (label == CORRECTING and (kind, seed) in forks)
    ]
    # the longest first (a lesson and its correcting twin, then the window's, then the robot
    # link's at 8 ticks a second), so that the workers finish together
    tasks.sort(key=lambda t: (t[0] in ROBOT_LESSONS) - (t[0] == "window" and t[2:4] in forks))
    say(f"teaching: {len(tasks)} lessons of {s.seconds:g} s, {s.jobs} at a time")
    # the workers end a second after the last lesson, not after joblib's idle 300 s: a process
    # that ends (`reproduce` runs each study in one) waits for them
    pool = Parallel(n_jobs=s.jobs, idle_worker_timeout=1)
    lessons = pool(delayed(_task)(s, *task, forks) for task in tasks)
    taught_by = {}
    for (label, _lesson, kind, seed, _after), out in zip(tasks, lessons, strict=True):
        taught_by[(label, kind, seed)] = out[0]
        if len(out) > 1:
            taught_by[(CORRECTING, kind, seed)] = out[1]
    # the demonstrations again, every sample counting the same (each row after its own)
    # and keeping the person's rests at a ball
    for label, again, field, count, people in [
        ("window", RESTS, "rests", s.lessons, s.people),
        ("window", ALIKE, "alike", s.lessons, s.people),
        (COACHED, COACHED_RESTS, "rests", s.coached_lessons, s.coached_people),
        (COACHED, COACHED_ALIKE, "alike", s.coached_lessons, s.coached_people),
        (CORRECTING, CORRECTING_RESTS, "rests", s.correct_lessons, s.correcting_people),
    ]:
        for kind in people:
            for seed in range(1, count + 1):
                taught = taught_by[(label, kind, seed)]
                taught_by[(again, kind, seed)] = {**taught, "final": taught[field], "best": None}
        at = [plan[0] for plan in plans].index(label) + 1
        plans.insert(at, (again, None, count, people, None))
    # every taught network (final, and the best the live score kept) on the test worlds at once
    tested = [
        (label, kind, seed, which)
        for label, _settings, count, people, _after in plans
        for kind in people
        for seed in range(1, count + 1)
        for which in ("final", "best")
        if taught_by[(label, kind, seed)][which] is not None  # re-learned: no best kept
    ]
    # a network kept twice (a best that is the final, a lesson re-learned as it was) runs once
    unique: dict[bytes, tuple[int, Network]] = {}
    index = []
    for key in tested:
        net = taught_by[key[:3]][key[3]]
        index.append(unique.setdefault(_key(net), (len(unique), net))[0])
    nets = [net for _, net in unique.values()]
    say(f"teaching: {len(nets)} taught networks on {s.worlds} worlds of each family")
    per_family = {f: rates_of(nets, robot, f, seeds) for f in s.families}
    judged = {
        key: {f: _judge(per_family[f][index[i]], ref[f]) for f in s.families}
        for i, key in enumerate(tested)
    }
    rows = []
    for label, _lesson_settings, count, people, _after in plans:
        for kind in people:
            per = []
            for seed in range(1, count + 1):
                taught = taught_by[(label, kind, seed)]
                entry: dict[str, Any] = {
                    "seed": seed, "samples": taught["samples"], "person": taught["person"],
                }  # fmt: skip
                for which in ("final", "best"):
                    net = taught[which]
                    if net is None:
                        continue
                    entry[which] = {
                        "weights": net.weights.tolist(),
                        "bias": net.bias.tolist(),
                        "wheels_at_a_ball": wheels_at_a_ball(net, robot).tolist(),
                        **judged[(label, kind, seed, which)],
                    }
                    entry[which]["good_everywhere"] = all(
                        entry[which][f]["good"] for f in s.families
                    )
                per.append(entry)
            results[f"{label}/{kind}"] = per
            rows.append(_row(label, kind, per, s.families, ref))
    body = _body(s, rows, results)
    return Section(KEY, TITLE, PAPER, body, [], results)


def _row(label, kind, per, families, ref) -> list[str]:
    cells = [label, kind, str(len(per))]
    for f in families:
        g = [e["final"][f]["gathered"] for e in per]
        c = [e["final"][f]["collisions"] for e in per]
        lo, hi = confidence_interval(g) if len(g) > 1 else (g[0], g[0])
        lo = max(lo, FLOOR)
        good = sum(e["final"][f]["good"] for e in per)
        cells.append(f"{np.mean(g):.2f} [{lo:.2f}, {hi:.2f}] / {np.mean(c):.2f} · {good}")
    person = np.mean([[e["person"]["gathered"], e["person"]["collisions"]] for e in per], axis=0)
    cells.append(f"{person[0]:.2f} / {person[1]:.2f}")
    at_ball = np.median([np.abs(e["final"]["wheels_at_a_ball"]).max() for e in per])
    cells.append(f"{at_ball:.2f}")
    cells.append(str(sum(e["final"]["good_everywhere"] for e in per)))
    kept = [e["best"]["good_everywhere"] for e in per if "best" in e]
    cells.append(str(sum(kept)) if kept else "—")
    return cells


def _body(s: Settings, rows: list[list[str]], results: dict[str, Any]) -> str:
    fig2 = results["paper-fig2"]
    ref = ", ".join(
        f"{f} {fig2[f]['gathered']:.2f} / {fig2[f]['collisions']:.2f}" for f in s.families
    )
    fig2_ball = max(abs(w) for w in fig2["wheels_at_a_ball"])
    headers = [
        "settings",
        "person",
        "lessons",
        *(f"{f}: gathered / collisions · good" for f in s.families),
    ]
    headers += [
        "the person while teaching",
        "wheel at a ball ahead",
        "good everywhere (final)",
        "(best kept)",
    ]
    return "\n".join(
        [
            f"Lessons of {s.seconds:g} simulated seconds, rounds as the window's defaults; each "
            f"taught network on {s.worlds} unseen worlds of each family (seeds {TEST_SEEDS}–"
            f"{TEST_SEEDS + s.worlds - 1}), 60 s each, paired with paper-fig2 on the same worlds "
            f"(paper-fig2 gathered / collisions a minute: {ref}). Rates per minute, the mean over "
            "lessons with a 95 % t interval; 'good' counts the lessons as good as paper-fig2. "
            f"'{CORRECTING}': the person demonstrates for {s.correct_after:g} s, then turns "
            "the window to watch mode and holds the take-over key where the network's wheels "
            "differ from theirs by more than 0.5, where it bumps, or where it rolls on through a "
            "ball; the network learns from the demonstration and the take-overs. "
            f"The window counts each sample 1 + {WINDOW_LESSON['obstacle_weight']:g} x its "
            f"highest obstacle reading; '{ALIKE}': the window's lessons with every sample "
            "counting the same (their samples re-learned unweighted, which is exactly those "
            "lessons at obstacle weight 0, since the robot moves as the person drives). "
            f"'{RESTS}': the same samples re-learned with `--keep-rests`: where the person "
            "stood still with a ball within the gather distance, the robot's mean output is "
            "exactly theirs (one linear condition per unit on the least-squares fit). "
            f"'{CORRECTING_RESTS}': the correcting lessons' samples re-learned with "
            "`--keep-rests`, as `huntgather replay REC --keep-rests` re-learns a recording (the "
            "network drove between the take-overs, so this is not the lesson the option would "
            "have taught live). "
            f"'{COACHED}': the graded-keys and gamepad people following the how-to-teach "
            "card, slowing for a ball from 1 m away (0.9 m before they rest) instead of from "
            "0.45 m, and otherwise the same people with the same seeds. "
            f"'{ROBOT}': the same people teach `robot --teach`'s session over the simulated "
            f"robot board, {ROBOT_LESSON['rate_hz']:g} control ticks a second and no rounds, "
            f"with its defaults ({ROBOT_LESSON['rule']}, graded input, a "
            f"{ROBOT_LESSON['delay']:g} s delay); '{ROBOT_BEFORE}': with what it did before "
            "(Widrow-Hoff at η 0.01, plain keys, no delay).",
            "",
            table(headers, rows, "ll" + "r" * (len(headers) - 2)),
            "",
            "Why the taught robots gather less: a ball is gathered only when the robot rests "
            "beside it, both wheels still. 'Wheel at a ball ahead' is the faster wheel's command "
            f"(the median over lessons, of the final weights) with one ball {BALL_GAP:g} m past "
            "the front of the body and nothing else in sight, where a hunting robot must stand "
            f"still: paper-fig2 gives {fig2_ball:.2f}. A taught robot that is still moving there "
            "drives on through the ball; the people rest at every ball, but a single layer of "
            "linear units fitted to how they slow down (a ramp in the last 0.35 m, full speed "
            "before it) cannot be still at the ball and fast far from it at once. Keeping "
            "their rests at a ball makes it still there, at the cost of the fit elsewhere.",
        ]
    )


__all__ = ["KEY", "TITLE", "Settings", "run"]
