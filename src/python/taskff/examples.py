"""Learners written in Python: examples to read and to copy.

AffineRls (model 'none'): the learner knows nothing of the plant. It fits the affine
model Y ≈ Z(p) + G(p) U, with Z and G linear in Gaussian RBF features φ(p) on a grid over
the task box, by recursive least squares on every task seen,

    Y ≈ W x,   x = φ(p) ⊗ [1; U]   (W: ny × Na(1 + nu)),

and proposes the minimiser of the estimated performance index [T 91]

    U(p) = argmin ‖Ẑ + Ĝ U‖² + ρ ‖U‖² = −(ĜᵀĜ + ρ I)⁻¹ Ĝᵀ Ẑ,

plus a self-excitation bounded by `excitation / k` (as [T 53]) so that G stays
identifiable. A scene names it "taskff.examples.AffineRls". Its state (W, P, k) is
saved, so its runs resume.
"""

from __future__ import annotations

from typing import Any, Dict, Tuple

import numpy as np

from . import _taskff
from .learner import Learner, Vector


class AffineRls(Learner):
    """Affine-in-U recursive least squares on RBF features (see the module docstring).

    Options: nodes (per axis, default 6), width (default 1.5 grid spacings of the first
    axis), rho (1e-4), forgetting (1.0: none), prior (1e3: P(0) = prior · I),
    excitation (0.1), seed (the scene's when absent)."""

    seeded = True

    def __init__(self, options: Dict[str, Any], context: _taskff.LearnerContext) -> None:
        super().__init__(options, context)
        known = {"nodes", "width", "rho", "forgetting", "prior", "excitation", "seed"}
        unknown = set(options) - known
        if unknown:
            raise ValueError(f"AffineRls: unknown option '{sorted(unknown)[0]}' "
                             f"(known: {', '.join(sorted(known))})")
        lo, hi = np.asarray(context.box_lower), np.asarray(context.box_upper)
        nodes = int(options.get("nodes", 6))
        if not 1 <= nodes <= 20:
            raise ValueError(f"AffineRls: option 'nodes' = {nodes} (1 … 20 per axis)")
        axes = [np.linspace(a, b, nodes) for a, b in zip(lo, hi)]
        self.centres = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, len(lo))
        spacing = (hi[0] - lo[0]) / max(nodes - 1, 1)
        self.width = float(options.get("width", 1.5 * spacing))
        self.rho = float(options.get("rho", 1e-4))
        self.forgetting = float(options.get("forgetting", 1.0))
        self.excitation = float(options.get("excitation", 0.1))
        for key, value, ok in [("width", self.width, self.width > 0), ("rho", self.rho, self.rho >= 0),
                               ("forgetting", self.forgetting, 0 < self.forgetting <= 1),
                               ("excitation", self.excitation, self.excitation >= 0)]:
            if not (np.isfinite(value) and ok):
                raise ValueError(f"AffineRls: option '{key}' = {value}")
        self.seed = int(options.get("seed", 0))
        if not 0 <= self.seed < 2**63:
            raise ValueError(f"AffineRls: option 'seed' = {self.seed} (0 … 2^63 - 1)")
        na, nu, ny = len(self.centres), context.nu, context.ny
        self.W = np.zeros((ny, na * (1 + nu)))
        self.P = float(options.get("prior", 1e3)) * np.eye(na * (1 + nu))
        self.k = 0

    def _phi(self, p: Vector) -> Vector:
        d2 = np.sum((self.centres - p) ** 2, axis=1)
        phi = np.exp(-d2 / (2 * self.width**2))
        return phi / phi.sum()

    def _model(self, p: Vector) -> Tuple[Vector, Vector]:
        """Ẑ (ny,) and Ĝ (ny, nu) at p."""
        nu = self.context.nu
        W = self.W.reshape(self.W.shape[0], len(self.centres), 1 + nu)
        ZG = np.tensordot(W, self._phi(p), axes=([1], [0]))  # ny × (1 + nu)
        return ZG[:, 0], ZG[:, 1:]

    def predict(self, p: Vector) -> Vector:
        z, g = self._model(np.asarray(p))
        return -np.linalg.solve(g.T @ g + self.rho * np.eye(g.shape[1]), g.T @ z)

    def propose(self, p: Vector) -> Vector:
        self.k += 1
        rng = np.random.default_rng([self.seed, self.k])  # ξ(k): a function of (seed, k)
        xi = rng.uniform(-1, 1, self.context.nu) * self.excitation / self.k
        return self.predict(p) + xi

    def observe(self, p: Vector, u: Vector, y: Vector) -> str:
        x = np.kron(self._phi(np.asarray(p)), np.concatenate([[1.0], u]))
        Px = self.P @ x
        gain = Px / (self.forgetting + x @ Px)
        self.W += np.outer(y - self.W @ x, gain)
        self.P = (self.P - np.outer(gain, Px)) / self.forgetting
        return "updated"

    def state(self) -> Dict[str, Any]:
        return {"W": self.W, "P": self.P, "k": self.k}

    def set_state(self, state: Any) -> None:
        self.W = np.array(state["W"], dtype=np.float64)
        self.P = np.array(state["P"], dtype=np.float64)
        self.k = int(state["k"])
