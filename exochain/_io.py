"""Output files: atomic, inside their folder, stale temporaries removed; JSON without NaN.

Every file exochain writes goes through `atomic_path`, directly (for libraries that write the
file themselves: ``np.savez_compressed``, matplotlib's ``savefig``) or through `write_bytes`,
`write_text` and `write_files`. The data goes to a new temporary file in the target's folder,
named ``.STEM.<12 hex digits>.part.SUFFIX`` (``run.npz``: ``.run.3fa2c1d04b7e.part.npz``; the
target's suffix stays last, as libraries that choose the format by the suffix or append one
need), is flushed to disk (``os.fsync``) and renamed onto the target (``os.replace``, which
replaces a symbolic link in the target's place instead of writing through it). A reader sees
the old file or the new one, never a part of one. On any failure, Ctrl-C included, the
temporary is removed and the target left as it was; a failure of the operating system raises
`OutputError`, one line naming the path and the reason.

A writer holds an advisory lock (``flock``) on its temporary until the rename, and every write
first removes the temporaries of its target that nobody holds (`remove_stale`): those a killed
process left behind. Writers of one target in other processes keep theirs. Where the system has
no ``flock`` (Windows), a temporary counts as stale an hour after it was last written.

`write_files` writes the files of one command's result into its output folder together: each
to its temporary first, then all renamed in the order given (the summary last), so a failure
before the renames leaves the old files, and the summary is never newer than the rest.
`output_path` is the check every such file passes: a plain name (`safe_name`: letters, digits,
``-_.``, no separator, not starting with a dot) that resolves inside the folder, no symbolic
link in its place.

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
import stat
import sys
import time
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from exochain.errors import OutputError

if sys.platform != "win32":
    import fcntl

_TOKEN_BYTES = 6  # a temporary's random part: 12 hex digits
MAX_NAME = 128  # characters of a file name exochain makes (its temporary stays under 255)
_NAME = re.compile(r"[A-Za-z0-9_-][A-Za-z0-9._-]*")
_STALE_AGE = 3600.0  # s, without flock: a temporary this old is taken for a dead writer's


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


def safe_name(name: object, *, what: str = "file name", hint: str = "") -> str:
    """Return ``name`` if it is a plain file name exochain may write; else raise.

    Accepted: 1 to `MAX_NAME` ASCII letters, digits, ``-``, ``_`` and ``.``, not starting with
    ``.`` (so no path separator, no ``.`` or ``..``, no hidden file, no NUL or newline).

    Raises:
        OutputError: Any other name; the message says ``what`` it is, then ``hint``.
    """
    if not (isinstance(name, str) and len(name) <= MAX_NAME and _NAME.fullmatch(name)):
        raise OutputError(
            f"{what} {name!r}: accepted as a file name: 1 to {MAX_NAME} letters, digits, '-', "
            f"'_' and '.' (not first){hint}"
        )
    return name


def output_path(folder: str | os.PathLike[str], name: str) -> Path:
    """Return ``folder / name`` after checking that writing it stays inside ``folder``.

    Raises:
        OutputError: ``name`` is not a `safe_name`, or a symbolic link (to anywhere) is in its
            place, or it resolves outside ``folder``.
    """
    base = Path(folder)
    target = base / safe_name(name)
    if target.is_symlink():
        raise OutputError(
            f"cannot write {str(target)!r}: a symbolic link is in its place; accepted: a "
            "regular file or none"
        )
    try:
        inside = target.resolve().parent == base.resolve()
    except (OSError, RuntimeError) as exc:  # RuntimeError: a symlink loop above it
        raise OutputError(f"cannot write {str(target)!r}: {exc}") from None
    if not inside:
        raise OutputError(f"cannot write {str(target)!r}: it resolves outside {str(base)!r}")
    return target


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a new, empty temporary file beside ``path``; on success, move it onto ``path``.

    Write the file's whole contents to the yielded path inside the ``with`` block (open it for
    writing, which truncates it). When the block ends, the temporary is synced to disk and
    renamed onto ``path``; when it raises, the temporary is removed and ``path`` is untouched.
    The stale temporaries of ``path`` (`remove_stale`) are removed first.

    Raises:
        OutputError: The temporary cannot be created or written (an OSError in the block), or
            cannot replace ``path`` (a missing folder, a folder in its place, a full disk ...).
    """
    target = Path(path)
    remove_stale(target)
    temporary = _Temporary(target)
    try:
        yield temporary.path
        temporary.sync()
        temporary.path.replace(target)
    except OSError as exc:
        temporary.discard()
        raise _error(target, exc) from None
    except BaseException:
        temporary.discard()
        raise
    finally:
        temporary.release()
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


