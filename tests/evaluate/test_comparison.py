"""Several controllers on the same worlds: each as evaluated alone, paired by world; `eval`
with more than one --controller prints one table, writes one JSON and one figure."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import huntgather as hg
from huntgather.cli import main
from huntgather.evaluate.comparison import COMPARED, compare_controllers, paired_values
from huntgather.evaluate.evaluation import confidence_interval, evaluate_controller

NAMES = ("paper-fig2", "paper-fig4b", "love")
SIZE = {"worlds": 4, "seconds": 3.0, "seed": 11, "obstacles": 4, "targets": 4}


def _main(argv: list[str], capsys) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as stop:
        main(argv)
    out, err = capsys.readouterr()
    return int(stop.value.code or 0), out, err


@pytest.fixture(scope="module")
def comparison():
    nets = {name: hg.load_controller(name) for name in NAMES}
    return compare_controllers(nets, hg.load_robot(), **SIZE)


def test_each_controller_is_evaluated_as_alone_on_the_same_worlds(comparison) -> None:
    assert list(comparison.evaluations) == list(NAMES) and comparison.baseline == "paper-fig2"
    for name, evaluation in comparison.evaluations.items():
        alone = evaluate_controller(hg.load_controller(name), hg.load_robot(), **SIZE)
        assert evaluation.rows == alone.rows and evaluation.aggregates == alone.aggregates
    seeds = {tuple(r["seed"] for r in e.rows) for e in comparison.evaluations.values()}
    assert seeds == {(11, 12, 13, 14)}


def test_the_differences_are_paired_by_world(comparison) -> None:
    assert set(comparison.paired) == {"paper-fig4b", "love"}
    base = comparison.evaluations["paper-fig2"]
    for label in ("paper-fig4b", "love"):
        other = comparison.evaluations[label]
        for name in COMPARED:
            triples = paired_values(base, other, name)
            by_hand = [
                o["metrics"][name] - b["metrics"][name]
                for b, o in zip(base.rows, other.rows, strict=True)
            ]
            assert [b - a for _, a, b in triples] == by_hand
            s = comparison.paired[label][name]
            assert s.n == 4 and s.mean == pytest.approx(np.mean(by_hand))
            low, high = confidence_interval(by_hand)
            if np.isfinite(low):
                assert (s.ci_low, s.ci_high) == pytest.approx((low, high))


def test_eval_compares_several_controllers_in_one_table_json_and_plot(
    tmp_path: Path, capsys
) -> None:
    args = ["eval", "--worlds", "4", "--seconds", "3", "--seed", "11", "--density", "4"]
    for name in NAMES:
        args += ["--controller", name]
    json_path, plot = tmp_path / "compare.json", tmp_path / "compare.png"
    code, out, err = _main([*args, "--json", str(json_path), "--plot", str(plot)], capsys)
    assert code == 0, err
    rows = [line for line in out.splitlines() if line.startswith("│")]
    assert [row.split("│")[1].strip() for row in rows] == list(NAMES)
    assert "gathered/min" in out and "Δ collisions/min" in out and "paired" in out
    assert rows[0].count("baseline") == 2
    data = json.loads(json_path.read_text())
    assert data["baseline"] == "paper-fig2" and list(data["controllers"]) == list(NAMES)
    for name in NAMES:
        alone = evaluate_controller(hg.load_controller(name), hg.load_robot(), **SIZE)
        assert data["controllers"][name]["worlds"] == json.loads(json.dumps(alone.rows))
    assert set(data["paired"]) == {"paper-fig4b", "love"}
    assert set(data["paired"]["love"]) == set(COMPARED)
    png = plot.read_bytes()
    assert png[:4] == b"\x89PNG" and len(png) > 10_000
    code, _, err = _main([*args, "--json", str(json_path)], capsys)
    assert code == 2 and "--json" in err and "already exists" in err


def test_one_controller_keeps_its_table_and_json_and_may_plot(tmp_path: Path, capsys) -> None:
    args = ["eval", "--controller", "love", "--worlds", "3", "--seconds", "2"]
    code, out, err = _main([*args, "--json", str(tmp_path / "one.json"), "--plot",
                            str(tmp_path / "one.png")], capsys)  # fmt: skip
    assert code == 0, err
    assert "gathered_per_minute" in out and "95% CI" in out and "Δ" not in out
    data = json.loads((tmp_path / "one.json").read_text())
    assert data["settings"]["controller"] == "love" and "controllers" not in data
    assert (tmp_path / "one.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--controller", "love", "--controller", "love"], "--controller: 'love' is given twice"),
        (["--controller", "love", "--controller", "fear", "--plots", "p"], "--plots"),
        (["--controller", "love", "--plot", "p.gif"], "--plot"),
        (["--controller", "love", "--controller", "agression"], "did you mean 'aggression'"),
    ],
)
def test_bad_comparisons_are_one_line_and_exit_2(args, needle, tmp_path, capsys) -> None:
    code, _, err = _main(["eval", "--worlds", "2", "--seconds", "1", *args], capsys)
    assert code == 2
    (line,) = err.strip().splitlines()
    assert line.startswith("error: ") and needle in line
