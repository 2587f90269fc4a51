"""python3 -m taskff run / compare: a scene naming a learner written in Python, with the
program's flags and files."""

import json
import os
import subprocess
import sys

from conftest import SOURCE


LEARNER = '''
import numpy as np
import taskff

class Half(taskff.Learner):
    """U = 0.5 (a constant program), for the command line's test."""
    def __init__(self, options, context):
        super().__init__(options, context)
        self.nu = context.nu
    def predict(self, p):
        return np.full(self.nu, 0.5)
'''


def module_run(tmp_path, *args):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(tmp_path), env.get("PYTHONPATH", "")])
    return subprocess.run([sys.executable, "-m", "taskff", *map(str, args)], cwd=tmp_path,
                          env=env, capture_output=True, text=True)


def test_a_scene_naming_a_python_learner_runs_from_the_command_line(tmp_path):
    (tmp_path / "half_learner.py").write_text(LEARNER)
    scene = tmp_path / "scene.json"
    base = (SOURCE / "scenes" / "fig5.json").read_text()
    text = "\n".join(line for line in base.splitlines() if not line.lstrip().startswith("//"))
    s = json.loads(text)
    s["learner"] = {"name": "half_learner:Half"}
    s["plant"]["model_path"] = str(SOURCE / "models" / "flexible_arm.xml")
    scene.write_text(json.dumps(s))
    r = module_run(tmp_path, "run", scene, "--out", tmp_path / "out", "--set", "tasks.count=3",
                   "--set", "heldout.count=2", "--set", "heldout.at=[2]", "--no-plots",
                   "--seed", 4)
    assert r.returncode == 0, r.stderr
    assert "results in" in r.stdout and "R = " in r.stdout
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["learner"] == "half_learner:Half" and summary["seed"] == 4
    bad = module_run(tmp_path, "run", scene, "--set", "tasks.cout=3")
    assert bad.returncode == 2 and "did you mean 'count'" in bad.stderr
    s["compare"] = {"learners": [{"label": "zero", "name": "zero"},
                                 {"label": "half", "name": "half_learner:Half"}],
                    "seeds": [1, 2], "table_at": [2]}
    scene.write_text(json.dumps(s))
    c = module_run(tmp_path, "compare", scene, "--out", tmp_path / "cmp", "--set",
                   "tasks.count=3", "--set", "heldout.count=2", "--set", "heldout.at=[2]",
                   "--jobs", 2)
    assert c.returncode == 0, c.stderr
    assert "half: R = " in c.stdout
    assert (tmp_path / "cmp" / "comparison_pairs.csv").exists()


def test_a_python_learner_is_scored_by_the_bench_against_stored_baselines(tmp_path):
    """python3 -m taskff bench: a Python learner scored on a small protocol (one arm of the
    analytic plant) against baselines stored by the program; every baseline paired."""
    (tmp_path / "half_learner.py").write_text(LEARNER)
    proto = tmp_path / "proto"
    proto.mkdir()
    (proto / "arm.json").write_text((SOURCE / "scenes" / "illustrative.json").read_text())
    (proto / "protocol.json").write_text(json.dumps({
        "format": "taskff-bench-protocol", "name": "tiny", "version": 1, "seeds": [1, 2],
        "heldout": 6, "checkpoints": [0, 5, 10], "budgets": [5, 10], "refine": 2,
        "arms": [{"name": "flat", "scene": "arm.json",
                  "baselines": [{"label": "zero", "name": "zero"},
                                {"label": "ceiling", "name": "ceiling", "options": {}}]}]}))
    from conftest import cli
    store = cli("bench", "--protocol", proto / "protocol.json", "--store", "--jobs", 2,
                "--out", tmp_path / "store", check=False)
    assert store.returncode == 0, store.stderr
    r = module_run(tmp_path, "bench", "--protocol", proto / "protocol.json", "--learner",
                   '{"name": "half_learner:Half", "label": "half"}', "--jobs", 2,
                   "--out", tmp_path / "bench")
    assert r.returncode == 0, r.stderr
    assert "# Scorecard: half on the bench protocol tiny v1" in r.stdout
    rows = (tmp_path / "bench" / "scorecard.csv").read_text().splitlines()
    pairs = [row.split(",") for row in rows if row.startswith("pair,")]
    assert {p[3] for p in pairs} == {"zero", "ceiling"}  # every baseline paired
    assert all(p[4] for p in pairs)  # with a ratio each
    pd = __import__("pytest").importorskip("pandas")
    import taskff
    df = taskff.load_bench(tmp_path / "bench")
    assert isinstance(df, pd.DataFrame) and set(df.arm) == {"flat"}
    assert set(df.label) == {"half"} and set(df.seed) == {1, 2}
