"""Scenes from Python: the CLI's checks and messages."""

import pytest

import taskff
from conftest import cli


def test_a_scene_loads_with_settings(scenes):
    scene = taskff.load_scene(str(scenes / "fig5.json"), set={"tasks.count": 7, "heldout.at": [5], "seed": 3})
    assert scene.task_count == 7 and scene.seed == 3 and scene.learner == "adaptive_affine"
    assert scene.json["tasks"]["count"] == 7


@pytest.mark.parametrize("setting", ["tasks.count=-5", "heldout.count=1e9", "plant.kp=[1,2,3]",
                                     "learner.options.rho=\"a\"", "tasks.generator=\"spiral\""])
def test_a_bad_scene_gives_the_programs_message(scenes, tmp_path, setting):
    key, value = setting.split("=", 1)
    import json
    with pytest.raises(ValueError) as error:
        scene = taskff.load_scene(str(scenes / "fig5.json"), set={key: json.loads(value)})
        taskff.run(scene, out=tmp_path, plots=False)  # the learner's options: checked on run
    r = cli("run", scenes / "fig5.json", "--out", tmp_path, "--set", setting, check=False)
    assert r.returncode != 0
    assert str(error.value) in r.stderr, (str(error.value), r.stderr)


def test_a_shortened_scene_keeps_the_reachable_checkpoints_with_a_warning(scenes):
    with pytest.warns(UserWarning, match=r"heldout.at 200, 300, 400 dropped: beyond tasks.count = 100"):
        scene = taskff.load_scene(str(scenes / "fig5.json"), set={"tasks.count": 100})
    assert scene.json["heldout"]["at"] == [0, 50, 100]


def test_a_missing_scene_file_is_an_error_naming_it(tmp_path):
    with pytest.raises((RuntimeError, ValueError), match="nope.json"):
        taskff.load_scene(str(tmp_path / "nope.json"))


def test_help_says_something():
    assert "numpy" in taskff.__doc__
    assert "propose" in taskff.Learner.__doc__
    assert "run_many" in dir(taskff.Plant) and "threads" in taskff.Plant.run_many.__doc__
    assert "Gymnasium" in taskff.TaskEnv.__doc__ or "gymnasium" in taskff.env.__doc__.lower()


def test_hostile_structure_from_python_is_a_value_error():
    deep: object = 1
    for _ in range(10000):
        deep = {"a": deep}
    with pytest.raises(ValueError, match="deeper than 64"):
        taskff.scene_from_dict({"comment": deep})
    loop: list = []
    loop.append(loop)
    with pytest.raises(ValueError, match="deeper than 64"):
        taskff.scene_from_dict({"comment": loop})
    with pytest.raises(ValueError, match="nan is not finite"):
        taskff.scene_from_dict({"seed": float("nan")})
    with pytest.raises(ValueError, match="nests lists and dicts deeper than 64"):
        taskff.load_scene("scenes/fig5.json", set={"comment": deep})


def test_taskff_run_is_refused_a_folder_another_process_writes(scenes, tmp_path):
    import fcntl

    out = tmp_path / "busy"
    out.mkdir()
    with open(out / ".taskff.lock", "w") as lock:  # the program's lock: flock on DIR/.taskff.lock
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        lock.write("pid 1: another program\n")  # as the holder names itself
        lock.flush()
        scene = taskff.load_scene(str(scenes / "fig5.json"),
                                  set={"tasks.count": 3, "heldout.count": 2, "heldout.at": []})
        with pytest.raises(RuntimeError, match=r"is being written by another process \(pid 1: another program"):
            taskff.run(scene, out=out, plots=False, progress=False)
        assert not (out / "curve.csv").exists()
    taskff.run(scene, out=out, plots=False, progress=False)  # free again
    assert (out / "summary.json").exists()


def test_load_scene_checks_the_learners_options_at_once(scenes):
    with pytest.raises(ValueError, match=r"option 'rhoo' = 1: unknown option \(did you mean 'rho'\?\)"):
        taskff.load_scene(str(scenes / "fig5.json"), set={"learner.options.rhoo": 1})
    with pytest.raises(ValueError, match=r"field 'tasks.cout' = 3: unknown field \(did you mean 'count'\?\)"):
        taskff.load_scene(str(scenes / "fig5.json"), set={"tasks.cout": 3})
