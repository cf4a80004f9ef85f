"""Sweeps: each grid cell is a direct run, and serial, joblib and Dask give the same results."""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from pathlib import Path

import pytest

import huntgather as hg
from huntgather.cli import main
from huntgather.evaluate import sweep
from huntgather.evaluate.evaluation import random_world
from huntgather.evaluate.sweep import SWEEP_SCHEMA_VERSION, run_sweep, with_sensor_range

GRID = {"densities": [0, 8], "ranges": [0.5, 1.25], "seeds": range(3, 6), "seconds": 1.0}


def _main(argv: list[str], capsys) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as stop:
        main(argv)
    out, err = capsys.readouterr()
    return int(stop.value.code or 0), out, err


@pytest.fixture(scope="module")
def nets() -> dict[str, hg.Network]:
    return {name: hg.load_controller(name) for name in ("paper-fig2", "paper-fig4b")}


@pytest.fixture(scope="module")
def serial(nets):
    return run_sweep(nets, hg.load_robot(), chunk=2, **GRID)


@pytest.fixture(scope="module")
def scheduler() -> Iterator[str]:
    """A one-worker Dask cluster in this process, listening on 127.0.0.1 only."""
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=1,
        threads_per_worker=1,
        processes=False,
        protocol="tcp://",
        host="127.0.0.1",
        dashboard_address=None,
    ) as cluster:
        yield cluster.scheduler_address


@pytest.fixture(scope="module")
def loky(nets):
    return run_sweep(nets, hg.load_robot(), jobs=2, chunk=2, **GRID)


@pytest.fixture
def light_local(monkeypatch) -> list:
    """ "local" starts two worker processes of one thread; the clusters it started, to check."""
    distributed = pytest.importorskip("distributed")
    started = []

    class Recorded(distributed.LocalCluster):
        def __init__(self, *args, **kwargs) -> None:
            super().__init__(*args, **kwargs)
            self.asked = kwargs
            started.append(self)

    monkeypatch.setattr(distributed, "LocalCluster", Recorded)
    monkeypatch.setitem(sweep.LOCAL_CLUSTER, "n_workers", 2)
    return started


def test_sensor_range_override() -> None:
    robot = hg.load_robot()
    short = with_sensor_range(robot, 0.5)
    assert short.range.tolist() == [0.5] * 4 and robot.range.tolist() == [1.0] * 4
    assert with_sensor_range(robot, None) is robot
    world = hg.load_world({"obstacles": [{"shape": "disc", "x": 1.3, "y": 0.5, "radius": 0.1}]})
    pose = (0.5, 0.5, 0.0)  # the disc's near edge is 0.52 m beyond the mount point
    assert hg.sense(world, robot, pose)[0] > 0 and hg.sense(world, short, pose)[0] == 0
    with pytest.raises(ValueError, match="range"):
        with_sensor_range(robot, 0.0)


def test_cells_are_direct_runs_in_grid_order(nets, serial) -> None:
    keys = [(r["controller"], r["density"], r["range"], r["seed"]) for r in serial.rows]
    assert keys == [
        (c, d, r, s)
        for c in nets
        for d in GRID["densities"]
        for r in GRID["ranges"]
        for s in GRID["seeds"]
    ]
    robot = hg.load_robot()
    for row in serial.rows[::5]:
        direct = hg.run(
            random_world(row["density"], 4),
            with_sensor_range(robot, row["range"]),
            nets[row["controller"]],
            1.0,
            row["seed"],
        )
        assert row["metrics"] == direct.metrics
    summary = serial.summary("paper-fig4b", 8, 0.5)
    assert summary["worlds"] == 3 and summary["metrics"]["coverage"].n == 3


def test_joblib_and_dask_give_the_same_results(nets, serial, loky, scheduler) -> None:
    robot = hg.load_robot()
    dask = run_sweep(nets, robot, scheduler=scheduler, chunk=2, **GRID)
    assert (loky.settings["backend"], dask.settings["backend"]) == ("loky", "dask")
    assert loky.rows == serial.rows and dask.rows == serial.rows
    assert loky.summaries == serial.summaries and dask.summaries == serial.summaries


def test_a_client_given_runs_the_sweep_and_stays_open(nets, loky, scheduler) -> None:
    distributed = pytest.importorskip("distributed")
    with distributed.Client(scheduler) as client:
        dask = run_sweep(nets, hg.load_robot(), scheduler=client, chunk=2, **GRID)
        assert client.status == "running"
    assert dask.settings["backend"] == "dask"
    assert dask.rows == loky.rows and dask.summaries == loky.summaries


