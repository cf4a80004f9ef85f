"""The batched vector environment against Gymnasium's own SyncVectorEnv and vector wrappers."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode, SyncVectorEnv
from gymnasium.wrappers.vector import RecordEpisodeStatistics

from huntgather.envs.hunt_gather import HuntGatherEnv
from huntgather.envs.vector import STEP_FINISHED, HuntGatherVectorEnv
from huntgather.envs.view import SIZE, STRIP

#: Short episodes that end at different times: a collision ends them, and so does the time limit.
ENDING = {
    "name": "ending",
    "arena": {"width": 2.5, "height": 2.5},
    "start": {"x": 1.25, "y": 1.25, "heading_deg": 30},
    "random": {"obstacles": 3, "targets": 2},
    "end_on_collision": True,
}
KW = {"world": ENDING, "max_seconds": 2.0}


def _same(a, b, where):
    assert a.keys() == b.keys(), where
    for key in a:
        if isinstance(a[key], dict):
            _same(a[key], b[key], f"{where}/{key}")
        elif a[key].dtype == object:
            for x, y in zip(a[key], b[key], strict=True):
                np.testing.assert_array_equal(x, y, err_msg=f"{where}/{key}")
        else:
            assert a[key].dtype == b[key].dtype, f"{where}/{key}"
            np.testing.assert_array_equal(a[key], b[key], err_msg=f"{where}/{key}")


def _pair(n, mode, **kw):
    vec = HuntGatherVectorEnv(n, autoreset_mode=mode, **kw)
    sync = SyncVectorEnv([lambda: HuntGatherEnv(**kw) for _ in range(n)], autoreset_mode=mode)
    return vec, sync


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
def test_every_step_agrees_with_sync_vector_env_through_autoresets(mode):
    vec, sync = _pair(4, mode, **KW)
    assert vec.metadata["autoreset_mode"] == mode
    (o1, i1), (o2, i2) = vec.reset(seed=3), sync.reset(seed=3)
    np.testing.assert_array_equal(o1, o2)
    _same(i1, i2, "reset")
    rng = np.random.default_rng(0)
    ends = 0
    for n in range(90):
        actions = rng.uniform(-1, 1, size=(4, 2)).astype(np.float32)
        a, b = vec.step(actions), sync.step(actions)
        for x, y in zip(a[:4], b[:4], strict=True):
            np.testing.assert_array_equal(x, y, err_msg=f"step {n}")
        _same(a[4], b[4], f"step {n}")
        ends += int(np.sum(a[2] | a[3]))
    assert ends > 8


def test_a_partial_reset_agrees_with_sync_vector_env():
    vec, sync = _pair(3, AutoresetMode.NEXT_STEP, **KW)
    vec.reset(seed=1)
    sync.reset(seed=1)
    rng = np.random.default_rng(2)
    for n in range(30):
        if n in (5, 17):
            mask = np.array([False, True, n == 17])
            seed = None if n == 5 else [None, 40, 41]
            (o1, i1), (o2, i2) = (
                env.reset(seed=seed, options={"reset_mask": mask.copy()}) for env in (vec, sync)
            )
            np.testing.assert_array_equal(o1, o2)
            _same(i1, i2, f"reset {n}")
        actions = rng.uniform(-1, 1, size=(3, 2)).astype(np.float32)
        a, b = vec.step(actions), sync.step(actions)
        for x, y in zip(a[:4], b[:4], strict=True):
            np.testing.assert_array_equal(x, y, err_msg=f"step {n}")
        _same(a[4], b[4], f"step {n}")


def test_record_episode_statistics_counts_each_episode_once():
    """8 environments, 2 s episodes, 10 s: four episodes each (a step to reset between)."""
    counts = []
    for env in _pair(8, AutoresetMode.NEXT_STEP, max_seconds=2.0):
        stats = RecordEpisodeStatistics(env, buffer_length=1000)
        stats.reset(seed=0)
        for _ in range(100):  # 10 s of 0.1 s steps
            stats.step(np.zeros((8, 2), dtype=np.float32))
        counts.append(stats.episode_count)
        assert list(stats.length_queue) == [20] * stats.episode_count
    assert counts == [32, 32]


def test_with_autoreset_disabled_finished_environments_must_be_reset_first():
    vec = HuntGatherVectorEnv(2, autoreset_mode=AutoresetMode.DISABLED, max_seconds=0.2)
    vec.reset(seed=0)
    vec.step(np.zeros((2, 2), dtype=np.float32))
    *_, truncated, _ = vec.step(np.zeros((2, 2), dtype=np.float32))
    assert truncated.all()
    with pytest.raises(RuntimeError, match=STEP_FINISHED.split("{")[0]):
        vec.step(np.zeros((2, 2), dtype=np.float32))
    vec.reset(options={"reset_mask": np.array([True, True])})
    assert not vec.step(np.zeros((2, 2), dtype=np.float32))[3].any()
    with pytest.raises(ValueError, match="autoreset_mode"):
        HuntGatherVectorEnv(2, autoreset_mode="sometimes")


def test_the_spec_gives_the_episode_length_in_environment_steps():
    assert gym.make("huntgather/HuntGather-v0").spec.max_episode_steps == 600
    assert gym.make("huntgather/HuntGather-v0", max_seconds=2.0).spec.max_episode_steps == 20
    vec = gym.make_vec(
        "huntgather/HuntGather-v0", num_envs=2, vectorization_mode="vector_entry_point"
    )
    assert vec.spec.max_episode_steps == 600
    assert vec.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    # The default arena has as many targets as `huntgather eval` places.
    assert HuntGatherEnv().world.config.random.targets == 4


def test_rendering_gives_each_environments_frame_as_the_single_environment_draws_it():
    kw = {"max_seconds": 1.0}
    vec = HuntGatherVectorEnv(2, render_mode="rgb_array", **kw)
    singles = [HuntGatherEnv(render_mode="rgb_array", **kw) for _ in range(2)]
    vec.reset(seed=9)
    for i, env in enumerate(singles):
        env.reset(seed=9 + i)
    rng = np.random.default_rng(1)
    for _ in range(10):  # to the time limit
        actions = rng.uniform(-1, 1, size=(2, 2)).astype(np.float32)
        vec.step(actions)
        frames = vec.render()
        assert len(frames) == 2
        for frame, env, action in zip(frames, singles, actions, strict=True):
            env.step(action)
            np.testing.assert_array_equal(frame, env.render())


def test_a_frame_shows_the_readings_time_and_score_under_the_arena():
    env = HuntGatherEnv(render_mode="rgb_array")
    env.reset(seed=0)
    first = env.render()
    assert first.shape == (SIZE[1], SIZE[0], 3)
    for _ in range(5):
        env.step(np.ones(2, dtype=np.float32))
    later = env.render()
    strip = slice(SIZE[1] - STRIP, SIZE[1])
    assert later[strip].std() > 0
    assert not np.array_equal(first[strip], later[strip])  # the time moved on
