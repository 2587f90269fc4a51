"""Whether the package of a build tree (build/python/taskff) is older than its sources.

CMake writes _build_tree.py beside the package it assembles; an installed package has none
and is never checked. The package is stale when a C++ source of the module (src/, learners/)
is newer than the built extension, or a Python file differs from its copy: then one note
says what to run, by name. The check reads file times and a dozen small files (milliseconds).
"""

import importlib
import os
import pathlib
from typing import Optional

_CPP = (".h", ".cc")
REBUILD = "cmake --build --preset default --target taskff_python (bash tools/main.sh does it)"


def stale_source(package: pathlib.Path, source_dir: pathlib.Path) -> Optional[pathlib.Path]:
    """The first source file newer than the package's build, or None when it is current."""
    modules = sorted(package.glob("_taskff*.so"))
    if not modules or not (source_dir / "src" / "python" / "taskff").is_dir():
        return None
    built = modules[0].stat().st_mtime
    for source in sorted((source_dir / "src" / "python" / "taskff").glob("*.py")):
        copy = package / source.name
        if not copy.is_file() or copy.read_bytes() != source.read_bytes():
            return source
    for folder in ("src", "learners"):
        for parent, _, files in os.walk(source_dir / folder):
            for name in files:
                path = pathlib.Path(parent) / name
                if name.endswith(_CPP) and path.stat().st_mtime > built:
                    return path
    return None


def note_if_stale(package: pathlib.Path) -> Optional[str]:
    """The note for a stale build tree's package (None for a current or installed one)."""
    try:  # (by name: mypy may or may not see the file, as a user's site names a build tree)
        _build_tree = importlib.import_module("._build_tree", __package__)
    except ImportError:
        return None
    source = stale_source(package, pathlib.Path(_build_tree.SOURCE_DIR))
    if source is None:
        return None
    return (f"taskff: note: the Python package in {package.parent} is older than its sources "
            f"({source} changed after it was built): rebuild it with {REBUILD}")
