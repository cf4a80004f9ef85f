"""What the command-line tests share: a small world file to teach in."""

from __future__ import annotations

from pathlib import Path

import pytest

WORLD = """\
name: small
arena: {width: 3.0, height: 3.0}
obstacles:
  - {shape: disc, x: 1.5, y: 1.6, radius: 0.2}
targets:
  - {x: 2.3, y: 0.7}
start: {x: 0.6, y: 0.6, heading_deg: 0}
"""


@pytest.fixture(scope="session")
def world_file(tmp_path_factory) -> Path:
    """A 3 m world with one obstacle and one ball, written once for the session."""
    path = tmp_path_factory.mktemp("world") / "small.yaml"
    path.write_text(WORLD)
    return path
