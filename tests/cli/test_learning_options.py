"""The learner's options on the command line (`--average`, `--pocket`, `--learning-rate`,
`--power-t`) and teach's `--delay` and `--obstacle-weight`: what they reach, and bad input.

The taught weights are checked against scikit-learn's `SGDRegressor`, fed the recorded samples
one at a time, so a flag that did not reach the learner (or reached it wrongly) shows.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from sklearn.linear_model import SGDRegressor

import huntgather as hg
from huntgather.bridge import SimulatedIO
from huntgather.live.robot_session import RobotSession
from huntgather.live.session import LiveSession
from huntgather.teach.recording import load_recording
from huntgather.teach.scripted import blank_network


def _teach(world: Path, out: Path, *extra: str) -> list[str]:
    return [
        "teach", "--world", str(world), "--teacher", "route", "--rule", "widrow-hoff",
        "--eta", "0.05", "--init", "zero", "--samples", "200", "--try-seconds", "2",
        "--out", str(out), "--no-progress", *extra,
    ]  # fmt: skip


def _sgd(x: np.ndarray, z: np.ndarray, **kw) -> tuple[np.ndarray, np.ndarray]:
    """One SGDRegressor per unit, shown the samples one at a time in order (from zero)."""
    coef, intercept = [], []
    for unit in range(z.shape[1]):
        m = SGDRegressor(loss="squared_error", penalty=None, eta0=0.05, shuffle=False, **kw)
        for k in range(len(x)):
            m.partial_fit(x[k : k + 1], z[k : k + 1, unit])
        coef.append(m.coef_.ravel())
        intercept.append(m.intercept_[0])
    return np.array(coef), np.array(intercept)


@pytest.mark.parametrize(
    ("flags", "sk"),
    [
        (["--average", "1"], {"learning_rate": "constant", "average": True}),
        (["--average", "40"], {"learning_rate": "constant", "average": 40}),
        (
            ["--learning-rate", "invscaling", "--power-t", "0.5"],
            {"learning_rate": "invscaling", "power_t": 0.5},
        ),
    ],
)
def test_teach_learns_with_the_options_given(flags, sk, world_file, tmp_path, cli) -> None:
    out = tmp_path / "out"
    code, _, err = cli(_teach(world_file, out, *flags))
    assert code == 0, err
    (path,) = out.glob("teaching-*.jsonl")
    rec = load_recording(path)
    coef, intercept = _sgd(rec.x, rec.zeta, **sk)
    net = hg.load_controller(out / "controller.yaml")
    np.testing.assert_allclose(net.weights, coef, rtol=0, atol=1e-9)
    np.testing.assert_allclose(net.bias, intercept, rtol=0, atol=1e-9)
    plain = _sgd(rec.x, rec.zeta, learning_rate="constant")[0]
    assert not np.allclose(net.weights, plain)  # the option changed what was learned
    kept = rec.header["notes"]["learning"]
    summary = json.loads((out / "session.json").read_text())["learning"]
    for key in ("average", "learning_rate", "power_t"):
        if key in sk:
            want = sk[key] if key != "average" else int(flags[1])
            assert kept[key] == want and summary[key] == want
    code, stdout, err = cli(["replay", str(path)])
    assert code == 0, err
    assert "equal the recorded final weights exactly" in stdout


def test_teach_takes_the_window_lessons_delay_and_obstacle_weight(world_file, tmp_path, cli):
    out = tmp_path / "ls"
    argv = _teach(world_file, out, "--delay", "0.2", "--obstacle-weight", "5")
    argv[argv.index("widrow-hoff")] = "least-squares"
    del argv[argv.index("--eta") : argv.index("--eta") + 2]
    code, _, err = cli(argv)
    assert code == 0, err
    (path,) = out.glob("teaching-*.jsonl")
    rec = load_recording(path)
    assert rec.header["notes"]["delay"] == 0.2
    assert rec.header["notes"]["learning"]["obstacle_weight"] == 5.0
    summary = json.loads((out / "session.json").read_text())
    assert summary["delay"] == 0.2 and summary["learning"]["obstacle_weight"] == 5.0
    # each target is learned with what was sensed 0.2 s (20 steps) before it: the recorded
    # inputs are the lesson's readings of 20 steps earlier, the first after 20 steps
    assert rec.t[0] == pytest.approx(0.2)
    # weighted least squares over the recorded samples gives the taught weights
    x1 = np.hstack([rec.x, np.ones((len(rec), 1))])
    weight = 1.0 + 5.0 * rec.x[:, :2].max(axis=1)
    a = (x1 * weight[:, None]).T @ x1
    b = (x1 * weight[:, None]).T @ rec.zeta
    exact = np.linalg.lstsq(a, b, rcond=None)[0]
    net = hg.load_controller(out / "controller.yaml")
    np.testing.assert_allclose(net.weights, exact[:4].T, atol=1e-3)
    np.testing.assert_allclose(net.bias, exact[4], atol=1e-3)


BAD = {
    "pocket-widrow-hoff": (["--pocket"], "--pocket is a Perceptron option"),
    "pocket-and-average": (
        ["--rule", "perceptron", "--pocket", "--average", "3"],
        "--pocket and --average",
    ),
    "power-t-alone": (["--power-t", "0.5"], "--power-t is the exponent"),
    "average-zero": (["--average", "0"], "--average: expected a whole number >= 1"),
    "average-half": (["--average", "1.5"], "--average"),
    "power-t-nan": (["--learning-rate", "invscaling", "--power-t", "nan"], "--power-t: expected"),
    "power-t-huge": (
        ["--learning-rate", "invscaling", "--power-t", "1e308"],
        "--power-t: expected",
    ),
    "schedule-typo": (["--learning-rate", "invscalin"], "did you mean 'invscaling'"),
    "least-squares-average": (["--rule", "least-squares", "--average", "2"], "--average is an"),
    "least-squares-rate": (
        ["--rule", "least-squares", "--learning-rate", "normalised"],
        "--learning-rate is an",
    ),
    "delay-nan": (["--delay", "nan"], "--delay: expected"),
    "delay-long": (["--delay", "3"], "--delay: expected"),
    "obstacle-weight-widrow-hoff": (["--obstacle-weight", "5"], "--obstacle-weight is a"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_learner_options_are_one_line(case, world_file, tmp_path, cli) -> None:
    extra, expected = BAD[case]
    argv = _teach(world_file, tmp_path / "out", *extra)
    if "--rule" in extra:  # the later value wins in click; drop the default one and its eta
        i = argv.index("--rule")
        del argv[i : i + 4]
    code, out, err = cli(argv)
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert expected in lines[0]
    assert "Traceback" not in err + out
    assert not (tmp_path / "out").exists()  # refused before anything was written


@pytest.mark.parametrize("command", [["drive"], ["robot", "--teach", "--udp", "x:1"]])
def test_drive_and_robot_refuse_bad_learner_options_in_one_line(command, cli) -> None:
    extra = ["--controller", "paper-fig2"] if command[0] == "robot" else ["--max-seconds", "0.1"]
    code, _, err = cli([*command, *extra, "--no-record", "--rule", "widrow-hoff", "--pocket"])
    assert code == 2
    assert err.strip().splitlines() == [
        "error: --pocket is a Perceptron option; --rule widrow-hoff has none"
    ]


def test_drive_records_the_options_it_learns_with(tmp_path, cli) -> None:
    record = tmp_path / "drive.jsonl"
    argv = ["drive", "--max-seconds", "0.1", "--record", str(record), "--no-score"]
    code, _, err = cli([*argv, "--rule", "perceptron", "--pocket", "--learning-rate", "normalised"])
    assert code == 0, err
    learning = load_recording(record).header["notes"]["learning"]
    assert learning["pocket"] is True and learning["learning_rate"] == "normalised"


def test_the_sessions_learn_with_their_options() -> None:
    """The window's and the robot link's sessions hand the options to their learner."""
    world, robot = hg.load_world("drive-room"), hg.load_robot(None)
    options = {"average": 3, "learning_rate": "invscaling", "power_t": 0.5}
    live = LiveSession(world, robot, blank_network("linear"), "widrow-hoff", 0.05, options=options)
    io = SimulatedIO(world, robot, seed=0)
    link = RobotSession(io, robot, blank_network("linear"), "widrow-hoff", 0.05, options=options)
    live.reset()  # R: the session starts again from its network, with the same options
    for session in (live, link):
        params = session.learning.learner.get_params()
        assert {k: params[k] for k in options} == options
    plain = LiveSession(world, robot, blank_network("linear"), "widrow-hoff", 0.05)
    assert plain.learning.learner.get_params()["average"] is False


def test_replay_relearns_a_recording_with_other_options(world_file, tmp_path, cli) -> None:
    """The demonstrator drives as it would whatever the weights, so replaying its lesson with
    --keep-rests gives exactly the controller that teaching with --keep-rests gives."""
    argv = _teach(world_file, tmp_path / "plain", "--samples", "1500")
    argv[argv.index("route")] = "demonstrator"
    argv[argv.index("widrow-hoff")] = "least-squares"
    del argv[argv.index("--eta") : argv.index("--eta") + 2]
    del argv[argv.index("--samples") : argv.index("--samples") + 2]  # the first, 200
    code, _, err = cli(argv)
    assert code == 0, err
    code, _, err = cli([*[a if a != str(tmp_path / "plain") else str(tmp_path / "kept")
                          for a in argv], "--keep-rests"])  # fmt: skip
    assert code == 0, err
    (plain,) = (tmp_path / "plain").glob("teaching-*.jsonl")
    assert load_recording(plain).header["notes"]["learning"].get("keep_rests") is None
    code, out, err = cli(["replay", str(plain), "--keep-rests", "--out", str(tmp_path / "re")])
    assert code == 0, err
    assert "keep_rests True" in out and "no exactness check" in out
    replayed = hg.load_controller(tmp_path / "re" / "controller.yaml")
    taught = hg.load_controller(tmp_path / "kept" / "controller.yaml")
    np.testing.assert_array_equal(replayed.weights, taught.weights)
    np.testing.assert_array_equal(replayed.bias, taught.bias)
    assert not np.array_equal(
        replayed.bias, hg.load_controller(tmp_path / "plain" / "controller.yaml").bias
    )
    # and a recording taught with it replays exactly, with no option given
    (kept,) = (tmp_path / "kept").glob("teaching-*.jsonl")
    code, out, _ = cli(["replay", str(kept)])
    assert code == 0 and "equal the recorded final weights exactly" in out
    # given as recorded, an option changes nothing: the exactness check is made
    code, out, _ = cli(["replay", str(plain), "--no-keep-rests"])
    assert code == 0 and "equal the recorded final weights exactly" in out
    code, out, _ = cli(["replay", str(kept), "--keep-rests"])
    assert code == 0 and "equal the recorded final weights exactly" in out
    # --no-keep-rests turns the recorded option off: the plain lesson's controller, exactly
    code, out, err = cli(["replay", str(kept), "--no-keep-rests", "--out", str(tmp_path / "off")])
    assert code == 0 and "keep_rests False" in out, err
    off = hg.load_controller(tmp_path / "off" / "controller.yaml")
    plain_taught = hg.load_controller(tmp_path / "plain" / "controller.yaml")
    np.testing.assert_array_equal(off.weights, plain_taught.weights)
    np.testing.assert_array_equal(off.bias, plain_taught.bias)


def test_replay_turns_off_the_recorded_average_and_pocket(world_file, tmp_path, cli) -> None:
    """A lesson taught with --average or --pocket, replayed with --no-average or --no-pocket,
    gives what the same samples teach without it (`replay`'s changes, checked against
    SGDRegressor for the plain Widrow-Hoff)."""
    from huntgather.teach.replay import replay

    assert cli(_teach(world_file, tmp_path / "avg", "--average", "1"))[0] == 0
    (path,) = (tmp_path / "avg").glob("teaching-*.jsonl")
    code, out, err = cli(["replay", str(path), "--no-average", "--out", str(tmp_path / "re")])
    assert code == 0 and "average False" in out, err
    rec = load_recording(path)
    coef, intercept = _sgd(rec.x, rec.zeta, learning_rate="constant")
    replayed = hg.load_controller(tmp_path / "re" / "controller.yaml")
    np.testing.assert_allclose(replayed.weights, coef, atol=1e-9)
    np.testing.assert_allclose(replayed.bias, intercept, atol=1e-9)
    argv = _teach(world_file, tmp_path / "pocket", "--pocket", "--samples", "1500")
    argv[argv.index("widrow-hoff")] = "perceptron"
    argv[argv.index("route")] = "demonstrator"
    argv[argv.index("--eta") + 1] = "0.5"
    del argv[argv.index("--samples") : argv.index("--samples") + 2]  # the first, 200
    code, _, err = cli(argv)
    assert code == 0, err
    (path,) = (tmp_path / "pocket").glob("teaching-*.jsonl")
    code, out, err = cli(["replay", str(path), "--no-pocket", "--out", str(tmp_path / "rp")])
    assert code == 0 and "pocket False" in out, err
    without = replay(load_recording(path), changes={"pocket": False}).network
    replayed = hg.load_controller(tmp_path / "rp" / "controller.yaml")
    np.testing.assert_array_equal(replayed.weights, without.weights)
    assert not np.array_equal(without.weights, replay(load_recording(path)).network.weights)
    code, _, err = cli(["replay", str(path), "--average", "2", "--no-average"])
    assert code == 2 and err.strip() == "error: --average and --no-average: give one"


@pytest.mark.parametrize(
    ("extra", "expected"),
    [
        (["--pocket"], "--pocket is an online rule's option"),
        (["--average", "3"], "--average is an online rule's option"),
        (["--rule", "widrow-hoff", "--pocket"], "--pocket is a Perceptron option"),
        (["--rule", "widrow-hoff", "--keep-rests"], "--keep-rests is a least-squares option"),
        (["--rule", "widrow-hoff", "--obstacle-weight", "3"], "--obstacle-weight is a"),
    ],
)
def test_replay_refuses_options_that_do_not_fit_in_one_line(
    extra, expected, world_file, tmp_path, cli
):
    argv = _teach(world_file, tmp_path / "ls")
    argv[argv.index("widrow-hoff")] = "least-squares"
    del argv[argv.index("--eta") : argv.index("--eta") + 2]
    assert cli(argv)[0] == 0
    (path,) = (tmp_path / "ls").glob("teaching-*.jsonl")
    code, out, err = cli(["replay", str(path), *extra])
    assert code == 2
    (line,) = err.strip().splitlines()
    assert line.startswith("error: ") and expected in line and "Traceback" not in out


def test_replays_changes_are_checked_against_the_rule(world_file, tmp_path, cli) -> None:
    from huntgather.teach.replay import replay

    assert cli(_teach(world_file, tmp_path / "wh"))[0] == 0
    (path,) = (tmp_path / "wh").glob("teaching-*.jsonl")
    rec = load_recording(path)
    averaged = replay(rec, changes={"average": 1}).network
    coef, _ = _sgd(rec.x, rec.zeta, learning_rate="constant", average=True)
    np.testing.assert_allclose(averaged.weights, coef, atol=1e-9)
    for changes, message in [
        ({"pocket": True}, "pocket is a Perceptron option"),
        ({"keep_rests": True}, "keep_rests is a least-squares option"),
        ({"forgetting": 0.9}, "replay changes no 'forgetting'"),
    ]:
        with pytest.raises(ValueError, match=message):
            replay(rec, changes=changes)
