"""The at-scale study runs end to end on a small budget and counts what it should."""

from huntgather.experiments import EXPERIMENTS, scale
from huntgather.experiments.analysis import FAILURES


def test_scale_scores_every_fitting_preset_and_the_taught_networks_on_the_same_worlds(tmp_path):
    assert EXPERIMENTS["scale"] is scale
    s = scale.Settings(worlds=6, seconds=5.0, chunk=4, fig3_worlds=5)
    m = scale.run(tmp_path, settings=s).metrics
    names = set(m["controllers"])
    assert {"paper-fig2", "paper-fig4b", "taught, Widrow-Hoff", "taught, Perceptron"} <= names
    assert "taught by tapping, Widrow-Hoff" in names
    assert not any(n.startswith("corgi") for n in names)  # they read the real robot's sensors
    for sc in m["controllers"].values():
        assert sc["collisions_per_minute"]["mean"] >= 0 and sc["coverage"]["ci95"] >= 0
    for family in ("random", "beside"):
        assert set(m["fig3_counts"][family]) == set(FAILURES)
        assert all(0 <= k <= 5 for k in m["fig3_counts"][family].values())
