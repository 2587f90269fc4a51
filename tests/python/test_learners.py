"""Learners from Python: the registered C++ learners on numpy arrays, and learners written
in Python run by the C++ experiment loop (held-out, files, checkpoints, resume, compare)."""

import json
import math

import numpy as np
import pytest

import taskff
from conftest import cli

ILLUSTRATIVE_OPTIONS = {"nodes": [6, 6], "width": 0.3, "rho": 0.0004, "mu": 0.002, "c": 1,
                        "deadzone": 0.002, "excitation": 1.0}


class Delegate(taskff.Learner):
    """A Python learner that hands every call to the C++ adaptive_affine learner."""

    seeded = True

    def __init__(self, options, context):
        super().__init__(options, context)
        self.inner = taskff.make_learner("adaptive_affine", options, context)

    def propose(self, p):
        return self.inner.propose(p)

    def predict(self, p):
        return self.inner.predict(p)

    def observe(self, p, u, y):
        return self.inner.observe(p, u, y)

    def state(self):
        return self.inner.save_state()

    def set_state(self, state):
        self.inner.load_state(state)


FAIL_AT = {"task": None}




def fragile_class():
    from taskff.examples import AffineRls

    class FailsAtTask(AffineRls):
        def observe(self, p, u, y):
            if FAIL_AT["task"] is not None and self.k == FAIL_AT["task"]:
                raise ZeroDivisionError(f"planted failure at task {self.k}")
            return super().observe(p, u, y)

    return FailsAtTask


def read(path):
    with open(path) as f:
        return f.read()


def test_a_python_learner_run_by_the_loop_gives_the_programs_files(scenes, tmp_path):
    """Delegate wraps the C++ learner: the same loop must give the same curve and held-out
    files, byte for byte, as `taskff run` of the C++ learner (the held-out snapshots then
    call Python from the pool's threads)."""
    scene = scenes / "illustrative.json"
    cli("run", scene, "--out", tmp_path / "cli", "--set", "output.plots=false")
    result = taskff.run(scene, out=tmp_path / "py", learner=Delegate, options=ILLUSTRATIVE_OPTIONS,
                        plots=False, threads=2)
    for name in ["curve.csv", "heldout.csv", "heldout_curve.csv"]:
        assert read(tmp_path / "py" / name) == read(tmp_path / "cli" / name), name
    summary = json.loads(read(tmp_path / "py" / "summary.json"))
    assert summary["learner"] == "test_learners.Delegate"
    assert result.R == json.loads(read(tmp_path / "cli" / "summary.json"))["reduction"]


def closed_form_u(p, rho):
    """The analytic plant's optimum (SPEC §2): min (Z + G U)² + ρU², G = −(1 − ½cos πp2)."""
    z = 0.5 * math.exp(p[0]) + math.cos(math.pi * p[0]) * math.sin(math.pi * p[1])
    g = -(1 - 0.5 * math.cos(math.pi * p[1]))
    return -g * z / (g * g + rho)


def test_the_example_learner_converges_to_the_closed_form_optimum(scenes, tmp_path):
    rho = 0.0004
    result = taskff.run(scenes / "illustrative.json", out=tmp_path, plots=False,
                        learner="taskff.examples.AffineRls", options={"rho": rho})
    assert [c["tasks"] for c in result.checkpoints] == [25, 50, 100, 150, 200]
    assert result.R > 50, result.checkpoints
    saved = json.loads(read(tmp_path / "learner_state.json"))["payload"]["learner"]
    learner = taskff.make_learner("taskff.examples.AffineRls", {"rho": rho},
                                  taskff.make_plant("analytic"))
    learner.set_state(saved["state"])
    grid = [(a, b) for a in np.linspace(0.1, 0.9, 5) for b in np.linspace(0.1, 0.9, 5)]
    errors = [abs(learner.predict(np.array(p))[0] - closed_form_u(p, rho)) for p in grid]
    scale = max(abs(closed_form_u(p, rho)) for p in grid)
    assert max(errors) < 0.05 * scale, (max(errors), scale)


def test_a_python_exception_stops_the_run_with_its_traceback(scenes, tmp_path):
    FAIL_AT["task"] = 57
    try:
        with pytest.raises(taskff.Error) as error:
            taskff.run(scenes / "illustrative.json", out=tmp_path, learner=fragile_class(),
                       plots=False, options={"rho": 0.0004})
    finally:
        FAIL_AT["task"] = None
    text = str(error.value)
    assert "observe raised" in text and "Traceback" in text
    assert "ZeroDivisionError: planted failure at task 57" in text and "test_learners.py" in text
    checkpoint = json.loads(read(tmp_path / "checkpoint.json"))  # intact: the one at task 50
    assert checkpoint["payload"]["tasks_done"] == 50


def test_a_run_stopped_by_an_exception_resumes_to_the_uninterrupted_files(scenes, tmp_path):
    cls = fragile_class()
    options = {"rho": 0.0004}
    taskff.run(scenes / "illustrative.json", out=tmp_path / "whole", learner=cls, plots=False,
               options=options)
    FAIL_AT["task"] = 123
    try:
        with pytest.raises(taskff.Error):
            taskff.run(scenes / "illustrative.json", out=tmp_path / "cut", learner=cls,
                       plots=False, options=options)
    finally:
        FAIL_AT["task"] = None
    taskff.run(scenes / "illustrative.json", out=tmp_path / "cut", learner=cls, plots=False,
               options=options, resume=True)
    for name in ["curve.csv", "heldout.csv", "heldout_curve.csv", "summary.json",
                 "learner_state.json"]:
        assert read(tmp_path / "cut" / name) == read(tmp_path / "whole" / name), name


