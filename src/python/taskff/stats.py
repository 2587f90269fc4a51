"""Statistics of comparisons: the numbers `taskff compare` writes, from a folder or from arrays.

A comparison's data are cells: per seed s and held-out task i, the error ‖Y‖ with no
feedforward (y0) and with a learner's (y; inf for a diverged task), arrays of shape
(seeds, tasks). A seed's R_s = Σ_i y0 / Σ_i y; a learner's R is the median over seeds.

Intervals come from a crossed, paired bootstrap: every seed is evaluated on the same
held-out set, so a resample draws the seeds with replacement and, independently, the
held-out tasks with replacement, the same tasks for every drawn seed; every learner is
resampled with the same draws, so differences are paired. The 95 % interval
is the 2.5th and 97.5th percentiles over the resamples (numpy's linear interpolation);
the point estimate is the statistic of the data. The same data and seed give the same
numbers as the C++ program (this module calls it). See docs/statistics.md.

    import taskff.stats as st
    cells = st.comparison_cells("out/compare")          # {label: Cells} at the last checkpoint
    st.reduction(cells["probed"])                        # Interval(value, lo, hi, note)
    st.ratio(cells["probed"], cells["least_squares"])    # R_a / R_b on the same draws
    st.probability_of_improvement(cells["probed"], cells["least_squares"])
"""

from __future__ import annotations

import json
import math
import pathlib
from dataclasses import dataclass
from typing import Dict, List, NamedTuple, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import _taskff

#: The seed of the bootstrap's draws, as the program uses it.
DEFAULT_SEED = 20211206
#: Resamples, as the program uses them.
DEFAULT_RESAMPLES = 2000

Array = npt.NDArray[np.float64]
PathLike = Union[str, pathlib.Path]


class Cells(NamedTuple):
    """One learner's held-out cells: y0 and y, each of shape (seeds, tasks)."""

    y0: Array
    y: Array


@dataclass(frozen=True)
class Interval:
    """A point estimate and its 95 % interval. With no number, all three are NaN and note
    says why; a note may also qualify a number (one seed, fewer than five)."""

    value: float
    lo: float
    hi: float
    note: str

    def contains(self, x: float) -> bool:
        return self.lo <= x <= self.hi

    @property
    def resolved(self) -> bool:
        """For a ratio: True when the interval excludes 1 (the learners differ)."""
        return not math.isnan(self.value) and (self.lo > 1 or self.hi < 1)


def _cells(c: Union[Cells, Tuple[npt.ArrayLike, npt.ArrayLike]]) -> Cells:
    y0 = np.asarray(c[0], dtype=np.float64)
    y = np.asarray(c[1], dtype=np.float64)
    if y0.ndim == 1:
        y0, y = y0[np.newaxis, :], y[np.newaxis, :]
    if y0.shape != y.shape or y0.ndim != 2:
        raise ValueError(f"cells: y0 {y0.shape} and y {y.shape} must be (seeds, tasks) alike")
    return Cells(y0, y)


def _interval(t: Tuple[float, float, float, str]) -> Interval:
    return Interval(float(t[0]), float(t[1]), float(t[2]), str(t[3]))


def reduction(a: Union[Cells, Tuple[npt.ArrayLike, npt.ArrayLike]], *,
              resamples: int = DEFAULT_RESAMPLES, seed: int = DEFAULT_SEED) -> Interval:
    """R (the median over seeds of R_s) with its 95 % interval. A 1-D pair is one seed."""
    c = _cells(a)
    return _interval(_taskff._bootstrap("reduction", c.y0, c.y, resamples=resamples, seed=seed))


def ratio(a: Union[Cells, Tuple[npt.ArrayLike, npt.ArrayLike]],
          b: Union[Cells, Tuple[npt.ArrayLike, npt.ArrayLike]], *,
          resamples: int = DEFAULT_RESAMPLES, seed: int = DEFAULT_SEED) -> Interval:
    """R_a / R_b with its 95 % interval, both on the same draws."""
    ca, cb = _cells(a), _cells(b)
    return _interval(_taskff._bootstrap("ratio", ca.y0, ca.y, cb.y0, cb.y, resamples=resamples,
                                        seed=seed))


