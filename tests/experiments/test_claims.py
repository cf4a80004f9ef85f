"""The studies of the paper's claims (§1 experience, §5 separability) run end to end, small."""

import numpy as np

from huntgather.experiments import experience, separable


def test_experience_compares_teaching_and_evolution_on_the_same_worlds(tmp_path):
    s = experience.Settings(
        samples=100,
        stops=(50, 100),
        seeds=(0,),
        generations=2,
        popsize=4,
        train_worlds=2,
        train_seconds=3.0,
        checkpoint_every=1,
        worlds=2,
        world_seconds=5.0,
        ppo_envs=4,
        ppo_timesteps=256,
        ppo_seconds=2.0,
        ppo_checkpoint=128,
    )
    section = experience.run(tmp_path, settings=s)
    curves = section.metrics["curves"]
    ppo = {"reinforced, PPO"} if experience.rl_available() else set()
    taught_names = {"taught, Perceptron", "taught, Widrow-Hoff", "taught by tapping, Widrow-Hoff"}
    assert set(curves) == taught_names | {"evolved, CMA-ES"} | ppo
    evolved = curves["evolved, CMA-ES"][0]
    assert [c["steps"] for c in evolved] == [4 * 2 * 300, 2 * 4 * 2 * 300]
    taught = curves["taught, Perceptron"][0]
    assert taught[1]["steps"] == 2 * taught[0]["steps"] and taught[1]["steps"] > 0
    tapped = curves["taught by tapping, Widrow-Hoff"][0]
    # A sample every 20 steps (5 Hz), the first at the start.
    assert np.allclose([c["steps"] for c in tapped], [50 * 20, 100 * 20], atol=20)
    assert (tmp_path / "experience.png").stat().st_size > 10_000
    if ppo:
        reinforced = curves["reinforced, PPO"][0]
        # Environment steps of 10 simulator steps, every 128 (PPO runs whole rollouts).
        steps = [c["steps"] for c in reinforced]
        assert len(steps) >= 2 and steps == [1280 * (k + 1) for k in range(len(steps))]


def test_evolution_is_the_same_for_the_same_seed():
    s = experience.Settings(popsize=4, generations=2, train_worlds=1, train_seconds=2.0)
    scores = []
    for _ in range(2):
        curve = experience.evolve(s, 3, lambda net: float(np.sum(net.weights)))
        scores.append([c["score"] for c in curve])
    assert scores[0] == scores[1]


def test_separable_tests_each_unit_and_drives_the_multilayer_perceptron(tmp_path):
    s = separable.Settings(samples=200, teaching_seeds=(0,), worlds=2, world_seconds=4.0)
    m = separable.run(tmp_path, settings=s).metrics["seeds"]["0"]
    assert len(m["separable"]) == 2 and all(isinstance(v, bool) for v in m["separable"])
    assert all(0 <= w <= n for w, n in zip(m["wrong"], m["distinct_samples"], strict=True))
    acc = m["training_accuracy"]
    assert all(0.0 <= v <= 1.0 for v in acc.values())
    loop = m["closed_loop"]
    assert set(loop) == {"perceptron", "MLP (16,)"}
    assert all(v["collisions_per_minute"] >= 0 for v in loop.values())
