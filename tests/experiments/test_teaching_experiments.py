"""Figs 5 and 6 and the training-length study run end to end on a small budget."""

import numpy as np

from huntgather.experiments import EXPERIMENTS, fig5, fig6, study


def test_every_teaching_experiment_is_registered():
    assert {"fig5", "fig6", "study"} <= set(EXPERIMENTS)


def test_fig5_measures_every_stop_point(tmp_path):
    s = fig5.Settings(samples=300, every=100, try_seconds=10.0, worlds=3, world_seconds=10.0)
    section = fig5.run(tmp_path, settings=s)
    assert section.metrics["stops"] == [100, 200, 300]
    assert len(section.metrics["collisions_per_minute_random"]) == 3
    assert 0.0 <= section.metrics["turning_error_share"] <= 1.0
    for name in section.figures:
        assert (tmp_path / name).stat().st_size > 10_000


def test_fig6_finds_the_first_corner_and_retrains_from_the_trained_weights(tmp_path):
    s = fig6.Settings(samples=600, try_seconds=15.0, worlds=3, world_seconds=10.0)
    section = fig6.run(tmp_path, settings=s)
    m = section.metrics
    assert m["taught_turn"] in ("left", "right")
    assert 0 <= m["first_corner_sample"] < 600
    assert m["retrain_samples"] == m["first_corner_sample"] + round(s.past_s * s.learn_hz)
    assert 0.0 <= m["agreement_before"] <= 1.0
    assert m["weights_before"] != m["weights_after"] or m["agreement_before"] == 1.0


def test_fig6_one_more_pass_mends_the_unexpected_turn_at_the_first_corner(tmp_path):
    """The paper's settings: the trained robot turns the other way at the first corner than it
    was shown; one more pass through that corner makes it turn the taught way."""
    s = fig6.Settings(worlds=1, world_seconds=1.0)
    m = fig6.run(tmp_path, settings=s).metrics
    assert m["turn_before"] in ("left", "right") and m["turn_before"] != m["taught_turn"]
    assert m["turn_after"] == m["taught_turn"]
    assert m["corner_agreement_after"] > m["corner_agreement_before"]


def test_turn_at_reads_the_heading_change_near_a_place():
    from huntgather import load_robot, load_world, run
    from huntgather.sim.network import Network

    world = load_world(
        {
            "arena": {"width": 4.0, "height": 4.0},
            "walls": False,
            "start": {"x": 1.0, "y": 2.0, "heading_deg": 0},
        }
    )
    left = Network("linear", ["target_left", "target_right"], np.zeros((2, 2)), [0.2, 1.0])
    ep = run(world, load_robot(), left, 5.0, 0)
    assert fig6.turn_at(ep, np.array([1.0, 2.0]), 0.1)[0] == "left"
    assert fig6.turn_at(ep, np.array([3.5, 0.5]), 0.1)[0] == "never reached"


def test_study_compares_taught_and_hand_wired_controllers(tmp_path):
    s = study.Settings(
        samples=200,
        teaching_seeds=(0,),
        stops=(100, 200),
        worlds=2,
        world_seconds=8.0,
        compare_at=200,
        compare_worlds=2,
        compare_seconds=8.0,
        tapping_seeds=(0, 1),
    )
    section = study.run(tmp_path, settings=s)
    assert set(section.metrics["collision_swing"]) == {"widrow-hoff", "perceptron"}
    compare = section.metrics["compare"]
    assert {"paper-fig2", "tapping 0", "tapping 1", "tapping intent"} <= set(compare)
    assert set(section.metrics["tapping"]["lessons"]) == {"0", "1"}
    assert "taught by tapping, Widrow-Hoff (mean of 2 lessons)" in section.body
    assert len(section.figures) == 2
