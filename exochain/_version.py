"""The installed version, read once from the package metadata (written only in pyproject.toml)."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("exochain")
except PackageNotFoundError:  # a source tree that was never installed
    __version__ = "0+unknown"
