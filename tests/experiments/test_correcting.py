"""Correcting the taught robot: the teacher takes over only where the network errs."""

from __future__ import annotations

import numpy as np

from huntgather.experiments import correcting
from huntgather.experiments.fig6 import Settings as Fig6Settings
from huntgather.sim.network import Network
from huntgather.sim.presets import INPUTS, load_controller

SMALL = correcting.Settings(
    fig6=Fig6Settings(samples=200, try_seconds=5.0, worlds=3, world_seconds=5.0),
    correct_seconds=6.0,
    hold=0.5,
)


def test_a_network_that_stops_everywhere_is_taken_over_and_learns_from_it():
    stop = Network("threshold", INPUTS, np.zeros((2, 4)), [0.0, 0.0], name="stop")
    corrected, how = correcting.correct(stop, SMALL)
    assert how["takeovers"] >= 1 and how["samples"] > 0
    assert 0 < how["teacher_share"] <= 1
    assert not np.array_equal(corrected.bias, stop.bias)  # it learned from the take-overs


def test_the_section_sets_the_corrected_robot_beside_paper_fig4b(tmp_path):
    section = correcting.run(tmp_path, None, SMALL)
    labels = {"taught (one pass)", "corrected by taking over", "paper-fig4b (hand-wired)"}
    assert set(section.metrics["random"]) == labels and set(section.metrics["room"]) == labels
    assert isinstance(section.metrics["as_good_as_fig4b"], bool)
    assert "| paper-fig4b (hand-wired) |" in section.body
    assert load_controller("paper-fig4b").units == "threshold"
