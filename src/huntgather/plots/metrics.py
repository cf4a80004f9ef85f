"""Figures of evaluations at scale: metric distributions over worlds, and sweep curves.

The histograms show how one controller's runs spread over many random arenas (with the mean
and its confidence interval marked); the curves show how the means move with obstacle density
or sensor range, one line per controller, with the intervals as error bars.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from huntgather.evaluate.comparison import COMPARED, Comparison
from huntgather.evaluate.evaluation import Evaluation, metric_values
from huntgather.evaluate.sweep import Sweep
from huntgather.plots.trajectory import save

#: Metrics whose distributions are drawn, with axis labels.
DISTRIBUTIONS = {
    "gathered_per_minute": "targets gathered per minute",
    "collisions_per_minute": "collisions per minute",
    "coverage": "coverage (fraction of 0.1 m cells)",
    "distance": "distance driven (m)",
    "longest_stall": "longest stall (s)",
    "first_gather_time": "time of the first gather (s)",
}
#: Metrics drawn against a swept parameter.
CURVES = {
    "gathered_per_minute": "targets gathered per minute",
    "collisions_per_minute": "collisions per minute",
    "coverage": "coverage",
}


def plot_distributions(evaluation: Evaluation, title: str | None = None) -> Figure:
    """One histogram per metric over the evaluation's worlds, mean and interval marked."""
    names = list(DISTRIBUTIONS)
    ncols = 3
    fig = Figure(figsize=(12, 3.6 * math.ceil(len(names) / ncols)), layout="constrained")
    axes = fig.subplots(math.ceil(len(names) / ncols), ncols, squeeze=False).ravel()
    level = evaluation.settings["level"]
    for ax, name in zip(axes, names, strict=False):
        values = metric_values(evaluation.rows, name)
        summary = evaluation.aggregates[name]
        ax.set_xlabel(DISTRIBUTIONS[name])
        ax.set_ylabel("worlds")
        ax.grid(alpha=0.3)
        if not values:
            ax.text(0.5, 0.5, "no values", transform=ax.transAxes, ha="center", va="center")
            continue
        ax.hist(values, bins=min(30, max(5, len(set(values)))), color="tab:blue", alpha=0.75)
        ax.axvline(summary.mean, color="black", lw=1.2, label=f"mean {summary.mean:.3g}")
        if math.isfinite(summary.ci_low):
            ax.axvspan(
                summary.ci_low,
                summary.ci_high,
                color="tab:orange",
                alpha=0.35,
                label=f"{level:.0%} CI [{summary.ci_low:.3g}, {summary.ci_high:.3g}]",
            )
        ax.set_title(f"n = {summary.n}", fontsize=9)
        ax.legend(fontsize=7)
    for ax in axes[len(names) :]:
        ax.set_visible(False)
    if title:
        fig.suptitle(title, fontsize=11)
    return fig


def plot_against(sweep: Sweep, parameter: str, xlabel: str, title: str | None = None) -> Figure:
    """Mean metrics against one swept parameter ("density" or "range"), one line per controller.

    Error bars are the summaries' confidence intervals; the other grid axes should hold one value.
    """
    if parameter not in ("density", "range"):
        raise ValueError(f"parameter must be 'density' or 'range', got {parameter!r}")
    fig = Figure(figsize=(4.2 * len(CURVES), 3.8), layout="constrained")
    axes = fig.subplots(1, len(CURVES), squeeze=False)[0]
    controllers = list(dict.fromkeys(s["controller"] for s in sweep.summaries))
    for ax, (name, label) in zip(axes, CURVES.items(), strict=True):
        for controller in controllers:
            points = sorted(
                (
                    (s[parameter], s["metrics"][name])
                    for s in sweep.summaries
                    if s["controller"] == controller and s[parameter] is not None
                ),
                key=lambda p: p[0],
            )
            if not points:
                continue
            x = np.array([p[0] for p in points], dtype=float)
            mean = np.array([p[1].mean for p in points])
            low = mean - np.array([p[1].ci_low for p in points])
            high = np.array([p[1].ci_high for p in points]) - mean
            yerr = np.nan_to_num(np.vstack([low, high]))
            ax.errorbar(x, mean, yerr=yerr, marker="o", ms=3.5, capsize=3, label=controller)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    if title:
        fig.suptitle(title, fontsize=11)
    return fig


def write_evaluation_plots(
    evaluation: Evaluation,
    out: str | os.PathLike[str],
    density_sweep: Sweep | None = None,
    range_sweep: Sweep | None = None,
) -> list[Path]:
    """Write distributions.png, and density.png / range.png for the sweeps given; their paths."""
    out = Path(out)
    name = evaluation.settings["controller"] or "controller"
    paths = [
        save(
            plot_distributions(evaluation, f"{name} on {len(evaluation.rows)} random worlds"),
            out / "distributions.png",
        )
    ]
    figures: Sequence[tuple[Sweep | None, str, str, str]] = (
        (density_sweep, "density", "random obstacles in the 4 m x 4 m arena", "density.png"),
        (range_sweep, "range", "sensor range (m)", "range.png"),
    )
    for sweep, parameter, xlabel, filename in figures:
        if sweep is not None:
            fig = plot_against(sweep, parameter, xlabel, f"{name}: performance against {xlabel}")
            paths.append(save(fig, out / filename))
    return paths


#: Most worlds a comparison figure draws one by one (all of them count in the means).
PAIRED_WORLDS = 200


def plot_comparison(comparison: Comparison, title: str | None = None) -> Figure:
    """The controllers of a comparison side by side, one panel per compared metric.

    Each controller is a column: its worlds as faint points, joined world by world to the
    next column by faint lines (the comparison is paired), and its mean with the confidence
    interval as an error bar. The baseline's column comes first.
    """
    labels = list(comparison.evaluations)
    x = np.arange(len(labels), dtype=float)
    fig = Figure(figsize=(1.6 + 1.5 * len(labels) * len(COMPARED), 4.2), layout="constrained")
    axes = fig.subplots(1, len(COMPARED), squeeze=False)[0]
    level = comparison.settings["level"]
    for ax, name in zip(axes, COMPARED, strict=True):
        per_world = []
        for evaluation in comparison.evaluations.values():
            values = {
                row["seed"]: row["metrics"][name]
                for row in evaluation.rows[:PAIRED_WORLDS]
                if row["metrics"] is not None and row["metrics"][name] is not None
            }
            per_world.append(values)
        seeds = sorted(set().union(*per_world))
        for seed in seeds:
            ys = [values.get(seed, np.nan) for values in per_world]
            ax.plot(x, ys, color="0.6", lw=0.5, alpha=0.35, marker="o", ms=2.5, zorder=1)
        for i, evaluation in enumerate(comparison.evaluations.values()):
            s = evaluation.aggregates[name]
            if not math.isfinite(s.mean):
                continue
            yerr = None
            if math.isfinite(s.ci_low):
                yerr = [[s.mean - s.ci_low], [s.ci_high - s.mean]]
            ax.errorbar(
                x[i], s.mean, yerr=yerr, marker="D", ms=6, capsize=5, lw=1.8, color=f"C{i}",
                zorder=3,
            )  # fmt: skip
        ax.set_xticks(x, labels, rotation=20 if len(labels) > 3 else 0, fontsize=8)
        ax.set_xlim(-0.5, len(labels) - 0.5)
        ax.set_ylabel(CURVES[name])
        ax.grid(alpha=0.3, axis="y")
        ax.set_title(f"mean and {level:.0%} CI; grey: each world", fontsize=8)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig
