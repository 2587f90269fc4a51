"""A Gymnasium-style environment: one task is one step.

Follows Gymnasium's Env API (reset/step, observation_space/action_space as Box, seeding
through reset(seed=...)); Gymnasium itself is not needed. When it can be imported, the
environment derives from gymnasium.Env, its spaces are gymnasium.spaces.Box, and it is
registered as "taskff/Task-v0".
"""

from __future__ import annotations

import time
from typing import Any, Dict, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

from . import _taskff
from .runs import make_plant

Vector = npt.NDArray[np.float64]

try:  # optional: not in Debian
    import gymnasium as _gym
except ImportError:  # pragma: no cover - depends on the machine
    _gym = None


class Box:
    """The shape and bounds of a space, as gymnasium.spaces.Box holds them (used when
    Gymnasium is not installed)."""

    def __init__(self, low: npt.ArrayLike, high: npt.ArrayLike,
                 shape: Optional[Tuple[int, ...]] = None, dtype: Any = np.float64,
                 seed: Optional[int] = None) -> None:
        shape = tuple(shape) if shape is not None else np.shape(low)
        self.low = np.broadcast_to(np.asarray(low, dtype=dtype), shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=dtype), shape).copy()
        self.shape = shape
        self.dtype = np.dtype(dtype)
        self._rng = np.random.default_rng(seed)

    def seed(self, seed: Optional[int] = None) -> List[Optional[int]]:
        self._rng = np.random.default_rng(seed)
        return [seed]

    def sample(self) -> Vector:
        if not (np.all(np.isfinite(self.low)) and np.all(np.isfinite(self.high))):
            raise ValueError("Box.sample: the box is unbounded")
        return self._rng.uniform(self.low, self.high).astype(self.dtype)

    def contains(self, x: npt.ArrayLike) -> bool:
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self) -> str:
        return f"Box({self.low}, {self.high}, {self.shape}, {self.dtype})"


def _box(low: npt.ArrayLike, high: npt.ArrayLike, shape: Tuple[int, ...]) -> Any:
    if _gym is not None:
        return _gym.spaces.Box(low=low, high=high, shape=shape, dtype=np.float64)
    return Box(low, high, shape)


class TaskEnv(_gym.Env if _gym is not None else object):  # type: ignore[misc]
    """One task per step: the observation is the task p, the action the feedforward U.

        env = taskff.TaskEnv("scenes/fig5.json")      # or a Scene, a plant section dict
        p, info = env.reset(seed=1)
        p, reward, terminated, truncated, info = env.step(u)

    step(u) runs task p with U and returns the next task (drawn uniformly in the task box
    from the generator seeded by reset), reward = -(‖Y‖² + rho ‖U‖²), terminated True
    (every task is an episode), truncated False, and info with "y", "task" (the p that
    was run), "norm_y", "plant_time" (wall-clock seconds of the simulation) and "status"
    ('ok' or 'diverged': then Y is NaN and the reward -inf). rho: the scene learner's
    "rho" option if it has one, else 1e-8 (SPEC's performance index).
    observation_space: the task box; action_space: U unbounded, shape (nu,).
    """

    metadata: Dict[str, Any] = {"render_modes": []}
    render_mode = None

    def __init__(self, scene_or_options: Any = "arm", rho: Optional[float] = None,
                 **plant_options: Any) -> None:
        scene = scene_or_options
        if isinstance(scene, str) and scene.endswith(".json"):
            scene = _taskff.load_scene(scene)
        self.scene = scene if isinstance(scene, _taskff.Scene) else None
        self.plant = make_plant(scene, **plant_options)
        if rho is None:
            options = self.scene.json.get("learner", {}).get("options", {}) if self.scene else {}
            rho = options.get("rho", 1e-8)
        if not np.isfinite(rho) or rho < 0:
            raise ValueError(f"rho: {rho!r} (a finite number ≥ 0)")
        self.rho = float(rho)
        low, high = self.plant.box
        self.observation_space = _box(low, high, (self.plant.np,))
        self.action_space = _box(-np.inf, np.inf, (self.plant.nu,))
        self.np_random = np.random.default_rng()
        self._p: Optional[Vector] = None

    def _draw(self) -> Vector:
        low, high = self.plant.box
        return self.np_random.uniform(low, high)

    def reset(self, *, seed: Optional[int] = None,
              options: Optional[Dict[str, Any]] = None) -> Tuple[Vector, Dict[str, Any]]:
        """Starts with a new task: (p, info). seed reseeds the task generator (Gymnasium's
        rule: once at the start, then only to restart the same sequence). options may give
        the task itself: {"task": p}."""
        if seed is not None:
            self.np_random = np.random.default_rng(seed)
        if options and "task" in options:
            self._p = np.array(options["task"], dtype=np.float64)
            if not self.observation_space.contains(self._p):
                raise ValueError(f"options['task']: {self._p} is outside the task box")
        else:
            self._p = self._draw()
        return self._p.copy(), {"task": self._p.copy()}

    def step(self, action: npt.ArrayLike) -> Tuple[Vector, float, bool, bool, Dict[str, Any]]:
        if self._p is None:
            raise _taskff.Error("TaskEnv.step before reset()")
        u = np.asarray(action, dtype=np.float64)
        p = self._p
        start = time.perf_counter()
        status = "ok"
        try:
            y = self.plant.run(p, u)
        except _taskff.DivergedError:
            y = np.full(self.plant.ny, np.nan)
            status = "diverged"
        seconds = time.perf_counter() - start
        norm_y = float(np.linalg.norm(y))
        reward = -(norm_y**2 + self.rho * float(u @ u)) if status == "ok" else -np.inf
        self._p = self._draw()
        info = {"y": y, "task": p.copy(), "norm_y": norm_y, "plant_time": seconds,
                "status": status}
        return self._p.copy(), reward, True, False, info

    def render(self) -> None:
        return None

    def close(self) -> None:
        pass


if _gym is not None:  # pragma: no cover - depends on the machine
    try:
        _gym.register(id="taskff/Task-v0", entry_point="taskff.env:TaskEnv")
    except Exception:  # already registered (a reload)
        pass
