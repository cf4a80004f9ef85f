"""Shared test set-up: a derandomised hypothesis profile for CI, headless plotting."""

import os

import matplotlib
import pytest
from hypothesis import HealthCheck, settings

matplotlib.use("Agg")
os.environ.setdefault("SDL_VIDEODRIVER", "dummy")

settings.register_profile(
    "ci",
    derandomize=True,
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile("dev", max_examples=60, deadline=None)
settings.load_profile("ci" if os.environ.get("CI") else "dev")


def pytest_sessionstart(session: pytest.Session) -> None:
    """Empty the compiled-kernel cache if a kernel source changed since it was compiled.

    A developer who edits a kernel and runs the tests would otherwise get the old kernels it
    inlines from the cache (`huntgather compile` does the same upkeep).
    """
    from huntgather.kernels import drop_stale_cache

    drop_stale_cache()


@pytest.fixture
def cli(capsys):
    """Run the console entry point in-process; returns exit code, stdout and stderr."""
    from huntgather.cli import main

    def run(argv: list[str]) -> tuple[int, str, str]:
        with pytest.raises(SystemExit) as stop:
            main(argv)
        out, err = capsys.readouterr()
        return int(stop.value.code or 0), out, err

    return run