def test_a_local_cluster_is_started_closed_and_gives_the_joblib_numbers(
    nets, loky, light_local
) -> None:
    dask = run_sweep(nets, hg.load_robot(), scheduler="local", chunk=2, **GRID)
    (cluster,) = light_local
    assert cluster.status.name == "closed"
    assert dask.settings["backend"] == "dask"
    assert dask.rows == loky.rows and dask.summaries == loky.summaries


def test_scheduler_of_another_type_is_refused(nets) -> None:
    pytest.importorskip("distributed")
    with pytest.raises(TypeError, match=r"distributed\.Client"):
        run_sweep(nets, hg.load_robot(), scheduler=8786, **GRID)


def test_sweep_command_locally_and_on_dask(tmp_path: Path, scheduler, capsys) -> None:
    args = ["sweep", "--controllers", "paper-fig2,love", "--densities", "0,4"]
    args += ["--ranges", "0.75", "--seeds", "2", "--seconds", "0.5"]
    code, out, _ = _main([*args, "--json", str(tmp_path / "local.json")], capsys)
    assert code == 0 and "paper-fig2" in out and "gathered/min" in out
    code, _, _ = _main(
        [*args, "--scheduler", scheduler, "--json", str(tmp_path / "d.json")], capsys
    )
    assert code == 0
    local = json.loads((tmp_path / "local.json").read_text())
    remote = json.loads((tmp_path / "d.json").read_text())
    assert local["schema_version"] == SWEEP_SCHEMA_VERSION
    assert local["huntgather_version"] == hg.__version__
    assert len(local["cells"]) == 2 * 2 * 1 * 2
    assert local["cells"] == remote["cells"] and local["summaries"] == remote["summaries"]
    assert remote["settings"]["backend"] == "dask"


def test_sweep_command_on_a_local_cluster(tmp_path: Path, light_local, capsys) -> None:
    args = ["sweep", "--controllers", "paper-fig2", "--densities", "0,4", "--seeds", "2"]
    args += ["--seconds", "0.5", "--jobs", "2"]
    code, _, _ = _main([*args, "--json", str(tmp_path / "loky.json")], capsys)
    assert code == 0
    code, out, _ = _main(
        [*args, "--scheduler", "local", "--json", str(tmp_path / "d.json")], capsys
    )
    assert code == 0 and "(dask)" in out
    assert [c.status.name for c in light_local] == ["closed"]
    loky = json.loads((tmp_path / "loky.json").read_text())
    dask = json.loads((tmp_path / "d.json").read_text())
    assert loky["settings"]["backend"] == "loky" and dask["settings"]["backend"] == "dask"
    assert loky["cells"] == dask["cells"] and loky["summaries"] == dask["summaries"]


def test_sweep_command_on_a_local_cluster_of_jobs_workers(
    tmp_path: Path, light_local, capsys
) -> None:
    args = ["sweep", "--controllers", "paper-fig2", "--densities", "0", "--seeds", "2"]
    args += ["--seconds", "0.5", "--scheduler", "local", "--jobs", "1"]
    code, out, _ = _main([*args, "--json", str(tmp_path / "d.json")], capsys)
    assert code == 0 and "(dask)" in out
    (cluster,) = light_local
    assert cluster.asked["n_workers"] == 1  # not LOCAL_CLUSTER's 2, nor one per core
    assert json.loads((tmp_path / "d.json").read_text())["settings"]["jobs"] == 1


def test_local_workers_are_jobs_else_the_cluster_settings_else_the_cores(monkeypatch) -> None:
    assert sweep.local_workers(3) == 3
    monkeypatch.setitem(sweep.LOCAL_CLUSTER, "n_workers", 2)
    assert sweep.local_workers(None) == 2 and sweep.local_workers(1) == 1
    monkeypatch.delitem(sweep.LOCAL_CLUSTER, "n_workers")
    assert sweep.local_workers(None) == (os.cpu_count() or 1)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--jobs", "2", "--scheduler", "tcp://127.0.0.1:8786"], "--jobs"),
        (["--densities", "0,x"], "--densities"),
        (["--densities", "-3"], "--densities"),
        (["--ranges", "0.5,nan"], "--ranges"),
        (["--ranges", "0"], "--ranges"),
        (["--seeds", "0"], "--seeds"),
        (["--seconds", "inf"], "--seconds"),
        (["--controllers", "paper-fig2,paper-fig2"], "--controllers"),
        (["--controllers", "paper-fig2,explorr"], "did you mean 'explorer'"),
    ],
)
def test_sweep_bad_input_is_one_line_and_exit_2(args: list[str], needle: str, capsys) -> None:
    code, out, err = _main(["sweep", "--seeds", "1", "--seconds", "0.5", *args], capsys)
    assert code == 2
    (line,) = err.strip().splitlines()
    assert line.startswith("error: ") and needle in line
    assert "Traceback" not in out + err
