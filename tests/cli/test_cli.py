"""The command line: run, presets, reproduce, and one-line errors with exit status 2."""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

import huntgather as hg
from huntgather.cli import app
from huntgather.experiments import EXPERIMENTS, UnknownExperiment, resolve

WORLD = """\
name: small
arena: {width: 3.0, height: 3.0}
obstacles:
  - {shape: disc, x: 1.5, y: 2.0, radius: 0.2}
targets:
  - {x: 2.4, y: 0.6}
start: {x: 0.5, y: 0.5, heading_deg: 30}
random: {obstacles: 2, targets: 1}
"""

BAD_WORLDS = {
    "unknown-key": ("arena: {width: 4.0, hieght: 4.0}\n", "hieght"),
    "negative-radius": (
        "obstacles:\n  - {shape: disc, x: 1.0, y: 1.0, radius: -0.5}\n",
        "obstacles[0].radius",
    ),
    "target-without-x": ("targets:\n  - {y: 1.0}\n", "targets[0].x"),
    "not-yaml": ("arena: {width: 4.0\nobstacles: [\n", "YAML"),
}


@pytest.fixture
def world_file(tmp_path: Path) -> Path:
    path = tmp_path / "small.yaml"
    path.write_text(WORLD)
    return path


def test_run_writes_json_and_png_matching_a_direct_run(tmp_path, world_file) -> None:
    out = tmp_path / "out"
    result = CliRunner().invoke(
        app,
        [
            "run",
            "--world",
            str(world_file),
            "--controller",
            "paper-fig2",
            "--seconds",
            "3",
            "--seed",
            "7",
            "--out",
            str(out),
        ],
    )
    assert result.exit_code == 0, result.output
    saved = json.loads((out / "episode.json").read_text())
    direct = hg.run(
        hg.load_world(world_file), hg.load_robot(), hg.load_controller("paper-fig2"), 3.0, 7
    )
    assert saved["metrics"] == json.loads(json.dumps(direct.metrics))
    assert saved["seed"] == 7
    png = (out / "episode.png").read_bytes()
    assert png[:4] == b"\x89PNG" and len(png) > 10_000
    assert "gathered" in result.output and "coverage" in result.output


def test_presets_lists_every_preset(cli) -> None:
    code, out, err = cli(["presets"])
    assert code == 0 and err == ""
    lines = out.splitlines()
    assert len(lines) == len(hg.PRESETS)
    for line, name in zip(lines, hg.preset_names(), strict=True):
        assert line.startswith(f"{name} — ")


@pytest.mark.parametrize("case", sorted(BAD_WORLDS))
def test_bad_world_file_is_one_line_and_exit_2(case, tmp_path, cli) -> None:
    text, field = BAD_WORLDS[case]
    path = tmp_path / f"{case}.yaml"
    path.write_text(text)
    code, out, err = cli(["run", "--world", str(path), "--out", str(tmp_path / "o")])
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("error: ") and str(path) in lines[0] and field in lines[0]
    assert "Traceback" not in err + out
    assert not (tmp_path / "o").exists()


def test_missing_world_file(tmp_path, cli) -> None:
    path = tmp_path / "nowhere.yaml"
    code, _, err = cli(["run", "--world", str(path)])
    assert code == 2
    assert err.strip().splitlines() == [f"error: {path}: no such file"]


def test_unknown_preset_suggests_the_closest(world_file, cli) -> None:
    code, _, err = cli(["run", "--world", str(world_file), "--controller", "agression"])
    assert code == 2
    (line,) = err.strip().splitlines()
    assert "agression" in line and "did you mean 'aggression'" in line


def test_bad_seconds_and_unknown_experiment(world_file, tmp_path, cli) -> None:
    code, _, err = cli(["run", "--world", str(world_file), "--seconds", "0"])
    assert code == 2 and len(err.strip().splitlines()) == 1 and "--seconds" in err
    code, _, err = cli(["reproduce", "fig9", "--out", str(tmp_path)])
    assert code == 2
    (line,) = err.strip().splitlines()
    assert "fig9" in line and "did you mean" in line


def test_console_script_gives_no_traceback(tmp_path) -> None:
    """The real entry point, in a fresh interpreter."""
    path = tmp_path / "bad.yaml"
    path.write_text(BAD_WORLDS["negative-radius"][0])
    proc = subprocess.run(
        [
            sys.executable,
            "-c",
            "from huntgather.cli import main; main()",
            "run",
            "--world",
            str(path),
        ],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        f"error: {path}: obstacles[0].radius: expected a number > 0, got -0.5"
    ]


