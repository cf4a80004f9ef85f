"""The package's import graph: no circles, and the compiled kernels import nothing else of it.

Imports are read from the source with ``ast``: at module level, in ``TYPE_CHECKING`` blocks and
inside functions alike (an import inside a function defers a heavy dependency; it must not hide
a circle). An edge goes from a module to the module it names; importing ``a.b.c`` does not count
as importing the packages ``a`` and ``a.b`` as well, which Python runs first but which only
re-export names.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGE = "huntgather"


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for p in sorted((SRC / PACKAGE).rglob("*.py"))}


def _imports(name: str, path: Path, known: set[str]) -> set[str]:
    """The package's modules that the module imports, anywhere in its source."""
    tree = ast.parse(path.read_text(), filename=str(path))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")
                anchor = anchor[: len(anchor) - node.level + 1]
                base = ".".join([*anchor, base] if base else anchor)
            # `from a import b` names module a.b when there is one, else a name in a.
            targets = [
                f"{base}.{a.name}" if f"{base}.{a.name}" in known else base for a in node.names
            ]
        else:
            continue
        out.update(t for t in targets if t in known and t != name)
    return out


def _graph() -> dict[str, set[str]]:
    modules = _modules()
    known = set(modules)
    return {name: _imports(name, path, known) for name, path in modules.items()}


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One circle in the graph, as the modules along it, or None."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                return [*stack[stack.index(nxt) :], nxt]
            if nxt not in state and (found := visit(nxt)):
                return found
        stack.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state and (found := visit(node)):
            return found
    return None


def test_the_import_graph_has_no_circles():
    cycle = _cycle(_graph())
    assert cycle is None, "import circle: " + " -> ".join(cycle or [])


def test_the_kernels_import_only_the_kernels():
    graph = _graph()
    kernels = [m for m in graph if m == f"{PACKAGE}.kernels" or m.startswith(f"{PACKAGE}.kernels.")]
    assert kernels
    outside = {
        (m, dep)
        for m in kernels
        for dep in graph[m]
        if not (dep == f"{PACKAGE}.kernels" or dep.startswith(f"{PACKAGE}.kernels."))
    }
    assert not outside


@pytest.mark.parametrize(
    "source, expected",
    [
        ("from huntgather.sim import robot\n", {"huntgather.sim.robot"}),
        ("from huntgather.sim.robot import DT\n", {"huntgather.sim.robot"}),
        (
            "if TYPE_CHECKING:\n    from huntgather.sim.scene import Scene\n",
            {"huntgather.sim.scene"},
        ),
        ("def f():\n    import huntgather.sim.scene\n", {"huntgather.sim.scene"}),
        ("from .robot import DT\n", {"huntgather.sim.robot"}),
    ],
)
def test_imports_are_read_in_every_form(tmp_path, source, expected):
    path = tmp_path / "m.py"
    path.write_text(source)
    known = {"huntgather.sim", "huntgather.sim.robot", "huntgather.sim.scene", "huntgather.sim.m"}
    assert _imports("huntgather.sim.m", path, known) == expected


def test_a_circle_is_found():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None
