"""The Gymnasium environment: Gymnasium's own checker, seeding, errors, and the engine's physics."""

import re
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import huntgather as hg
from huntgather.envs import IDS
from huntgather.envs.hunt_gather import (
    BAD_ACTION_SHAPE,
    BAD_ACTION_VALUE,
    NOT_RESET,
    HuntGatherEnv,
    network_policy,
)


@pytest.mark.parametrize("env_id", IDS)
def test_every_registered_environment_passes_gymnasiums_checker(env_id):
    env = gym.make(env_id, render_mode="rgb_array")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped)
    env.reset(seed=0)
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    assert frame.std() > 0  # something is drawn
    env.close()


def _episode(env, seed, steps=80):
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    out = [obs]
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        out.append(np.concatenate([obs, [reward, terminated, truncated], info["pose"]]))
        if terminated or truncated:
            break
    return out


def test_the_same_seed_gives_the_same_episode_and_another_seed_another_world():
    env = gym.make("huntgather/HuntGather-v0")
    a, b, c = _episode(env, 7), _episode(env, 7), _episode(env, 8)
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x, y)
    assert not np.array_equal(a[0], c[0]) or not np.array_equal(a[-1], c[-1])


def test_step_before_reset_and_bad_actions_raise_clear_errors():
    env = HuntGatherEnv()
    with pytest.raises(RuntimeError, match=re.escape(NOT_RESET)):
        env.step(np.zeros(2, dtype=np.float32))
    env.reset(seed=0)
    with pytest.raises(ValueError, match=BAD_ACTION_VALUE.split("{")[0]):
        env.step(np.array([np.nan, 0.0]))
    with pytest.raises(ValueError, match=BAD_ACTION_SHAPE.split("{")[0]):
        env.step(np.zeros(3))
    with pytest.raises(ValueError, match="action_type"):
        HuntGatherEnv(action_type="joystick")


def test_driving_the_env_with_a_network_is_the_engines_own_run():
    """Same world, same network: the environment's poses equal huntgather.run's at every step."""
    world = hg.load_world("worlds/paper-arena.yaml")
    net = hg.load_controller("paper-fig2")
    env = HuntGatherEnv(world=world, frame_skip=1, max_seconds=6.0)
    obs, _ = env.reset(seed=0)
    policy = network_policy(net, env)
    done = False
    while not done:
        obs, _, terminated, truncated, _ = env.step(policy(obs))
        done = terminated or truncated
    episode = hg.run(world, hg.load_robot(), net, 6.0, seed=0)
    np.testing.assert_allclose(np.array(env.path), episode.poses, atol=1e-12)


def test_gathering_is_rewarded_and_ends_the_episode_when_no_target_is_left():
    world = hg.load_world(
        {
            "arena": {"width": 3.0, "height": 3.0},
            "targets": [{"x": 1.0, "y": 1.5}],
            "start": {"x": 0.5, "y": 1.5, "heading_deg": 0},
        }
    )
    env = HuntGatherEnv(world=world)
    obs, _ = env.reset(seed=0)
    policy = network_policy(hg.load_controller("paper-fig4b"), env)
    total, terminated, truncated = 0.0, False, False
    while not (terminated or truncated):
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += reward
    assert terminated and not truncated
    assert total == 1.0 and info["gathered"] == 1


def test_collisions_cost_the_penalty_and_the_time_limit_truncates():
    world = hg.load_world(
        {"arena": {"width": 2.0, "height": 2.0}, "start": {"x": 1.0, "y": 1.0, "heading_deg": 0}}
    )
    env = HuntGatherEnv(world=world, max_seconds=8.0, collision_penalty=2.5)
    env.reset(seed=0)
    total, steps, terminated, truncated = 0.0, 0, False, False
    while not (terminated or truncated):
        _, reward, terminated, truncated, info = env.step(np.ones(2, dtype=np.float32))
        total += reward
        steps += 1
    assert truncated and not terminated and steps == 80
    assert info["collisions"] == 1 and total == -2.5


def test_unit_actions_drive_the_motors_through_the_motor_matrix():
    env = gym.make("huntgather/HuntGatherCorgi-v0").unwrapped
    env.reset(seed=0)
    np.testing.assert_array_equal(env.motors_for(np.array([1, 0, 0, 1])), [1.0, -1.0])
    np.testing.assert_array_equal(env.motors_for(np.array([0, 0, 1, 0])), [0.0, 1.0])


@pytest.mark.parametrize("action", [[0.7, 0, 0, 0], [2, 0, 0, 0], [-1, 0, 0, 0], [0, 0, 0.5, 1]])
def test_unit_actions_other_than_0_and_1_are_refused_not_rounded(action):
    env = gym.make("huntgather/HuntGatherCorgi-v0").unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match="must hold only 0 and 1"):
        env.step(np.array(action, dtype=float))


