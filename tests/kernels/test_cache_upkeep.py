"""The compiled-kernel cache's upkeep: emptied when a kernel source changes, never at import."""

from __future__ import annotations

import ast
from pathlib import Path

from huntgather.kernels import drop_stale_cache

KERNELS = Path(__file__).resolve().parents[2] / "src" / "huntgather" / "kernels"


def _cache_with_files(tmp_path: Path) -> tuple[Path, Path]:
    sources, cache = tmp_path / "src", tmp_path / "cache"
    sources.mkdir()
    cache.mkdir()
    (sources / "motion.py").write_text("def f():\n    return 1\n")
    for name in ("motion.f-1.py311.nbi", "motion.f-1.py311.1.nbc"):
        (cache / name).write_bytes(b"compiled")
    return sources, cache


def test_a_cache_without_a_stamp_is_emptied_and_stamped(tmp_path):
    sources, cache = _cache_with_files(tmp_path)
    assert drop_stale_cache(cache, sources)
    assert sorted(p.name for p in cache.iterdir()) == ["huntgather-kernels.sha256"]


def test_a_cache_of_the_same_sources_is_kept(tmp_path):
    sources, cache = _cache_with_files(tmp_path)
    drop_stale_cache(cache, sources)
    (cache / "motion.f-1.py311.nbi").write_bytes(b"compiled again")
    assert not drop_stale_cache(cache, sources)
    assert (cache / "motion.f-1.py311.nbi").read_bytes() == b"compiled again"


def test_a_changed_kernel_source_empties_the_cache(tmp_path):
    sources, cache = _cache_with_files(tmp_path)
    drop_stale_cache(cache, sources)
    (cache / "motion.f-1.py311.nbi").write_bytes(b"compiled again")
    (sources / "motion.py").write_text("def f():\n    return 2\n")
    assert drop_stale_cache(cache, sources)
    assert not (cache / "motion.f-1.py311.nbi").exists()


def test_a_cache_that_cannot_be_written_is_left_alone(tmp_path):
    sources, _ = _cache_with_files(tmp_path)
    blocked = tmp_path / "a-file"
    blocked.write_text("not a folder")
    assert not drop_stale_cache(blocked / "cache", sources)
    assert blocked.read_text() == "not a folder"


def test_importing_the_kernels_runs_nothing():
    """Every kernel module's top level only defines names: no call runs as a statement."""
    for path in sorted(KERNELS.glob("*.py")):
        tree = ast.parse(path.read_text(), filename=str(path))
        calls = [
            node.lineno
            for node in tree.body
            if isinstance(node, ast.Expr) and isinstance(node.value, ast.Call)
        ]
        assert calls == [], f"{path.name}: a call at import, line(s) {calls}"
