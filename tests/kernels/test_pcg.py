"""The compiled generator (kernels.pcg) is numpy's default_rng, word for word, and the placer
that draws from it lays out the same arenas on any number of threads and for any generator."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numba import njit

from huntgather import kernels
from huntgather.evaluate.evaluation import random_world
from huntgather.kernels import pcg
from huntgather.sim.world import World, random_discs_of_seeds

SEEDS = [0, 1, 7, 12345, 2**32 - 1, 2**32, 2**40 + 7, 2**63 + 5, 2**64 - 1, *range(100, 140)]
WORD = (1 << 64) - 1


@njit
def high_word(a: np.uint64, b: np.uint64) -> np.uint64:
    return pcg.mulhi(a, b)


@given(st.integers(0, WORD), st.integers(0, WORD))
def test_mulhi_is_the_high_word_of_the_whole_product(a, b):
    """Against Python's unbounded integers (the generator's 128-bit step rests on it)."""
    assert int(high_word(np.uint64(a), np.uint64(b))) == (a * b) >> 64


def test_mulhi_at_the_extremes():
    for a, b in [(0, WORD), (WORD, WORD), (1 << 63, 2), (1 << 32, 1 << 32), (WORD, 1)]:
        assert int(high_word(np.uint64(a), np.uint64(b))) == (a * b) >> 64


def test_seeded_states_and_draws_equal_numpys():
    gens = np.zeros((len(SEEDS), 4), dtype=np.uint64)
    pcg.seed_generators(np.array(SEEDS, dtype=np.uint64), gens)
    for seed, gen in zip(SEEDS, gens, strict=True):
        rng = np.random.default_rng(seed)
        state = rng.bit_generator.state["state"]
        words = [state["state"] >> 64, state["state"] & WORD, state["inc"] >> 64]
        assert [int(w) for w in gen] == [*words, state["inc"] & WORD]
        np.testing.assert_array_equal(pcg.doubles(gen, 500), rng.random(500))


def test_layouts_do_not_depend_on_the_thread_count():
    cfg = random_world(20, 6).config
    seeds = list(range(200))
    try:
        kernels.set_threads(1)
        one = random_discs_of_seeds(cfg, seeds)
        kernels.set_threads(2)
        two = random_discs_of_seeds(cfg, seeds)
    finally:
        kernels.set_threads()
    for a, b in zip(one, two, strict=True):
        np.testing.assert_array_equal(a, b)
    assert 0 < one[1].sum() < len(seeds)  # some seeds do not fit


@pytest.mark.parametrize("seed", [3, 2**70])
def test_other_generators_and_huge_seeds_give_the_same_layouts(seed):
    """Seeds past 2**64 go through numpy's own seeding; a non-PCG64 generator through the
    Python placer, which lays out what the compiled one would from the same draws."""
    world = random_world(12, 4)
    layouts, fits = random_discs_of_seeds(world.config, [seed])
    assert fits[0]
    want = world.populate(np.random.default_rng(seed)).config
    assert world.with_discs(layouts[0]).config == want
    mt = World.populate(world, np.random.Generator(np.random.MT19937(seed)))
    assert mt.config != want and len(mt.config.obstacles) == 12
