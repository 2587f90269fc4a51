#!/usr/bin/env python3
"""What the hinge's rows of the Jacobian are worth on arm2_flexlink (docs/results/arms.md): a
diagnosis, not a learner. For a run of scenes/arm2_flexlink.json (its learner_state.json and
heldout.csv), on each held-out task, from the learner's prediction U, two Gauss–Newton steps
on the plant, U − (AᵀA + (ρ + μ)I)⁻¹(AᵀY + ρU), for four A:

  G       the identified model's Jacobian (central differences, step --step), its Y in the
          plant's channels with the hinge's deflection 0
  G+hinge G with its hinge rows taken from the plant's Jacobian J
  J       the plant's Jacobian at the prediction, held fixed
  J(U)    the plant's Jacobian at each U

Prints each task's R after each run and R as a run reports it (mean ‖Y(0)‖ / mean ‖Y‖), with
the median ‖G − J‖/‖J‖ and the hinge rows' share of ‖J‖. J costs 2·NU plant runs a Jacobian.

  PYTHONPATH=build/python /usr/bin/python3 tools/hinge_rows.py RUN_FOLDER [--mu 1e-6]
"""
import argparse
import csv
import json
from typing import Any, Dict, List, Optional

import numpy as np
import numpy.typing as npt
import taskff
from taskff.diagnostics import jacobian

Array = npt.NDArray[np.float64]


def in_plant_channels(g: Array, per_model: int, per_plant: int) -> Array:
    """The model's rows (per_model channels a sample) in the plant's layout, the rest 0."""
    samples = g.shape[0] // per_model
    out = np.zeros((samples * per_plant, g.shape[1]))
    for k in range(samples):
        out[per_plant * k:per_plant * k + per_model] = g[per_model * k:per_model * (k + 1)]
    return out


def main(argv: Optional[List[str]] = None) -> None:
    a = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    a.add_argument("run", help="a run folder of scenes/arm2_flexlink.json")
    a.add_argument("--mu", type=float, default=1e-6, help="the steps' damping μ")
    a.add_argument("--step", type=float, default=1e-3, help="the differences' step in U (N m)")
    args = a.parse_args(argv)
    with open(f"{args.run}/learner_state.json") as f:
        payload: Dict[str, Any] = json.load(f)["payload"]
    scene, saved = payload["scene"], payload["learner"]
    if saved.get("learner") != "identified_model":
        raise SystemExit(f"{args.run}: learner '{saved.get('learner')}' is not identified_model")
    plant = taskff.make_plant(scene["plant"])
    model = taskff.make_plant(scene["model"])
    learner = taskff.make_learner("identified_model", saved["options"],
                                  taskff.LearnerContext(plant, model))
    learner.load_state(saved)
    identified = taskff.make_plant(dict(scene["model"], **saved["state"]["values"]))
    per_model = 2 * 2  # the model's channels a sample: θ and the springs of 2 links
    per_plant = per_model * plant.ny // model.ny
    if per_plant != per_model + 1 or plant.ny % per_plant:
        raise SystemExit(f"{args.run}: NY {plant.ny} against the model's {model.ny}: not the "
                         "layout of arm2_flexlink (one hinge channel a sample)")
    rho = float(saved["options"]["rho"])
    with open(f"{args.run}/heldout.csv") as f:
        tasks = [np.array([float(r[f"p{i + 1}"]) for i in range(plant.np)])
                 for r in csv.DictReader(f)]
    norms: List[List[float]] = []
    errors: List[List[float]] = []
    eye = np.eye(plant.nu)
    for p in tasks:
        n0 = float(np.linalg.norm(plant.run(p, np.zeros(plant.nu))))
        u0 = learner.predict(p)
        y0 = plant.run(p, u0)
        g = in_plant_channels(jacobian(identified, p, u0, args.step), per_model, per_plant)
        j = jacobian(plant, p, u0, args.step)
        g_hinge = g.copy()
        g_hinge[per_plant - 1::per_plant] = j[per_plant - 1::per_plant]
        row = [n0, float(np.linalg.norm(y0))]
        for fixed in (g, g_hinge, j, None):
            u, y = u0, y0
            for _ in range(2):
                aa = fixed if fixed is not None else jacobian(plant, p, u, args.step)
                u = u - np.linalg.solve(aa.T @ aa + (rho + args.mu) * eye, aa.T @ y + rho * u)
                y = plant.run(p, u)
                row.append(float(np.linalg.norm(y)))
        norms.append(row)
        errors.append([float(np.linalg.norm(g - j) / np.linalg.norm(j)),
                       float(np.linalg.norm(j[per_plant - 1::per_plant]) / np.linalg.norm(j))])
        print(" ".join(f"{n0 / x:7.2f}" for x in row[1:]), flush=True)
    n = np.array(norms)
    print("R      ", " ".join(f"{n[:, 0].mean() / n[:, k].mean():7.2f}" for k in range(1, n.shape[1])))
    print("columns: R_1 | G: R_2 R_3 | G+hinge: R_2 R_3 | J: R_2 R_3 | J(U): R_2 R_3")
    e = np.median(np.array(errors), axis=0)
    print(f"median ‖G − J‖/‖J‖ {e[0]:.3f}, the hinge rows' share of ‖J‖ {e[1]:.3f}")


if __name__ == "__main__":
    main()
