"""`huntgather --help` groups the commands in panels; every `--help` ends with examples that run
as written (run here with smaller sizes), `drive --help` lists the window's keys, and the
README's shell examples run too.

Each command's examples run in order, in-process, in a fresh folder (so `out/...` lands in
tmp_path), with every size option the command takes set small (SMALL) and nothing else
changed. Those that need a robot board, or take minutes by design, are skipped with the reason
beside them (SKIP). The window's (drive) run headless, with SDL_VIDEODRIVER=dummy, for one
simulated second.
"""

from __future__ import annotations

import glob
import re
import shlex
from pathlib import Path

import pytest
import typer

from huntgather.cli import app
from huntgather.cli.helptext import (
    EXAMPLES,
    PANELS,
    WIDTH,
    default_key_lines,
    examples_of,
)

ROOT = Path(__file__).resolve().parents[2]
COMMANDS = typer.main.get_command(app).commands

#: The options that set how much work a command does, and the small values run here. --jobs
#: is among them: starting worker processes costs more than these small runs themselves.
SMALL = {
    "--seconds": "2",
    "--worlds": "3",
    "--seeds": "2",
    "--samples": "100",
    "--try-seconds": "2",
    "--max-seconds": "1",  # drive: the window stops itself after 1 simulated second
    "--passes": "1",
    "--jobs": "1",
}
#: Size flags added to a command that has one.
SMALL_FLAGS = {"bench": ["--quick"]}  # the full benchmark takes minutes; --quick, seconds
#: Example lines not run here, by their beginning, with the reason.
SKIP = {
    "huntgather robot": "needs a robot board on a serial port or UDP (tests/bridge fake one)",
    "huntgather reproduce all": "every experiment of the paper: four to eight minutes",
}


def _size_down(argv: list[str]) -> list[str]:
    """argv with each size option its command takes set to SMALL's value (added if absent)."""
    name = argv[0]
    takes = {opt for p in COMMANDS[name].params for opt in getattr(p, "opts", [])}
    out = list(argv)
    for option, value in SMALL.items():
        if option not in takes:
            continue
        if option in out:
            out[out.index(option) + 1] = value
        else:
            out += [option, value]
    return out + [f for f in SMALL_FLAGS.get(name, []) if f not in out]


def _expand(argv: list[str]) -> list[str]:
    """Shell globs expanded in the current folder, as a shell would (kept when none match)."""
    out = []
    for arg in argv:
        found = sorted(glob.glob(arg)) if any(c in arg for c in "*?") else []
        out += found or [arg]
    return out


def _run_examples(lines: list[str] | tuple[str, ...], cli) -> None:
    """Run each line in turn (skipping SKIP's); the test is skipped if none could run."""
    skipped = []
    for line in lines:
        reason = next((why for start, why in SKIP.items() if line.startswith(start)), None)
        if reason is not None:
            skipped.append(f"{line}: {reason}")
            continue
        words = shlex.split(line, comments=True)
        argv = _size_down(_expand(words[1:]))
        code, out, err = cli(argv)
        assert code == 0, f"{line}\n  ran as: {shlex.join(argv)}\n{out}\n{err}"
    if skipped and len(skipped) == len(lines):
        pytest.skip("; ".join(skipped))


@pytest.fixture
def example_folder(tmp_path: Path, monkeypatch) -> Path:
    """A fresh folder to run examples in, with Minari's datasets kept inside it."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path / "minari"))
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    return tmp_path


def test_every_command_is_in_one_panel_in_order(cli) -> None:
    named = [name for names in PANELS.values() for name in names]
    assert sorted(named) == sorted(COMMANDS) and len(set(named)) == len(named)
    code, out, _ = cli(["--help"])
    assert code == 0
    titles = re.findall(r"╭─ (.+?) ─", out)
    assert titles == ["Options", *PANELS]
    listed = re.findall(r"^│ (\w+) ", out, flags=re.MULTILINE)
    assert listed == named


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_every_help_ends_with_examples_of_that_command(name: str, cli) -> None:
    lines = examples_of(COMMANDS[name].epilog)
    assert 1 <= len(lines) <= 2
    assert list(lines) == list(EXAMPLES[name])
    assert any(shlex.split(line)[1] == name for line in lines)
    for line in lines:
        assert len(line) <= WIDTH, f"{line!r} would wrap in an 80-column terminal"
        assert "worlds/" not in line and "controllers/" not in line  # bundled names instead
    code, out, _ = cli([name, "--help"])
    assert code == 0 and ("Examples:" in out or "Example:" in out)
    shown = [" ".join(line.split()) for line in out.splitlines()]
    for line in lines:
        assert f"{line}" in [s.strip(" │") for s in shown], f"{line!r} not shown as one line"


def test_drive_help_lists_the_default_keys_of_the_window(cli) -> None:
    from huntgather.live.controls import default_bindings
    from huntgather.live.help_card import help_lines

    assert default_key_lines() == help_lines(default_bindings())
    code, out, _ = cli(["drive", "--help"])
    assert code == 0 and "Keys (the defaults" in out
    text = " ".join(out.split())
    for entry in help_lines(default_bindings())[1:]:
        assert " ".join(entry.split()) in text, entry


@pytest.mark.parametrize("name", sorted(EXAMPLES))
def test_the_examples_of_a_help_run(name: str, example_folder: Path, cli) -> None:
    if name == "export":
        pytest.importorskip("minari", reason="export needs huntgather[data]")
    _run_examples(EXAMPLES[name], cli)


def _readme_commands() -> list[str]:
    """The huntgather lines of the README's shell blocks, continuation lines joined."""
    shells = ("bash", "sh", "shell", "console", "")
    blocks: list[list[str]] = []
    fence = None  # the language of the open block, if one is open
    for line in (ROOT / "README.md").read_text(encoding="utf-8").splitlines():
        if line.startswith("```"):
            fence = line[3:].strip() if fence is None else None
            if fence in shells:
                blocks.append([])
        elif fence in shells:
            blocks[-1].append(line)
    lines = []
    for block in blocks:
        for line in "\n".join(block).replace("\\\n", " ").splitlines():
            words = shlex.split(line, comments=True)
            if words and Path(words[0]).name == "huntgather":
                lines.append(shlex.join(["huntgather", *words[1:]]))
    return lines


def test_the_readme_shell_examples_run(example_folder: Path, cli) -> None:
    """In order, in a folder laid out like a checkout (its worlds/, robots/, controllers/),
    as the README's reader runs them after `make setup`."""
    for kind in ("worlds", "robots", "controllers"):
        (example_folder / kind).symlink_to(ROOT / kind)
    lines = _readme_commands()
    assert len(lines) >= 5 and any(" teach " in f" {line} " for line in lines)
    _run_examples(lines, cli)