def test_resolve_names() -> None:
    paper = ["fig1", "fig2", "fig3", "fig4", "fig5", "fig6", "correcting", "study", "teaching"]
    assert list(EXPERIMENTS)[:9] == paper
    assert resolve(["all"]) == list(EXPERIMENTS)
    assert resolve([]) == resolve(["all"])
    assert resolve(["fig4", "fig1", "fig4"]) == ["fig1", "fig4"]
    assert resolve(["claims"]) == ["experience", "separable"]
    with pytest.raises(UnknownExperiment, match="did you mean 'fig2'"):
        resolve(["fgi2"])


def test_compile_notice_tells_only_when_the_engine_must_compile(monkeypatch, capsys) -> None:
    """At a terminal (forced here) the notice is one line on stderr when the loops are not in
    the cache, and nothing otherwise; away from a terminal it stays quiet."""
    from huntgather import kernels
    from huntgather.cli.common import COMPILING, compile_notice

    monkeypatch.setattr(kernels, "compiled_on_disk", lambda fused, stepwise: False)
    assert compile_notice(force=True) is True
    out, err = capsys.readouterr()
    assert out == "" and err.strip() == COMPILING
    assert compile_notice() is False  # stderr is captured, not a terminal
    for cached in (True, None):
        monkeypatch.setattr(kernels, "compiled_on_disk", lambda fused, stepwise, c=cached: c)
        assert compile_notice(force=True) is False
    assert capsys.readouterr() == ("", "")


def test_reproduce_help_names_every_experiment():
    from huntgather.cli.episodes import EXPERIMENT_NAMES
    from huntgather.experiments import EXPERIMENTS, GROUPS

    named = EXPERIMENT_NAMES.replace("fig1 ... fig6", "fig1, fig2, fig3, fig4, fig5, fig6")
    for key in [*EXPERIMENTS, *GROUPS, "all"]:
        assert key in named, key


#: Loaded on first use only: `huntgather --version` must load none of them.
HEAVY = ("numpy", "numba", "scipy", "matplotlib", "sklearn", "pygame")


def test_version_prints_the_package_version_and_loads_nothing_heavy() -> None:
    """A fresh interpreter: the version line, exit 0, and no heavy library in sys.modules."""
    from huntgather.version import __version__

    code = (
        "import contextlib, json, sys\n"
        "from huntgather.cli import main\n"
        "try:\n"
        "    main(['--version'])\n"
        "except SystemExit as stop:\n"
        "    code = stop.code or 0\n"
        "print(json.dumps([code, sorted(sys.modules)]))\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=60
    )
    first, last = proc.stdout.strip().splitlines()[0], proc.stdout.strip().splitlines()[-1]
    status, modules = json.loads(last)
    assert first == f"huntgather {__version__}"
    assert status == 0
    assert {m for m in modules if m.split(".")[0] in HEAVY} == set()


def _help_texts() -> dict[str, list[str]]:
    """Every command's help and its options' help, by command name ("" for the app)."""
    import typer

    group = typer.main.get_command(app)
    texts = {"": [group.help or ""]}
    for name, command in group.commands.items():
        texts[name] = [command.help or ""] + [getattr(p, "help", "") or "" for p in command.params]
    return texts


@pytest.mark.parametrize("command", sorted(_help_texts()))
def test_help_keeps_every_bracketed_word(command: str) -> None:
    """Rich markup would eat "[data]" in "(needs huntgather[data])": every "[...]" written in a
    help text appears in the rendered --help."""
    import re

    argv = ([command] if command else []) + ["--help"]
    result = CliRunner().invoke(app, argv, terminal_width=400)
    assert result.exit_code == 0
    shown = " ".join(result.output.split())
    written = [m for text in _help_texts()[command] for m in re.findall(r"\[[^\]]*\]", text)]
    missing = [m for m in written if m.replace("\\[", "[") not in shown]
    assert missing == []
    if command == "export":
        assert "(needs huntgather[data])" in shown


@pytest.mark.parametrize(
    ("option", "path", "name"),
    [
        ("--world", "worlds/paper-arena.yaml", "paper-arena"),
        ("--robot", "robots/corgi.yaml", "corgi"),
        ("--controller", "controllers/aggression.yaml", "aggression"),
    ],
)
def test_a_missing_path_naming_a_bundled_file_says_how_to_name_it(
    option, path, name, tmp_path, monkeypatch, cli
) -> None:
    """Run outside the checkout, a checkout-relative path is missing; the one line says that a
    bundled file of that name exists and the option that names it."""
    from huntgather.files import shipped

    monkeypatch.chdir(tmp_path)
    argv = ["run", "--world", "paper-arena", "--out", str(tmp_path / "o"), option, path]
    code, _, err = cli(argv)
    kind = option.removeprefix("--")
    assert code == 2
    assert err.strip().splitlines() == [
        f"error: {path}: no such file; a bundled {kind} of that name exists: use {option} {name}"
    ]
    assert shipped(f"{kind}s", name).is_file()
    assert not (tmp_path / "o").exists()


