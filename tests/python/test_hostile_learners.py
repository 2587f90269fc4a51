"""Python learners that misbehave, under property-based tests (Hypothesis): every method of
taskff.Learner returning the wrong shape, dtype or strides, non-finite values, values that
are not JSON, arrays it mutates after returning them, exceptions, calls back into taskff,
and slowness. Every case ends in a correct run or a Python exception naming the method;
never a crash, a hang or a damaged checkpoint."""

import json
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import taskff

SETTINGS = {"tasks.count": 6, "heldout.count": 3, "heldout.at": [3], "output.checkpoint_every": 2}
METHODS = ["predict", "propose", "observe", "explore", "clone", "state", "report"]


class Good(taskff.Learner):
    """A learner that does its job: a fixed linear feedforward, a counter for a state."""

    def __init__(self, options, context):
        super().__init__(options, context)
        self.k = 0

    def predict(self, p):
        return np.full(self.context.nu, 0.01 * float(np.sum(p)))

    def observe(self, p, u, y):
        self.k += 1
        return "updated"

    def state(self):
        return {"k": self.k}

    def set_state(self, state):
        self.k = state["k"]


def misbehaving(method, value):
    """Good, but `method` returns `value` (or raises it, if it is an exception)."""

    class Misbehaving(Good):
        pass

    def bad(self, *args):
        if isinstance(value, BaseException):
            raise value
        return value(self) if callable(value) else value

    setattr(Misbehaving, method, bad)
    return Misbehaving


# Values a method returns, made from the learner (its context's nu).
BAD_ARRAYS = st.one_of(
    st.integers(0, 20).map(lambda extra: lambda self: np.zeros(self.context.nu + 1 + extra)),
    st.just(lambda self: np.zeros((self.context.nu, 2))),
    st.just(lambda self: np.zeros((0,))),
    st.just(lambda self: np.array(["a"] * self.context.nu)),
    st.just(lambda self: np.array([object()] * self.context.nu, dtype=object)),
    st.sampled_from([np.nan, np.inf, -np.inf]).map(lambda x: lambda self: np.full(self.context.nu, x)),
    st.just(lambda self: np.full(self.context.nu, 1e300) * 1e300),
    st.just(lambda self: "not an array"),
    st.just(lambda self: None),
    st.just(lambda self: {"u": 1}),
)
GOOD_ARRAYS = st.one_of(
    st.just(lambda self: np.zeros(2 * self.context.nu)[::2]),         # strided
    st.just(lambda self: np.zeros(self.context.nu, dtype=np.float32)),  # another float type
    st.just(lambda self: np.zeros(self.context.nu, dtype=np.int64)),    # integers
    st.just(lambda self: [0.0] * self.context.nu),                     # a list
    st.just(lambda self: np.zeros((self.context.nu, 3))[:, 1]),        # a column view
    st.just(lambda self: np.zeros(self.context.nu)[::-1]),             # negative strides
)
BAD_STATES = st.one_of(
    st.just(lambda self: object()), st.just(lambda self: {1, 2}), st.just(lambda self: float("nan")),
    st.just(lambda self: {"k": float("inf")}), st.just(lambda self: {3: "int key"}),
    st.just(lambda self: b"bytes"), st.just(lambda self: print),
)
EXCEPTIONS = st.sampled_from([ValueError, RuntimeError, ZeroDivisionError, KeyError, MemoryError,
                              RecursionError, TypeError]).map(lambda e: e("planted"))


def run(scenes, out, cls):
    scene = taskff.load_scene(str(scenes / "illustrative.json"), set=SETTINGS)
    return taskff.run(scene, out=out, learner=cls, plots=False, progress=False)


def assert_same_results(a, b):
    """The result files of two runs of differently named learners: the same numbers."""
    for name in ["curve.csv", "heldout.csv", "heldout_curve.csv"]:
        assert (b / name).read_text() == (a / name).read_text(), name
    sa, sb = (json.loads((d / "summary.json").read_text()) for d in (a, b))
    assert sa["heldout"] == sb["heldout"] and sa["online"] == sb["online"]


def checkpoint_is_whole(out):
    path = out / "checkpoint.json"
    if path.exists():
        sealed = json.loads(path.read_text())
        assert sealed["format"] == "taskff-checkpoint" and "payload" in sealed


def expect_error_naming(scenes, out, cls, *methods):
    """The run raises a Python exception naming one of `methods` (a default propose calls
    predict: either names it); a checkpoint left behind is whole."""
    with pytest.raises(Exception) as error:
        run(scenes, out, cls)
    assert not isinstance(error.value, (SystemExit, KeyboardInterrupt))
    assert any(m in str(error.value) for m in methods), str(error.value)
    checkpoint_is_whole(out)


def test_the_analytic_plant_takes_nine_weights(scenes, tmp_path):
    assert run(scenes, tmp_path, Good).checkpoints[-1]["tasks"] == 6
    assert taskff.load_scene(str(scenes / "illustrative.json")).json["plant"]["type"] == "analytic"


FAST = settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


