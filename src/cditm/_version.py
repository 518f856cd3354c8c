"""The package version, at the bottom layer (importing it runs nothing else of cditm).

The one place the version is written: ``pyproject.toml`` reads it from here when the package
is built, so a running cditm need not ask ``importlib.metadata`` (which scans the installed
distributions: 45 ms of every command's start-up).
"""

__version__ = "0.1.0"