def probability_of_improvement(a: Union[Cells, Tuple[npt.ArrayLike, npt.ArrayLike]],
                               b: Union[Cells, Tuple[npt.ArrayLike, npt.ArrayLike]], *,
                               resamples: int = DEFAULT_RESAMPLES,
                               seed: int = DEFAULT_SEED) -> Interval:
    """P(a > b): over the cells, 1 where a's own reduction y0/y exceeds b's, ½ where equal."""
    ca, cb = _cells(a), _cells(b)
    return _interval(_taskff._bootstrap("p_improvement", ca.y0, ca.y, cb.y0, cb.y,
                                        resamples=resamples, seed=seed))


def reduction_distribution(a: Union[Cells, Tuple[npt.ArrayLike, npt.ArrayLike]], *,
                           resamples: int = DEFAULT_RESAMPLES,
                           seed: int = DEFAULT_SEED) -> Array:
    """The statistic of reduction() on every resample, in draw order."""
    c = _cells(a)
    return np.asarray(_taskff._bootstrap_distribution(c.y0, c.y, resamples=resamples, seed=seed))


def draws(seeds: int, tasks: int, r: int, *, resamples: int = DEFAULT_RESAMPLES,
          seed: int = DEFAULT_SEED) -> List[Tuple[int, int]]:
    """The (seed, task) index pairs resample r draws, seed by seed (0-based)."""
    return [(int(s), int(t)) for s, t in _taskff._bootstrap_draws(seeds, tasks, resamples, seed, r)]


def performance_profile(a: Union[Cells, Tuple[npt.ArrayLike, npt.ArrayLike]],
                        taus: Sequence[float]) -> Array:
    """The fraction of cells whose own reduction y0/y exceeds each τ (a diverged cell's is 0)."""
    c = _cells(a)
    return np.asarray(_taskff._profile(c.y0, c.y, [float(t) for t in taus]))


def run_cells(run_dir: PathLike) -> Dict[int, Tuple[int, Array, Array]]:
    """A finished run's held-out cells: {tasks: (learning runs, y0, y)} per checkpoint, read
    through the run's seal (a changed or cut file is ValueError)."""
    return {int(c["tasks"]): (int(c["online"] + c["probe"] + c["offline"]),
                              np.asarray(c["norm_y0"], dtype=float),
                              np.asarray(c["norm_y"], dtype=float))
            for c in _taskff._run_frame(str(run_dir))["checkpoints"]}


def comparison_cells(folder: PathLike, at: Optional[int] = None) -> Dict[str, Cells]:
    """Every learner's cells of a comparison folder (`taskff compare --out`), seeds in the
    comparison's order: at its last checkpoint, or at the checkpoint after `at` tasks."""
    root = pathlib.Path(folder)
    plan = json.loads((root / "sweep.json").read_text())
    out: Dict[str, Cells] = {}
    for label in plan["learners"]:
        rows0, rows = [], []
        for cell in plan["cells"]:
            if cell["learner"] != label:
                continue
            checkpoints = run_cells(root / "cells" / cell["name"])
            tasks = max(checkpoints) if at is None else at
            if tasks not in checkpoints:
                raise ValueError(f"run '{cell['name']}' has no checkpoint after {tasks} tasks")
            rows0.append(checkpoints[tasks][1])
            rows.append(checkpoints[tasks][2])
        out[str(label)] = Cells(np.vstack(rows0), np.vstack(rows))
    return out


def pairs(cells: Dict[str, Cells], *, resamples: int = DEFAULT_RESAMPLES,
          seed: int = DEFAULT_SEED) -> List[Dict[str, object]]:
    """Every pair (a, b) as comparison_pairs.csv orders them (each against the first beyond
    six learners): ratio and probability of improvement with their intervals."""
    labels = list(cells)
    rows: List[Dict[str, object]] = []
    for i in range(1, len(labels)):
        for j in range(i):
            if len(labels) > 6 and j != 0:
                continue
            a, b = cells[labels[i]], cells[labels[j]]
            rows.append({"a": labels[i], "b": labels[j],
                         "ratio": ratio(a, b, resamples=resamples, seed=seed),
                         "p_improvement": probability_of_improvement(a, b, resamples=resamples,
                                                                     seed=seed)})
    return rows


__all__ = ["Cells", "DEFAULT_RESAMPLES", "DEFAULT_SEED", "Interval", "comparison_cells", "draws",
           "pairs", "performance_profile", "probability_of_improvement", "ratio", "reduction",
           "reduction_distribution", "run_cells"]
