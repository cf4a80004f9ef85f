"""Evaluation at scale: the t and Wilson intervals, per-world metrics equal to direct runs, JSON,
the CLI."""

from __future__ import annotations

import json
import math
from pathlib import Path
from statistics import NormalDist

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import huntgather as hg
from huntgather.cli import main
from huntgather.evaluate.evaluation import (
    AGGREGATED,
    EVALUATION_SCHEMA_VERSION,
    MetricSummary,
    confidence_interval,
    evaluate_controller,
    random_world,
    summarise,
    t_quantile,
    wilson_interval,
)
from huntgather.sim.world import PlacementError


def _main(argv: list[str], capsys) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as stop:
        main(argv)
    out, err = capsys.readouterr()
    return int(stop.value.code or 0), out, err


@pytest.mark.parametrize("p", [0.6, 0.9, 0.95, 0.975, 0.995, 0.9995, 0.05, 0.001])
def test_t_quantile_closed_forms_for_one_and_two_degrees_of_freedom(p: float) -> None:
    """df = 1 is the Cauchy distribution; df = 2 has t = (2p − 1) / √(2 p (1 − p))."""
    assert t_quantile(p, 1) == pytest.approx(math.tan(math.pi * (p - 0.5)), rel=1e-9)
    assert t_quantile(p, 2) == pytest.approx((2 * p - 1) / math.sqrt(2 * p * (1 - p)), rel=1e-9)


def test_t_quantile_tends_to_the_normal_and_matches_tables() -> None:
    z = NormalDist().inv_cdf(0.975)
    assert t_quantile(0.975, 1e7) == pytest.approx(z, rel=1e-6)
    # Printed tables: t_{0.975} for 4, 10 and 30 degrees of freedom.
    for df, table in ((4, 2.776), (10, 2.228), (30, 2.042)):
        assert round(t_quantile(0.975, df), 3) == table
    assert t_quantile(0.5, 7) == 0.0
    assert t_quantile(0.2, 5) == pytest.approx(-t_quantile(0.8, 5), rel=1e-14)
    for p, df in ((1.0, 3), (0.0, 3), (0.5, 0), (0.9, -1.0)):
        with pytest.raises(ValueError):
            t_quantile(p, df)


def test_confidence_interval_by_hand() -> None:
    """1..5: mean 3, s = √2.5, t_{0.975,4} = 2.7764451051977987; half-width t·s/√5."""
    low, high = confidence_interval([1, 2, 3, 4, 5])
    half = 2.7764451051977987 * math.sqrt(2.5) / math.sqrt(5)
    assert (low, high) == pytest.approx((3 - half, 3 + half), rel=1e-12)
    assert confidence_interval([2.5, 2.5, 2.5]) == (2.5, 2.5)
    assert all(math.isnan(v) for v in confidence_interval([1.0]))
    with pytest.raises(ValueError):
        confidence_interval([1, 2], level=1.5)


@given(
    st.integers(1, 5000).flatmap(lambda n: st.tuples(st.integers(0, n), st.just(n))),
    st.sampled_from([0.5, 0.8, 0.9, 0.95, 0.99, 0.999]),
)
def test_wilson_interval_agrees_with_scipy(kn: tuple[int, int], level: float) -> None:
    from scipy.stats import binomtest

    k, n = kn
    low, high = wilson_interval(k, n, level)
    oracle = binomtest(k, n).proportion_ci(confidence_level=level, method="wilson")
    assert (low, high) == pytest.approx((oracle.low, oracle.high), rel=1e-12, abs=1e-15)
    assert 0.0 <= low <= k / n <= high <= 1.0


def test_wilson_interval_ends_and_refusals() -> None:
    """No collisions in 50 worlds: the share lies in [0.929, 1], not at 1 for certain (a
    t-interval of fifty ones has no width); the textbook 3/10 case; no trials, no interval."""
    assert wilson_interval(0, 50) == (0.0, pytest.approx(0.0713, abs=1e-4))
    assert wilson_interval(50, 50) == (pytest.approx(0.9287, abs=1e-4), 1.0)
    assert confidence_interval([1.0] * 50) == (1.0, 1.0)
    assert wilson_interval(3, 10) == pytest.approx((0.1078, 0.6032), abs=1e-4)
    assert all(math.isnan(v) for v in wilson_interval(0, 0))
    for args in ((1, 2, 1.0), (3, 2, 0.95), (-1, 2, 0.95)):
        with pytest.raises(ValueError):
            wilson_interval(*args)


