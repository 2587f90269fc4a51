#!/usr/bin/env python3
"""What a learner written in Python costs in the C++ loop (issue 20), measured in one run.

The same scene (fig5, the arm; tasks and held-out counts below) is run three ways:
  cpp       the C++ adaptive_affine learner (the baseline)
  delegate  a Python learner handing every call to that same C++ learner: the cost of
            the Python boundary and of the GIL (the held-out snapshots' predict calls take
            it on the pool's threads); its files are byte-identical to cpp's
  affine    taskff.examples.AffineRls, a learner in numpy
and prints seconds and ratios to cpp. Usage: PYTHONPATH=build/python python3 tools/bench_python.py
"""

import argparse
import os
import pathlib
import sys
import tempfile
import time

import taskff

SOURCE = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(SOURCE / "tests" / "python"))
from test_learners import Delegate  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tasks", type=int, default=200)
    parser.add_argument("--heldout", type=int, default=100)
    parser.add_argument("--threads", type=int, default=0)
    a = parser.parse_args()
    if not 1 <= a.tasks <= 100000 or not 1 <= a.heldout <= 100000 or a.threads < 0:
        parser.error("--tasks and --heldout in 1 … 100000, --threads ≥ 0")
    scene = taskff.load_scene(str(SOURCE / "scenes" / "fig5.json"), set={
        "tasks.count": a.tasks, "heldout.count": a.heldout,
        "heldout.at": [t for t in (0, a.tasks // 2) if t < a.tasks], "output.plots": False})
    options = scene.json["learner"]["options"]
    runs = [("cpp", None, None), ("delegate", Delegate, options),
            ("affine", "taskff.examples.AffineRls", {"nodes": 3})]
    seconds = {}
    with tempfile.TemporaryDirectory() as out:
        for name, learner, opts in runs:
            start = time.perf_counter()
            r = taskff.run(scene, out=os.path.join(out, name), learner=learner, options=opts,
                           threads=a.threads, plots=False)
            seconds[name] = time.perf_counter() - start
            print(f"{name:9s} {seconds[name]:7.2f} s  {seconds[name] / seconds['cpp']:5.2f} × cpp"
                  f"  R = {r.R:.3f}", flush=True)


if __name__ == "__main__":
    main()
