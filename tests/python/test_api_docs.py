"""The Python API's docstrings say what its functions return: every key and type they
document, checked against a real run's and a real comparison's results."""

import math
import re

import taskff


def documented(doc):
    """{key: type name} of the first {key: type, …} of a docstring."""
    body = re.search(r"\{([^}]*)\}", doc).group(1)
    return {k.strip(): t.strip() for k, t in (item.split(":") for item in body.split(","))}


TYPES = {"int": int, "float": float, "str": str, "dict": dict, "list": list}


def check(row, doc):
    keys = documented(doc)
    assert set(row) == set(keys), (sorted(row), sorted(keys))
    for k, t in keys.items():
        assert isinstance(row[k], TYPES[t]), (k, t, type(row[k]), row[k])


def test_a_runs_checkpoints_are_what_its_docstring_says(scenes, tmp_path):
    scene = taskff.load_scene(str(scenes / "fig5.json"),
                              set={"tasks.count": 4, "heldout.count": 3, "heldout.at": [2]})
    r = taskff.run(scene, out=tmp_path / "run", plots=False, progress=False)
    assert r.checkpoints
    for c in r.checkpoints:
        check(c, taskff.RunResult.__doc__)
        assert set(c["learning_runs"]) >= {"online", "probe", "offline"}


def test_a_comparisons_rows_are_floats_where_they_are_numbers(scenes, tmp_path):
    scene = taskff.load_scene(str(scenes / "compare.json"), set={
        "tasks.count": 4, "heldout.count": 3, "heldout.at": [2], "compare.table_at": [2],
        "compare.seeds": [1, 2],
        "compare.learners": [{"label": "zero", "name": "zero"},
                             {"label": "adaptive", "name": "adaptive_affine"}]})
    result = taskff.compare(scene, tmp_path / "cmp", jobs=2)
    for row in result.table:
        check(row, taskff.CompareResult.__doc__)
    zero = result.row("zero")
    assert zero["tasks_to_r10"] == math.inf  # never reached: a number, not the text 'inf'
    assert zero["reduction_median"] == 1.0 and zero["reduction_lo"] == 1.0
