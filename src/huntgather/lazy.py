"""Packages whose exported names load their modules on first use (PEP 562).

`import huntgather`, a command's ``--help`` and the window's key table stay light because the
packages that gather names from heavier modules (`huntgather`, `huntgather.config`,
`huntgather.live`) import each module only when one of its names is first read.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping, Sequence
from typing import Any

__all__ = ["lazy_exports"]


def lazy_exports(
    package: str, exports: Mapping[str, str], public: Sequence[str]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """A package's module-level ``__getattr__`` and ``__dir__`` for names loaded on first use.

    Args:
        package: the package's ``__name__``.
        exports: each exported name and the module that defines it.
        public: the package's ``__all__`` (listed by ``dir`` whether loaded or not).

    Returns:
        ``(__getattr__, __dir__)``: the first imports a name's module when the name is first
        read and keeps the value in the package, so later reads are plain attribute reads.
    """

    def __getattr__(name: str) -> Any:
        module = exports.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(module), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted({*vars(sys.modules[package]), *public})

    return __getattr__, __dir__
