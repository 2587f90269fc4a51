"""The package of a build tree says when it is older than its sources, and
tools/python_site.sh makes `python3 -m taskff` work from any folder with no PYTHONPATH."""

import os
import pathlib
import shutil
import subprocess
import sys

import taskff
from taskff import build_tree

from conftest import SOURCE

PACKAGE = pathlib.Path(taskff.__file__).parent


def fake_tree(tmp_path):
    """A source tree and a build tree's package like CMake's, the module built last."""
    source = tmp_path / "src_tree"
    (source / "src" / "python" / "taskff").mkdir(parents=True)
    (source / "learners").mkdir()
    (source / "src" / "python" / "taskff" / "runs.py").write_text("x = 1\n")
    (source / "learners" / "zero.cc").write_text("// a learner\n")
    package = tmp_path / "build" / "python" / "taskff"
    package.mkdir(parents=True)
    (package / "runs.py").write_text("x = 1\n")
    module = package / "_taskff.cpython-311-x86_64-linux-gnu.so"
    module.write_bytes(b"")
    old = module.stat().st_mtime - 100
    os.utime(source / "learners" / "zero.cc", (old, old))
    return source, package


def test_a_current_build_is_not_stale_and_each_kind_of_change_is_named(tmp_path):
    source, package = fake_tree(tmp_path)
    assert build_tree.stale_source(package, source) is None
    (source / "src" / "python" / "taskff" / "runs.py").write_text("x = 2\n")
    assert build_tree.stale_source(package, source) == source / "src/python/taskff/runs.py"
    (package / "runs.py").write_text("x = 2\n")
    assert build_tree.stale_source(package, source) is None
    newer = (package / "_taskff.cpython-311-x86_64-linux-gnu.so").stat().st_mtime + 100
    os.utime(source / "learners" / "zero.cc", (newer, newer))
    assert build_tree.stale_source(package, source) == source / "learners" / "zero.cc"
    # Sources that are not there (an installed package's) are never called stale.
    shutil.rmtree(source / "src")
    assert build_tree.stale_source(package, source) is None


def test_the_package_under_test_is_its_sources_build():
    # The tests run after the build: this build tree is current, so importing it says nothing.
    assert (PACKAGE / "_build_tree.py").is_file()
    assert build_tree.note_if_stale(PACKAGE) is None
    r = subprocess.run([sys.executable, "-c", "import taskff"], capture_output=True, text=True,
                       env=dict(os.environ, PYTHONPATH=str(PACKAGE.parent)))
    assert r.returncode == 0 and "older than its sources" not in r.stderr, r.stderr


def test_python_site_makes_the_module_run_from_any_folder(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONUSERBASE"] = str(tmp_path / "userbase")  # the path file goes here, not ~/.local
    script = SOURCE / "tools" / "python_site.sh"
    made = subprocess.run(["bash", str(script), str(PACKAGE.parent)], env=env,
                          capture_output=True, text=True)
    assert made.returncode == 0, made.stderr
    pth = list((tmp_path / "userbase").rglob("taskff.pth"))
    assert len(pth) == 1 and pth[0].read_text() == str(PACKAGE.parent) + "\n"
    assert "from any folder" in made.stdout and "remove that file to undo" in made.stdout
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    r = subprocess.run(["/usr/bin/python3", "-m", "taskff", "--help"], cwd=elsewhere, env=env,
                       capture_output=True, text=True)
    assert r.returncode == 0 and "run" in r.stdout, r.stderr
    again = subprocess.run(["bash", str(script), str(PACKAGE.parent)], env=env,
                           capture_output=True, text=True)
    assert again.returncode == 0 and "runs the package in" in again.stdout
    empty = tmp_path / "empty"
    empty.mkdir()
    refused = subprocess.run(["bash", str(script), str(empty)], env=env, capture_output=True,
                             text=True)
    assert refused.returncode == 1 and "no built module" in refused.stderr
    assert pth[0].read_text() == str(PACKAGE.parent) + "\n"  # a refusal changed nothing
