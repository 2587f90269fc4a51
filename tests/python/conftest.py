"""The Python module's tests (ctest -L python; tools/test.sh runs them in the default
stage). TASKFF_SOURCE_DIR and TASKFF_TOOL come from CTest; PYTHONPATH=build/python."""

import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("TASKFF_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
TOOL = os.environ.get("TASKFF_TOOL", str(SOURCE / "build" / "taskff"))


@pytest.fixture
def scenes():
    return SOURCE / "scenes"


def cli(*args, check=True):
    """Runs the taskff program; returns the completed process (text output)."""
    return subprocess.run([TOOL, *map(str, args)], capture_output=True, text=True, check=check)
