"""taskff from the command line, with learners written in Python.

    python3 -m taskff run SCENE [--out DIR] [--set key.path=value ...] [--seed N]
                                [--threads N] [--resume] [--no-plots] [--cache DIR]
    python3 -m taskff compare SCENE [--out DIR] [--set ...] [--jobs N] [--cache DIR]
    python3 -m taskff bench --learner LEARNER [--protocol quick] [--out DIR] [--jobs N]

The same runs, flags and files as `taskff run` and `taskff compare`, in this Python
process, so that a scene's learner (or a compare learner) may be a class written in
Python, named "module:Class" or "module.Class" (imported from the current folder or
PYTHONPATH). A --set value is JSON (`tasks.count=100`, `'heldout.at=[0,50]'`); text that
is not JSON is a string (`plant.type=arm`). Exit codes as the program's: 0 done, 2 bad
input, 3 a comparison whose every cell diverged.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from typing import Any, Dict, List, Optional

from . import _taskff
from .runs import compare, default_cache_dir, run


def _settings(pairs: List[str]) -> Dict[str, Any]:
    out: Dict[str, Any] = {}
    for text in pairs:
        key, eq, value = text.partition("=")
        if not eq or not key:
            raise ValueError(f"--set '{text}': expected key.path=value")
        try:
            out[key] = json.loads(value)
        except json.JSONDecodeError:
            out[key] = value
    return out


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python3 -m taskff", description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="Run the experiment of a scene file.")
    c = sub.add_parser("compare", help="Run every learner × seed of a scene's compare section.")
    for s in (r, c):
        s.add_argument("scene", help="Scene file (JSON)")
        s.add_argument("--out", help="Output folder (default: out/<scene name>)")
        s.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                       help="Override a scene field: key.path=value (JSON value)")
        s.add_argument("--cache", default=default_cache_dir(), help="Folder for offline results")
    r.add_argument("--seed", type=int, help="Experiment seed (overrides the scene's)")
    r.add_argument("--threads", type=int, default=0, help="Held-out workers (0: all cores)")
    r.add_argument("--resume", action="store_true", help="Continue from the checkpoint")
    r.add_argument("--no-plots", action="store_true", help="Write no plots")
    c.add_argument("--jobs", type=int, default=1, help="Runs at once (1: one after another)")
    b = sub.add_parser("bench", help="Score a learner on a bench protocol against the stored "
                       "baselines (docs/bench.md).")
    b.add_argument("--learner", required=True,
                   help='A learner object (JSON: {"name": "module:Class", "options": {...}, '
                        '"label": ...}) or a scene file whose learner it is')
    b.add_argument("--protocol", default="quick", help="quick, full, or a protocol.json file")
    b.add_argument("--out", help="Output folder (default: out/bench_<protocol>_<label>)")
    b.add_argument("--jobs", type=int, default=0, help="Runs at once (0: all cores)")
    b.add_argument("--cache", default=default_cache_dir(), help="Folder for offline results")
    return p


def _bench(a: argparse.Namespace) -> int:
    learner = a.learner
    label = "learner"
    if learner.lstrip().startswith("{"):
        label = str(json.loads(learner).get("label", json.loads(learner).get("name", label)))
    else:
        label = _taskff.load_scene(learner).name
    safe = "".join(c if c.isalnum() or c in "_-." else "_" for c in label)
    name = (os.path.basename(os.path.dirname(os.path.abspath(a.protocol)))
            if a.protocol.endswith(".json") else a.protocol)
    out = a.out or f"out/bench_{name}_{safe}"
    jobs = _taskff.worker_threads(a.jobs)
    print(_taskff._bench(a.protocol, learner, out, jobs, a.cache, _taskff._bench_dir), end="")
    print(f"scorecard in {out}/scorecard.md, scorecard.csv, scorecard_fraction.png, profiles/")
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    a = _parser().parse_args(argv)
    try:
        if a.command == "bench":
            return _bench(a)
        settings = _settings(a.set)
        if a.command == "run" and a.seed is not None:
            settings["seed"] = a.seed
        scene = _taskff.load_scene(a.scene, set=settings)
        out = a.out or f"out/{scene.name}"
        if a.command == "run":
            result = run(scene, out, resume=a.resume, threads=a.threads, plots=not a.no_plots,
                         cache_dir=a.cache)
            for c in result.checkpoints:
                runs = c["learning_runs"]
                spent = runs["online"] + runs["probe"] + runs["offline"]  # a model's are compute
                print(f"  after {c['tasks']:4d} tasks ({spent} learning runs): "
                      f"R = {c['reduction']:.4g}")
            print(f"  results in {out}")
            return 0
        table = compare(scene, out, jobs=a.jobs, cache_dir=a.cache)
        for row in table.table:
            print(f"  {row['label']}: R = {row['reduction_median']:.4g} "
                  f"[{row['reduction_lo']:.4g}, {row['reduction_hi']:.4g}]")
        print(f"  results in {out} (comparison.md)")
        return 0
    except ValueError as e:
        print(f"taskff: {e}", file=sys.stderr)
        return 2
    except _taskff.Error as e:
        print(f"taskff: {e}", file=sys.stderr)
        return 3 if "diverged: not a result" in str(e) else 2


if __name__ == "__main__":
    sys.exit(main())
