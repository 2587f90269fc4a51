"""taskff.load_run / load_comparison / load_bench: tidy DataFrames whose numbers are the run
folders' own (heldout.csv, summary.json), read through the runs' seals."""

import csv
import json

import pytest

import taskff
from conftest import SOURCE, cli

pd = pytest.importorskip("pandas")


def small_comparison(tmp_path):
    out = tmp_path / "cmp"
    cli("compare", SOURCE / "scenes" / "fig5_ls_compare.json", "--out", out, "--jobs", 2,
        "--set", "tasks.count=6", "--set", "heldout.count=4", "--set", "heldout.at=[0,3]",
        "--set", "compare.seeds=[1,2]", "--set", "compare.table_at=[3]",
        "--set", 'compare.learners=[{"label": "zero", "name": "zero"},'
                 '{"label": "papers", "name": "adaptive_affine", "options": {"nodes": [2,2,2]}}]',
        "--set", "heldout.refine=2", "--cache", tmp_path / "cache")
    return out


def test_a_comparison_frame_holds_the_run_files_numbers(tmp_path):
    out = small_comparison(tmp_path)
    df = taskff.load_comparison(out)
    assert list(df.columns) == taskff.frames.COLUMNS
    # 2 learners × 2 seeds × (checkpoints 0, 3, 6 × 4 tasks + the refinement's j = 2 × 4)
    assert len(df) == 2 * 2 * (3 * 4 + 4)
    plan = json.loads((out / "sweep.json").read_text())
    for cell in plan["cells"]:
        rows = list(csv.DictReader((out / "cells" / cell["name"] / "heldout.csv").open()))
        mine = df[(df.label == cell["learner"]) & (df.seed == cell["seed"])]
        for tasks in (0, 3, 6):
            got = mine[(mine.tasks == tasks) & (mine.j == 1)].sort_values("task")
            assert list(got.norm_y) == [float(r[f"norm_y_k{tasks}"]) for r in rows]
        refined = mine[mine.j == 2].sort_values("task")
        assert list(refined.norm_y) == [float(r["norm_y_refined2"]) for r in rows]
        summary = json.loads((out / "cells" / cell["name"] / "summary.json").read_text())
        last = summary["heldout"]["checkpoints"][-1]
        runs = last["plant_runs"]
        at_last = mine[mine.tasks == last["tasks"]]
        assert set(at_last.learning_runs) == {runs["online"] + runs["probe"] + runs["offline"]}
        r = at_last[at_last.j == 1]
        assert r.norm_y0.sum() / r.norm_y.sum() == pytest.approx(last["reduction"], rel=1e-12)


def test_a_run_frame_refuses_a_changed_file(tmp_path):
    out = small_comparison(tmp_path)
    cell = out / "cells" / json.loads((out / "sweep.json").read_text())["cells"][0]["name"]
    assert len(taskff.load_run(cell)) == 3 * 4 + 4
    text = (cell / "heldout.csv").read_text()
    (cell / "heldout.csv").write_text(text.replace("0.", "1.", 1))
    with pytest.raises(ValueError, match="heldout.csv"):
        taskff.load_run(cell)
