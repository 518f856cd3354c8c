"""The package version, at the bottom layer (importing it runs nothing else of cditm)."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("cditm")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0.0.0+unknown"