def test_a_proportion_summary_takes_the_wilson_interval() -> None:
    free = [True] * 48 + [False] * 2
    s = MetricSummary.of(free, proportion=True)
    assert (s.n, s.mean, s.min, s.max) == (50, 0.96, 0.0, 1.0)
    assert (s.ci_low, s.ci_high) == wilson_interval(48, 50)
    assert MetricSummary.of(free).ci_low == confidence_interval(free)[0]


def test_a_t_interval_is_cut_at_the_least_value_the_metric_takes() -> None:
    """One long stall among 49 worlds without: mean − t·s/√n is below 0, the mean is not."""
    stalls = [0.0] * 49 + [5.0]
    low, high = confidence_interval(stalls)
    assert low < 0.0
    s = MetricSummary.of(stalls, lowest=0.0)
    assert (s.ci_low, s.ci_high) == (0.0, high)
    zeros = {name: 0.0 for name in AGGREGATED if name != "collision_free"}
    got = summarise([{"metrics": zeros | {"longest_stall": v}} for v in stalls])["longest_stall"]
    assert (got.ci_low, got.ci_high) == (0.0, high)
    above = [2.0, 2.5, 3.0]
    assert MetricSummary.of(above, lowest=0.0).ci_low == confidence_interval(above)[0] > 0.0


def test_t_interval_covers_the_true_mean_95_percent_of_the_time() -> None:
    rng = np.random.default_rng(11)
    samples = rng.normal(10.0, 3.0, (4000, 6))
    t = t_quantile(0.975, 5)
    half = t * samples.std(axis=1, ddof=1) / math.sqrt(6)
    covered = np.abs(samples.mean(axis=1) - 10.0) <= half
    assert 0.94 <= covered.mean() <= 0.96


def test_metric_summary_of_few_values() -> None:
    s = MetricSummary.of([4.0])
    assert s.n == 1 and s.mean == 4.0 and math.isnan(s.ci_low) and math.isnan(s.std)
    assert MetricSummary.of([]).n == 0


def test_per_world_metrics_equal_direct_runs() -> None:
    """Chunked batches give world K + i exactly what hg.run gives it alone."""
    robot, net = hg.load_robot(), hg.load_controller("paper-fig4b")
    result = evaluate_controller(net, robot, worlds=5, seconds=3.0, seed=40, chunk=2)
    assert [r["seed"] for r in result.rows] == [40, 41, 42, 43, 44]
    world = random_world(6, 4)
    for row in result.rows:
        direct = hg.run(world, robot, net, 3.0, row["seed"])
        assert row["placed"] and row["metrics"] == direct.metrics
    gathered = [r["metrics"]["gathered_per_minute"] for r in result.rows]
    agg = result.aggregates["gathered_per_minute"]
    assert agg.n == 5 and agg.mean == pytest.approx(np.mean(gathered), rel=1e-12)
    low, high = confidence_interval(gathered)
    assert (agg.ci_low, agg.ci_high) == pytest.approx((max(low, 0.0), high))
    free = [r["metrics"]["collisions"] == 0 for r in result.rows]
    agg = result.aggregates["collision_free"]
    assert agg.mean == pytest.approx(np.mean(free))
    assert (agg.ci_low, agg.ci_high) == wilson_interval(sum(free), len(free))
    assert set(result.aggregates) == set(AGGREGATED)


def test_parallel_chunks_give_the_same_rows() -> None:
    robot, net = hg.load_robot(), hg.load_controller("paper-fig2")
    serial = evaluate_controller(net, robot, worlds=4, seconds=1.0, seed=3)
    parallel = evaluate_controller(net, robot, worlds=4, seconds=1.0, seed=3, jobs=2, chunk=2)
    assert parallel.settings["chunk"] == 2
    assert parallel.rows == serial.rows


