"""LiveSession's teaching aids: graded input, rounds, undo, who drove, the live score."""

from __future__ import annotations

import threading

import numpy as np
import pytest

import huntgather as hg
from huntgather.evaluate.probes import BALL_GAP
from huntgather.live.score import AS_GOOD, SEEDS, LiveScore, Score, advice, reference_for
from huntgather.live.session import LiveSession
from huntgather.teach.recording import load_recording

ROBOT = hg.load_robot()
INPUTS = ["obstacle_left", "obstacle_right", "target_left", "target_right"]


def arena() -> hg.World:
    return hg.load_world(
        {
            "arena": {"width": 4.0, "height": 4.0},
            "obstacles": [{"shape": "disc", "x": 2.0, "y": 3.0, "radius": 0.3}],
            "targets": [{"x": 3.3, "y": 1.6}],
            "start": {"x": 1.0, "y": 1.0, "heading_deg": 0},
        }
    )


def blank() -> hg.Network:
    return hg.Network("linear", INPUTS, np.zeros((2, 4)), [0.0, 0.0], name="taught")


def session(**kw) -> LiveSession:
    return LiveSession(arena(), ROBOT, kw.pop("network", blank()), "widrow-hoff", 0.05, **kw)


class FakeClock:
    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


def test_graded_input_teaches_and_the_panel_sees_v_beside_zeta():
    s = session()
    for _ in range(20):
        assert s.step(np.array([0.8, 0.3])) is True
    assert s.command == "graded"
    np.testing.assert_array_equal(s.wheels, [0.8, 0.3])
    np.testing.assert_array_equal(s.targets, [0.8, 0.3])
    np.testing.assert_array_equal(s.outputs, [0.8, 0.3])  # what drove the motors
    # The network's own V for the readings now: not the teacher's targets.
    lesson = s.lesson
    expected = lesson.learner.coef_ @ s.readings[lesson.index] + lesson.learner.intercept_
    np.testing.assert_array_equal(s.network_outputs, expected)
    assert not np.allclose(s.network_outputs, s.targets)


def test_wheel_targets_are_clipped_to_the_motor_range():
    s = session()
    s.step(np.array([3.0, -7.0]))
    np.testing.assert_array_equal(s.wheels, [1.0, -1.0])
    np.testing.assert_array_equal(s.lesson.log["zeta"][-1], [1.0, -1.0])


def test_the_path_says_who_drove_each_step():
    s = session(network=hg.load_controller("paper-fig2"), mode="watch")
    s.step(None)
    s.step("forward", takeover=True)
    s.step(np.array([0.5, 0.5]), takeover=True)
    s.step(None)
    assert s.path_drivers == [False, True, False, False, True]
    assert len(s.path_drivers) == len(s.path)
    assert s.driver == "network"


def test_rounds_every_few_seconds_move_the_robot_and_are_counted(tmp_path):
    record = tmp_path / "rounds.jsonl"
    s = session(rounds=0.5, record=record, seed=4)
    for _ in range(120):
        s.step("forward")
    assert s.round == 2  # new rounds at 0.5 s and 1.0 s
    s.new_round()
    assert s.round == 3
    s.close()
    rec = load_recording(record)
    assert rec.round == [0] * 50 + [1] * 50 + [2] * 20


