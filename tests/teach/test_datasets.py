"""Teaching recordings exported to Minari and back, and replayed in the environment."""

import numpy as np
import pytest

import huntgather as hg
from huntgather.envs.hunt_gather import HuntGatherEnv
from huntgather.teach.datasets import export_minari, load_minari
from huntgather.teach.lesson import teach
from huntgather.teach.recording import load_recording
from huntgather.teach.settings import TeachingSettings
from huntgather.teach.teachers import RouteFollower

ROUTE = [(2.5, 1.0), (2.5, 2.5), (1.0, 2.5)]


def _recording(tmp_path, learn_hz=None):
    world = hg.load_world(
        {
            "arena": {"width": 3.5, "height": 3.5},
            "obstacles": [{"shape": "disc", "x": 1.8, "y": 1.8, "radius": 0.25}],
            "start": {"x": 1.0, "y": 1.0, "heading_deg": 0},
        }
    )
    robot = hg.load_robot({"learning_rate_hz": learn_hz})
    net = hg.Network("linear", ["obstacle_left", "obstacle_right"], np.zeros((2, 2)), [0, 0])
    path = tmp_path / "session.jsonl"
    teach(
        world,
        robot,
        net,
        RouteFollower(ROUTE),
        TeachingSettings(rule="widrow-hoff", eta=0.01, init="zero"),
        600,
        seed=4,
        record=path,
    )
    return path


def test_an_exported_dataset_loads_back_to_the_recording(tmp_path):
    path = _recording(tmp_path, learn_hz=25.0)
    rec = load_recording(path)
    export_minari(path, "huntgather/route-v0", root=tmp_path / "minari")
    ds = load_minari("huntgather/route-v0", root=tmp_path / "minari")
    assert ds.total_episodes == 1 and ds.total_steps == len(rec) - 1
    ep = next(ds.iterate_episodes())
    np.testing.assert_array_equal(ep.observations, rec.x.astype(np.float32))
    np.testing.assert_array_equal(ep.actions, rec.zeta[:-1].astype(np.float32))
    np.testing.assert_array_equal(ep.infos["pose"], rec.pose)
    np.testing.assert_array_equal(ep.infos["time"], rec.t)
    assert ep.truncations[-1] and not ep.terminations.any()
    assert ds.recover_environment().unwrapped.frame_skip == 4  # 25 Hz samples, 10 ms steps


def test_replaying_the_datasets_actions_in_its_environment_drives_the_same_path(tmp_path):
    path = _recording(tmp_path)  # a sample every step: the actions are every command
    export_minari(path, "huntgather/route-every-step-v0", root=tmp_path / "minari")
    ds = load_minari("huntgather/route-every-step-v0", root=tmp_path / "minari")
    ep = next(ds.iterate_episodes())
    env = ds.recover_environment().unwrapped
    assert isinstance(env, HuntGatherEnv) and env.frame_skip == 1
    env.reset(seed=4)
    for action in ep.actions:
        env.step(action)
    np.testing.assert_allclose(np.array(env.path), ep.infos["pose"], atol=1e-12)


def test_bad_exports_say_what_is_wrong(tmp_path, cli):
    path = _recording(tmp_path, learn_hz=25.0)
    root = tmp_path / "minari"
    export_minari(path, "huntgather/twice-v0", root=root)
    code, _, err = cli(
        ["export", str(path), "--dataset-id", "huntgather/twice-v0", "--root", str(root)]
    )
    assert code == 2 and "already exists" in err and len(err.strip().splitlines()) == 1
    short = tmp_path / "short.jsonl"
    short.write_text(path.read_text().splitlines()[0] + "\n")
    with pytest.raises(ValueError, match="at least two samples"):
        export_minari(short, "huntgather/short-v0", root=root)


def test_the_export_command_writes_the_dataset(tmp_path, cli):
    path = _recording(tmp_path, learn_hz=25.0)
    code, out, _ = cli(
        ["export", str(path), "--dataset-id", "huntgather/cli-v0", "--root", str(tmp_path / "m")]
    )
    assert code == 0 and "1 episode" in out
    assert load_minari("huntgather/cli-v0", root=tmp_path / "m").total_episodes == 1


def _rounds_recording(tmp_path, name, seed):
    world = hg.load_world("worlds/paper-arena.yaml")
    net = hg.Network("threshold", ["target_left", "target_right"], np.zeros((2, 2)), [0, 0])
    from huntgather.teach.teachers import Demonstrator

    path, robot = tmp_path / name, hg.load_robot()
    session = teach(
        world,
        robot,
        net,
        Demonstrator(robot),
        TeachingSettings(rule="perceptron", eta=0.1, init="zero"),
        3000,
        seed=seed,
        record=path,
        rounds=10.0,
    )
    return path, session


def test_rewards_are_the_targets_gathered_and_each_round_is_an_episode(tmp_path):
    path, session = _rounds_recording(tmp_path, "rounds.jsonl", 2)
    gathers = sum(e.kind == "gather" for e in session.events)
    collisions = sum(e.kind == "collision" for e in session.events)
    export_minari(path, "huntgather/rounds-v0", root=tmp_path / "m")
    ds = load_minari("huntgather/rounds-v0", root=tmp_path / "m")
    episodes = list(ds.iterate_episodes())
    assert len(episodes) == 3  # 30 s of samples in rounds of 10 s
    assert gathers > 0
    # Only what happens between a round's last sample and the next round's first is not a step.
    total = sum(float(ep.rewards.sum()) for ep in episodes)
    assert total <= gathers and total >= gathers - 3 - 3 * collisions
    times = [ep.infos["time"] for ep in episodes]
    assert [int(t[0] // 10) for t in times] == [0, 1, 2]
    assert all(ep.truncations[-1] for ep in episodes)
    assert ds.storage.metadata.get("code_permalink") is None


def test_several_recordings_go_into_one_dataset_and_force_replaces_it(tmp_path, cli):
    a, _ = _rounds_recording(tmp_path, "a.jsonl", 2)
    b, _ = _rounds_recording(tmp_path, "b.jsonl", 3)
    root = tmp_path / "m"
    args = ["export", str(a), str(b), "--dataset-id", "huntgather/two-v0", "--root", str(root)]
    code, out, _ = cli(args)
    assert code == 0 and "6 episodes" in out
    code, _, err = cli(args)
    assert code == 2 and "already exists" in err
    code, out, _ = cli([*args[:2], *args[3:], "--force"])
    assert code == 0 and "3 episodes" in out
