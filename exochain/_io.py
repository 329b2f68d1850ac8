"""Output files: written atomically, and JSON without NaN.

Every file exochain writes goes through `atomic_path`, directly (for libraries that write the
file themselves: ``np.savez_compressed``, matplotlib's ``savefig``) or through `write_bytes`
and `write_text`. The data goes to a new temporary file in the target's folder, named
``.STEM.<12 hex digits>.part.SUFFIX`` (``run.npz``: ``.run.3fa2c1d04b7e.part.npz``; the
target's suffix stays last, as libraries that choose the format by the suffix or append one
need), is flushed to disk (``os.fsync``) and renamed onto the target (``os.replace``). A reader
sees the old file or the new one, never a part of one. On any failure, Ctrl-C included, the
temporary is removed and the target left as it was; a failure of the operating system raises
`OutputError`, one line naming the path and the reason. `remove_stale` removes the temporaries
a killed process left behind.

`to_json` and `json_bytes` make the JSON of every file exochain writes: NaN and infinities as
``null``, numpy scalars and arrays as numbers and lists, keys sorted, indented by two spaces.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import re
import secrets
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from exochain.errors import OutputError

_TOKEN_BYTES = 6  # a temporary's random part: 12 hex digits


def temporary_name(name: str) -> str:
    """Return a new temporary name for the target file ``name``: ``.STEM.<hex>.part.SUFFIX``."""
    stem, suffix = _split(name)
    return f".{stem}.{secrets.token_hex(_TOKEN_BYTES)}.part{suffix}"


def is_temporary_of(candidate: str, name: str) -> bool:
    """Whether ``candidate`` is a name `temporary_name` gives the target file ``name``."""
    stem, suffix = _split(name)
    hex_digits = 2 * _TOKEN_BYTES
    pattern = rf"\.{re.escape(stem)}\.[0-9a-f]{{{hex_digits}}}\.part{re.escape(suffix)}"
    return re.fullmatch(pattern, candidate) is not None


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a new, empty temporary file beside ``path``; on success, move it onto ``path``.

    Write the file's whole contents to the yielded path inside the ``with`` block (open it for
    writing, which truncates it). When the block ends, the temporary is synced to disk and
    renamed onto ``path``; when it raises, the temporary is removed and ``path`` is untouched.

    Raises:
        OutputError: The temporary cannot be created or written (an OSError in the block), or
            cannot replace ``path`` (a missing folder, a folder in its place, a full disk ...).
    """
    target = Path(path)
    tmp = _create(target)
    try:
        yield tmp
        with tmp.open("r+b") as handle:
            os.fsync(handle.fileno())
        tmp.replace(target)
    except OSError as exc:
        _discard(tmp)
        raise _error(target, exc) from None
    except BaseException:
        _discard(tmp)
        raise
    _sync_folder(target.parent)


def write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (see `atomic_path`); return ``path``.

    Raises:
        OutputError: ``path`` cannot be written.
    """
    target = Path(path)
    with atomic_path(target) as tmp, tmp.open("wb") as handle:
        handle.write(data)
        handle.flush()
    return target


def write_text(path: str | os.PathLike[str], text: str, *, encoding: str = "utf-8") -> Path:
    """Write ``text`` to ``path`` atomically, encoded as ``encoding``; no newline translation.

    Raises:
        OutputError: ``path`` cannot be written.
    """
    return write_bytes(path, text.encode(encoding))


def make_folder(path: str | os.PathLike[str]) -> Path:
    """Create the output folder ``path`` and its parents if missing; return it.

    Raises:
        OutputError: It cannot be created (e.g. a file is in the way).
    """
    folder = Path(path)
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"output folder {str(folder)!r} is a file; accepted: a folder")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot create {str(folder)!r}: {_reason(exc)}") from None
    return folder


def remove_stale(path: str | os.PathLike[str]) -> list[Path]:
    """Remove the temporaries of the target ``path`` that an interrupted process left behind.

    Only names `temporary_name` makes for this target are touched. Best effort: a temporary
    that cannot be removed, or a folder that cannot be listed, is left as it is.

    Returns:
        The removed temporaries.
    """
    target = Path(path)
    try:
        entries = list(target.parent.iterdir())
    except OSError:
        return []
    removed = []
    for entry in entries:
        if is_temporary_of(entry.name, target.name) and entry.is_file():
            with contextlib.suppress(OSError):
                entry.unlink()
                removed.append(entry)
    return removed


def jsonable(value: Any) -> Any:
    """Return ``value`` in plain JSON types: NaN and infinities as None, numpy as Python.

    Mappings, lists and tuples are converted item by item (tuples become lists); other values
    are returned as they are.
    """
    if isinstance(value, np.ndarray | np.generic):
        value = value.tolist()
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, Mapping):
        return {key: jsonable(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [jsonable(item) for item in value]
    return value


def to_json(data: Any) -> str:
    """Return the JSON text of ``data`` (see `jsonable`): keys sorted, indented, a final newline.

    Raises:
        TypeError: ``data`` holds a value JSON has no type for.
    """
    return json.dumps(jsonable(data), indent=2, sort_keys=True, allow_nan=False) + "\n"


def json_bytes(data: Any) -> bytes:
    """Return `to_json` of ``data`` as UTF-8 bytes."""
    return to_json(data).encode("utf-8")


def _split(name: str) -> tuple[str, str]:
    suffix = Path(name).suffix
    return name[: len(name) - len(suffix)], suffix


def _create(target: Path) -> Path:
    """Create a new empty temporary for ``target`` in its folder (never an existing file)."""
    if not target.name:
        raise OutputError(f"cannot write {str(target)!r}: not a file path")
    while True:
        tmp = target.with_name(temporary_name(target.name))
        try:
            os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
        except FileExistsError:
            continue
        except OSError as exc:
            raise _error(target, exc) from None
        return tmp


def _discard(tmp: Path) -> None:
    with contextlib.suppress(OSError):
        tmp.unlink(missing_ok=True)


def _sync_folder(folder: Path) -> None:
    """Sync the folder entry of the rename to disk, where the system allows it (not Windows)."""
    with contextlib.suppress(OSError):
        handle = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(handle)
        finally:
            os.close(handle)


def _reason(exc: OSError) -> str:
    return " ".join(str(exc.strerror or exc).split())


def _error(target: Path, exc: OSError) -> OutputError:
    return OutputError(f"cannot write {str(target)!r}: {_reason(exc)}")
