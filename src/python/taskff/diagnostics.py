"""How good is an adaptive_affine learner's model of the plant? (docs/results: the diagnosis)

    python3 -m taskff.diagnostics RUN/learner_state.json [--tasks 20] [--seed 5]

(tools/model_error.py is the same command.)

Loads the learner a run saved and its plant (the state holds the scene), draws random
tasks p in the task box and, at the learner's U = KΦ(p) for each, compares the model
Ĝ(p) [T 40] with the plant's Jacobian J = ∂Y/∂U by central differences (2·NU runs):

  rel_error     ‖Ĝ − J‖_F / ‖J‖_F
  weak_error    ‖(Ĝ − J) v_i‖ / σ_i along J's right singular vectors v_i, σ_i > 0: the
                model's slope error in each direction of U, relative to the slope itself
                (≥ 1: the direction is not identified)
  R, R_J, R_G   ‖Y(0)‖ / ‖Y‖ at U, and after one Gauss–Newton step from U,
                U − (AᵀA + ρI)⁻¹(AᵀY + ρU), with A = J and with A = Ĝ (the measured Y
                both): what a step with the true slope would give, and the model's step
  cost_J, cost_G  ‖Y‖² + ρ‖U‖² after each step over its value at U (< 1: the step helps)

Prints one line per task and the medians.

    python3 -m taskff.diagnostics STATE --fit 400 [--network 5,5,9:1.571 ...]

asks instead what a network could represent at best: the Jacobian J(p) at the learner's
U(p) at --fit random tasks, fitted by least squares as Σ_j φ_j(p) G_j on each network
(NODES:WIDTH; the learner's own network when none is given), and the fit's errors
(rel_error, weak_error) at 40 other tasks. A weak_error near 1 there means no model of
that form, however many tasks it learns from, has the slope in that direction.
Its functions are the module's API.
"""

from __future__ import annotations

import argparse
import json
from typing import Any, Dict, List, Sequence, Tuple

import numpy as np
import numpy.typing as npt

from . import _taskff
from .runs import make_plant

Array = npt.NDArray[np.float64]


def load(state_path: str) -> Tuple[_taskff.CppLearner, _taskff.Plant, float]:
    """(learner, plant, rho) from a learner_state.json of a run."""
    with open(state_path) as f:
        payload = json.load(f)["payload"]
    saved = payload["learner"]
    if saved.get("learner") != "adaptive_affine":
        raise SystemExit(f"{state_path}: learner '{saved.get('learner')}' has no affine model "
                         "(adaptive_affine has)")
    plant = make_plant(payload["scene"].get("plant", {"type": "arm"}))
    learner = _taskff.make_learner("adaptive_affine", saved["options"], plant)
    learner.load_state(saved)
    return learner, plant, float(saved["options"]["rho"])


def jacobian(plant: _taskff.Plant, p: npt.ArrayLike, u: Array, step: float = 1e-3,
             threads: int = 0) -> Array:
    """∂Y/∂U at (p, U) by central differences: NY × NU."""
    nu = len(u)
    shifts = np.vstack([np.eye(nu), -np.eye(nu)]) * step
    ys = plant.run_many(np.tile(p, (2 * nu, 1)), u + shifts, threads=threads)
    return (ys[:nu] - ys[nu:]).T / (2 * step)


def slope_errors(model: Array, j: Array) -> Tuple[float, Array, Array]:
    """(rel_error, weak_error, σ) of a slope model against the Jacobian j (σ: j's nonzero
    singular values)."""
    _, sigma, vt = np.linalg.svd(j)
    rank = int(np.sum(sigma > sigma[0] * 1e-6))
    weak = np.array([np.linalg.norm((model - j) @ vt[i]) / sigma[i] for i in range(rank)])
    return float(np.linalg.norm(model - j) / np.linalg.norm(j)), weak, sigma[:rank]


def diagnose(learner: _taskff.CppLearner, plant: _taskff.Plant, p: npt.ArrayLike, rho: float,
             step: float = 1e-3, threads: int = 0) -> Dict[str, Any]:
    """The figures of the module's docstring for one task p, as a dict."""
    p = np.asarray(p, dtype=np.float64)
    u = learner.predict(p)
    g, _ = learner.affine_model(p)
    y = plant.run(p, u)
    y0 = plant.run(p, np.zeros_like(u))
    j = jacobian(plant, p, u, step, threads)
    rel, weak, sigma = slope_errors(g, j)

    def cost(y_: Array, u_: Array) -> float:
        return float(y_ @ y_ + rho * u_ @ u_)

    def step_with(a: Array) -> Tuple[Array, Array]:
        un = u - np.linalg.solve(a.T @ a + rho * np.eye(len(u)), a.T @ y + rho * u)
        return un, plant.run(p, un)

    (uj, yj), (ug, yg) = step_with(j), step_with(g)
    n0 = np.linalg.norm(y0)
    return {
        "p": p, "jacobian": j, "model": g, "sigma": sigma, "rel_error": rel, "weak_error": weak,
        "R": n0 / np.linalg.norm(y), "R_J": n0 / np.linalg.norm(yj), "R_G": n0 / np.linalg.norm(yg),
        "cost_J": cost(yj, uj) / cost(y, u), "cost_G": cost(yg, ug) / cost(y, u),
    }


def fit_slopes(net: _taskff.RbfNetwork, points: Sequence[Array], jacobians: Sequence[Array],
               ridge: float = 1e-10) -> Array:
    """Least-squares weights W (Na × NY·NU) of Σ_j φ_j(p) G_j through the Jacobians."""
    f = np.array([net.regressor(p) for p in points])
    y = np.array(jacobians).reshape(len(points), -1)
    return np.linalg.solve(f.T @ f + ridge * np.eye(net.size), f.T @ y)


