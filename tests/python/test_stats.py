"""taskff.stats: the numbers `taskff compare` writes, from a folder and from arrays, and
the bootstrap checked against numpy's percentiles on its own draws and scipy's bootstrap."""

import csv
import math

import numpy as np
import pytest

import taskff
import taskff.stats as st

from conftest import cli


def simulated(rng, seeds, tasks, mu=-2.0):
    y = np.exp(mu + 0.3 * rng.standard_normal((seeds, 1)) + 0.6 * rng.standard_normal((seeds, tasks)))
    return st.Cells(np.ones((seeds, tasks)), y)


def test_a_learner_against_itself_and_identical_values():
    a = simulated(np.random.default_rng(1), 6, 20)
    p = st.probability_of_improvement(a, a)
    assert (p.value, p.lo, p.hi) == (0.5, 0.5, 0.5)
    r = st.ratio(a, a)
    assert (r.value, r.lo, r.hi) == (1.0, 1.0, 1.0) and not r.resolved
    flat = st.reduction((np.ones((5, 4)), np.full((5, 4), 0.1)))
    assert flat.value == pytest.approx(10.0) and flat.lo == pytest.approx(10.0)
    assert flat.note == ""


def test_degenerate_cells_say_so():
    one = st.reduction((np.ones(10), np.linspace(0.1, 0.2, 10)))  # 1-D: one seed
    assert "one seed" in one.note and one.lo < one.value < one.hi
    missing = np.full((5, 4), 0.1)
    missing[1, 2] = np.nan
    m = st.reduction((np.ones((5, 4)), missing))
    assert math.isnan(m.value) and "NaN" in m.note
    everything = np.full((5, 4), np.inf)
    assert math.isnan(st.ratio((np.ones((5, 4)), everything), (np.ones((5, 4)), everything)).value)
    with pytest.raises(ValueError, match="resamples"):
        st.reduction((np.ones((5, 4)), missing), resamples=10)
    with pytest.raises(ValueError, match=r"must be \(seeds, tasks\) alike"):
        st.reduction((np.ones((5, 4)), np.ones((4, 5))))


def test_the_interval_is_numpys_percentiles_of_its_own_draws():
    a = simulated(np.random.default_rng(2), 5, 12)
    e = st.reduction(a, resamples=500, seed=3)
    d = st.reduction_distribution(a, resamples=500, seed=3)
    lo, hi = np.percentile(d, [2.5, 97.5])
    assert (e.lo, e.hi) == (lo, hi)
    for r in (0, 7, 499):  # a resample recomputed here from its draws
        idx = st.draws(5, 12, r, resamples=500, seed=3)
        s = np.array([i[0] for i in idx]).reshape(5, 12)
        t = np.array([i[1] for i in idx]).reshape(5, 12)
        rs = a.y0[s, t].sum(axis=1) / a.y[s, t].sum(axis=1)
        assert d[r] == pytest.approx(np.median(rs), rel=1e-12)


def test_one_seed_agrees_with_scipys_percentile_bootstrap():
    scipy_stats = pytest.importorskip("scipy.stats")
    rng = np.random.default_rng(4)
    y0 = np.exp(rng.standard_normal(40) * 0.2)
    y = np.exp(-2 + rng.standard_normal(40) * 0.7)
    ours = st.reduction((y0, y), resamples=40000)
    theirs = scipy_stats.bootstrap((y0, y), lambda a, b, axis=-1: a.sum(axis) / b.sum(axis),
                                   paired=True, vectorized=True, method="percentile",
                                   n_resamples=40000, random_state=5)
    ci = theirs.confidence_interval
    assert ours.value == pytest.approx(y0.sum() / y.sum())
    # The same interval up to the resampling's own error (each side ~0.5 % here).
    assert ours.lo == pytest.approx(ci.low, rel=0.02)
    assert ours.hi == pytest.approx(ci.high, rel=0.02)


def test_a_comparison_folders_numbers_are_the_programs(scenes, tmp_path):
    out = tmp_path / "cmp"
    learners = ('[{"label":"zero","name":"zero"},'
                '{"label":"adaptive","name":"adaptive_affine","options":{"c":10}}]')
    cli("compare", scenes / "compare.json", "--out", out, "--jobs", "2",
        "--set", "tasks.count=8", "--set", "heldout.count=6", "--set", "heldout.at=[4]",
        "--set", "compare.table_at=[4]", "--set", "compare.seeds=[1,2,3,4,5]",
        "--set", f"compare.learners={learners}")
    cells = st.comparison_cells(out)
    assert list(cells) == ["zero", "adaptive"]
    assert cells["adaptive"].y.shape == (5, 6)
    with open(out / "comparison_pairs.csv", newline="") as f:
        first = next(csv.DictReader(f))
    assert (first["a"], first["b"], first["at"]) == ("adaptive", "zero", "last checkpoint")
    pair = st.pairs(cells)[0]
    assert pair["a"] == "adaptive" and pair["b"] == "zero"
    assert pair["ratio"].value == float(first["ratio"])
    assert pair["ratio"].lo == float(first["ratio_lo"])
    assert pair["ratio"].hi == float(first["ratio_hi"])
    assert pair["p_improvement"].value == float(first["p_improvement"])
    with open(out / "comparison_heldout.csv", newline="") as f:
        last = list(csv.DictReader(f))[-1]
    r = st.reduction(cells["adaptive"])
    assert (r.lo, r.hi) == (float(last["adaptive_r_lo"]), float(last["adaptive_r_hi"]))
    at4 = st.comparison_cells(out, at=4)["adaptive"]
    assert st.reduction(at4).lo == float(list(csv.DictReader(open(out / "comparison_heldout.csv")))[0]["adaptive_r_lo"])
    with pytest.raises(ValueError, match="no checkpoint after 3 tasks"):
        st.comparison_cells(out, at=3)


def test_a_changed_heldout_file_is_refused(scenes, tmp_path):
    out = tmp_path / "run"
    cli("run", scenes / "fig5.json", "--out", out, "--no-plots", "--set", "tasks.count=4",
        "--set", "heldout.count=3", "--set", "heldout.at=[2]")
    assert sorted(st.run_cells(out)) == [2, 4]
    text = (out / "heldout.csv").read_text()
    (out / "heldout.csv").write_text(text.replace("\n1,", "\n2,", 1))
    with pytest.raises(ValueError, match="heldout.csv"):
        st.run_cells(out)
    assert taskff.stats is st
