#!/usr/bin/env python3
"""The sizes the project keeps: no file of src/ or learners/ over 450 lines, no function of
the program's own code (src/, learners/, tools/; tests aside) over 60 lines.

    python3 tools/sizes.py [--root DIR] [--list N]

A function is found as clang-format writes one (Google style): its signature ends in `{`
on a line of its own indentation, its body ends at the first `}` back at that indentation;
lambdas and local classes count as part of it. Exits 1, listing each one over, if any is.
"""
from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
from typing import List, Tuple

MAX_FILE_LINES = 450
MAX_FUNCTION_LINES = 60
SIGNATURE_END = re.compile(r"^.*\)\s*(const\s*)?(override\s*)?(final\s*)?(noexcept\s*)?\{\s*$"
                           r"|^\s*:.*\{\s*$|^.*\)\s*(const)?\s*->.*\{\s*$")
NOT_A_FUNCTION = re.compile(r"^\s*(if|for|while|switch|else|do|catch|try)\b")


def functions(lines: List[str]) -> List[Tuple[int, int, str]]:
    """(length, first line, signature) of every function definition."""
    found = []
    i = 0
    while i < len(lines):
        if not SIGNATURE_END.match(lines[i]) or lines[i].lstrip().startswith("//"):
            i += 1
            continue
        j = i  # the signature's first line
        while (j > 0 and lines[j - 1].strip() and not re.search(r"(;|\}|\{|\*/)\s*$", lines[j - 1])
               and not lines[j - 1].lstrip().startswith(("//", "#"))
               and not re.search(r"(public|private|protected):\s*$", lines[j - 1])):
            j -= 1
        head = lines[j].split("(")[0]
        if NOT_A_FUNCTION.match(lines[j]) or "[" in head or "=" in head or "return" in head:
            i += 1
            continue
        indent = lines[j][: len(lines[j]) - len(lines[j].lstrip(" "))]
        k = i + 1
        while k < len(lines) and not re.match("^" + indent + r"\}", lines[k]):
            k += 1
        found.append((k - j + 1, j + 1, lines[j].strip()))
        i = k + 1
    return found


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", default=".")
    ap.add_argument("--list", type=int, default=0, help="also list the N longest functions")
    args = ap.parse_args()
    files = subprocess.run(["git", "-C", args.root, "ls-files", "src", "learners", "tools"],
                           capture_output=True, text=True, check=True).stdout.split()
    over: List[str] = []
    longest: List[Tuple[int, str]] = []
    for f in files:
        if not f.endswith((".cc", ".h")) or not os.path.exists(f"{args.root}/{f}"):
            continue
        with open(f"{args.root}/{f}", encoding="utf-8") as text:
            lines = text.read().split("\n")
        if f.startswith(("src/", "learners/")) and len(lines) - 1 > MAX_FILE_LINES:
            over.append(f"{f}: {len(lines) - 1} lines (at most {MAX_FILE_LINES})")
        for length, line, signature in functions(lines):
            longest.append((length, f"{f}:{line} {signature[:70]}"))
            if length > MAX_FUNCTION_LINES:
                over.append(f"{f}:{line}: a function of {length} lines (at most "
                            f"{MAX_FUNCTION_LINES}): {signature[:70]}")
    listed = [f"{length:4d} {where}" for length, where in sorted(longest, reverse=True)[:args.list]]
    print("\n".join(listed + over + [f"sizes: {len(files)} files, {len(over)} over"]))
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
