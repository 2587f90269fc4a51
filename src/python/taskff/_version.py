"""taskff's version: the one place it is written (CMakeLists.txt and pyproject.toml read it)."""

__version__ = "0.3.0"
