"""taskff.diagnostics (tools/model_error.py) and CppLearner.affine_model: the model of adaptive_affine against
the plant's Jacobian, checked on the analytic plant, where G(p) and the optimum are known
in closed form (SPEC §2)."""

import math

import numpy as np
import pytest

import taskff

RHO = 4e-4
OPTIONS = {"nodes": [6, 6], "width": 0.3, "rho": RHO, "mu": 0.002, "c": 2.0,
           "deadzone": 0.0, "excitation": 1.0, "model_update": "rls", "forgetting": 1.0}


def tool():
    return taskff.diagnostics


def g_true(p):  # [T 83]: Y = Z(p) − (1 − 0.5 cos π p2) U
    return -(1 - 0.5 * math.cos(math.pi * p[1]))


def test_affine_model_sums_the_node_blocks():
    plant = taskff.make_plant("analytic")
    learner = taskff.make_learner("adaptive_affine", OPTIONS, plant)
    state = learner.save_state()
    theta = state["state"]["Theta"]
    nodes = theta["cols"] // 2  # NU + 1 = 2 columns per node: [θ_z, θ_G]
    theta["data"] = [0.7, -0.4] * nodes
    learner.load_state(state)
    for p in ([0.1, 0.2], [0.5, 0.5], [0.9, 0.3]):
        g, z = learner.affine_model(p)
        scale = g[0, 0] / -0.4  # Σ_j φ_j(p)
        assert scale > 0.5
        assert z[0] == pytest.approx(2.0 * 0.7 * scale, rel=1e-12)  # Ẑ = c Σ φ_j θ_z


def test_affine_model_refuses_a_learner_without_one():
    plant = taskff.make_plant("analytic")
    with pytest.raises(ValueError, match="learner 'zero' has no affine model"):
        taskff.make_learner("zero", None, plant).affine_model([0.5, 0.5])


def test_jacobian_and_the_true_step_match_the_closed_form():
    m = tool()
    plant = taskff.make_plant("analytic")
    learner = taskff.make_learner("adaptive_affine", OPTIONS, plant)
    rng = np.random.default_rng(3)
    for _ in range(400):  # learn the model from random tasks
        p = rng.random(2)
        u = learner.propose(p)
        learner.observe(p, u, plant.run(p, u))
    for p in ([0.2, 0.7], [0.6, 0.1], [0.8, 0.9]):
        d = m.diagnose(learner, plant, p, RHO)
        g = g_true(p)
        assert d["jacobian"][0, 0] == pytest.approx(g, rel=1e-8)
        # Affine plant: the step with the true slope lands on the optimum,
        # Y* = Z ρ / (G² + ρ), so R_J = (G² + ρ) / ρ, and it cannot raise the cost.
        assert d["R_J"] == pytest.approx((g * g + RHO) / RHO, rel=1e-6)
        assert d["cost_J"] <= 1 + 1e-12
        # The model's slope error is |Ĝ − G| / |G|; learned, it is within 25 % of G at these
        # tasks (0.01–0.13 measured; an untrained model, Ĝ = 0, is 100 % off).
        g_model = learner.affine_model(p)[0][0, 0]
        assert d["rel_error"] == pytest.approx(abs(g_model - g) / abs(g), rel=1e-6)
        assert d["weak_error"][0] == pytest.approx(d["rel_error"], rel=1e-9)  # NU = NY = 1
        assert d["rel_error"] < 0.25


def test_an_untrained_model_is_all_error():
    m = tool()
    plant = taskff.make_plant("analytic")
    learner = taskff.make_learner("adaptive_affine", OPTIONS, plant)
    d = m.diagnose(learner, plant, [0.4, 0.6], RHO)
    assert d["rel_error"] == pytest.approx(1.0)
    assert d["R"] == pytest.approx(1.0)  # U = 0
    assert d["cost_G"] == pytest.approx(1.0)  # Ĝ = 0: the step only shrinks U = 0


def test_the_best_fit_of_a_constant_network_is_the_mean_slope():
    # One node of a width far above the box: Φ(p) is the same number at every p, so the
    # least-squares fit of G(p) is the mean of G over the fitted tasks.
    m = tool()
    plant = taskff.make_plant("analytic")
    learner = taskff.make_learner("adaptive_affine", OPTIONS, plant)
    lower, upper = (np.asarray(b) for b in plant.box)
    flat = taskff.RbfNetwork(lower, upper, [1, 1], 1e4)
    rich = taskff.RbfNetwork(lower, upper, [1, 5], [1e4, 0.25])  # flat along p1
    (rel_flat, weak_flat), (rel_rich, _) = m.representation(
        learner, plant, [flat, rich], fit=100, rng=np.random.default_rng(4), test=10)
    points = lower + (upper - lower) * np.random.default_rng(4).random((110, 2))
    mean = np.mean([g_true(p) for p in points[:100]])
    expected = np.median([abs(mean - g_true(p)) / abs(g_true(p)) for p in points[100:]])
    assert rel_flat == pytest.approx(expected, rel=1e-5)
    assert weak_flat[0] == pytest.approx(rel_flat, rel=1e-9)
    assert rel_rich < 0.1 * rel_flat  # G varies with p2 only, smoothly: a grid along it fits


def test_rbf_network_is_the_learners_regressor():
    plant = taskff.make_plant("arm")
    lower, upper = (np.asarray(b) for b in plant.box)
    net = taskff.RbfNetwork(lower, upper, [3, 3, 5], math.pi)
    assert net.size == 45 and net.centers.shape == (45, 3)
    p = lower + 0.3 * (upper - lower)
    phi = net.regressor(p)
    assert phi == pytest.approx(np.exp(-((net.centers - p) ** 2).sum(1) / math.pi ** 2), rel=1e-12)
    with pytest.raises(ValueError, match="nodes has 2 entries"):
        taskff.RbfNetwork(lower, upper, [3, 3], 1.0)
    with pytest.raises(ValueError, match="p: expected shape"):
        net.regressor([1.0, 2.0])
    with pytest.raises(ValueError, match="width: 'wide' is not a number"):
        taskff.RbfNetwork(lower, upper, [3, 3, 5], "wide")
    with pytest.raises(ValueError, match="more than 1000000 nodes"):
        taskff.RbfNetwork(lower, upper, [65536, 65536, 65536], 1.0)
