"""The base class of learners written in Python (the C++ interface: learners/learner.h)."""

from __future__ import annotations

import copy
from typing import Any, Dict, Optional, Union

import numpy as np
import numpy.typing as npt

from . import _taskff

Vector = npt.NDArray[np.float64]


class Learner:
    """A learner written in Python, run by taskff's C++ experiment loop.

    Per task k the loop calls U = propose(p); Y = plant(p, U); observe(p, U, Y);
    explore(p, U, Y, probes).
    predict(p) is the learned feedforward without excitation and changes nothing: the
    held-out evaluation applies it to frozen copies made by clone(), on background
    threads (each call holds the GIL, so keep it short; the physics runs without it).

    Override:
      __init__(self, options, context)  options: the scene's learner options (a dict);
                                        context: a taskff.LearnerContext (np, nu, ny,
                                        box_lower, box_upper, model). Raise ValueError
                                        for a bad option: the scene is refused.
      predict(self, p) -> U             (nu,) float64, finite
      propose(self, p) -> U             default: predict(p)
      observe(self, p, u, y) -> None or an outcome ('updated', 'deadzone', 'rejected',
                                        'none', 'change'); not called for a diverged task
      explore(self, p, u, y, probes)    after every task (y NaN if it diverged): extra runs
                                        (probes, SPEC §9) through
                                        probes.run(p, u, purpose) -> y and probes.run_many(P,
                                        U, purpose) -> Y, counted and recorded by the loop;
                                        default: none
      refine(self, p, u, y, refinement) new-task refinement of held-out task p (heldout.refine
                                        > 1): run 1 applied u = predict(p) and measured y;
                                        refinement.apply(u) runs a correction, .run(p, u) a
                                        probe, .remaining runs are left; default: none
      clone(self)                       default: copy.deepcopy(self)
      state(self) / set_state(self, s)  a JSON-able value (dicts, lists, numbers, strings,
                                        numpy arrays) for checkpoints, --resume and
                                        learner_state.json; default: no state (a run is
                                        not resumable)
      report(self)                      what summary.json echoes as learner_report

    Class attributes: model = 'none' | 'scene' | 'plant' (the offline model in
    context.model), seeded = True if it takes a 'seed' option (derived from the scene's
    seed when the scene does not set it).

    A scene names the class as "module.Class" (importable) or by the name given to
    taskff.register_learner(name, cls).
    """

    model: str = "none"
    seeded: bool = False

    def __init__(self, options: Dict[str, Any], context: _taskff.LearnerContext) -> None:
        self.options = dict(options)
        self.context = context

    def propose(self, p: Vector) -> npt.ArrayLike:
        return self.predict(p)

    def predict(self, p: Vector) -> npt.ArrayLike:
        raise NotImplementedError(f"{type(self).__name__}.predict")

    def observe(self, p: Vector, u: Vector, y: Vector) -> Union[_taskff.Outcome, str, None]:
        return "none"

    def explore(self, p: Vector, u: Vector, y: Vector, probes: _taskff.Probes) -> None:
        return None

    def refine(self, p: Vector, u: Vector, y: Vector, refinement: _taskff.Probes) -> None:
        return None

    def clone(self) -> "Learner":
        return copy.deepcopy(self)

    def state(self) -> Any:
        return None

    def set_state(self, state: Any) -> None:
        if state is None:
            raise ValueError(
                f"{type(self).__name__} keeps no state (define state() and set_state()): "
                "it cannot be resumed or restored")
        raise NotImplementedError(f"{type(self).__name__}.set_state")

    def report(self) -> Optional[Any]:
        return None
