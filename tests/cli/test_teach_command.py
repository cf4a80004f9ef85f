"""The command line's teach and replay: files written, exact replay, one-line errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import huntgather as hg
from huntgather.cli import main
from huntgather.teach.recording import load_recording


def _teach(world: Path, out: Path, *extra: str) -> list[str]:
    return [
        "teach",
        "--world",
        str(world),
        "--samples",
        "150",
        "--try-seconds",
        "5",
        "--out",
        str(out),
        *extra,
    ]


@pytest.fixture(scope="module")
def taught(world_file, tmp_path_factory) -> Path:
    """One tiny route-taught session, shared by the tests that read its files."""
    out = tmp_path_factory.mktemp("taught")
    argv = _teach(world_file, out, "--teacher", "route", "--rule", "widrow-hoff", "--eta", "0.05")
    with pytest.raises(SystemExit) as stop:
        main(argv)
    assert stop.value.code in (0, None)
    return out


def test_teach_writes_a_controller_that_loads_and_learned(taught) -> None:
    net = hg.load_controller(taught / "controller.yaml")
    assert net.units == "linear"
    assert net.weights.shape == (2, 4)
    assert np.any(net.weights != 0) or np.any(net.bias != 0)


def test_teach_writes_a_recording_figure_and_summary(taught) -> None:
    (recording,) = taught.glob("teaching-*.jsonl")
    rec = load_recording(recording)
    assert len(rec) == 150 and rec.complete
    assert rec.header["rule"] == "widrow-hoff" and rec.header["eta"] == 0.05
    png = (taught / "teaching.png").read_bytes()
    assert png[:4] == b"\x89PNG" and len(png) > 20_000
    summary = json.loads((taught / "session.json").read_text())
    assert summary["taught"]["samples"] == 150
    assert summary["taught"]["seconds"] == pytest.approx(1.5)
    assert {"gathered", "collisions"} <= set(summary["taught"])
    assert summary["trained"]["metrics"]["seconds"] == pytest.approx(5.0)
    assert summary["files"]["recording"] == str(recording)
    net = hg.load_controller(taught / "controller.yaml")
    w_last, b_last = rec.weights_at(len(rec))
    assert np.allclose(net.weights, w_last) and np.allclose(net.bias, b_last)


def test_replay_with_recorded_rule_is_exact(taught, tmp_path, cli) -> None:
    (recording,) = taught.glob("teaching-*.jsonl")
    code, out, err = cli(["replay", str(recording), "--out", str(tmp_path)])
    assert code == 0, err
    assert "equal the recorded final weights exactly" in out
    assert (tmp_path / "learning.png").stat().st_size > 10_000
    replayed = hg.load_controller(tmp_path / "controller.yaml")
    original = hg.load_controller(taught / "controller.yaml")
    assert np.array_equal(replayed.weights, original.weights)


def test_replay_several_passes_skips_the_check_and_says_so(taught, cli) -> None:
    (recording,) = taught.glob("teaching-*.jsonl")
    code, out, _ = cli(["replay", str(recording), "--passes", "3"])
    assert code == 0
    assert "3 passes" in out and "no exactness check" in out


def test_replay_with_another_eta_skips_the_check(taught, cli) -> None:
    (recording,) = taught.glob("teaching-*.jsonl")
    code, out, _ = cli(["replay", str(recording), "--eta", "0.01"])
    assert code == 0
    assert "no exactness check" in out


def test_teach_perceptron_with_demonstrator_and_learning_rate(world_file, tmp_path, cli):
    record = tmp_path / "session.jsonl"
    argv = _teach(
        world_file, tmp_path, "--rule", "perceptron", "--learn-hz", "8", "--record", str(record)
    )
    argv[argv.index("--samples") + 1] = "20"
    code, _, err = cli(argv)
    assert code == 0, err
    rec = load_recording(record)
    assert len(rec) == 20 and rec.header["units"] == "threshold"
    assert rec.header["robot"]["learning_rate_hz"] == 8
    assert np.allclose(np.diff(rec.t), 0.125, atol=0.0051)  # 8 Hz on the 10 ms step grid
    assert hg.load_controller(tmp_path / "controller.yaml").units == "threshold"


def test_teach_by_tapping_in_rounds_writes_a_masked_controller(world_file, tmp_path, cli):
    record = tmp_path / "session.jsonl"
    argv = _teach(
        world_file,
        tmp_path,
        *("--teacher", "tapping", "--rounds", "1", "--learn-hz", "100", "--record", str(record)),
    )
    code, _, err = cli(argv)
    assert code == 0, err
    net = hg.load_controller(tmp_path / "controller.yaml")
    assert net.mask.tolist() == [[True, True, True, False], [True, True, False, True]]
    rec = load_recording(record)
    steps = np.hypot(*np.diff(rec.pose[:, :2], axis=0).T)
    assert np.sum(steps > 0.05) == 1  # 150 samples at 100 Hz: put down afresh once, at 1 s
    assert json.loads((tmp_path / "session.json").read_text())["rounds"] == 1.0


def test_teach_refuses_to_overwrite_a_recording(world_file, tmp_path, cli) -> None:
    record = tmp_path / "old.jsonl"
    record.write_text("precious\n")
    code, _, err = cli(_teach(world_file, tmp_path, "--record", str(record)))
    assert code == 2
    assert err.strip().splitlines() == [
        f"error: --record {record}: already exists; refusing to overwrite a recording"
    ]
    assert record.read_text() == "precious\n"


BAD_TEACH = {
    "unknown-rule": (["--rule", "widrow-hof"], "did you mean 'widrow-hoff'"),
    "zero-eta": (["--eta", "0"], "--eta: expected a finite number > 0"),
    "negative-eta": (["--eta", "-0.1"], "--eta: expected a finite number > 0"),
    "nan-eta": (["--eta", "nan"], "--eta: expected a finite number > 0"),
    "no-samples": (["--samples", "0"], "--samples: expected a whole number >= 1"),
    "unknown-teacher": (["--teacher", "demonstrater"], "did you mean 'demonstrator'"),
    "unknown-init": (["--init", "zeros"], "did you mean 'zero'"),
    "bad-route": (["--teacher", "route", "--route", "1,2;3"], "--route"),
    "route-letters": (["--teacher", "route", "--route", "a,b"], "--route"),
    "route-outside": (["--teacher", "route", "--route", "1,1;9,9"], "outside the arena"),
    "bad-learn-hz": (["--learn-hz", "0"], "--learn-hz"),
    "zero-rounds": (["--rounds", "0"], "--rounds: expected a finite number >= 0.01"),
    "nan-rounds": (["--rounds", "nan"], "--rounds: expected a finite number >= 0.01"),
    "missing-robot": (["--robot", "nowhere.yaml"], "no such file"),
}


@pytest.mark.parametrize("case", sorted(BAD_TEACH))
def test_teach_bad_input_is_one_line(case, world_file, tmp_path, cli) -> None:
    extra, expected = BAD_TEACH[case]
    argv = _teach(world_file, tmp_path / "out", *extra)
    if "--samples" in extra:  # the later value wins in click; drop the default one
        i = argv.index("--samples")
        del argv[i : i + 2]
    code, _, err = cli(argv)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert expected in lines[0]
    assert "Traceback" not in err
    assert not (tmp_path / "out" / "controller.yaml").exists()


def test_teach_missing_world_is_one_line(tmp_path, cli) -> None:
    missing = tmp_path / "nowhere.yaml"
    code, _, err = cli(_teach(missing, tmp_path / "out"))
    assert code == 2
    assert err.strip().splitlines() == [f"error: {missing}: no such file"]


def _recording_lines(taught: Path) -> list[str]:
    (recording,) = taught.glob("teaching-*.jsonl")
    return recording.read_text().splitlines()


def _bad_schema(lines: list[str]) -> list[str]:
    header = json.loads(lines[0])
    header["schema_version"] = 99
    return [json.dumps(header), *lines[1:]]


def _corrupt_sample(lines: list[str]) -> list[str]:
    return [*lines[:5], lines[5][: len(lines[5]) // 2], *lines[6:]]


BAD_REPLAY = {
    "schema": (_bad_schema, "schema_version 99 is not supported"),
    "corrupted": (_corrupt_sample, "line 6: not valid JSON"),
    "not-a-recording": (lambda lines: ["hello", "world"], "not a huntgather teaching recording"),
}


@pytest.mark.parametrize("case", sorted(BAD_REPLAY))
def test_replay_bad_recording_is_one_line(case, taught, tmp_path, cli) -> None:
    change, expected = BAD_REPLAY[case]
    path = tmp_path / "bad.jsonl"
    path.write_text("\n".join(change(_recording_lines(taught))) + "\n")
    code, _, err = cli(["replay", str(path)])
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {path}: "), err
    assert expected in lines[0] and "Traceback" not in err


@pytest.mark.parametrize(
    ("extra", "expected"),
    [
        (["--rule", "perceptrn"], "did you mean 'perceptron'"),
        (["--eta", "nan"], "--eta: expected a finite number > 0"),
        (["--eta", "0"], "--eta: expected a finite number > 0"),
        (["--passes", "0"], "--passes: expected a whole number >= 1"),
    ],
)
def test_replay_bad_options_are_one_line(extra, expected, taught, cli) -> None:
    (recording,) = taught.glob("teaching-*.jsonl")
    code, _, err = cli(["replay", str(recording), *extra])
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and expected in lines[0] and "Traceback" not in err


def test_replay_missing_file_is_one_line(tmp_path, cli) -> None:
    missing = tmp_path / "gone.jsonl"
    code, _, err = cli(["replay", str(missing)])
    assert code == 2
    assert err.strip().splitlines() == [f"error: {missing}: no such file"]


def test_teach_from_a_preset_continues_its_weights(world_file, tmp_path, cli) -> None:
    record = tmp_path / "r.jsonl"
    argv = _teach(world_file, tmp_path, "--controller", "paper-fig2", "--record", str(record))
    code, _, err = cli(argv)
    assert code == 0, err
    rec = load_recording(record)
    start = hg.load_controller("paper-fig2")
    assert np.array_equal(rec.weights_at(0)[0], start.weights)
    assert json.loads((tmp_path / "session.json").read_text())["init"] == "network"


def test_teach_preset_of_the_wrong_unit_type_is_one_line(world_file, tmp_path, cli) -> None:
    argv = _teach(world_file, tmp_path, "--controller", "paper-fig2", "--rule", "perceptron")
    code, _, err = cli(argv)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "perceptron" in lines[0] and "Traceback" not in err


# ------------------------------------------------------------------ drive: its room and options
#: The room drive opened in when it was written inline in the command (the reference).
DRIVE_ROOM_MAPPING = {
    "name": "drive-room",
    "arena": {"width": 4.0, "height": 4.0},
    "obstacles": [
        {"shape": "polygon", "points": [[1.5, 1.7], [2.3, 1.7], [2.3, 2.3], [1.5, 2.3]]},
        {"shape": "disc", "x": 3.3, "y": 3.2, "radius": 0.25},
        {"shape": "disc", "x": 0.8, "y": 3.0, "radius": 0.15},
        {"shape": "segment", "from": [2.8, 0.0], "to": [2.8, 1.2]},
    ],
    "targets": [{"x": 3.4, "y": 0.6}, {"x": 1.8, "y": 1.2}],
    "start": {"x": 0.5, "y": 0.5, "heading_deg": 45},
}


def test_the_drive_room_is_a_shipped_world_equal_to_the_inline_one() -> None:
    from huntgather.cli.live import DRIVE_ROOM

    shipped = hg.load_world(DRIVE_ROOM).config
    assert shipped == hg.load_world(DRIVE_ROOM_MAPPING).config


def test_run_names_the_drive_room(tmp_path, cli) -> None:
    code, _, err = cli(["run", "--world", "drive-room", "--seconds", "1", "--out", str(tmp_path)])
    assert code == 0, err
    assert json.loads((tmp_path / "episode.json").read_text())["metrics"]["seconds"] == 1.0


def test_drive_takes_seed_init_and_learn_hz(tmp_path, cli) -> None:
    record = tmp_path / "drive.jsonl"
    argv = ["drive", "--max-seconds", "0.1", "--record", str(record), "--no-score"]
    code, _, err = cli([*argv, "--seed", "7", "--init", "random", "--learn-hz", "5"])
    assert code == 0, err
    header = load_recording(record).header
    assert header["seed"] == 7
    assert header["notes"]["learning"]["init"] == "random"
    assert np.any(np.array(header["initial_weights"]) != 0)  # random, not the lesson's zeros


def test_live_session_learns_at_learn_hz() -> None:
    from huntgather.live.session import LiveSession
    from huntgather.teach.scripted import blank_network

    world, robot = hg.load_world("drive-room"), hg.load_robot(None)
    counts = {}
    for hz in (None, 5.0):
        s = LiveSession(world, robot, blank_network("linear"), "least-squares", 1.0, learn_hz=hz)
        for _ in range(100):  # one simulated second, driven forward
            s.step("forward")
        counts[hz] = s.samples
    assert counts == {None: 100, 5.0: 5}


@pytest.mark.parametrize(
    ("extra", "expected"),
    [
        (["--learn-hz", "0"], "--learn-hz"),
        (["--learn-hz", "nan"], "--learn-hz"),
        (["--learn-hz", "-3"], "--learn-hz"),
        (["--init", "ones"], "--init"),
        (["--init", "network"], "--init network"),
        (["--seed", "-1"], "--seed"),
    ],
)
def test_drive_bad_teaching_options_are_one_line(extra, expected, cli) -> None:
    code, out, err = cli(["drive", "--no-record", "--max-seconds", "0.1", *extra])
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and expected in err
    assert "Traceback" not in err + out


# ------------------------------------------------------------------ replay of several recordings
def test_replay_learns_several_recordings_in_turn(taught, world_file, tmp_path, cli) -> None:
    from huntgather.teach.replay import replay

    (first,) = taught.glob("teaching-*.jsonl")
    second = tmp_path / "teaching-second.jsonl"
    argv = _teach(world_file, tmp_path / "t", "--teacher", "route", "--eta", "0.05")
    code, _, err = cli([*argv, "--seed", "4", "--record", str(second)])
    assert code == 0, err
    code, out, err = cli(["replay", str(first), str(second), "--out", str(tmp_path / "r")])
    assert code == 0, err
    assert f"{first}: 150 samples" in out and f"{second}: 150 samples" in out
    assert "no exactness check" in out
    both = replay([load_recording(first), load_recording(second)])
    written = hg.load_controller(tmp_path / "r" / "controller.yaml")
    np.testing.assert_array_equal(written.weights, both.network.weights)


def test_replay_refuses_recordings_of_another_rule_in_one_line(
    taught, world_file, tmp_path, cli
) -> None:
    (first,) = taught.glob("teaching-*.jsonl")
    other = tmp_path / "perceptron.jsonl"
    argv = _teach(world_file, tmp_path / "t", "--rule", "perceptron", "--record", str(other))
    code, _, err = cli(argv)
    assert code == 0, err
    code, out, err = cli(["replay", str(first), str(other)])
    assert code == 2 and "Traceback" not in err + out
    assert err.strip().splitlines() == [
        f"error: {other}: rule 'perceptron' differs from {first}'s 'widrow-hoff'; "
        "recordings replayed together must share their rule, units and inputs"
    ]


# ------------------------------------------------------------------ teach: the progress bar
def test_teach_calls_progress_after_every_sample_taught(world_file, tmp_path) -> None:
    from huntgather.teach.scripted import scripted_lesson

    calls: list[int] = []
    lesson = scripted_lesson(
        world_file, tmp_path / "r.jsonl", tmp_path, samples=40, try_seconds=1.0,
        progress=calls.append,
    )  # fmt: skip
    assert calls == list(range(1, 41)) and len(lesson.session) == 40


def test_teach_shows_a_progress_bar_only_when_asked(world_file, tmp_path, cli) -> None:
    code, _, err = cli([*_teach(world_file, tmp_path / "a"), "--progress"])
    assert code == 0, err
    assert "teaching" in err and "150/150" in err
    code, out, err = cli(_teach(world_file, tmp_path / "b"))
    assert code == 0, err
    assert "150/150" not in err + out  # not a terminal, not asked: no bar
