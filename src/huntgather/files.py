"""Where the shipped YAML files live: the worlds, robots and controllers users copy.

In a checkout (and an editable install) they are the source tree's `worlds/`, `robots/` and
`controllers/`. An installed wheel carries copies under `<prefix>/share/huntgather/`, so the
experiments and the Gymnasium environments find them without the checkout.
"""

from __future__ import annotations

import difflib
import os
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

KINDS = ("worlds", "robots", "controllers")
_HERE = Path(__file__).resolve().parent
UNKNOWN_FILE = "no shipped {kind} file {name!r}{hint}; shipped: {known}"
BUNDLED_HINT = "; a bundled {kind} of that name exists: use --{kind} {stem}"


def shipped_dir(kind: str) -> Path:
    """The directory of one kind of shipped file ("worlds", "robots" or "controllers").

    Raises:
        ValueError: for another kind.
        FileNotFoundError: when neither the checkout nor an installed copy has it.
    """
    if kind not in KINDS:
        raise ValueError(f"unknown kind {kind!r}; known: {', '.join(KINDS)}")
    places = [_HERE.parents[1] / kind]
    # An installed wheel: <prefix>/lib/pythonX.Y/site-packages/huntgather -> <prefix>/share.
    prefixes = [_HERE.parents[3], Path(sys.prefix), Path(sys.base_prefix)]
    places += [p / "share" / "huntgather" / kind for p in prefixes]
    for place in places:
        if place.is_dir() and any(place.glob("*.yaml")):
            return place
    raise FileNotFoundError(f"no {kind}/ directory found (looked in {', '.join(map(str, places))})")


def shipped(kind: str, name: str) -> Path:
    """One shipped file by name, with or without ".yaml".

    For example ``shipped("worlds", "paper-arena")``.
    """
    folder = shipped_dir(kind)
    stem = name[:-5] if name.endswith(".yaml") else name
    path = folder / f"{stem}.yaml"
    if not path.is_file():
        known = sorted(p.stem for p in folder.glob("*.yaml"))
        close = difflib.get_close_matches(stem, known, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise FileNotFoundError(
            UNKNOWN_FILE.format(kind=kind[:-1], name=name, hint=hint, known=", ".join(known))
        )
    return path


def by_name(
    kind: str, source: str | os.PathLike[str] | Mapping[str, Any]
) -> str | os.PathLike[str] | Mapping[str, Any]:
    """A shipped file for a bare name that is not a file here ("paper-arena"), else source as is.

    So `load_world("paper-arena")` and `--world paper-arena` work from any directory, while a
    path that exists, a path with a folder or a ".yaml", and a mapping are left alone.

    Raises:
        ConfigError: "no such file", with a did-you-mean, for a bare name close to a shipped one.
    """
    if isinstance(source, Mapping):
        return source
    path = Path(source)
    if path.exists() or path.suffix or path.parent != Path("."):
        return source
    try:
        return shipped(kind, path.name)
    except FileNotFoundError:
        pass
    known = [p.stem for p in shipped_dir(kind).glob("*.yaml")]
    close = difflib.get_close_matches(path.name, known, n=1)
    if close:
        # Here, not at the top: importing huntgather.config runs the package, which imports this.
        from huntgather.config.errors import NO_SUCH_FILE, ConfigError

        hint = f"{NO_SUCH_FILE} (did you mean the shipped {kind[:-1]} {close[0]!r}?)"
        raise ConfigError(os.fspath(source), "", hint)
    return source


def bundled_hint(source: str | os.PathLike[str]) -> str:
    """The hint for a missing path whose stem names a shipped file, else "".

    `--world worlds/paper-arena.yaml` run outside the checkout finds no file, while
    `--world paper-arena` would: this says so, to end the "no such file" line. A folder named
    after a kind ("robots/paper.yaml") looks in that kind only; otherwise in each kind in turn.
    """
    path = Path(source)
    if path.suffix not in ("", ".yaml"):
        return ""
    kinds = [path.parent.name] if path.parent.name in KINDS else KINDS
    for kind in kinds:
        try:
            if (shipped_dir(kind) / f"{path.stem}.yaml").is_file():
                return BUNDLED_HINT.format(kind=kind[:-1], stem=path.stem)
        except FileNotFoundError:
            continue
    return ""
