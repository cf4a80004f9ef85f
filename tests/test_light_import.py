"""`import huntgather` and `huntgather --help` stay light; the exported names still work.

Each check runs in a fresh interpreter and reads its `sys.modules`: what matters is which heavy
libraries get loaded, not how long it took (no timing assertion).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import huntgather

#: Loaded on first use only: never by `import huntgather` or `huntgather --help`.
HEAVY = ("numba", "scipy", "matplotlib", "sklearn", "pygame", "numpy", "huntgather.kernels")
SRC = Path(__file__).resolve().parents[1] / "src"


def _loaded(code: str) -> set[str]:
    """The heavy modules a fresh interpreter has loaded after running code."""
    probe = f"{code}\nimport json, sys\nprint(json.dumps(sorted(sys.modules)))"
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(SRC), os.environ.get("PYTHONPATH", "")]),
    }
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True, env=env
    ).stdout
    modules = json.loads(out.strip().splitlines()[-1])
    return {m for m in modules if m.split(".")[0] in HEAVY or m in HEAVY}


def test_import_huntgather_loads_nothing_heavy() -> None:
    assert _loaded("import huntgather") == set()


def test_help_loads_nothing_heavy() -> None:
    code = (
        "import contextlib, io\n"
        "from huntgather.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()), contextlib.suppress(SystemExit):\n"
        "    main(['--help'])\n"
    )
    assert _loaded(code) == set()


def test_help_does_not_load_the_file_models() -> None:
    """The top-level help needs the limits table only: not pydantic, PyYAML or the models."""
    code = (
        "import contextlib, io, json, sys\n"
        "from huntgather.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()), contextlib.suppress(SystemExit):\n"
        "    main(['--help'])\n"
        "print(json.dumps(sorted(sys.modules)))"
    )
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env
    )
    modules = set(json.loads(out.stdout.strip().splitlines()[-1]))
    assert not {"pydantic", "yaml", "huntgather.config.base"} & modules


#: Every command: its --help must stay as light as the app's.
COMMANDS = [
    "run",
    "check",
    "teach",
    "drive",
    "replay",
    "export",
    "robot",
    "eval",
    "sweep",
    "bench",
    "reproduce",
    "compile",
]


@pytest.mark.parametrize("command", COMMANDS)
def test_a_command_help_loads_nothing_heavy(command: str) -> None:
    code = (
        "import contextlib, io\n"
        "from huntgather.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()), contextlib.suppress(SystemExit):\n"
        f"    main([{command!r}, '--help'])\n"
    )
    assert _loaded(code) == set()


def test_exported_names_load_on_first_use() -> None:
    from huntgather.sim.runner import run
    from huntgather.sim.world import World

    assert huntgather.run is run
    assert huntgather.World is World
    assert set(huntgather.__all__) <= set(dir(huntgather))
    assert sorted(huntgather.__all__) == sorted(huntgather._EXPORTS)
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        _ = huntgather.nothing


@pytest.mark.parametrize(
    "code",
    [
        "import huntgather\nimport gymnasium",  # gymnasium after: registered as it loads
        "import gymnasium\nimport huntgather",  # gymnasium before: registered at once
    ],
)
def test_the_environments_are_registered_either_way(code: str) -> None:
    probe = f"{code}\nprint('huntgather/HuntGather-v0' in gymnasium.registry)"
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True, env=env
    )
    assert out.stdout.strip() == "True"
