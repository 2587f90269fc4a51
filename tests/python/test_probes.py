"""Python learners that spend extra runs (SPEC §9): probes while learning, counted in every
file; the refinement's corrections and its budget; probes kept past their call refused."""

import json

import numpy as np
import pytest

import taskff


class Probing(taskff.Learner):
    """U = 0; after every task, options['k'] probes of the same task at U = 0.1 i, the
    first half as one batch; keeps no state."""

    def predict(self, p):
        return np.zeros(self.context.nu)

    def explore(self, p, u, y, probes):
        k = self.options.get("k", 2)
        assert probes.remaining is None  # no budget while learning
        half = k // 2
        if half:
            ys = probes.run_many(np.tile(p, (half, 1)),
                                 np.array([[0.1 * (i + 1)] for i in range(half)]), "batch")
            assert ys.shape == (half, self.context.ny)
        for i in range(half, k):
            probes.run(p, np.array([0.1 * (i + 1)]), "single")

    def state(self):
        return {}

    def set_state(self, state):
        pass


class Leaky(Probing):
    """Probes from predict with the probes of its last explore: refused."""

    def explore(self, p, u, y, probes):
        super().explore(p, u, y, probes)
        self.kept = probes  # deep-copied with the learner: the same handle

    def predict(self, p):
        if getattr(self, "kept", None) is not None:
            self.kept.run(p, np.zeros(self.context.nu))
        return np.zeros(self.context.nu)


class Secant(taskff.Learner):
    """U = 0; refine: the secant (Newton) step on a scalar plant: run 2 at u + 0.1 as a
    probe, then apply u − y / slope; one correction."""

    def predict(self, p):
        return np.zeros(self.context.nu)

    def refine(self, p, u, y, refinement):
        assert refinement.remaining == 2
        y2 = refinement.run(p, u + 0.1, "slope")
        slope = (y2 - y) / 0.1
        refinement.apply(u - y / slope)
        assert refinement.remaining == 0

    def state(self):
        return {}

    def set_state(self, state):
        pass


def analytic_scene(learner, tasks=6, heldout=None):
    return taskff.scene_from_dict({
        "name": "probes", "seed": 2, "plant": {"type": "analytic"},
        "tasks": {"generator": "chained", "count": tasks},
        "learner": learner,
        "heldout": heldout or {"count": 5, "at": [0, 3]},
        "output": {"plots": False}})


def test_k_probes_a_task_are_counted_in_every_file(tmp_path):
    taskff.register_learner("test_probes.Probing", Probing)
    scene = analytic_scene({"name": "test_probes.Probing", "options": {"k": 3}})
    taskff.run(scene, out=tmp_path, progress=False)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["plant_runs"] == {
        "online": 6, "probe": 18, "offline": 0, "model": 0, "heldout": 20}
    assert [c["plant_runs"]["probe"] for c in summary["heldout"]["checkpoints"]] == [0, 9, 18]
    rows = (tmp_path / "probes.csv").read_text().splitlines()
    assert rows[0] == "k,i,purpose,p1,p2,norm_y,norm_u" and len(rows) == 19
    assert [r.split(",")[2] for r in rows[1:4]] == ["batch", "single", "single"]


def test_probes_kept_past_their_call_are_refused(tmp_path):
    taskff.register_learner("test_probes.Leaky", Leaky)
    scene = analytic_scene({"name": "test_probes.Leaky", "options": {"k": 1}})
    with pytest.raises(taskff.Error, match="used after the call it was handed to returned"):
        taskff.run(scene, out=tmp_path, progress=False)


def test_a_secant_refinement_solves_the_scalar_plant(tmp_path):
    # Y is affine in U: the secant slope is exact and one correction gives Y = 0.
    taskff.register_learner("test_probes.Secant", Secant)
    scene = analytic_scene({"name": "test_probes.Secant"},
                           heldout={"count": 5, "at": [0], "refine": 3})
    taskff.run(scene, out=tmp_path, progress=False)
    summary = json.loads((tmp_path / "summary.json").read_text())
    refinement = summary["heldout"]["refinement"]
    assert refinement["1"] == pytest.approx(1.0)
    assert refinement["2"] == refinement["1"]  # run 2 was a probe: nothing applied yet
    assert refinement["3"] > 1e9 or refinement["3"] == "inf"  # Y = 0 up to round-off
    assert summary["plant_runs"]["heldout"] == 5 * 3 + 5 * 2
