"""Plants, runs and comparisons: the Python face of the C++ core (src/python/*.cc)."""

from __future__ import annotations

import dataclasses
import os
import sys
from typing import Any, Dict, List, Optional, Union

import numpy as np
import numpy.typing as npt

from . import _taskff
from .learner import Learner

PathLike = Union[str, "os.PathLike[str]"]
SceneLike = Union[PathLike, _taskff.Scene]


def default_cache_dir() -> str:
    """The offline cache the taskff program uses: $TASKFF_CACHE, else ~/.cache/taskff
    (the C++ core's policy, one for the program and Python)."""
    return _taskff.default_cache_dir()


def make_plant(plant: Union[str, Dict[str, Any], _taskff.Scene] = "arm", *, seed: int = 0,
               **options: Any) -> _taskff.Plant:
    """A plant from a type name and keyword options, a scene's plant section (a dict), or a
    taskff.Scene (its plant).

        taskff.make_plant("arm", stiffness=[160, 200], noise=0.001)
        taskff.make_plant({"type": "analytic"})

    The options and their checks are a scene's "plant" object's (docs/scenes.md); a bad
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
    """A run's results: the held-out checkpoints, dicts of
    {tasks: int, mean_y0: float, mean_y: float, reduction: float, diverged: int,
    learning_runs: dict} (learning_runs: what the learner had spent by purpose, as
    summary.json's plant_runs); the online ‖Y(k)‖; summary.json and timing.json as dicts;
    and the folder."""

    checkpoints: List[Dict[str, Any]]
    online_norm_y: npt.NDArray[np.float64]
    summary: Dict[str, Any]
    timing: Dict[str, Any]
    out: str

    @property
    def R(self) -> float:
        """The held-out reduction R at the last checkpoint."""
        return float(self.checkpoints[-1]["reduction"]) if self.checkpoints else float("nan")

    @property
    def plant_runs(self) -> Dict[str, int]:
        """Every plant run of the run by purpose: online, probe, offline, heldout."""
        return dict(self.summary["plant_runs"])


@dataclasses.dataclass
class CompareResult:
    """A comparison's results: its table, a row per learner of
    {label: str, name: str, reduction_median: float, reduction_min: float,
    reduction_max: float, reduction_lo: float, reduction_hi: float, tasks_to_r10: float,
    tasks_to_r20: float, seconds: float, learning_runs: float, model_per_plant_run: float,
    refinement: list}
    (R: the final one over seeds, its 95 % interval lo–hi; −inf where it diverged, NaN where
    there is none; tasks to R = 10 and 20: inf where never reached; model_per_plant_run: the
    median runs of the learner's model per run of the plant, 0 without one; refinement: the
    median R_j, as floats), and the folder holding comparison.md/.csv, the plots and cells/."""

    table: List[Dict[str, Any]]
    out: str

    def row(self, label: str) -> Dict[str, Any]:
        """The table's row of the learner labelled `label` (KeyError if none)."""
        for r in self.table:
            if r["label"] == label:
                return r
        raise KeyError(f"no learner labelled {label!r} (labels: "
                       f"{', '.join(r['label'] for r in self.table)})")

    @property
    def R(self) -> Dict[str, float]:
        """The median final R of every learner, by label."""
        return {r["label"]: float(r["reduction_median"]) for r in self.table}


_CLASS_NAMES: Dict[type, str] = {}  # the name each learner class was registered under


def _learner_name(learner: Union[str, type]) -> str:
    """A learner class's registry name: "module.Qualname", or, when another class of that
    name was registered first (a class redefined in a notebook, two classes made by one
    function), "module.Qualname~2", "~3", … in the order they are first run: each class
    runs as itself, and the same class always gets the same name."""
    if isinstance(learner, str):
        return learner
    if isinstance(learner, type) and issubclass(learner, Learner):
        if learner in _CLASS_NAMES:
            return _CLASS_NAMES[learner]
        base = f"{learner.__module__}.{learner.__qualname__}"
        taken = set(_taskff.learner_names())
        name, n = base, 1
        while name in taken:
            n += 1
            name = f"{base}~{n}"
        _taskff.register_learner(name, learner)
        _CLASS_NAMES[learner] = name
        return name
    raise ValueError(f"learner: a registered name or a subclass of taskff.Learner, got {learner!r}")


def importable_beside(scene_file: str) -> None:
    """A learner module in the scene's folder ("module:Class") is found too: the folder is
    appended to sys.path, after the current folder and PYTHONPATH, which come first."""
    folder = os.path.dirname(os.path.abspath(scene_file))
    if os.path.isdir(folder) and folder not in sys.path:
        sys.path.append(folder)


def _scene(scene: SceneLike, learner: Union[str, type, None] = None,
           options: Optional[Dict[str, Any]] = None) -> _taskff.Scene:
    if isinstance(scene, (str, os.PathLike)):
        importable_beside(os.fspath(scene))
        scene = _taskff.load_scene(os.fspath(scene))
    if not isinstance(scene, _taskff.Scene):
        raise ValueError(f"scene: a path or a taskff.Scene, got a {type(scene).__name__}")
    importable_beside(scene.file)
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


def run(scene: SceneLike, out: PathLike, learner: Union[str, type, None] = None,
        options: Optional[Dict[str, Any]] = None, resume: bool = False, threads: int = 0,
        progress: bool = True, plots: bool = True,
        cache_dir: Optional[PathLike] = None) -> RunResult:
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
    cache = default_cache_dir() if cache_dir is None else os.fspath(cache_dir)
    r = _taskff._run(scene, os.fspath(out), bool(resume), int(threads), bool(progress),
                     bool(plots), cache)
    return RunResult(r["checkpoints"], r["online_norm_y"], r["summary"], r["timing"],
                     os.fspath(out))


def compare(scene: SceneLike, out: PathLike, jobs: int = 1,
            cache_dir: Optional[PathLike] = None) -> CompareResult:
    """Runs a scene's compare section (every learner × every seed on the same tasks; C++
    and Python learners alike, "module.Class" names included) into `out` as the program's
    `taskff compare` does (the same sweep of cells, `jobs` at a time, in this process),
    writing its files (cells/…, comparison.md/.csv, the bands and plots, R against
    learning runs). Returns a CompareResult."""
    scene = _scene(scene)
    if not isinstance(jobs, (int, np.integer)) or jobs < 1:
        raise ValueError(f"jobs: {jobs!r} (an integer ≥ 1)")
    cache = default_cache_dir() if cache_dir is None else os.fspath(cache_dir)
    table = _taskff._compare(scene, os.fspath(out), int(jobs), cache)
    return CompareResult([_numbers(dict(row)) for row in table], os.fspath(out))


def _number(x: Any) -> Any:
    """A figure of the program's JSON as a float: "diverged" → −inf, "inf"/"nan" and None
    (no number) → inf/NaN; other values as they are."""
    if x is None:
        return float("nan")
    if isinstance(x, str) and x in ("inf", "-inf", "nan"):
        return float(x)
    if x == "diverged":
        return float("-inf")
    if isinstance(x, (int, float)) and not isinstance(x, bool):
        return float(x)
    return x


def _numbers(row: Dict[str, Any]) -> Dict[str, Any]:
    out: Dict[str, Any] = {}
    for k, v in row.items():
        out[k] = [_number(x) for x in v] if k == "refinement" else (
            v if k in ("label", "name") else _number(v))
    return out
