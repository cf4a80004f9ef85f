"""``huntgather bench --quick``: it runs and its JSON has every field (no timing assertions)."""

from __future__ import annotations

import json
import math
import os
import platform
from pathlib import Path

import numpy as np
import pytest

import huntgather as hg
from huntgather import kernels
from huntgather.cli import main
from huntgather.evaluate.benchmarks import BENCH_SCHEMA_VERSION, machine, run_benchmarks
from huntgather.evaluate.engine_benchmarks import QUICK, cold_start, distinct_layouts, layouts
from huntgather.evaluate.window_benchmark import QUICK_WINDOW_SECONDS


def _number(value: object) -> bool:
    return isinstance(value, int | float) and not math.isnan(value) and value >= 0


def test_machine_describes_this_one() -> None:
    m = machine()
    assert m["cores"] == os.cpu_count()
    assert m["versions"]["python"] == platform.python_version()
    assert m["versions"]["numpy"] == np.__version__
    assert m["versions"]["huntgather"] == hg.__version__
    assert isinstance(m["cpu"], str) and m["cpu"]


def test_layouts_have_twenty_objects() -> None:
    """12 obstacles and 4 targets inside the 4 walls, all placed, in distinct layouts."""
    worlds = layouts(3)
    assert all(w.concrete for w in worlds)
    assert [(len(w.config.obstacles), len(w.config.targets)) for w in worlds] == [(12, 4)] * 3
    assert len({w.config.obstacles[0].x for w in worlds}) == 3


def test_distinct_layouts_give_every_robot_its_own_arena() -> None:
    """The batches' arenas: as many as asked, all different, from seeds that fit."""
    world, placed, seeds = distinct_layouts(40)
    assert placed.shape == (40, 16, 3) and len(seeds) == 40 == len(set(seeds))
    assert len({tuple(p[0]) for p in placed}) == 40
    first = world.populate(np.random.default_rng(seeds[0]))
    assert first.config.obstacles[0].x == placed[0, 0, 0]


def test_quick_bench_writes_every_field(tmp_path: Path, capsys) -> None:
    path = tmp_path / "bench.json"
    with pytest.raises(SystemExit) as stop:
        main(["bench", "--quick", "--json", str(path)])
    out, _ = capsys.readouterr()
    assert stop.value.code in (0, None)
    assert "robot-steps" in out and "batched learning" in out and "numba threads" in out
    data = json.loads(path.read_text())
    assert data["schema_version"] == BENCH_SCHEMA_VERSION and data["quick"] is True
    assert data["huntgather_version"] == hg.__version__
    assert set(data["machine"]) >= {"cpu", "cores", "numba_threads", "versions"}
    assert set(data["machine"]["versions"]) == {"python", "numpy", "numba", "huntgather"}
    assert _number(data["single"]["robot_steps_per_second"]) and data["single"]["steps"] > 0
    counts = sorted({1, kernels.threads()})
    assert [b["robots"] for b in data["batches"]] == list(QUICK.batches) * len(counts)
    assert [b["threads"] for b in data["batches"]] == [n for n in counts for _ in QUICK.batches]
    assert all(_number(b["robot_steps_per_second"]) and b["steps"] > 0 for b in data["batches"])
    assert all(0 < b["robot_steps"] <= b["robots"] * b["steps"] for b in data["batches"])
    learning = data["learning"]
    assert learning["batched"]["updates"] == QUICK.learn_networks * QUICK.learn_samples
    for kind in ("single", "batched"):
        assert _number(learning[kind]["updates_per_second"])
    ev = data["evaluation"]
    assert ev["worlds"] == QUICK.eval_worlds and ev["steps"] == QUICK.eval_steps
    assert _number(ev["episodes_per_second"]) and _number(ev["placement_seconds"])
    assert ev["threads"] == kernels.threads()
    times = {
        "run_first_call_seconds",
        "run_warm_call_seconds",
        "learning_first_call_seconds",
        "learning_warm_call_seconds",
    }
    assert set(data["compile"]) == times | {"run_first_call_compiled", "cold_start"}
    assert all(_number(data["compile"][k]) for k in times)
    assert isinstance(data["compile"]["run_first_call_compiled"], bool)
    assert data["compile"]["cold_start"] is None  # not timed by --quick unless asked
    assert data["window"] is None  # measured with --window only
    assert "best batch" in out and "live window" not in out


def test_bench_window_reports_the_live_windows_frame_rate(tmp_path: Path, capsys) -> None:
    """The figure is reported (frames per second, and while the live score ran), not judged."""
    path = tmp_path / "bench.json"
    before = os.environ.get("SDL_VIDEODRIVER")
    with pytest.raises(SystemExit) as stop:
        main(["bench", "--quick", "--threads", "1", "--window", "--json", str(path)])
    out, _ = capsys.readouterr()
    assert stop.value.code in (0, None)
    assert os.environ.get("SDL_VIDEODRIVER") == before  # headless only while it measured
    window = json.loads(path.read_text())["window"]
    assert window["sim_seconds"] == pytest.approx(QUICK_WINDOW_SECONDS)
    assert window["frames"] > 1 and window["samples"] > 0 and window["cap"] == 60
    assert _number(window["fps"]) and _number(window["seconds"])
    assert window["scoring_fps"] is None or _number(window["scoring_fps"])
    assert "live window, live score running" in out and f"{window['fps']:.1f} frames" in out


def test_bench_measures_batches_on_the_thread_counts_asked() -> None:
    before = kernels.threads()
    result = run_benchmarks(quick=True, threads=[1])
    assert {b["threads"] for b in result["batches"]} == {1}
    assert kernels.threads() == before  # the thread count is put back


def test_bench_takes_the_best_of_as_many_runs_as_asked() -> None:
    result = run_benchmarks(quick=True, threads=[1], repeats=2)
    assert result["settings"]["repeats"] == 2
    with pytest.raises(ValueError, match="repeats"):
        run_benchmarks(quick=True, threads=[1], repeats=0)


@pytest.mark.parametrize("bad", ["0", "-2"])
def test_bench_refuses_bad_repeat_counts(bad: str, capsys) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["bench", "--quick", "--repeats", bad])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert "--repeats" in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("bad", ["0", "1,x", ","])
def test_bench_refuses_bad_thread_counts(bad: str, capsys) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["bench", "--quick", "--threads", bad])
    assert stop.value.code == 2
    assert "--threads" in capsys.readouterr().err


def test_cold_start_compiles_in_a_fresh_process_with_an_empty_cache() -> None:
    """The cold start finds no cached kernels (so the first run compiles) and leaves the
    package's own cache alone."""
    cache = Path(kernels.__file__).parent / "__pycache__"
    before = sorted(p.name for p in cache.glob("*.nbi")) if cache.is_dir() else []
    started = cold_start()
    assert started["compiled"] is True
    assert 0 < started["run_first_call_seconds"] < started["process_seconds"]
    after = sorted(p.name for p in cache.glob("*.nbi")) if cache.is_dir() else []
    assert after == before