def write_files(folder: str | os.PathLike[str], files: Mapping[str, bytes]) -> dict[str, Path]:
    """Write the files ``{name: data}`` into ``folder`` together, the last one last.

    Every name is checked (`output_path`) and every file written and synced to its own
    temporary before the first rename; then the temporaries are renamed in the order of
    ``files``. A failure (or Ctrl-C) before the renames leaves every target as it was; a kill
    during them can leave the first ones new and the rest old, never a part of a file; put the
    file that lists the others (the summary) last.

    Returns:
        The written paths, by name.

    Raises:
        OutputError: A bad name, or a file that cannot be written.
    """
    targets = {name: output_path(folder, name) for name in files}
    staged: list[tuple[_Temporary, Path]] = []
    target = Path(folder)
    try:
        for name, data in files.items():
            target = targets[name]
            remove_stale(target)
            staged.append((_Temporary(target), target))
            staged[-1][0].write(data)
        for temporary, target in staged:
            temporary.path.replace(target)
    except OSError as exc:
        for temporary, _ in staged:
            temporary.discard()
        raise _error(target, exc) from None
    except BaseException:
        for temporary, _ in staged:
            temporary.discard()
        raise
    finally:
        for temporary, _ in staged:
            temporary.release()
    _sync_folder(Path(folder))
    return targets


def make_folder(path: str | os.PathLike[str]) -> Path:
    """Create the output folder ``path`` and its parents if missing; return it.

    Raises:
        OutputError: It cannot be created (e.g. a file is in the way).
    """
    folder = Path(path)
    if folder.exists() and not folder.is_dir():
        raise OutputError(
            f"output folder {str(folder)!r} is a file; accepted: a folder (existing or new)"
        )
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot create {str(folder)!r}: {_reason(exc)}") from None
    return folder


def remove_stale(path: str | os.PathLike[str]) -> list[Path]:
    """Remove the temporaries of the target ``path`` that an interrupted process left behind.

    Only names `temporary_name` makes for this target are touched, and only regular files no
    writer holds locked (a live writer's temporary, in this process or another, is kept).
    Best effort: a temporary that cannot be removed, or a folder that cannot be listed, is
    left as it is.

    Returns:
        The removed temporaries.
    """
    target = Path(path)
    try:
        entries = list(target.parent.iterdir())
    except OSError:
        return []
    return [e for e in entries if is_temporary_of(e.name, target.name) and _remove_if_stale(e)]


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


class _Temporary:
    """A new temporary file beside ``target``, locked by this process until `release`."""

    def __init__(self, target: Path) -> None:
        if not target.name:
            raise OutputError(f"cannot write {str(target)!r}: not a file path")
        while True:
            path = target.with_name(temporary_name(target.name))
            try:
                fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
            except FileExistsError:
                continue
            except OSError as exc:
                raise _error(target, exc) from None
            if sys.platform == "win32":  # no flock; an open file could not be renamed
                os.close(fd)
                self.path, self._fd = path, -1
                return
            if _lock(fd) is not False and _same_file(fd, path):
                self.path, self._fd = path, fd
                return
            os.close(fd)  # another process's `remove_stale` took it first: a new name

    def write(self, data: bytes) -> None:
        with self.path.open("wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())

    def sync(self) -> None:
        with self.path.open("r+b") as handle:
            os.fsync(handle.fileno())

    def discard(self) -> None:
        with contextlib.suppress(OSError):
            self.path.unlink(missing_ok=True)

    def release(self) -> None:
        if self._fd >= 0:
            os.close(self._fd)
            self._fd = -1


def _lock(fd: int) -> bool | None:
    """Lock ``fd`` exclusively if nobody holds it: True, False if held, None if unsupported."""
    if sys.platform == "win32":
        return None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        return False
    except OSError:  # e.g. ENOLCK on a file system without locks
        return None
    return True


def _same_file(fd: int, path: Path) -> bool:
    try:
        mine, there = os.fstat(fd), os.lstat(path)
    except OSError:
        return False
    return (mine.st_dev, mine.st_ino) == (there.st_dev, there.st_ino)


def _remove_if_stale(entry: Path) -> bool:
    """Remove the temporary ``entry`` if it is a regular file that no writer holds."""
    flags = os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0)
    try:
        fd = os.open(entry, flags)
    except OSError:
        return False
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            return False
        locked = _lock(fd)
        if locked is False or (locked is None and time.time() - info.st_mtime < _STALE_AGE):
            return False
        if not _same_file(fd, entry):
            return False
        entry.unlink()
    except OSError:
        return False
    finally:
        os.close(fd)
    return True


def _split(name: str) -> tuple[str, str]:
    suffix = Path(name).suffix
    return name[: len(name) - len(suffix)], suffix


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
