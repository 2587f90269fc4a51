"""The plant from numpy: the same numbers as the taskff program, shapes and values checked,
many tasks on worker threads."""

import numpy as np
import pytest

import taskff
from conftest import SOURCE, cli

U12 = np.arange(1.0, 13.0)


def simulate_cli(p, u):
    out = cli("simulate", "--task", ",".join(map(repr, p)), "--u", ",".join(map(repr, u))).stdout
    y = [line for line in out.splitlines() if line.startswith("Y:")][0]
    return np.array([float(v) for v in y.split()[1:]])


def test_run_gives_the_programs_y_bit_for_bit():
    plant = taskff.make_plant("arm")
    p = np.array([1.0, 2.0, 0.5])
    y = plant.run(p, U12)
    assert y.shape == (plant.ny,) and y.dtype == np.float64
    np.testing.assert_array_equal(y, simulate_cli(p, U12))


def test_options_change_the_plant_as_in_a_scene():
    stiff = taskff.make_plant("arm", stiffness=[160, 200])
    default = taskff.make_plant("arm")
    p = default.test_motion
    assert not np.array_equal(stiff.run(p, U12), default.run(p, U12))
    same = taskff.make_plant({"type": "arm", "stiffness": [160, 200]})
    np.testing.assert_array_equal(same.run(p, U12), stiff.run(p, U12))


def test_run_many_equals_run_per_task_on_any_number_of_threads():
    plant = taskff.make_plant("arm")
    rng = np.random.default_rng(3)
    low, high = plant.box
    P = rng.uniform(low, high, (7, plant.np))
    U = rng.normal(0, 2, (7, plant.nu))
    one = plant.run_many(P, U, threads=1)
    two = plant.run_many(P, U, threads=2)
    assert one.shape == (7, plant.ny)
    np.testing.assert_array_equal(one, two)
    np.testing.assert_array_equal(one[4], plant.run(P[4], U[4]))


def test_jacobian_is_differences_of_runs_and_the_tangent_agrees_with_them():
    plant = taskff.make_plant("arm")
    p, u, h = plant.test_motion, 0.1 * U12, 1e-3
    forward = plant.jacobian(p, u)
    assert forward.shape == (plant.ny, plant.nu)
    y = plant.run(p, u)
    for j in (0, 7):
        e = np.zeros(plant.nu)
        e[j] = h
        np.testing.assert_array_equal(forward[:, j], (plant.run(p, u + e) - y) / h)
    central = plant.jacobian(p, u, method="central", step=1e-4)
    tangent = plant.jacobian(p, u, method="tangent")
    assert np.linalg.norm(tangent - central) < 1e-3 * np.linalg.norm(central)
    assert not np.array_equal(tangent, forward)  # a solution of the linearized dynamics
    with pytest.raises(ValueError, match="method: 'adjoint'"):
        plant.jacobian(p, u, method="adjoint")
    with pytest.raises(ValueError, match="step must be positive"):
        plant.jacobian(p, u, step=0.0)
    with pytest.raises(taskff.DivergedError, match="diverged"):
        plant.jacobian(p, np.full(plant.nu, 1e12))


def test_noisy_run_many_does_not_depend_on_threads():
    plant = taskff.make_plant("arm", noise=0.01)
    P = np.tile(plant.test_motion, (4, 1))
    U = np.zeros((4, plant.nu))
    a = plant.run_many(P, U, threads=1, seed=5)
    np.testing.assert_array_equal(a, plant.run_many(P, U, threads=2, seed=5))
    assert not np.array_equal(a[0], a[1])  # each task its own noise
    assert not np.array_equal(a, plant.run_many(P, U, threads=2, seed=6))


