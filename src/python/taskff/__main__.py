"""taskff from the command line, with learners written in Python.

    python3 -m taskff run SCENE [--out DIR] [--set key.path=value ...] [--seed N]
                                [--threads N] [--no-plots] [--cache DIR]
    python3 -m taskff run --resume DIR [--threads N] [--no-plots] [--cache DIR]
    python3 -m taskff compare SCENE [--out DIR] [--set ...] [--jobs N] [--cache DIR]
    python3 -m taskff bench --learner LEARNER [--protocol quick] [--out DIR] [--jobs N]

The same runs, flags, defaults, files and printed tables as `taskff run`, `taskff compare`
and `taskff bench`, in this Python process, so that a scene's learner (or a compare
learner) may be a class written in Python, named "module:Class" or "module.Class",
imported from the current folder, PYTHONPATH, or the scene's folder. A --set value is
JSON (`tasks.count=100`, `'heldout.at=[0,50]'`); text that is not JSON is a string
(`plant.type=arm`). The scene's notes are printed as the program prints them. Exit codes
as the program's: 0 done, 2 bad input, 3 a comparison whose every cell diverged.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import warnings
from typing import Any, Dict, List, Optional

from . import _taskff
from .runs import compare, default_cache_dir, importable_beside, run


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
    r.add_argument("scene", nargs="?", help="Scene file (JSON); none with --resume")
    c.add_argument("scene", help="Scene file (JSON) with a compare section")
    for s in (r, c):
        s.add_argument("--out", help="Output folder (default: out/<scene name>)")
        s.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                       help="Override a scene field: key.path=value (JSON value)")
        s.add_argument("--cache", default=default_cache_dir(), help="Folder for offline results")
    r.add_argument("--seed", type=int, help="Experiment seed (overrides the scene's)")
    r.add_argument("--threads", type=int, default=0, help="Held-out workers (0: all cores)")
    r.add_argument("--resume", metavar="DIR",
                   help="Continue the interrupted run in DIR (its own scene)")
    r.add_argument("--no-plots", action="store_true", help="Write no plots")
    c.add_argument("--jobs", type=int, default=0, help="Runs at once (0: all cores)")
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
    jobs = _taskff.worker_threads(a.jobs)  # the folder by default as the program names it
    out, scorecard = _taskff._bench(a.protocol, a.learner, a.out or "", jobs, a.cache,
                                    _taskff._bench_dir)
    print(scorecard, end="")
    print(f"scorecard in {out}/scorecard.md, scorecard.csv, scorecard_fraction.png, profiles/")
    return 0


def _load_scene(path: str, settings: Dict[str, Any]) -> _taskff.Scene:
    """The scene, its notes printed as the program prints them (not as Python warnings), its
    folder importable after the current one and PYTHONPATH (a learner module beside it)."""
    importable_beside(path)
    with warnings.catch_warnings(record=True) as notes:
        warnings.simplefilter("always")
        scene = _taskff.load_scene(path, set=settings)
    for note in notes:
        print(str(note.message), file=sys.stderr)
    return scene


def _resumed_scene(folder: str) -> _taskff.Scene:
    """The scene an interrupted run in `folder` was started with (its checkpoint's; the run
    checks the checkpoint whole against it before it continues)."""
    path = os.path.join(folder, "checkpoint.json")
    try:
        with open(path, encoding="utf-8") as f:
            payload = json.load(f)["payload"]
        scene, file = payload["scene"], str(payload.get("scene_file", path))
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise ValueError(f"--resume {folder}: no checkpoint of a run to continue ({e})") from e
    importable_beside(file)
    return _taskff.scene_from_dict(scene, file)


def _run(a: argparse.Namespace) -> int:
    if (a.scene is None) == (a.resume is None):
        raise ValueError("taskff run: a scene, or --resume DIR (not both)")
    if a.resume is not None:
        if a.set or a.seed is not None or a.out:
            raise ValueError("--resume DIR runs the folder's own scene: no --set, --seed or --out")
        scene, out = _resumed_scene(a.resume), a.resume
    else:
        settings = _settings(a.set)
        if a.seed is not None:
            settings["seed"] = a.seed
        scene = _load_scene(a.scene, settings)
        out = a.out or f"out/{scene.name}"
    result = run(scene, out, resume=a.resume is not None, threads=a.threads,
                 plots=not a.no_plots, cache_dir=a.cache)
    for c in result.checkpoints:
        runs = c["learning_runs"]
        spent = runs["online"] + runs["probe"] + runs["offline"]  # a model's are compute
        print(f"  after {c['tasks']:4d} tasks ({spent} learning runs): "
              f"R = {c['reduction']:.4g}")
    print(f"  results in {out}")
    return 0


def _compare(a: argparse.Namespace) -> int:
    scene = _load_scene(a.scene, _settings(a.set))
    out = a.out or f"out/{scene.name}"
    compare(scene, out, jobs=_taskff.worker_threads(a.jobs), cache_dir=a.cache)
    # What the program prints: the comparison's page (its table, the paired differences,
    # the notes on seeds), then where the files are.
    with open(os.path.join(out, "comparison.md"), encoding="utf-8") as f:
        print(f.read(), end="")
    print(f"results in {out}/sweep.csv, sweep.md, comparison.md")
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    a = _parser().parse_args(argv)
    try:
        if a.command == "bench":
            return _bench(a)
        return _run(a) if a.command == "run" else _compare(a)
    except ValueError as e:
        print(f"taskff: {e}", file=sys.stderr)
        return 2
    except _taskff.Error as e:
        print(f"taskff: {e}", file=sys.stderr)
        return 3 if "diverged: not a result" in str(e) else 2


if __name__ == "__main__":
    sys.exit(main())
