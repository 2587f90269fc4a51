"""Results as pandas DataFrames: a run's, a comparison's, a bench's, tidy.

    import taskff
    df = taskff.load_comparison("out/fig5_ls_compare")
    r = df[df.j == 1].groupby(["label", "seed", "tasks"]).apply(
        lambda g: g.norm_y0.sum() / g.norm_y.sum())        # R per seed and checkpoint

One row per seed × checkpoint × held-out task (and, at the last checkpoint, per run j of the
refinement on each new task: j = 1 is the feedforward's own ‖Y‖, j ≥ 2 after j runs), with
the columns

    label, learner, seed, tasks, learning_runs, online, probe, offline, model_runs,
    seconds, task, j, norm_y0, norm_y

— learning_runs = online + probe + offline (what the learner spent at the checkpoint,
docs/learners.md), model_runs its model's runs (compute), seconds the run's whole time.
Every number is read through the run's seal (a file cut or changed is ValueError), the
same as the program reads it. Needs pandas (Debian's python3-pandas, which tools/setup.sh
installs); ImportError naming it otherwise.
"""

from __future__ import annotations

import json
import os
import pathlib
from typing import Any, Dict, List, Optional, Union

from . import _taskff

PathLike = Union[str, "os.PathLike[str]"]
COLUMNS = ["label", "learner", "seed", "tasks", "learning_runs", "online", "probe", "offline",
           "model_runs", "seconds", "task", "j", "norm_y0", "norm_y"]


def _pandas() -> Any:
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - Debian 12 has python3-pandas
        raise ImportError("taskff.load_run needs pandas: apt-get install python3-pandas "
                          "(tools/setup.sh installs it)") from e
    return pandas


def _rows(run_dir: PathLike, label: str) -> List[Dict[str, Any]]:
    r = _taskff._run_frame(os.fspath(run_dir))
    rows: List[Dict[str, Any]] = []
    for c in r["checkpoints"]:
        base = {"label": label, "learner": r["learner"], "seed": int(r["seed"]),
                "tasks": int(c["tasks"]),
                "learning_runs": int(c["online"] + c["probe"] + c["offline"]),
                "online": int(c["online"]), "probe": int(c["probe"]),
                "offline": int(c["offline"]), "model_runs": int(c["model"]),
                "seconds": float(r["seconds"])}
        series = [c["norm_y"]] + list(c["refined_norm_y"])
        for j, norms in enumerate(series, start=1):
            for task, (y0, y) in enumerate(zip(c["norm_y0"], norms)):
                rows.append({**base, "task": task, "j": j, "norm_y0": float(y0),
                             "norm_y": float(y)})
    return rows


def load_run(run_dir: PathLike, label: Optional[str] = None) -> Any:
    """A finished run's held-out results as a DataFrame (the module's columns); `label`
    defaults to the folder's name."""
    pd = _pandas()
    name = label if label is not None else pathlib.Path(run_dir).name
    return pd.DataFrame(_rows(run_dir, name), columns=COLUMNS)


def load_comparison(folder: PathLike) -> Any:
    """Every cell of a comparison or sweep folder (`taskff compare --out`, a bench's arm), in
    the plan's order, as one DataFrame; `label` is the cell's learner label. Cells not done
    are ValueError naming them."""
    pd = _pandas()
    root = pathlib.Path(folder)
    plan = json.loads((root / "sweep.json").read_text())
    rows: List[Dict[str, Any]] = []
    for cell in plan["cells"]:
        cell_dir = root / "cells" / cell["name"]
        try:
            rows += _rows(cell_dir, str(cell["learner"]))
        except (ValueError, _taskff.Error) as e:
            raise ValueError(f"comparison '{root}': cell '{cell['name']}' is not done: {e}") from e
    return pd.DataFrame(rows, columns=COLUMNS)


def load_bench(folder: PathLike) -> Any:
    """A bench folder's runs (every arm's comparison) as one DataFrame, with an `arm` column
    first."""
    pd = _pandas()
    root = pathlib.Path(folder)
    bench = json.loads((root / "bench.json").read_text())
    frames = []
    for arm in sorted(p.name for p in root.iterdir() if (p / "sweep.json").exists()):
        df = load_comparison(root / arm)
        df.insert(0, "arm", arm)
        frames.append(df)
    if not frames:
        raise ValueError(f"bench folder '{root}' ({bench.get('format')}) has no arm's runs")
    return pd.concat(frames, ignore_index=True)