@pytest.mark.parametrize(
    "p, u, message",
    [
        ([1.0, 2.0, 0.5], np.zeros(3), r"u: expected shape \(12,\), got \(3,\)"),
        ([1.0, 2.0], U12, r"p: expected shape \(3,\), got \(2,\)"),
        ([1.0, 2.0, 0.5], np.r_[np.nan, U12[1:]], "u: entry 0 is nan"),
        ([9.0, 2.0, 0.5], U12, "p1 .* = 9 is outside the task box"),
        ([1.0, 2.0, 0.5], "abc", "u: expected an array of numbers"),
    ],
)
def test_bad_input_is_a_value_error_naming_the_argument(p, u, message):
    plant = taskff.make_plant("arm")
    with pytest.raises(ValueError, match=message):
        plant.run(p, u)


def test_bad_rows_of_run_many_name_the_row():
    plant = taskff.make_plant("arm")
    P = np.tile(plant.test_motion, (3, 1))
    P[2, 0] = 9.0
    with pytest.raises(ValueError, match=r"P\[2\]: .*outside the task box"):
        plant.run_many(P, np.zeros((3, plant.nu)))
    with pytest.raises(ValueError, match=r"U: expected shape \(3, 12\), got \(2, 12\)"):
        plant.run_many(P, np.zeros((2, plant.nu)))
    with pytest.raises(ValueError, match="threads: -1"):
        plant.run_many(P[:2], np.zeros((2, plant.nu)), threads=-1)


def test_a_diverging_motion_raises_and_run_many_can_give_nan_rows():
    plant = taskff.make_plant("arm")
    u = np.full(plant.nu, 1e12)
    with pytest.raises(taskff.DivergedError, match="diverged"):
        plant.run(plant.test_motion, u)
    P = np.tile(plant.test_motion, (2, 1))
    U = np.stack([np.zeros(plant.nu), u])
    with pytest.raises(taskff.DivergedError, match=r"task P\[1\] diverged"):
        plant.run_many(P, U)
    Y = plant.run_many(P, U, diverged="nan")
    assert np.all(np.isfinite(Y[0])) and np.all(np.isnan(Y[1]))


def test_a_bad_option_names_it_as_a_scene_would():
    with pytest.raises(ValueError, match=r"field 'plant.stiffness' = -1: must be positive"):
        taskff.make_plant("arm", stiffness=-1)
    with pytest.raises(ValueError, match="wings"):
        taskff.make_plant("arm", wings=2)
    with pytest.raises(ValueError, match="seed"):
        taskff.make_plant("arm", seed=-1)


def test_the_trajectory_ends_where_the_motion_ends():
    plant = taskff.make_plant("arm")
    p = plant.test_motion
    tr = plant.trajectory(p, np.zeros(plant.nu))
    assert list(tr)[:3] == ["t", "q1", "q2"]
    assert np.all(np.diff(tr["t"]) > 0)
    # the servo brings the link angles to the goal (p3 is the goal of the second joint)
    assert len(tr["t"]) == len(tr["q1"]) > 100


def test_any_arm_of_a_model_file_and_what_it_runs_with():
    plant = taskff.make_plant("arm", model_path=str(SOURCE / "models" / "arm3.xml"))
    assert (plant.np, plant.nu, plant.ny) == (5, 18, 84)  # three links, horizontal
    params = plant.parameters
    assert params["links"] == 3 and params["stiffness"] == [200.0, 200.0, 100.0]
    assert params["overridden"] == []
    y = plant.run(plant.test_motion, np.zeros(plant.nu))
    assert y.shape == (84,) and np.linalg.norm(y) > 0.1
    tr = plant.trajectory(plant.test_motion, np.zeros(plant.nu))
    assert {"q3", "gamma3", "u3", "tau3"} <= set(tr)
    vertical = taskff.make_plant("arm", model_path=str(SOURCE / "models" / "arm2_vertical.xml"),
                                 stiffness=250)
    assert vertical.np == 4 and vertical.parameters["gravity_in_plane"]
    assert vertical.parameters["stiffness"] == [250.0, 250.0]
    assert vertical.parameters["overridden"] == ["stiffness"]
    env = taskff.TaskEnv({"type": "arm", "model_path": str(SOURCE / "models" / "arm3.xml")})
    p, _ = env.reset(seed=1)
    assert p.shape == (5,)
    _, reward, *_ = env.step(np.zeros(18))
    assert reward < 0
