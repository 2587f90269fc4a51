"""TaskEnv: Gymnasium's Env API, one task per step."""

import numpy as np
import pytest

import taskff


def test_spaces_are_the_task_box_and_the_feedforward():
    env = taskff.TaskEnv("arm")
    low, high = env.plant.box
    assert env.observation_space.shape == (3,) and env.action_space.shape == (12,)
    np.testing.assert_array_equal(env.observation_space.low, low)
    np.testing.assert_array_equal(env.observation_space.high, high)
    assert np.all(np.isinf(env.action_space.low)) and np.all(np.isinf(env.action_space.high))


def test_reset_with_a_seed_repeats_the_task_sequence():
    env = taskff.TaskEnv({"type": "analytic"})
    u = np.zeros(1)
    first = [env.reset(seed=4)[0]] + [env.step(u)[0] for _ in range(3)]
    again = [env.reset(seed=4)[0]] + [env.step(u)[0] for _ in range(3)]
    np.testing.assert_array_equal(np.array(first), np.array(again))
    other = env.reset(seed=5)[0]
    assert not np.array_equal(other, first[0])
    assert all(env.observation_space.contains(p) for p in first)


def test_step_runs_the_task_and_rewards_minus_the_performance_index():
    env = taskff.TaskEnv("arm", rho=1e-6)
    p, info = env.reset(seed=1)
    np.testing.assert_array_equal(info["task"], p)
    u = np.linspace(-1, 1, 12)
    p_next, reward, terminated, truncated, info = env.step(u)
    y = env.plant.run(p, u)
    np.testing.assert_array_equal(info["y"], y)
    np.testing.assert_array_equal(info["task"], p)
    assert reward == pytest.approx(-(y @ y + 1e-6 * u @ u), rel=1e-15)
    assert terminated is True and truncated is False and info["status"] == "ok"
    assert info["plant_time"] > 0 and not np.array_equal(p_next, p)


def test_rho_comes_from_the_scene_and_bad_values_are_refused(scenes):
    env = taskff.TaskEnv(str(scenes / "fig5_ls.json"))
    assert env.rho == taskff.load_scene(str(scenes / "fig5_ls.json")).json["learner"]["options"]["rho"]
    with pytest.raises(ValueError, match="rho"):
        taskff.TaskEnv("arm", rho=-1)
    env = taskff.TaskEnv("arm")
    with pytest.raises(taskff.Error, match="before reset"):
        env.step(np.zeros(12))
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"u: expected shape \(12,\)"):
        env.step(np.zeros(3))


def test_a_diverged_task_ends_with_nan_and_minus_infinity():
    env = taskff.TaskEnv("arm")
    env.reset(seed=0, options={"task": env.plant.test_motion})
    _, reward, terminated, _, info = env.step(np.full(12, 1e12))
    assert info["status"] == "diverged" and np.all(np.isnan(info["y"]))
    assert reward == -np.inf and terminated
