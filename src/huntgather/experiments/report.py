"""The reproduction report: ``report.md`` for people and ``results.json`` for programs.

Both are written atomically (temporary file, then rename), so a report on disk is either the
old one or the new one, never half of each.
"""

from __future__ import annotations

import datetime as _dt
import json
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from huntgather.experiments.base import Section, jsonable
from huntgather.version import __version__

TITLE = "huntgather: reproducing Wyeth, “Neural Mechanisms for Training Autonomous Robots”"
DEFAULT_SEED_POLICY = (
    "Every random choice flows from fixed seeds written in each experiment's settings "
    "dataclass, so running the same command again gives the same numbers and figures."
)
RESULTS_SCHEMA_VERSION = 1


def _write_atomic(path: Path, text: str) -> None:
    """Write text to path through a temporary file in the same directory."""
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def _quote(text: str) -> str:
    """The paper's words as a Markdown blockquote (blank lines kept inside the quote)."""
    return "\n".join(f"> {line}".rstrip() for line in text.strip().splitlines())


def _anchor(title: str) -> str:
    """A GitHub-style anchor for a heading."""
    kept = "".join(c for c in title.lower() if c.isalnum() or c in " -")
    return kept.replace(" ", "-")


def _header(sections: Sequence[Section], meta: Mapping[str, Any]) -> list[str]:
    """The title and the "how this was made" list."""
    lines = [f"# {TITLE}", "", "## How this report was made", ""]
    if meta.get("command"):
        lines.append(f"- Command: `{meta['command']}`")
    lines += [
        f"- huntgather version: {meta.get('version', __version__)}",
        f"- Date: {meta['date']}",
    ]
    if meta.get("elapsed_seconds") is not None:
        lines.append(f"- Elapsed: {float(meta['elapsed_seconds']):.1f} s")
    timings = meta.get("timings") or {}
    if timings:
        parts = ", ".join(f"{k} {float(v):.1f} s" for k, v in timings.items())
        lines.append(f"- Per experiment: {parts}")
    lines.append(f"- Seeds: {meta.get('seed_policy') or DEFAULT_SEED_POLICY}")
    lines += ["", "Contents:", ""]
    lines += [f"- [{s.title}](#{_anchor(s.title)})" for s in sections]
    return lines


def _section(section: Section) -> list[str]:
    """One section: title, the paper's words, figures, then the body."""
    lines = ["", f"## {section.title}", ""]
    if section.paper.strip():
        lines += ["The paper:", "", _quote(section.paper), ""]
    for name in section.figures:
        lines += [f"![{section.key}: {Path(name).stem}]({name})", ""]
    lines.append(section.body.strip())
    return lines


def write_report(
    sections: Sequence[Section], out_dir: str | os.PathLike[str], meta: Mapping[str, Any]
) -> Path:
    """Write report.md and results.json into out_dir; return the path of report.md.

    Args:
        sections: what the experiments returned, in report order.
        out_dir: the directory that already holds (or will hold) the figures.
        meta: how the report was made: "command", "elapsed_seconds", "seed_policy", and
            optionally "timings" (seconds per section key), "date" and "version".
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    meta = dict(meta)
    meta.setdefault("date", _dt.datetime.now().astimezone().isoformat(timespec="seconds"))
    meta.setdefault("version", __version__)

    lines = _header(sections, meta)
    for section in sections:
        lines += _section(section)
    report = out / "report.md"
    _write_atomic(report, "\n".join(lines) + "\n")

    results = {
        "schema_version": RESULTS_SCHEMA_VERSION,
        "huntgather_version": meta["version"],
        "date": meta["date"],
        "command": meta.get("command"),
        "elapsed_seconds": meta.get("elapsed_seconds"),
        "timings": meta.get("timings") or {},
        "seed_policy": meta.get("seed_policy") or DEFAULT_SEED_POLICY,
        "sections": {
            s.key: {"title": s.title, "figures": list(s.figures), "metrics": s.metrics}
            for s in sections
        },
    }
    text = json.dumps(jsonable(results), indent=2, allow_nan=False, ensure_ascii=False, default=str)
    _write_atomic(out / "results.json", text + "\n")
    return report