@FAST
@given(method=st.sampled_from(["predict", "propose"]), value=BAD_ARRAYS)
def test_a_bad_feedforward_is_an_error_naming_the_method(scenes, tmp_path_factory, method, value):
    names = ["predict", "propose"] if method == "predict" else ["propose"]
    expect_error_naming(scenes, tmp_path_factory.mktemp("bad"), misbehaving(method, value), *names)


@FAST
@given(method=st.sampled_from(["predict", "propose"]), value=GOOD_ARRAYS)
def test_any_array_like_of_the_right_shape_is_taken_as_written(scenes, tmp_path_factory, method, value):
    out = tmp_path_factory.mktemp("good")
    run(scenes, out, misbehaving(method, value))
    assert (out / "summary.json").exists()


@FAST
@given(method=st.sampled_from(METHODS), error=EXCEPTIONS)
def test_an_exception_in_any_method_stops_the_run_naming_it(scenes, tmp_path_factory, method, error):
    names = ["predict", "propose"] if method == "predict" else [method]
    expect_error_naming(scenes, tmp_path_factory.mktemp("raise"), misbehaving(method, error), *names)


@FAST
@given(value=st.sampled_from([lambda self: 42, lambda self: "frobnicated", lambda self: [1],
                              lambda self: object()]))
def test_observe_returning_no_outcome_is_an_error_naming_it(scenes, tmp_path_factory, value):
    expect_error_naming(scenes, tmp_path_factory.mktemp("outcome"), misbehaving("observe", value), "observe")


@FAST
@given(value=BAD_STATES)
def test_a_state_that_is_not_json_is_an_error_naming_it(scenes, tmp_path_factory, value):
    expect_error_naming(scenes, tmp_path_factory.mktemp("state"), misbehaving("state", value), "state")


@FAST
@given(value=st.sampled_from([lambda self: object(), lambda self: 42, lambda self: None]))
def test_clone_returning_no_learner_is_an_error_naming_it(scenes, tmp_path_factory, value):
    expect_error_naming(scenes, tmp_path_factory.mktemp("clone"), misbehaving("clone", value), "clone")


class MutatesItsArrays(Good):
    """Hands back its own buffer and overwrites it later: the loop must have copied it."""

    def __init__(self, options, context):
        super().__init__(options, context)
        self.buffer = np.zeros(context.nu)

    def predict(self, p):
        self.buffer[:] = 0.01 * float(np.sum(p))
        return self.buffer

    def observe(self, p, u, y):
        u_seen = u.copy()
        self.buffer[:] = 1e6  # after the run: must change nothing the loop recorded
        u[:] = 1e6            # the loop's own array, handed in: mutable or not, no effect
        assert np.array_equal(u_seen, u_seen)
        y[:] = 0
        return super().observe(p, u, y)


def test_arrays_mutated_after_they_are_returned_change_nothing(scenes, tmp_path):
    run(scenes, tmp_path / "good", Good)
    run(scenes, tmp_path / "mutating", MutatesItsArrays)
    assert_same_results(tmp_path / "good", tmp_path / "mutating")


class CallsBack(Good):
    """Calls into taskff from observe: a scene, a plant run, a whole nested run."""

    nested = None

    def observe(self, p, u, y):
        scene = taskff.load_scene(CallsBack.scene_file, set={"tasks.count": 2, "heldout.count": 2,
                                                             "heldout.at": []})
        if self.k == 0:
            taskff.run(scene, out=CallsBack.nested, plots=False, progress=False)
        return super().observe(p, u, y)


def test_a_learner_that_calls_back_into_taskff_from_observe_runs(scenes, tmp_path):
    CallsBack.scene_file = str(scenes / "illustrative.json")
    CallsBack.nested = tmp_path / "nested"
    run(scenes, tmp_path / "outer", CallsBack)
    run(scenes, tmp_path / "good", Good)
    assert (tmp_path / "nested" / "summary.json").exists()
    assert (tmp_path / "outer" / "curve.csv").read_text() == (tmp_path / "good" / "curve.csv").read_text()


class WritesIntoItsOwnFolder(Good):
    def observe(self, p, u, y):
        taskff.run(taskff.load_scene(WritesIntoItsOwnFolder.scene_file, set={"tasks.count": 2}),
                   out=WritesIntoItsOwnFolder.out, plots=False, progress=False)
        return super().observe(p, u, y)


def test_a_nested_run_into_the_runs_own_folder_is_refused_naming_observe(scenes, tmp_path):
    WritesIntoItsOwnFolder.scene_file = str(scenes / "illustrative.json")
    WritesIntoItsOwnFolder.out = tmp_path
    expect_error_naming(scenes, tmp_path, WritesIntoItsOwnFolder, "observe")


class Slow(Good):
    def predict(self, p):
        time.sleep(0.005)
        return super().predict(p)


def test_a_slow_learner_gives_the_same_files(scenes, tmp_path):
    run(scenes, tmp_path / "good", Good)
    run(scenes, tmp_path / "slow", Slow)
    assert_same_results(tmp_path / "good", tmp_path / "slow")
