"""The Fig 3 search runs end to end on a small budget and reports consistent numbers."""

from huntgather.experiments import fig3
from huntgather.experiments.analysis import FAILURES


def test_fig3_search_counts_every_failure_and_draws_what_it_found(tmp_path):
    settings = fig3.Settings(worlds=8, seconds=15.0)
    section = fig3.run(tmp_path, settings=settings)
    assert section.key == "fig3"
    for family in fig3.FAMILIES:
        counts = section.metrics[family]
        for kind in FAILURES:
            assert 0 <= counts[kind]["count"] <= settings.worlds
            lo, hi = counts[kind]["ci95"]
            assert lo <= counts[kind]["rate"] <= hi
        assert 0 <= counts["clean"] <= settings.worlds
    for name in section.figures:
        assert (tmp_path / name).stat().st_size > 10_000
    assert "(a) unexplored" in section.body


def test_targets_in_the_beside_family_lie_close_to_an_obstacle():
    w = fig3.beside_world(fig3.Settings(), 7)
    discs = [o for o in w.config.obstacles if o.shape == "disc"]
    for t in w.config.targets:
        gap = min(((t.x - o.x) ** 2 + (t.y - o.y) ** 2) ** 0.5 - o.radius - t.radius for o in discs)
        assert 0.0 < gap <= 0.2 + 1e-9
