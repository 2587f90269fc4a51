#!/usr/bin/env python3
"""Write a new C++ learner's files into the tree: the file pair learners/NAME.{h,cc}, its
test tests/NAME_test.cc, its line in learners/registry.cc (and the include) and its two
entries in CMakeLists.txt (the learners' sources and the learners' test list).

    python3 tools/new_learner.py my_learner [--root DIR] [--description TEXT]

The learner it writes compiles, registers, refuses unknown options and runs in a scene
with U = 0; its test checks that much. What it learns is then the author's: DoPredict,
DoObserve, DoSaveState/DoLoadState (docs/learners.md), and a test that it converges to a known
answer (tests/affine_plant.h has a plant whose optimum is known).

Nothing is written unless every edit can be made: a name that is taken, a file that
exists, or a registry or CMakeLists.txt of another shape stops it before any file changes.
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
from typing import Dict, List, NoReturn, Tuple

NAME = re.compile(r"^[a-z][a-z0-9]*(_[a-z0-9]+)*$")
MAX_NAME = 40


def class_name(name: str) -> str:
    return "".join(part[:1].upper() + part[1:] for part in name.split("_"))


def header(name: str, cls: str, description: str) -> str:
    return f'''// The {name} learner: {description}.
// Cite here the equations it implements (docs/spec.md §, the papers' numbers).
#pragma once

#include "learners/learner.h"

namespace taskff {{

class {cls} final : public LearnerBase<{cls}> {{
 public:
  /// Its options, each read and range-checked by the OptionReader; any other key is an
  /// error naming it.
  {cls}(const Json& options, const LearnerContext& context);

  /// The registry name, written here only (registry.cc reads it).
  static constexpr char kName[] = "{name}";
  static constexpr char kDescription[] = "{description}";

 protected:
  void DoPredict(const Eigen::Ref<const Eigen::VectorXd>& p,
                 Eigen::Ref<Eigen::VectorXd> u) const override;
  // If it learns: Outcome DoObserve(const TaskRecord& task) override, and Json DoSaveState() const /
  // void DoLoadState(const Json&) override for its learned state (a resumed run restores it);
  // DoExplore(task, probes) spends probe runs through the loop, which counts them.
}};

}}  // namespace taskff
'''


def source(name: str, cls: str) -> str:
    return f'''#include "learners/{name}.h"

namespace taskff {{

{cls}::{cls}(const Json& options, const LearnerContext& context)
    : LearnerBase(context, OptionReader(options, LearnerWho(kName)).Finish()) {{}}

void {cls}::DoPredict(const Eigen::Ref<const Eigen::VectorXd>& /*p*/,
                      Eigen::Ref<Eigen::VectorXd> u) const {{
  u.setZero();  // the learned U for task p
}}

}}  // namespace taskff
'''


def test(name: str, cls: str) -> str:
    return f'''// The {name} learner. Written by tools/new_learner.py for a learner that predicts U = 0:
// when it learns, replace the first test by one that it converges to a known answer
// (tests/affine_plant.h: an affine plant whose optimum is known).
#include "learners/{name}.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "learners/learner.h"
#include "tests/affine_plant.h"

namespace taskff {{
namespace {name}_test {{
namespace {{

TEST({cls}, PredictsZeroAndRefusesAnUnknownOption) {{
  testing_util::AffinePlant plant(2, 3, 1);
  {cls} learner(Json::object(), LearnerContext::ForPlant(plant));
  const Eigen::Vector2d p(0.2, 0.4);
  const Eigen::VectorXd u = learner.Propose(p);
  EXPECT_EQ(u, Eigen::VectorXd::Zero(2));
  EXPECT_EQ(learner.Observe(p, u, plant.Run(p, u)), Outcome::kNoUpdate);
  EXPECT_THROW({cls}(Json{{{{"no_such_option", 1}}}}, LearnerContext::ForPlant(plant)),
               std::invalid_argument);
}}

TEST({cls}, IsInTheRegistryByItsName) {{
  const std::vector<std::string> names = LearnerNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "{name}"), names.end());
}}

}}  // namespace
}}  // namespace {name}_test
}}  // namespace taskff
'''


def fail(message: str) -> NoReturn:
    sys.stderr.write(f"new_learner: {message}\n")
    sys.exit(2)


def add_include(text: str, name: str) -> str:
    """The include, in the sorted block of learners/*.h includes (not the file's own header,
    learners/registry.h, which stands first)."""
    lines = text.split("\n")
    includes = [i for i, l in enumerate(lines)
                if re.match(r'#include "learners/[a-z0-9_]+\.h"$', l) and l != '#include "learners/registry.h"']
    if not includes:
        fail("learners/registry.cc: no '#include \"learners/….h\"' block to add to")
    new = f'#include "learners/{name}.h"'
    at = next((i for i in includes if lines[i] > new), includes[-1] + 1)
    lines.insert(at, new)
    return "\n".join(lines)


def add_entry(text: str, cls: str) -> str:
    """The registry line, after the table's last Entry/CheckedEntry line."""
    entries = list(re.finditer(r"^( *)(Checked)?Entry<[A-Za-z0-9_]+>\(.*\),$", text, re.M))
    if not entries:
        fail("learners/registry.cc: no 'Entry<…>(…),' line to add after")
    last = entries[-1]
    line = f"\n{last.group(1)}Entry<{cls}>(Traits(Model::kNone)),"
    return text[: last.end()] + line + text[last.end():]


def add_source(text: str, name: str) -> str:
    """learners/NAME.cc in add_library(taskff_learners …)."""
    m = re.search(r"add_library\(taskff_learners\n((?:  learners/[a-z0-9_]+\.cc\n)+)\)", text)
    if m is None:
        fail("CMakeLists.txt: no 'add_library(taskff_learners' list of learners/*.cc to add to")
    files = m.group(1).split("\n")[:-1]
    line = f"  learners/{name}.cc"  # before the first that sorts after it; the others stay
    files.insert(next((i for i, f in enumerate(files) if f > line), len(files)), line)
    return text[: m.start(1)] + "\n".join(files) + "\n" + text[m.end(1):]


def add_test(text: str, name: str) -> str:
    """NAME in the learners' test list (taskff_test_files before learners_tests)."""
    m = re.search(r"taskff_test_files\(files ([^)]*)\)\n\s*taskff_add_tests\(learners_tests ", text)
    if m is None:
        fail("CMakeLists.txt: no learners' test list (taskff_test_files before learners_tests)")
    stems = m.group(1).rstrip()
    return text[: m.start(1)] + stems + f" {name}" + text[m.start(1) + len(stems):]


def plan(root: str, name: str, description: str) -> Tuple[Dict[str, str], Dict[str, str]]:
    """The new files and the edited ones, each with its text; refuses before anything is
    written."""
    if len(name) > MAX_NAME or not NAME.match(name):
        fail(f"name '{name}': must be lower_case_with_underscores, a letter first, at most {MAX_NAME} characters")
    if any(c in description for c in '"\\\n'):
        fail("--description: no quotes, backslashes or line breaks (it is a C++ string)")
    cls = class_name(name)
    files = {f"learners/{name}.h": header(name, cls, description),
             f"learners/{name}.cc": source(name, cls),
             f"tests/{name}_test.cc": test(name, cls)}
    for path in files:
        if os.path.lexists(os.path.join(root, path)):
            fail(f"'{path}' exists: the name '{name}' is taken")
    registry_path = os.path.join(root, "learners/registry.cc")
    cmake_path = os.path.join(root, "CMakeLists.txt")
    for path in (registry_path, cmake_path):
        if not os.path.isfile(path) or os.path.islink(path):
            fail(f"'{path}': not a regular file (is --root the source tree?)")
    with open(registry_path, encoding="utf-8") as f:
        registry = f.read()
    if re.search(rf"\b{cls}\b", registry):
        fail(f"learners/registry.cc already names {cls}")
    with open(cmake_path, encoding="utf-8") as f:
        cmake = f.read()
    edits = {"learners/registry.cc": add_entry(add_include(registry, name), cls),
             "CMakeLists.txt": add_test(add_source(cmake, name), name)}
    return files, edits


def write(root: str, new: Dict[str, str], edits: Dict[str, str]) -> List[str]:
    written = []
    for path, text in {**new, **edits}.items():
        target = os.path.join(root, path)
        temporary = target + ".new_learner"
        with open(temporary, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(temporary, target)
        written.append(path)
    formatter = shutil.which("clang-format")
    if formatter is not None:  # the new files by the tree's .clang-format, as every file of it
        subprocess.run([formatter, "-i"] + [os.path.join(root, p) for p in new], check=False)
    return written


def main(argv: List[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("name", help="the learner's registry name, e.g. my_learner")
    parser.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                        help="the source tree (default: this script's)")
    parser.add_argument("--description", default="a new learner (write what it does here)",
                        help="its line in `taskff list learners`")
    args = parser.parse_args(argv)
    written = write(args.root, *plan(args.root, args.name, args.description))
    print(f"new_learner: wrote {', '.join(written)}")
    print(f"  build and run its test: cmake --build build && ctest --test-dir build -R {class_name(args.name)}")
    print(f"  a scene names it: \"learner\": {{\"name\": \"{args.name}\"}}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
