"""The paper's figures as experiments: one module per figure, run by ``huntgather reproduce``.

Each module has ``KEY``, ``TITLE`` and ``run(out_dir, progress) -> Section``.
"""

from __future__ import annotations

import difflib
from types import ModuleType

from huntgather.experiments import (
    corgi,
    correcting,
    experience,
    fig1,
    fig2,
    fig3,
    fig4,
    fig5,
    fig6,
    scale,
    separable,
    study,
    teaching,
)
from huntgather.experiments.base import Progress, Section

EXPERIMENTS: dict[str, ModuleType] = {
    m.KEY: m
    for m in (
        fig1,
        fig2,
        fig3,
        fig4,
        fig5,
        fig6,
        correcting,
        study,
        teaching,
        corgi,
        scale,
        experience,
        separable,
    )
}
"""Every experiment, by key, in the paper's order."""
#: Names that stand for several experiments.
GROUPS: dict[str, tuple[str, ...]] = {"claims": ("experience", "separable")}


class UnknownExperiment(ValueError):
    """An experiment name that is neither a known key nor "all"."""


def resolve(names: list[str]) -> list[str]:
    """Experiment keys for names given on the command line, in paper order, without repeats.

    "all" (or no names) means every experiment, "claims" the studies of the paper's claims
    (§1 and §5). An unknown name raises UnknownExperiment with
    a did-you-mean suggestion.
    """
    wanted: set[str] = set()
    for name in names or ["all"]:
        key = name.strip().lower()
        if key == "all":
            wanted.update(EXPERIMENTS)
        elif key in EXPERIMENTS:
            wanted.add(key)
        elif key in GROUPS:
            wanted.update(GROUPS[key])
        else:
            names_ = [*EXPERIMENTS, *GROUPS, "all"]
            close = difflib.get_close_matches(key, names_, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            known = ", ".join(names_)
            raise UnknownExperiment(f"unknown experiment {name!r}{hint}; known: {known}")
    return [key for key in EXPERIMENTS if key in wanted]


__all__ = ["EXPERIMENTS", "GROUPS", "Progress", "Section", "UnknownExperiment", "resolve"]