@pytest.mark.parametrize("rounds", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_rounds_are_refused(rounds):
    with pytest.raises(ValueError, match=r"^rounds: expected a finite number >= 0.01"):
        session(rounds=rounds)


def test_undo_withdraws_the_last_seconds_and_their_errors(tmp_path):
    record = tmp_path / "undo.jsonl"
    s = session(record=record)
    for _ in range(100):
        s.step("forward")
    before = s.network
    for _ in range(50):
        s.step("left")
    assert s.undo(0.5) == 50 and s.samples == 100 and len(s.errors) == 100
    np.testing.assert_array_equal(s.network.weights, before.weights)
    s.close()
    rec = load_recording(record)
    assert len(rec) == 100 and rec.undone == 50 and set(rec.command) == {"forward"}


def test_the_live_score_keeps_the_best_and_scores_the_reference_once():
    clock = FakeClock()
    seen: list[str] = []
    merits = iter([(1.0, 0.1), (0.5, 0.0), (0.9, 0.6), (1.2, 0.1)])

    def rates(net: hg.Network) -> tuple[float, float]:
        seen.append(net.name or "")
        return next(merits)

    reference = hg.load_controller("paper-fig2")
    live = LiveScore(ROBOT, reference, every=5.0, clock=clock, rates=rates)
    net = blank()
    assert live.offer(net, 10) is True
    live.wait()
    # paper-fig2 with a ball just ahead: bias 1, each target reading (1 - gap) at weight -1.05
    assert live.reference == Score(1.0, 0.1, 0, 0.0, pytest.approx(1 - 1.05 * (1 - BALL_GAP)))
    assert live.current is not None and live.current.at_a_ball == 0.0  # blank: wheels at 0
    assert live.current is not None and live.current.gathered == 0.5
    assert live.offer(net, 20) is False  # not 5 s yet
    clock.now = 5.0
    assert live.offer(net, 30) is True
    live.wait()
    assert live.best is not None and live.best.samples == 10  # 0.5 - 0 beats 0.9 - 0.6
    clock.now = 10.0
    net.weights[0, 0] = 1.0
    assert live.offer(net, 40) is True
    live.wait()
    assert live.best.samples == 40 and live.best_network is not None
    assert live.best_network.weights[0, 0] == 1.0
    assert seen.count("paper-fig2") == 1 and len(seen) == 4


def test_a_failing_score_shows_its_error_and_stops():
    def rates(net: hg.Network) -> tuple[float, float]:
        raise RuntimeError("no worlds")

    live = LiveScore(ROBOT, hg.load_controller("paper-fig2"), every=0.0, rates=rates)
    assert live.offer(blank(), 1) is True
    live.wait()
    assert live.error == "live score stopped: RuntimeError: no worlds"
    assert live.offer(blank(), 2) is False


def test_the_score_runs_in_the_background_while_the_robot_drives():
    gate = threading.Event()

    def rates(net: hg.Network) -> tuple[float, float]:
        gate.wait(10)
        return 0.4, 0.2

    live = LiveScore(ROBOT, hg.load_controller("paper-fig2"), every=0.0, rates=rates)
    s = session(score=live)
    s.advance(0.05, "forward")
    assert live.busy and s.score == {"reference": "paper-fig2", "busy": True, "samples": 32}
    s.advance(0.05, "forward")  # the session goes on while the score is busy
    assert s.samples == 10
    gate.set()
    live.wait()
    score = s.score
    assert score is not None and score["gathered"] == 0.4 and score["collisions"] == 0.2
    assert score["taught_on"] == 5 and score["best"]["gathered"] == 0.4
    assert score["ref_gathered"] == 0.4  # the fake scores the reference the same


def test_save_best_writes_the_best_weights(tmp_path):
    live = LiveScore(
        ROBOT, hg.load_controller("paper-fig2"), every=0.0, rates=lambda net: (0.3, 0.0)
    )
    s = session(score=live)
    assert s.save_best(tmp_path / "none.yaml") is None
    s.advance(0.02, "forward")
    live.wait()
    path = s.save_best(tmp_path / "best.yaml")
    assert path is not None and hg.load_controller(path).weights.shape == (2, 4)


def test_the_real_score_uses_arenas_apart_from_the_tests_and_the_robots_reference():
    assert SEEDS >= 200_000
    assert reference_for(None) == "paper-fig2" and reference_for("corgi") == "corgi-handwired"
    live = LiveScore(ROBOT, hg.load_controller("paper-fig2"), arenas=4, seconds=5.0)
    assert live.offer(hg.load_controller("paper-fig4b"), 1)
    live.wait()
    assert live.reference is not None and live.current is not None
    assert live.reference.gathered >= 0 and live.current.collisions >= 0


def test_a_robot_with_noisy_sensors_is_taught_without_a_live_score():
    # Its score would need the stepwise engine, which would hold the window for many seconds.
    corgi = hg.load_robot("corgi")
    net = hg.load_controller("corgi-fig7")
    s = LiveSession(arena(), corgi, net, "perceptron", 0.5, score=True)
    assert s.live_score is None and s.score is None
    assert session(score=True).live_score is not None  # the paper's robot keeps its score


def test_a_forked_live_score_keeps_the_best_so_far_and_then_goes_its_own_way():
    results = iter([(1.0, 0.1), (0.5, 0.0), (0.2, 0.0), (0.9, 0.0)])

    def rates(net):
        return next(results)

    live = LiveScore(ROBOT, hg.load_controller("paper-fig2"), every=0.0, rates=rates)
    first = blank()
    assert live.offer(first, 10)
    other = live.fork()  # waits for the running evaluation
    assert other.best == live.best and other.best_network is live.best_network
    assert not other.busy and other.offer(blank(), 20)
    other.wait()
    assert other.current.gathered == 0.2 and live.current.gathered == 0.5  # apart from here
    assert live.offer(blank(), 30)
    live.wait()
    assert live.best.gathered == 0.9 and other.best.gathered == 0.5


def test_the_advice_names_the_one_thing_to_teach_next():
    """Against the reference on the same arenas: rolling on through balls first, then bumping,
    then gathering too little; else as good (at least 90 % of its gathering, at most its
    collisions + 0.05)."""
    share, slack = AS_GOOD
    ref = Score(1.0, 0.10, 0, 0.0, 0.03)

    def says(gathered: float, collisions: float, at_a_ball: float) -> str:
        return advice(Score(gathered, collisions, 50, 0.0, at_a_ball), ref, "paper-fig2")

    rolls = says(0.4, 0.9, 0.43)
    assert rolls.startswith("It rolls on through balls (wheels at 0.43") and "slow down" in rolls
    assert rolls.endswith("stop on it.")
    hinted = advice(Score(0.4, 0.9, 50, 0.0, 0.43), ref, "paper-fig2", suggest_keep_rests=True)
    assert hinted == rolls[:-1] + "; or teach with --keep-rests."
    assert says(0.4, 0.9, 0.05).startswith("It bumps 0.90 times a minute (paper-fig2 0.10)")
    # gathering enough, rolling or not: bumping is what is left to teach
    assert says(0.95, 0.9, 0.43).startswith("It bumps")
    assert says(0.4, 0.1, 0.05).startswith("It gathers 0.40 a minute (paper-fig2 1.00)")
    assert (
        says(share * 1.0, 0.10 + slack, 0.43) == "As good as paper-fig2 on these arenas: save it."
    )
    assert says(share * 1.0 - 0.01, 0.1, 0.05).startswith("It gathers")
    assert says(1.0, 0.10 + slack + 0.01, 0.0).startswith("It bumps")


def test_the_windows_score_gives_its_advice_once_both_are_scored():
    def rates(net: hg.Network) -> tuple[float, float]:
        return (1.0, 0.1) if net.name == "paper-fig2" else (0.2, 0.0)

    live = LiveScore(ROBOT, hg.load_controller("paper-fig2"), every=0.0, rates=rates)
    s = session(score=live)
    assert s.score is not None and "advice" not in s.score
    s.advance(0.05, "forward")
    live.wait()
    # taught to drive forward, it drives on with a ball just ahead (both target readings 1 - gap)
    net = s.network
    ahead = np.abs(net.weights @ [0, 0, 1 - BALL_GAP, 1 - BALL_GAP] + net.bias).max()
    said = (
        f"It rolls on through balls (wheels at {ahead:.2f} of full speed with a ball just "
        "ahead): slow down sooner as you near a ball, and stop on it"
    )
    assert ahead > 0.1 and s.score["advice"] == said + "."  # widrow-hoff: no --keep-rests
    # a least-squares lesson is told of --keep-rests, unless it keeps the rests already
    for options, ending in [({}, "; or teach with --keep-rests."), ({"keep_rests": True}, ".")]:
        ls = LiveSession(arena(), ROBOT, blank(), "least-squares", 1.0, options=options,
                         score=LiveScore(ROBOT, hg.load_controller("paper-fig2"), every=0.0,
                                         rates=rates))  # fmt: skip
        ls.advance(0.05, "forward")
        ls.live_score.wait()
        assert ls.score["advice"].startswith("It rolls on") and ls.score["advice"].endswith(ending)