def test_a_missing_path_naming_nothing_bundled_gets_no_hint(tmp_path, monkeypatch) -> None:
    """A folder named after a kind looks in that kind only: "paper" is a robot, not a world."""
    from huntgather.config import ConfigError
    from huntgather.sim.world import load_world

    monkeypatch.chdir(tmp_path)
    for path in ("worlds/paper.yaml", "nowhere.yaml"):
        with pytest.raises(ConfigError) as caught:
            load_world(path)
        assert str(caught.value) == f"{path}: no such file"


@pytest.mark.parametrize(
    "argv, words",
    [
        (["eval", "--worlds", "1e11"], "'--worlds'"),
        (["run", "--no-such-option"], "--no-such-option"),
        (["no-such-command"], "no-such-command"),
        (["replay"], "Missing argument"),
    ],
)
def test_the_command_lines_own_usage_errors_are_one_line(cli, argv, words):
    code, out, err = cli(argv)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("error: ") and words in err


def test_help_and_version_still_exit_0(cli):
    assert cli(["--help"])[0] == 0
    assert cli(["run", "--help"])[0] == 0


def test_run_video_writes_a_gif_of_every_frame_and_refuses_to_overwrite(tmp_path, cli) -> None:
    from PIL import Image

    from huntgather.plots.animation import frame_times

    video = tmp_path / "run.gif"
    args = ["run", "--world", "paper-arena", "--seconds", "2", "--out", str(tmp_path / "o")]
    code, out, err = cli([*args, "--video", str(video)])
    assert code == 0, err
    expected = len(frame_times(2.0))  # every 1/15 s from 0 to 2 s
    assert expected == 31 and f"wrote {video} ({expected} frames)" in out
    with Image.open(video) as gif:
        assert gif.n_frames == expected and gif.size == (432, 480)
    written = video.read_bytes()
    code, out, err = cli([*args, "--video", str(video), "--seed", "3"])
    assert code == 2
    (line,) = err.strip().splitlines()
    assert line.startswith(f"error: --video {video}: already exists") and "--force" in line
    assert video.read_bytes() == written
    code, out, err = cli([*args, "--video", str(video), "--seed", "3", "--force"])
    assert code == 0, err
    assert video.read_bytes() != written


@pytest.mark.parametrize(
    ("name", "needle"), [("run.avi", "unknown video format"), ("run.mp4", "imageio-ffmpeg")]
)
def test_run_video_refuses_what_it_cannot_write_before_running(name, needle, tmp_path, cli) -> None:
    if name.endswith(".mp4") and importlib.util.find_spec("imageio_ffmpeg") is not None:
        pytest.skip("imageio-ffmpeg is installed here: MP4 is written, not refused")
    out_dir = tmp_path / "o"
    code, _, err = cli(["run", "--world", "paper-arena", "--out", str(out_dir), "--video",
                        str(tmp_path / name)])  # fmt: skip
    assert code == 2
    (line,) = err.strip().splitlines()
    assert line.startswith("error: --video ") and needle in line
    assert not out_dir.exists()  # refused before the episode ran


def test_python_dash_m_huntgather_is_the_command() -> None:
    src = Path(hg.__file__).resolve().parents[1]
    proc = subprocess.run(
        [sys.executable, "-m", "huntgather", "--version"],
        capture_output=True,
        text=True,
        timeout=60,
        env={**os.environ, "PYTHONPATH": str(src)},
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == f"huntgather {hg.__version__}"


def test_reproduce_in_worker_processes_gives_what_one_at_a_time_gives(tmp_path, cli) -> None:
    """`reproduce` runs experiments in spawned worker processes with --jobs 2: the sections are
    those of running them one after the other in this process."""
    for jobs in ("1", "2"):
        code, _, err = cli(
            ["reproduce", "fig1", "fig6", "--jobs", jobs, "--out", str(tmp_path / jobs)]
        )
        assert code == 0, err
    one, two = (json.loads((tmp_path / j / "results.json").read_text()) for j in ("1", "2"))
    assert list(two["sections"]) == ["fig1", "fig6"]
    assert two["sections"] == one["sections"]
