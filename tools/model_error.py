#!/usr/bin/env python3
"""tools/model_error.py: the diagnosis of an adaptive_affine learner's model, an entry point
for `python3 -m taskff.diagnostics` (its docstring says what it prints)."""

import os
import sys

try:
    from taskff.diagnostics import main
except ImportError:  # not installed: the default build's module
    sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "python"))
    from taskff.diagnostics import main

if __name__ == "__main__":
    main()
