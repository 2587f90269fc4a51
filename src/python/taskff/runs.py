"""Plants, runs and comparisons: the Python face of the C++ core (src/python/*.cc)."""

import dataclasses
import os

import numpy as np

from . import _taskff
from .learner import Learner


def default_cache_dir():
    """The offline cache the taskff program uses: $TASKFF_CACHE, else ~/.cache/taskff
    (the C++ core's policy, one for the program and Python)."""
    return _taskff.default_cache_dir()


def make_plant(plant="arm", *, seed=0, **options):
    """A plant from a type name and keyword options, a scene's plant section (a dict), or a
    taskff.Scene (its plant).

        taskff.make_plant("arm", stiffness=[160, 200], noise=0.001)
        taskff.make_plant({"type": "analytic"})

    The options and their checks are a scene's "plant" object's (README: scenes); a bad
    one is ValueError naming it. seed seeds the measurement noise stream.
    """
    if isinstance(plant, _taskff.Scene):
        section = dict(plant.json.get("plant", {}))
    elif isinstance(plant, dict):
        section = dict(plant)
    elif isinstance(plant, str):
        section = {"type": plant}
    else:
        raise ValueError(f"plant: a type name, a plant section (dict) or a taskff.Scene, "
                         f"got a {type(plant).__name__}")
    section.update(options)
    if not isinstance(seed, (int, np.integer)) or not 0 <= seed < 2**64:
        raise ValueError(f"seed: {seed!r} (an integer in [0, 2^64))")
    return _taskff._make_plant(section, int(seed))


@dataclasses.dataclass
class RunResult:
    """A run's results: the held-out checkpoints (tasks, mean_y0, mean_y, reduction,
    diverged), the online ‖Y(k)‖, summary.json and timing.json as dicts."""

    checkpoints: list
    online_norm_y: np.ndarray
    summary: dict
    timing: dict
    out: str

    @property
    def R(self):
        """The held-out reduction R at the last checkpoint."""
        return self.checkpoints[-1]["reduction"] if self.checkpoints else float("nan")


def _learner_name(learner):
    if isinstance(learner, str):
        return learner
    if isinstance(learner, type) and issubclass(learner, Learner):
        name = f"{learner.__module__}.{learner.__qualname__}"
        if name not in _taskff.learner_names():
            _taskff.register_learner(name, learner)
        return name
    raise ValueError(f"learner: a registered name or a subclass of taskff.Learner, got {learner!r}")


def _scene(scene, learner=None, options=None):
    if isinstance(scene, (str, os.PathLike)):
        scene = _taskff.load_scene(os.fspath(scene))
    if not isinstance(scene, _taskff.Scene):
        raise ValueError(f"scene: a path or a taskff.Scene, got a {type(scene).__name__}")
    if learner is None and options is None:
        return scene
    json = scene.json
    spec = dict(json.get("learner", {}))
    if learner is not None:
        spec = {k: v for k, v in spec.items() if k == "model"}
        spec["name"] = _learner_name(learner)
    if options is not None:
        spec["options"] = dict(options)
    json["learner"] = spec
    return _taskff.scene_from_dict(json, scene.file)


def run(scene, out, learner=None, options=None, resume=False, threads=0, progress=True,
        plots=True, cache_dir=None):
    """Runs a scene (a path or a taskff.Scene) into the folder `out`, writing exactly the
    files `taskff run` writes (curve.csv, heldout*.csv, summary.json, checkpoint.json,
    learner_state.json, the plots), and returns a RunResult.

    learner: None (the scene's), a registered name, or a subclass of taskff.Learner (run
    under the name "module.Class"); options: the learner's options (default: the scene's
    when the learner is the scene's, else none). resume: continue from out's checkpoint.
    threads: held-out workers (0: all cores). progress: the program's progress line on
    stderr. A Python learner's exception stops the run
    with its traceback (taskff.Error); the last checkpoint stays as it was written.
    """
    scene = _scene(scene, learner, options)
    cache = default_cache_dir() if cache_dir is None else cache_dir
    r = _taskff._run(scene, os.fspath(out), bool(resume), int(threads), bool(progress),
                     bool(plots), os.fspath(cache))
    return RunResult(r["checkpoints"], r["online_norm_y"], r["summary"], r["timing"],
                     os.fspath(out))


def compare(scene, out, jobs=1, cache_dir=None):
    """Runs a scene's compare section (every learner × every seed on the same tasks; C++
    and Python learners alike, "module.Class" names included) into `out`, `jobs` runs at a
    time in this process, writing the files `taskff compare` writes (cells/…,
    comparison.md/.csv, the bands and plots). Returns the table as a dict."""
    scene = _scene(scene)
    cache = default_cache_dir() if cache_dir is None else cache_dir
    return _taskff._compare(scene, os.fspath(out), int(jobs), os.fspath(cache))