class Stateless(taskff.Learner):
    def predict(self, p):
        return np.zeros(self.context.nu)


def test_a_learner_without_state_runs_but_does_not_resume(scenes, tmp_path):
    result = taskff.run(scenes / "illustrative.json", out=tmp_path, learner=Stateless,
                        plots=False)
    assert result.R == pytest.approx(1.0)
    with pytest.raises(ValueError, match="keeps no state"):
        taskff.run(scenes / "illustrative.json", out=tmp_path, learner=Stateless, plots=False,
                   resume=True)


class BadU(taskff.Learner):
    def predict(self, p):
        return np.zeros(2)


def test_a_python_learner_returning_a_wrong_shape_is_named(scenes, tmp_path):
    with pytest.raises(ValueError, match=r"propose\(p\): expected shape \(1,\), got \(2,\)"):
        taskff.run(scenes / "illustrative.json", out=tmp_path, learner=BadU, plots=False)


def test_compare_runs_python_and_cpp_learners_on_the_same_tasks(tmp_path):
    scene = taskff.scene_from_dict({
        "name": "py_compare", "plant": {"type": "analytic"},
        "tasks": {"generator": "uniform", "count": 60},
        "heldout": {"count": 100, "at": [30]},
        "output": {"plots": False},
        "compare": {"learners": [
            {"label": "rls", "name": "taskff.examples.AffineRls", "options": {"rho": 0.0004}},
            {"label": "affine", "name": "adaptive_affine", "options": ILLUSTRATIVE_OPTIONS}],
            "seeds": [1, 2]},
    })
    taskff.compare(scene, out=tmp_path, jobs=2)
    table = read(tmp_path / "comparison.md")
    assert "| rls |" in table and "| affine |" in table
    for label in ["rls", "affine"]:
        for seed in [1, 2]:
            assert (tmp_path / "cells" / f"{label}_seed={seed}" / "summary.json").exists()
    r = {label: json.loads(read(tmp_path / "cells" / f"{label}_seed=1" / "summary.json"))
         ["reduction"] for label in ["rls", "affine"]}
    assert r["rls"] > r["affine"] > 1


def test_cpp_learners_from_numpy():
    plant = taskff.make_plant("analytic")
    learner = taskff.make_learner("adaptive_affine", ILLUSTRATIVE_OPTIONS, plant)
    rng = np.random.default_rng(1)
    for _ in range(30):
        p = rng.uniform(0, 1, 2)
        u = learner.propose(p)
        outcome = learner.observe(p, u, plant.run(p, u))
        assert outcome in {taskff.Outcome.UPDATED, taskff.Outcome.DEADZONE, taskff.Outcome.NONE}
        assert str(outcome) in {"updated", "deadzone", "none"}
    p = np.array([0.3, 0.6])
    copy = taskff.make_learner("adaptive_affine", ILLUSTRATIVE_OPTIONS, plant)
    copy.load_state(learner.save_state())
    np.testing.assert_array_equal(copy.predict(p), learner.predict(p))
    assert learner.observe(p, np.zeros(1), np.array([np.nan])) == taskff.Outcome.DIVERGED
    with pytest.raises(ValueError, match="rho"):
        taskff.make_learner("adaptive_affine", {"rho": -1}, plant)
    with pytest.raises(ValueError, match="unknown learner 'nope'"):
        taskff.make_learner("nope", {}, plant)
    with pytest.raises(ValueError, match="cannot import it from Python"):
        taskff.make_learner("no_such_module.Learner", {}, plant)


def test_the_program_refuses_a_python_learner_with_a_hint(scenes, tmp_path):
    r = cli("run", scenes / "illustrative.json", "--out", tmp_path, "--set",
            "learner.name=taskff.examples.AffineRls", check=False)
    assert r.returncode != 0
    assert "a learner written in Python, named module:Class, runs with python3 -m taskff run" in r.stderr


def test_taskff_run_writes_exactly_the_programs_files(scenes, tmp_path):
    settings = {"tasks.count": 12, "heldout.count": 6, "heldout.at": [6]}
    scene = taskff.load_scene(str(scenes / "fig5.json"), set=settings)
    taskff.run(scene, out=tmp_path / "py")
    cli("run", scenes / "fig5.json", "--out", tmp_path / "cli",
        *[a for k, v in settings.items() for a in ("--set", f"{k}={json.dumps(v)}")])
    files = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert sorted(p.name for p in (tmp_path / "py").iterdir()) == files
    assert "motion_strip.png" in files and "fig5_learning_curve.png" in files
    for name in files:
        # timing.*, the checkpoint and the seal (.taskff: timing.*'s checksums) hold times
        if not name.startswith("timing") and name not in ("checkpoint.json", ".taskff"):
            assert read_bytes(tmp_path / "py" / name) == read_bytes(tmp_path / "cli" / name), name


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


def test_ctrl_c_stops_a_run_that_then_resumes(scenes, tmp_path):
    import os
    import signal
    import threading
    settings = {"tasks.count": 300, "heldout.count": 10, "heldout.at": [100],
                "output.checkpoint_every": 10, "output.plots": False}
    scene = taskff.load_scene(str(scenes / "fig5.json"), set=settings)
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            taskff.run(scene, out=tmp_path, progress=False)
    finally:
        timer.cancel()
    done = json.loads(read(tmp_path / "checkpoint.json"))["payload"]["tasks_done"]
    assert 0 < done < 300
    result = taskff.run(scene, out=tmp_path, resume=True, progress=False)
    assert result.checkpoints[-1]["tasks"] == 300
