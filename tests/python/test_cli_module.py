"""python3 -m taskff run / compare: a scene naming a learner written in Python, with the
program's flags and files."""

import json
import os
import subprocess
import sys

from conftest import SOURCE, cli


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
    # It prints what the program prints: the comparison's page (table, paired differences,
    # the warning of fewer than five seeds), then where the files are.
    page = (tmp_path / "cmp" / "comparison.md").read_text()
    assert page in c.stdout and "fewer than five" in page and "P(a > b)" in page
    assert c.stdout.endswith(f"results in {tmp_path / 'cmp'}/sweep.csv, sweep.md, comparison.md\n")
    # C++ learners alone, through the program and the module: the same printed page (but
    # for the wall-clock column) and the same paired differences, to the digit.
    s["compare"]["learners"] = [{"label": "zero", "name": "zero"},
                                {"label": "papers", "name": "adaptive_affine",
                                 "options": {"nodes": [2, 2, 2]}}]
    scene.write_text(json.dumps(s))
    short = ["--set", "tasks.count=3", "--set", "heldout.count=2", "--set", "heldout.at=[2]",
             "--jobs", 2, "--cache", tmp_path / "cache"]
    py = module_run(tmp_path, "compare", scene, "--out", tmp_path / "py", *short)
    prog = cli("compare", scene, "--out", tmp_path / "prog", *short)
    assert py.returncode == 0, py.stderr
    def table(text, out):  # the page as printed, without the time column and the folder
        lines = [l.rsplit("|", 2)[0] if l.startswith("| ") and "time per run" not in l else l
                 for l in text.splitlines() if "cells planned" not in l]
        return "\n".join(lines).replace(str(out), "OUT")
    assert table(py.stdout, tmp_path / "py") == table(prog.stdout, tmp_path / "prog")
    assert ((tmp_path / "py" / "comparison_pairs.csv").read_text()
            == (tmp_path / "prog" / "comparison_pairs.csv").read_text())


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


def test_the_module_finds_a_learner_beside_its_scene_resumes_a_folder_and_prints_notes(tmp_path):
    """A learner module in the scene's folder is found from another folder; --resume DIR as
    the program takes it; a scene's note is a note line, not a Python warning."""
    beside = tmp_path / "experiment"
    beside.mkdir()
    (beside / "half_beside.py").write_text(LEARNER)
    base = (SOURCE / "scenes" / "fig5.json").read_text()
    s = json.loads("\n".join(l for l in base.splitlines() if not l.lstrip().startswith("//")))
    s["learner"] = {"name": "half_beside:Half"}
    s["plant"]["model_path"] = str(SOURCE / "models" / "flexible_arm.xml")
    (beside / "scene.json").write_text(json.dumps(s))
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    r = module_run(elsewhere, "run", beside / "scene.json", "--out", tmp_path / "out",
                   "--set", "tasks.count=3", "--set", "heldout.count=2", "--no-plots")
    assert r.returncode == 0, r.stderr
    assert "taskff: note: heldout.at" in r.stderr and "Warning" not in r.stderr, r.stderr
    # A finished run's folder resumed: nothing to continue, said by name.
    again = module_run(elsewhere, "run", "--resume", tmp_path / "out")
    assert again.returncode in (0, 2), again.stderr
    both = module_run(elsewhere, "run", beside / "scene.json", "--resume", tmp_path / "out")
    assert both.returncode == 2 and "a scene, or --resume DIR" in both.stderr
