#!/usr/bin/env python3
"""Every fenced sh and python block of the README and docs/ runs, or says why not.

A block is run unless the line before its fence is `<!-- not run: REASON -->`. Shell blocks
run with bash -e in a fresh temporary folder that holds `scenes/` and `models/` (links to
the source's) and `build/taskff`, a wrapper of the built program on PATH as `taskff`;
Python blocks run there with the built module on PYTHONPATH. Quick mode: every scene a
block runs gets `tasks.count=20` and `heldout.count=5` added (`taskff run|compare|sweep
SCENE …` through the wrapper, `taskff.load_scene` and the scene paths of `taskff.run` and
`taskff.compare` in Python), so the shortened-run rule (docs/scenes.md) trims what the
scenes list beyond. Each block runs within 300 s and 8 GiB of address space (MEMORY). A
block that fails is named by its file and line.

  examples_test.py --tool build/taskff --python build/python --root .
"""

import argparse
import os
import pathlib
import re
import resource
import subprocess
import sys
import tempfile
import time

QUICK = ["tasks.count=20", "heldout.count=5"]
MEMORY = 8 << 30  # bytes of address space a block may take (and 300 s)


def _bounded() -> None:
    """In a block's process, before it starts: at most MEMORY bytes of address space."""
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))
FENCE = re.compile(r"^```(\w*)\s*$")
NOT_RUN = re.compile(r"^<!-- not run: (.+) -->$")

WRAPPER = """#!/bin/sh
# taskff with the examples test's quick settings on every scene it runs.
case "$1" in
  run|compare|sweep)
    case "$2" in
      --resume|-h|--help) exec {tool} "$@" ;;
    esac
    exec {tool} "$@" --set {quick0} --set {quick1} ;;
esac
exec {tool} "$@"
"""

PRELUDE = """
import taskff as _taskff_examples
from taskff import _taskff as _native

def _quick(load):
    def load_quick(path, set=None):
        settings = dict(set or {{}})
        settings.update({quick})
        return load(path, set=settings)
    return load_quick

_native.load_scene = _quick(_native.load_scene)   # the paths taskff.run and compare take
_taskff_examples.load_scene = _quick(_taskff_examples.load_scene)
"""


def blocks(path):
    """(line, language, text, reason-not-run) of every fenced sh/python block."""
    lines = path.read_text().split("\n")
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if m and m.group(1):
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            if m.group(1) in ("sh", "bash", "python"):
                before = NOT_RUN.match(lines[i - 1].strip()) if i > 0 else None
                yield i + 1, m.group(1), "\n".join(lines[i + 1:j]), before.group(1) if before else None
            i = j
        i += 1


def folder(root, tool):
    d = pathlib.Path(tempfile.mkdtemp(prefix="taskff_examples_"))
    for name in ("scenes", "models"):
        (d / name).symlink_to(root / name)
    (d / "build").mkdir()
    wrapper = d / "build" / "taskff"
    wrapper.write_text(WRAPPER.format(tool=tool, quick0=QUICK[0], quick1=QUICK[1]))
    wrapper.chmod(0o755)
    return d


def run_block(root, tool, python_path, language, text):
    d = folder(root, tool)
    env = dict(os.environ, PATH=f"{d / 'build'}:{os.environ.get('PATH', '')}",
               PYTHONPATH=str(python_path))
    if language == "python":
        quick = {k: int(v) for k, v in (s.split("=") for s in QUICK)}
        command = [sys.executable, "-c", PRELUDE.format(quick=quick) + "\n" + text]
    else:
        command = ["bash", "-e", "-c", text]
    start = time.monotonic()
    r = subprocess.run(command, cwd=d, env=env, capture_output=True, text=True, timeout=300,
                       preexec_fn=_bounded)
    return r, time.monotonic() - start


def main():
    a = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    a.add_argument("--tool", required=True, type=pathlib.Path)
    a.add_argument("--python", required=True, type=pathlib.Path)
    a.add_argument("--root", required=True, type=pathlib.Path)
    args = a.parse_args()
    root, tool = args.root.resolve(), args.tool.resolve()
    pages = [root / "README.md"] + sorted((root / "docs").rglob("*.md"))
    failed, ran, skipped = [], 0, 0
    for page in pages:
        for line, language, text, reason in blocks(page):
            where = f"{page.relative_to(root)}:{line}"
            if reason is not None:
                skipped += 1
                print(f"{where}: not run ({reason})")
                continue
            r, seconds = run_block(root, tool, args.python.resolve(), language, text)
            ran += 1
            if r.returncode != 0:
                failed.append(where)
                print(f"{where}: FAILED ({language}, exit {r.returncode})\n{r.stdout[-3000:]}"
                      f"{r.stderr[-3000:]}")
            else:
                print(f"{where}: ran ({language}, {seconds:.1f} s)")
    print(f"examples_test: {ran} blocks ran, {skipped} not run (with their reasons), "
          f"{len(failed)} failed{': ' + ', '.join(failed) if failed else ''}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