def test_worlds_that_cannot_be_laid_out_are_kept_without_metrics() -> None:
    crowded = random_world(14, 4)

    def fits(seed: int) -> bool:
        try:
            crowded.populate(np.random.default_rng(seed))
        except PlacementError:
            return False
        return True

    fitting = [fits(s) for s in range(12)]
    assert not all(fitting) and any(fitting)
    robot, net = hg.load_robot(), hg.load_controller("paper-fig2")
    result = evaluate_controller(net, robot, worlds=12, seconds=0.5, obstacles=14)
    assert [r["placed"] for r in result.rows] == fitting
    assert result.unplaced == fitting.count(False)
    assert result.aggregates["distance"].n == fitting.count(True)
    first = fitting.index(True)
    assert result.rows[first]["metrics"] == hg.run(crowded, robot, net, 0.5, first).metrics


def test_json_is_strict_and_atomic(tmp_path: Path) -> None:
    robot, net = hg.load_robot(), hg.load_controller("paper-fig2")
    result = evaluate_controller(net, robot, worlds=2, seconds=0.5, seed=9)
    path = result.save_json(tmp_path / "sub" / "eval.json")
    text = path.read_text()
    assert "NaN" not in text
    data = json.loads(text)
    assert data["schema_version"] == EVALUATION_SCHEMA_VERSION
    assert data["huntgather_version"] == hg.__version__
    assert data["seed"] == 9 and data["settings"]["worlds"] == 2
    assert data["interval"] == {
        "method": "student-t",
        "level": 0.95,
        "floor": 0.0,
        "proportions": {"method": "wilson", "metrics": ["collision_free"]},
    }
    assert [w["seed"] for w in data["worlds"]] == [9, 10]
    assert data["aggregates"]["first_gather_time"]["mean"] is None
    assert sorted(p.name for p in path.parent.iterdir()) == ["eval.json"]


def test_eval_command_table_json_and_plots(tmp_path: Path, capsys) -> None:
    out = tmp_path / "eval.json"
    code, stdout, _ = _main(
        [
            "eval",
            "--controller",
            "paper-fig4b",
            "--worlds",
            "3",
            "--seconds",
            "1",
            "--seed",
            "5",
            "--density",
            "4",
            "--json",
            str(out),
            "--plots",
            str(tmp_path / "plots"),
        ],
        capsys,
    )
    assert code == 0
    assert "gathered_per_minute" in stdout and "95% CI" in stdout and "student-t" in stdout
    data = json.loads(out.read_text())
    direct = hg.run(random_world(4, 4), hg.load_robot(), hg.load_controller("paper-fig4b"), 1.0, 7)
    assert data["worlds"][2]["metrics"] == json.loads(json.dumps(direct.metrics))
    assert data["settings"]["obstacles"] == 4 and data["settings"]["targets"] == 4
    assert [s["density"] for s in data["sweeps"]["density"]["summaries"]] == [0, 2, 4, 6, 8, 10, 12]
    assert [s["range"] for s in data["sweeps"]["range"]["summaries"]] == [0.5, 0.75, 1.0, 1.25, 1.5]
    for name in ("distributions.png", "density.png", "range.png"):
        png = (tmp_path / "plots" / name).read_bytes()
        assert png[:4] == b"\x89PNG" and len(png) > 10_000


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--controller", "agression"], "did you mean 'aggression'"),
        (["--worlds", "0"], "--worlds"),
        (["--seconds", "nan"], "--seconds"),
        (["--seconds", "-2"], "--seconds"),
        (["--density", "-1"], "--density"),
        (["--jobs", "0"], "--jobs"),
        (
            ["--controller", "corgi-fig7"],
            "corgi-fig7: inputs: 'ball_left' is not a sensor of the default robot",
        ),
    ],
)
def test_eval_bad_input_is_one_line_and_exit_2(args: list[str], needle: str, capsys) -> None:
    code, out, err = _main(["eval", "--worlds", "2", "--seconds", "1", *args], capsys)
    assert code == 2
    (line,) = err.strip().splitlines()
    assert line.startswith("error: ") and needle in line
    assert "Traceback" not in out + err