def representation(learner: _taskff.CppLearner, plant: _taskff.Plant,
                   nets: Sequence[_taskff.RbfNetwork], fit: int, rng: np.random.Generator,
                   test: int = 40, step: float = 1e-3,
                   threads: int = 0) -> List[Tuple[float, Array]]:
    """For each network, the medians (rel_error, weak_error) at `test` tasks of the
    least-squares fit of J(p) at the learner's U(p) over `fit` other tasks."""
    lower, upper = (np.asarray(b) for b in plant.box)
    points = lower + (upper - lower) * rng.random((fit + test, len(lower)))
    jac = [jacobian(plant, p, learner.predict(p), step, threads) for p in points]
    out = []
    for net in nets:
        w = fit_slopes(net, points[:fit], jac[:fit])
        errs = [slope_errors((net.regressor(p) @ w).reshape(jac[0].shape), j)[:2]
                for p, j in zip(points[fit:], jac[fit:])]
        rank = min(len(e[1]) for e in errs)
        out.append((float(np.median([e[0] for e in errs])),
                    np.median([e[1][:rank] for e in errs], axis=0)))
    return out


def _network(text: str, plant: _taskff.Plant) -> _taskff.RbfNetwork:
    try:
        nodes, width = text.split(":")
        return _taskff.RbfNetwork(*plant.box, [int(n) for n in nodes.split(",")], float(width))
    except ValueError as e:
        raise SystemExit(f"--network {text!r}: {e} (expected NODES:WIDTH, e.g. 5,5,9:1.571)")


def _parse_args(argv: Sequence[str] | None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n")[0])
    ap.add_argument("state", help="a run's learner_state.json (adaptive_affine)")
    ap.add_argument("--tasks", type=int, default=20, help="random tasks to check (≥ 1)")
    ap.add_argument("--seed", type=int, default=5, help="seed of the tasks")
    ap.add_argument("--fd-step", type=float, default=1e-3, help="central-difference step on U")
    ap.add_argument("--threads", type=int, default=0, help="threads for the runs (0: all)")
    ap.add_argument("--fit", type=int, default=0,
                    help="fit the Jacobians of this many tasks on each --network instead")
    ap.add_argument("--network", action="append", default=[], metavar="NODES:WIDTH",
                    help="a network for --fit, e.g. 5,5,9:1.571 (repeatable)")
    args = ap.parse_args(argv)
    if args.tasks < 1 or not args.fd_step > 0 or args.fit < 0 or args.threads < 0:
        ap.error(f"--tasks must be ≥ 1 (got {args.tasks}), --fd-step > 0 (got {args.fd_step}), "
                 f"--fit ≥ 0 (got {args.fit}), --threads ≥ 0 (got {args.threads})")
    if args.network and not args.fit:
        ap.error("--network applies only with --fit")
    return args


def _print_fit(args: argparse.Namespace, learner: _taskff.CppLearner, plant: _taskff.Plant,
               rng: np.random.Generator) -> None:
    o = learner.options
    nets = [_network(t, plant) for t in args.network] or [
        _taskff.RbfNetwork(*plant.box, o["nodes"], o["width"], o.get("kernel", "gaussian"))]
    names = args.network or [f"{','.join(map(str, o['nodes']))}:{o['width']:.4g} (the learner's)"]
    results = representation(learner, plant, nets, args.fit, rng, step=args.fd_step,
                             threads=args.threads)
    for name, (rel, weak) in zip(names, results):
        print(f"{name}: rel_error {rel:.4f}  weak_error " + " ".join(f"{e:.2f}" for e in weak))


def _print_tasks(args: argparse.Namespace, learner: _taskff.CppLearner, plant: _taskff.Plant,
                 rho: float, rng: np.random.Generator) -> None:
    lower, upper = (np.asarray(b) for b in plant.box)
    rows = []
    for k in range(args.tasks):
        d = diagnose(learner, plant, lower + (upper - lower) * rng.random(len(lower)), rho,
                     args.fd_step, args.threads)
        rows.append(d)
        print(f"task {k + 1:3d}: R {d['R']:7.2f}  R_J {d['R_J']:7.2f}  R_G {d['R_G']:7.2f}  "
              f"cost_J {d['cost_J']:.3f}  cost_G {d['cost_G']:.3f}  rel_error {d['rel_error']:.3f}  "
              f"weak_error " + " ".join(f"{e:.2f}" for e in d["weak_error"]), flush=True)
    med = {k: float(np.median([r[k] for r in rows]))
           for k in ("R", "R_J", "R_G", "cost_J", "cost_G", "rel_error")}
    rank = min(len(r["weak_error"]) for r in rows)
    weak = np.median(np.array([r["weak_error"][:rank] for r in rows]), axis=0)
    print("median: " + "  ".join(f"{k} {v:.3f}" for k, v in med.items()))
    print("median weak_error per direction (σ_1 first): " + " ".join(f"{e:.2f}" for e in weak))
    print(f"the model's step lowers the cost on {sum(r['cost_G'] < 1 for r in rows)} of "
          f"{len(rows)} tasks, the true Jacobian's on {sum(r['cost_J'] < 1 for r in rows)}")


def main(argv: Sequence[str] | None = None) -> None:
    """The command line (the module's docstring)."""
    args = _parse_args(argv)
    learner, plant, rho = load(args.state)
    rng = np.random.default_rng(args.seed)
    if args.fit:
        _print_fit(args, learner, plant, rng)
    else:
        _print_tasks(args, learner, plant, rho, rng)


if __name__ == "__main__":
    main()