def test_the_vector_environment_steps_every_world_as_its_single_environment_would():
    vec = gym.make_vec(
        "huntgather/HuntGather-v0", num_envs=3, vectorization_mode="vector_entry_point"
    )
    obs, _ = vec.reset(seed=20)
    singles = [gym.make("huntgather/HuntGather-v0").unwrapped for _ in range(3)]
    single_obs = [env.reset(seed=20 + i)[0] for i, env in enumerate(singles)]
    np.testing.assert_array_equal(obs, np.stack(single_obs))
    rng = np.random.default_rng(0)
    for _ in range(40):
        actions = rng.uniform(-1, 1, size=(3, 2)).astype(np.float32)
        obs, rewards, terminated, truncated, _ = vec.step(actions)
        for i, env in enumerate(singles):
            o, r, te, tr, _ = env.step(actions[i])
            np.testing.assert_array_equal(obs[i], o)
            assert (rewards[i], terminated[i], truncated[i]) == (r, te, tr)
    with pytest.raises(ValueError, match=BAD_ACTION_SHAPE.split("{")[0]):
        vec.step(np.zeros((2, 2)))


def test_human_rendering_opens_a_window_steps_and_closes_headless():
    env = gym.make("huntgather/HuntGather-v0", render_mode="human")
    env.reset(seed=0)
    for _ in range(3):
        assert env.step(np.ones(2, dtype=np.float32))[0].shape == (4,)
    assert env.render() is None
    env.close()


def test_rendering_does_not_change_a_noisy_episode():
    """The real-robot profile's sensors are noisy: drawing a frame must not use up draws."""
    runs = []
    for mode in (None, "rgb_array"):
        env = gym.make("huntgather/HuntGatherCorgi-v0", render_mode=mode)
        obs, _ = env.reset(seed=5)
        seen = [obs]
        for _ in range(30):
            if mode is not None:
                env.render()
            seen.append(env.step(np.array([1, 0, 1, 0]))[0])
        runs.append(np.array(seen))
    np.testing.assert_array_equal(runs[0], runs[1])


def test_shaping_rewards_each_metre_closed_on_the_nearest_target():
    world = hg.load_world(
        {
            "arena": {"width": 4.0, "height": 3.0},
            "targets": [{"x": 3.0, "y": 1.5}, {"x": 3.9, "y": 2.9}],
            "start": {"x": 0.5, "y": 1.5, "heading_deg": 0},
        }
    )
    plain, shaped = HuntGatherEnv(world=world), HuntGatherEnv(world=world, shaping=2.0)
    plain.reset(seed=0)
    shaped.reset(seed=0)
    half = np.full(2, 0.5, dtype=np.float32)
    for _ in range(20):
        _, r0, *_ = plain.step(half)
        _, r1, *_ = shaped.step(half)
        # Straight on at 0.15 m/s for 0.1 s, towards the target ahead (the nearer one).
        assert r0 == 0.0
        assert r1 == pytest.approx(2.0 * 0.015, abs=1e-12)


def test_shaping_adds_only_the_start_distance_minus_the_end_distance_over_an_episode():
    from huntgather.envs.hunt_gather import target_distance
    from huntgather.envs.vector import HuntGatherVectorEnv

    vec = HuntGatherVectorEnv(3, shaping=1.0, max_seconds=6.0)
    plain = HuntGatherVectorEnv(3, max_seconds=6.0)
    vec.reset(seed=5)
    plain.reset(seed=5)
    start = target_distance(vec.sim).copy()
    singles = [HuntGatherEnv(shaping=1.0, max_seconds=6.0) for _ in range(3)]
    for i, env in enumerate(singles):
        env.reset(seed=5 + i)
    rng = np.random.default_rng(1)
    extra = np.zeros(3)
    for _ in range(60):
        actions = rng.uniform(-1, 1, size=(3, 2)).astype(np.float32)
        _, shaped, *_ = vec.step(actions)
        _, rewards, *_ = plain.step(actions)
        extra += shaped - rewards
        for i, env in enumerate(singles):
            assert env.step(actions[i])[1] == shaped[i]
    np.testing.assert_allclose(extra, start - target_distance(vec.sim), atol=1e-12)


@pytest.mark.parametrize("field", ["collision_penalty", "shaping"])
@pytest.mark.parametrize("value", [float("nan"), float("inf"), 1e7, -1e7, "1"])
def test_reward_terms_are_checked_against_the_limits_table(field, value):
    with pytest.raises(ValueError, match=rf"^{field}: expected a finite number >= -1e\+06"):
        HuntGatherEnv(**{field: value})
    HuntGatherEnv(**{field: 1e6}).close()  # the bound itself is in range
