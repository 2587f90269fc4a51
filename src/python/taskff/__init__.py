"""taskff from Python: the plant, the scenes and every learner from numpy.

The C++ core (the MuJoCo arm, the learners, the experiment loop) runs at C++ speed;
Python gives and takes float64 numpy arrays.

    import taskff
    plant = taskff.make_plant("arm", stiffness=[160, 200])
    y = plant.run(plant.test_motion, u)            # Y for task p and feedforward U
    scene = taskff.load_scene("scenes/fig5.json", set={"tasks.count": 100})
    result = taskff.run(scene, out="out/fig5_py")  # the files `taskff run` writes
    result.R, result.plant_runs                    # the final held-out R and what it cost

Learners written in Python derive from taskff.Learner and are run by the same C++ loop
(held-out evaluation, curve, plots, checkpoints, resume); see help(taskff.Learner).
taskff.TaskEnv is a Gymnasium-style environment with one task per step.

Errors: bad input is ValueError naming the argument and the value; a diverged motion
taskff.DivergedError; a run that cannot go on taskff.Error (both RuntimeError).
"""

try:
    from . import _taskff  # noqa: F401  (the C++ core, built by CMake beside this file)
except ImportError as _missing:  # the sources' package, or a build without the module
    raise ImportError(
        "taskff's C++ module (taskff._taskff) is not built beside " + __file__ + ": build it "
        "with `cmake --build build --target taskff_python` (bash tools/main.sh and "
        "bash tools/test.sh build it), then use PYTHONPATH=build/python, or pip install ."
    ) from _missing

import pathlib as _pathlib
import sys as _sys

from .build_tree import note_if_stale as _note_if_stale

_STALE = _note_if_stale(_pathlib.Path(__file__).parent)
if _STALE:  # a build tree older than its sources: say what to run before anything fails
    print(_STALE, file=_sys.stderr)

from ._taskff import (  # noqa: F401  (the C++ core)
    CppLearner,
    DivergedError,
    Error,
    LearnerContext,
    Outcome,
    Plant,
    Probes,
    RbfNetwork,
    Scene,
    _set_default_model,
    learner_names,
    load_scene,
    make_learner,
    register_learner,
    scene_from_dict,
)
from ._version import __version__  # noqa: F401
from .learner import Learner  # noqa: F401
from .runs import CompareResult, RunResult, compare, default_cache_dir, make_plant, run  # noqa: F401
from .env import TaskEnv  # noqa: F401
from . import diagnostics  # noqa: F401  (python3 -m taskff.diagnostics)
from . import stats  # noqa: F401  (intervals and paired differences of comparisons)
from .frames import load_bench, load_comparison, load_run  # noqa: F401  (pandas DataFrames)

# An installed package carries the arm's model (models/flexible_arm.xml beside this file):
# it is the default, unless TASKFF_MODEL says otherwise; a build tree uses its sources'.
_MODEL = _pathlib.Path(__file__).with_name("models") / "flexible_arm.xml"
if _MODEL.is_file():
    _set_default_model(str(_MODEL))

__all__ = [
    "CompareResult", "CppLearner", "DivergedError", "Error", "Learner", "LearnerContext",
    "Outcome", "Plant", "Probes", "RunResult", "Scene", "TaskEnv", "__version__", "compare",
    "default_cache_dir", "diagnostics", "learner_names", "load_bench", "load_comparison",
    "load_run", "load_scene", "make_learner",
    "make_plant", "register_learner", "run", "scene_from_dict", "stats",
]
