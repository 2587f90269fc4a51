#!/usr/bin/env python3
"""What each non-ideality of a real arm does (docs/results/arms.md): on the papers' arm, for
each option alone and for scenes/arm2_real.json's plant, the mean ‖Y‖ at U = 0 over
`--tasks` random tasks, and the singular values of ∂Y/∂U (central differences of step
`--step` N m: a secant where Y(U) is not smooth) at the test motion and U = 0: its
numerical rank (σ_i > 1e-9 σ_1), σ_1, σ_8 (4N = 8: the state at T), σ_1/σ_8, and σ_9/σ_1
(what lies beyond the state at T: 0 for a linear free motion after T).

  PYTHONPATH=build/python /usr/bin/python3 tools/real_arm_effects.py
"""
import argparse
import json
from typing import Any, Dict, List, Tuple

import numpy as np
import numpy.typing as npt
import taskff

REAL: Dict[str, Any] = {"stiffness": 180, "link_friction": 0.3, "link_damping": 0.05, "rotor_friction": 1.0,
        "drive_damping": 0.5, "torque_limit": [12, 6], "delay": 0.0075}
CASES: List[Tuple[str, Dict[str, Any]]] = [
    ("ideal (the papers' arm)", {}),
    ("Coulomb + viscous friction", {k: REAL[k] for k in
                                    ("link_friction", "link_damping", "rotor_friction",
                                     "drive_damping")}),
    ("torque limits 12 / 6 N m", {"torque_limit": REAL["torque_limit"]}),
    ("delay 7.5 ms", {"delay": REAL["delay"]}),
    ("stiffness 180 (10 % off)", {"stiffness": REAL["stiffness"]}),
    ("stiffening K3 = 2e4", {"stiffening": 2e4}),
    ("arm2_real (all but stiffening)", REAL),
]


def jacobian(plant: taskff.Plant, p: npt.NDArray[np.float64], u: npt.NDArray[np.float64],
             step: float) -> npt.NDArray[np.float64]:
    cols = []
    for i in range(plant.nu):
        e = np.zeros(plant.nu)
        e[i] = step
        cols.append((plant.run(p, u + e) - plant.run(p, u - e)) / (2 * step))
    return np.column_stack(cols)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tasks", type=int, default=20)
    ap.add_argument("--step", type=float, default=1e-2)
    args = ap.parse_args()
    rng = np.random.default_rng(777)
    print("| plant | mean ‖Y‖ at U = 0 | rank ∂Y/∂U | σ_1 | σ_8 | σ_1/σ_8 | σ_9/σ_1 |")
    print("|---|---|---|---|---|---|---|")
    for name, options in CASES:
        plant = taskff.make_plant("arm", **options)
        lo, hi = plant.box
        tasks = lo + (hi - lo) * rng.random((args.tasks, len(lo)))
        zero = np.zeros(plant.nu)
        mean_y = np.mean([np.linalg.norm(plant.run(p, zero)) for p in tasks])
        test = plant.test_motion
        assert test is not None  # the arm has one
        s = np.linalg.svd(jacobian(plant, test, zero, args.step), compute_uv=False)
        rank = int(np.sum(s > 1e-9 * s[0]))
        print(f"| {name} | {mean_y:.4f} | {rank} | {s[0]:.4g} | {s[7]:.4g} | {s[0] / s[7]:.3g} "
              f"| {s[8] / s[0]:.2g} |")
        rng = np.random.default_rng(777)  # the same tasks for every plant
    print("\noptions: " + json.dumps(REAL))


if __name__ == "__main__":
    main()
