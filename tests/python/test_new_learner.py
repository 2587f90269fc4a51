"""tools/new_learner.py on a copy of the two files it edits: what it adds, where, and what
it refuses without writing anything. (That what it writes compiles, registers and runs is
recipe_tests': CMake runs the tool on such a copy and compiles its files.)"""

import difflib
import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Dict, List, Tuple

import pytest

from conftest import SOURCE

TOOL = os.path.join(SOURCE, "tools", "new_learner.py")


def tree(tmp_path: Path) -> Path:
    root = tmp_path / "tree"
    (root / "learners").mkdir(parents=True)
    (root / "tests").mkdir()
    shutil.copy(os.path.join(SOURCE, "CMakeLists.txt"), root / "CMakeLists.txt")
    shutil.copy(os.path.join(SOURCE, "learners", "registry.cc"), root / "learners" / "registry.cc")
    return root


def snapshot(root: Path) -> Dict[str, str]:
    return {str(p.relative_to(root)): p.read_text() for p in root.rglob("*") if p.is_file()}


def tool(root: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, TOOL, *args, "--root", str(root)],
                          capture_output=True, text=True)


def changes(before: str, after: str) -> Tuple[List[str], List[str]]:
    """The lines removed from before and those added in after (a line diff)."""
    diff = list(difflib.ndiff(before.split("\n"), after.split("\n")))
    return ([l[2:] for l in diff if l.startswith("- ")], [l[2:] for l in diff if l.startswith("+ ")])


def test_writes_the_pair_the_test_the_registry_line_and_the_cmake_entries(tmp_path):
    root = tree(tmp_path)
    before = snapshot(root)
    r = tool(root, "friction_aware", "--description", "U from a friction model")
    assert r.returncode == 0, r.stderr
    after = snapshot(root)
    assert set(after) - set(before) == {"learners/friction_aware.h", "learners/friction_aware.cc",
                                        "tests/friction_aware_test.cc"}
    h = after["learners/friction_aware.h"]
    assert "class FrictionAware final : public LearnerBase<FrictionAware>" in h
    assert 'static constexpr char kName[] = "friction_aware";' in h
    assert 'static constexpr char kDescription[] = "U from a friction model";' in h
    assert "#pragma once" in h
    assert 'TEST(FrictionAware, ' in after["tests/friction_aware_test.cc"]
    # The registry: its include in the sorted block, its line last in the table.
    assert changes(before["learners/registry.cc"], after["learners/registry.cc"]) == (
        [], ['#include "learners/friction_aware.h"',
             "      Entry<FrictionAware>(Traits(Model::kNone)),"])
    lines = after["learners/registry.cc"].split("\n")
    i = lines.index('#include "learners/friction_aware.h"')
    assert lines[i - 1] == '#include "learners/fixed_interpolation.h"'
    j = lines.index("      Entry<FrictionAware>(Traits(Model::kNone)),")
    assert lines[j + 1].strip() == "};"
    # CMakeLists.txt: the source among the learners' sources, the stem in their test list.
    removed, cmake = changes(before["CMakeLists.txt"], after["CMakeLists.txt"])
    assert removed == [
        "                      ceiling probed_gauss_newton identified_model model_plans)"]
    assert cmake == ["  learners/friction_aware.cc",
                     "                      ceiling probed_gauss_newton identified_model model_plans "
                     "friction_aware)"]
    text = after["CMakeLists.txt"]
    library = text[text.index("add_library(taskff_learners"):]
    assert "  learners/friction_aware.cc\n" in library[:library.index(")")]
    tests = text[:text.index("taskff_add_tests(learners_tests ")]
    assert tests[tests.rindex("taskff_test_files(files "):].rstrip().endswith(
        "identified_model model_plans friction_aware)")


@pytest.mark.parametrize("name", ["MyLearner", "my-learner", "1st", "_x", "x__y", "a" * 41, "",
                                  "x;rm"])
def test_a_bad_name_is_refused_and_nothing_is_written(tmp_path, name):
    root = tree(tmp_path)
    before = snapshot(root)
    r = tool(root, name)
    assert r.returncode == 2
    assert f"name '{name}'" in r.stderr
    assert snapshot(root) == before


def test_a_taken_name_is_refused_and_nothing_is_written(tmp_path):
    root = tree(tmp_path)
    assert tool(root, "mine").returncode == 0
    before = snapshot(root)
    r = tool(root, "mine")
    assert r.returncode == 2 and "'learners/mine.h' exists" in r.stderr
    assert snapshot(root) == before
    # A class the registry names already, though its files are gone.
    for f in ("learners/mine.h", "learners/mine.cc", "tests/mine_test.cc"):
        (root / f).unlink()
    r = tool(root, "mine")
    assert r.returncode == 2 and "already names Mine" in r.stderr


def test_a_description_that_is_not_a_plain_line_is_refused(tmp_path):
    root = tree(tmp_path)
    before = snapshot(root)
    r = tool(root, "ok", "--description", 'say "hi"')
    assert r.returncode == 2 and "--description" in r.stderr
    assert snapshot(root) == before


def test_a_root_that_is_not_the_tree_is_refused(tmp_path):
    r = tool(tmp_path, "mine")
    assert r.returncode == 2 and "is --root the source tree?" in r.stderr
    assert list(tmp_path.iterdir()) == []
