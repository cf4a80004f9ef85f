"""The learner's options on the command line: ``--average``, ``--pocket``, ``--learning-rate``.

``teach``, ``drive`` and ``robot --teach`` take the same options, which become fields of
the lesson's one settings object (`huntgather.teach.settings.TeachingSettings`): averaged
weights (from the n-th update on), Gallant's pocket (the Perceptron rules), a learning rate
that decays (``invscaling``, η / t^``--power-t``) or adapts to the size of the input
(``normalised``, η / (1 + |x|²)), and least squares' ``--keep-rests``.
:func:`learner_options` checks them together with the rule and names the option in its
one-line message; `--average` and `--power-t` are also held to
their ranges (`config.limits`) by `cli.option_limits`, as every numeric option is.
"""

from __future__ import annotations

import functools
import inspect
from collections.abc import Callable
from typing import Annotated, Any

import typer

from huntgather.cli.common import _choice

__all__ = [
    "LEARNER_OPTIONS",
    "RECORDED_OPTIONS",
    "AverageOption",
    "KeepRestsOption",
    "LearningRateOption",
    "PocketOption",
    "PowerTOption",
    "learner_options",
    "with_learner_options",
]

AverageOption = Annotated[
    int | None,
    typer.Option(
        "--average",
        help="Online rules: drive by the mean of the weights after each update, from the N-th "
        "update on (1: from the first); the averaged Widrow-Hoff or Perceptron.",
    ),
]
PocketOption = Annotated[
    bool | None,
    typer.Option(
        "--pocket",
        help="Perceptron: drive by the weights with the longest run of correct outputs so far.",
    ),
]
LearningRateOption = Annotated[
    str,
    typer.Option(
        "--learning-rate",
        help="Online rules: constant (eta), invscaling (eta / t^power-t at update t) or "
        "normalised (eta / (1 + |x|^2)).",
    ),
]
KeepRestsOption = Annotated[
    bool | None,
    typer.Option(
        "--keep-rests",
        help="Least squares: where you stood still beside a ball, the robot's mean output is "
        "exactly yours, so that it stops where you stopped.",
    ),
]
#: `replay`'s forms, which can also turn off what a recording was taught with.
RecordedPocketOption = Annotated[
    bool | None,
    typer.Option(
        "--pocket/--no-pocket",
        help="Perceptron: with or without the pocket; default: as recorded.",
    ),
]
RecordedKeepRestsOption = Annotated[
    bool | None,
    typer.Option(
        "--keep-rests/--no-keep-rests",
        help="Least squares: keep the rests at a ball, or not; default: as recorded.",
    ),
]
NoAverageOption = Annotated[
    bool,
    typer.Option("--no-average", help="Online rules: drive by the weights, not their average."),
]
PowerTOption = Annotated[
    float | None,
    typer.Option("--power-t", help="The exponent of --learning-rate invscaling; default 0.25."),
]


#: The options `with_learner_options` gives a command: their types and defaults, by name.
LEARNER_OPTIONS: dict[str, tuple[Any, Any]] = {
    "average": (AverageOption, None),
    "pocket": (PocketOption, None),
    "learning_rate": (LearningRateOption, "constant"),
    "power_t": (PowerTOption, None),
    "keep_rests": (KeepRestsOption, None),
}
#: `replay`'s: the same, but each option can also be turned off, and --learning-rate has no
#: default (the recorded one).
RECORDED_OPTIONS: dict[str, tuple[Any, Any]] = {
    **LEARNER_OPTIONS,
    "pocket": (RecordedPocketOption, None),
    "learning_rate": (LearningRateOption, None),
    "keep_rests": (RecordedKeepRestsOption, None),
    "no_average": (NoAverageOption, False),
}


