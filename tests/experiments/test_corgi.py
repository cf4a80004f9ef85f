"""The §4 CORGI experiment runs end to end on a tiny budget and fills every row."""

from huntgather.experiments import EXPERIMENTS, corgi


def test_corgi_is_registered():
    assert EXPERIMENTS["corgi"] is corgi and corgi.COST > 0


def test_corgi_runs_end_to_end_and_measures_every_statement(tmp_path):
    s = corgi.Settings(
        avoid_samples=40,
        correct_samples=16,
        ball_samples=40,
        seconds=6.0,
        training_runs=2,
        runs_per_unseen=1,
        reliabilities=(1.0, 0.7),
    )
    section = corgi.run(tmp_path, settings=s)
    m = section.metrics
    assert m["samples"] == [40, 16, 40]
    for key in (
        "collisions_training",
        "collisions_unseen",
        "no_reverse_unseen",
        "ideal_unseen",
        "no_reverse_training",
        "ideal_training",
    ):
        assert m[key]["mean"] >= 0.0
    assert m["collisions_unseen"]["runs"] == 5
    assert set(m["reliability_sweep"]) == {"1.0", "0.7"}
    assert {"heading_sd_deg", "speed_sd", "halted", "reached"} <= set(m["balls"])
    assert len(m["turns"]) == 3 and len(m["symmetric"]) == 4
    rows = [line for line in section.body.splitlines() if line.startswith("| ")][2:]
    assert len(rows) == 9 + len(s.reliabilities)
    for name in section.figures:
        assert (tmp_path / name).stat().st_size > 10_000
