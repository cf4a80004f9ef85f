"""The reproduction report: report.md for people, results.json for programs."""

from __future__ import annotations

import json
import math

from matplotlib.figure import Figure

from huntgather import __version__
from huntgather.experiments.base import Section, table
from huntgather.experiments.report import write_report
from huntgather.plots import save


def _sections(tmp_path) -> list[Section]:
    for name in ("one.png", "two_a.png", "two_b.png"):
        fig = Figure(figsize=(2, 2))
        fig.add_subplot().plot([0, 1], [1, 0])
        save(fig, tmp_path / name)
    return [
        Section(
            "one",
            "Fig 1 — first",
            "The paper said this.\nAnd that.",
            "Body one.\n\n" + table(["a", "b"], [[1, 2.5]]),
            ["one.png"],
            {"value": 1.5, "missing": math.nan, "nested": {"n": [1, 2]}},
        ),
        Section(
            "two",
            "Fig 2 — second",
            "Words of the paper.",
            "Body two.",
            ["two_a.png", "two_b.png"],
            {"count": 3},
        ),
    ]


def test_report_has_both_sections_with_figures(tmp_path) -> None:
    sections = _sections(tmp_path)
    path = write_report(
        sections,
        tmp_path,
        {
            "command": "huntgather reproduce all",
            "elapsed_seconds": 1.25,
            "timings": {"one": 0.5, "two": 0.75},
        },
    )
    assert path == tmp_path / "report.md"
    text = path.read_text()
    assert "# " in text.splitlines()[0]
    assert "## Fig 1 — first" in text and "## Fig 2 — second" in text
    assert text.index("Fig 1 — first") < text.index("Fig 2 — second")
    for name in ("one.png", "two_a.png", "two_b.png"):
        assert f"]({name})" in text
        assert (tmp_path / name).exists()
    assert "> The paper said this.\n> And that." in text
    assert "`huntgather reproduce all`" in text and __version__ in text and "1.2 s" in text
    assert "| a | b |" in text and "Body two." in text


def test_results_json_is_valid_and_complete(tmp_path) -> None:
    write_report(_sections(tmp_path), tmp_path, {"command": "x", "elapsed_seconds": 2.0})
    results = json.loads((tmp_path / "results.json").read_text())
    assert results["huntgather_version"] == __version__
    assert results["elapsed_seconds"] == 2.0 and results["command"] == "x"
    assert set(results["sections"]) == {"one", "two"}
    one = results["sections"]["one"]
    assert one["metrics"] == {"value": 1.5, "missing": None, "nested": {"n": [1, 2]}}
    assert one["figures"] == ["one.png"] and one["title"] == "Fig 1 — first"
    assert results["sections"]["two"]["metrics"] == {"count": 3}
    assert "date" in results and results["seed_policy"]


def test_rewriting_leaves_no_temporary_files(tmp_path) -> None:
    sections = _sections(tmp_path)
    write_report(sections, tmp_path / "out", {"command": "a"})
    write_report(sections[:1], tmp_path / "out", {"command": "b"})
    names = sorted(p.name for p in (tmp_path / "out").iterdir())
    assert names == ["report.md", "results.json"]
    assert "Fig 2" not in (tmp_path / "out" / "report.md").read_text()
