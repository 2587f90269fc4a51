#!/usr/bin/env python3
"""R of every learner of a comparison (or sweep) folder on the first K held-out tasks:
R = mean ‖Y(0)‖ / mean ‖Y‖ at the last checkpoint over tasks 1 … K of each cell's
heldout.csv, the median (min–max) over seeds, and the learning runs spent. For comparing
learners with a per-task ceiling solved on those K tasks only (docs/results/arms.md).

  tools/heldout_subset.py FOLDER [--first 40]
"""
import argparse
import csv
import json
import statistics
from pathlib import Path
from typing import Dict, List, Tuple


def cell_r(cell: Path, first: int) -> Tuple[float, int]:
    rows = list(csv.DictReader(open(cell / "heldout.csv")))[:first]
    if len(rows) < first:
        raise SystemExit(f"{cell}/heldout.csv: {len(rows)} tasks, fewer than {first}")
    last = [c for c in rows[0] if c.startswith("norm_y_k")][-1]
    y0 = sum(float(r["norm_y0"]) for r in rows) / first
    y = sum(float(r[last]) for r in rows) / first
    runs = json.load(open(cell / "summary.json"))["plant_runs"]
    return y0 / y, int(runs["online"] + runs["probe"] + runs["offline"])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", type=Path)
    ap.add_argument("--first", type=int, default=40)
    args = ap.parse_args()
    plan = json.load(open(args.folder / "sweep.json"))
    by_learner: Dict[str, List[Tuple[float, int]]] = {}
    for cell in plan["cells"]:
        path = args.folder / "cells" / cell["name"]
        if not (path / "summary.json").is_file():
            continue  # not finished
        by_learner.setdefault(cell["learner"], []).append(cell_r(path, args.first))
    print(f"| learner | seeds | R on the first {args.first} held-out tasks, median (min–max) "
          "| learning runs (median) |")
    print("|---|---|---|---|")
    for learner, cells in by_learner.items():
        r = [c[0] for c in cells]
        runs = statistics.median(c[1] for c in cells)
        print(f"| {learner} | {len(r)} | {statistics.median(r):.2f} ({min(r):.2f}–{max(r):.2f}) "
              f"| {runs:.0f} |")


if __name__ == "__main__":
    main()