def with_learner_options(
    command: Callable[..., None] | None = None, *, recorded: bool = False
) -> Any:
    """A command that also takes the learner's options, handed to it as one mapping, learner.

    The options are declared once, here: each command that teaches (``teach``, ``drive``,
    ``robot``) or re-learns (``replay``) takes a ``learner`` parameter instead, the values
    given by option name (`learner_options`' arguments but the rule), and the command line
    shows the options after the command's own. Used bare (``@with_learner_options``), or with
    recorded=True for a command that changes a recording's options (``replay``:
    `RECORDED_OPTIONS`, which can also turn them off).
    """
    table = RECORDED_OPTIONS if recorded else LEARNER_OPTIONS

    def wrap(command: Callable[..., None]) -> Callable[..., None]:
        signature = inspect.signature(command)
        own = [p for p in signature.parameters.values() if p.name != "learner"]
        added = [
            inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=default,
                              annotation=kind)
            for name, (kind, default) in table.items()
        ]  # fmt: skip

        @functools.wraps(command)
        def with_options(*args: Any, **kwargs: Any) -> None:
            learner = {name: kwargs.pop(name) for name in table}
            command(*args, learner=learner, **kwargs)

        with_options.__signature__ = signature.replace(parameters=[*own, *added])  # type: ignore[attr-defined]
        annotations = {k: v for k, v in command.__annotations__.items() if k != "learner"}
        added_kinds = {name: kind for name, (kind, _) in table.items()}
        with_options.__annotations__ = annotations | added_kinds
        return with_options

    return wrap if command is None else wrap(command)


def learner_options(
    rule: str,
    average: int | None,
    pocket: bool | None,
    learning_rate: str | None,
    power_t: float | None,
    keep_rests: bool | None = None,
    no_average: bool = False,
) -> dict[str, Any]:
    """The learner options given, as `TeachingSettings` fields, checked against the rule.

    Only the options given are returned (``--learning-rate`` always but in `replay`), so that
    a lesson without them is exactly the lesson it was before them. An option turned off
    (``replay``'s ``--no-pocket``, ``--no-keep-rests``, ``--no-average``) is returned off.

    Args:
        rule: the lesson's rule, already checked.
        average: ``--average`` (None: not given), held to its range already.
        pocket: ``--pocket`` (True), ``--no-pocket`` (False) or neither (None).
        learning_rate: ``--learning-rate`` (None: not given, as `replay` has it).
        power_t: ``--power-t`` (None: not given), held to its range already.
        keep_rests: ``--keep-rests`` (True), ``--no-keep-rests`` (False) or neither (None).
        no_average: ``--no-average``.

    Raises:
        ValueError: one line naming the option: an option the rule has not, an unknown
            schedule, ``--pocket`` with ``--average``, ``--average`` with ``--no-average``, or
            ``--power-t`` without invscaling.
    """
    from huntgather.teach.checks import LEARNING_RATES

    if learning_rate is not None:
        learning_rate = _choice("--learning-rate", learning_rate, LEARNING_RATES)
    given = {
        "--average": average is not None,
        "--pocket": pocket is True,
        "--learning-rate": learning_rate not in (None, "constant"),
        "--power-t": power_t is not None,
    }
    if rule == "least-squares":
        for option, on in given.items():
            if on:
                raise ValueError(
                    f"{option} is an online rule's option; --rule least-squares has no learning "
                    "rate and keeps every sample exactly"
                )
    if keep_rests and rule != "least-squares":
        raise ValueError(f"--keep-rests is a least-squares option; --rule {rule} has none")
    if pocket and not rule.startswith("perceptron"):
        raise ValueError(f"--pocket is a Perceptron option; --rule {rule} has none")
    if pocket and average is not None:
        raise ValueError("--pocket and --average are two ways to keep weights: give one")
    if no_average and average is not None:
        raise ValueError("--average and --no-average: give one")
    if power_t is not None and learning_rate != "invscaling":
        raise ValueError("--power-t is the exponent of --learning-rate invscaling; give both")
    options: dict[str, Any] = {}
    if average is not None or no_average:
        options["average"] = False if no_average else average
    if pocket is not None:
        options["pocket"] = pocket
    if learning_rate is not None:
        options["learning_rate"] = learning_rate
    if power_t is not None:
        options["power_t"] = power_t
    if keep_rests is not None:
        options["keep_rests"] = keep_rests
    return options
