"""Limits on the work exochain accepts: estimates checked before anything large is allocated.

The memory limit is half the machine's physical memory unless the environment variable
``EXOCHAIN_MEMORY_LIMIT`` sets it (bytes, or a number with a ``K``, ``M``, ``G`` suffix).
"""

from __future__ import annotations

import os

from exochain.errors import LimitError, ParameterError

_SUFFIXES = {"": 1, "K": 2**10, "M": 2**20, "G": 2**30, "T": 2**40}


def physical_memory() -> int:
    """Return the machine's physical memory, bytes (0 if the platform does not say)."""
    try:
        return int(os.sysconf("SC_PHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return 0


def memory_limit() -> int:
    """Return the most memory one piece of work may take, bytes."""
    text = os.environ.get("EXOCHAIN_MEMORY_LIMIT", "").strip().upper().removesuffix("B")
    if not text:
        return physical_memory() // 2 or 8 * 2**30
    number, suffix = (text[:-1], text[-1]) if text[-1] in _SUFFIXES else (text, "")
    try:
        value = float(number) * _SUFFIXES[suffix]
    except ValueError:
        value = -1.0
    if not value > 0:
        raise ParameterError(
            f"EXOCHAIN_MEMORY_LIMIT={os.environ['EXOCHAIN_MEMORY_LIMIT']!r}: accepted: bytes, "
            "or a number with K, M, G or T (e.g. 4G)"
        )
    return int(value)


def format_bytes(count: float) -> str:
    """Return ``count`` bytes as a short text (``"2.4 GB"``)."""
    for unit in ("B", "kB", "MB", "GB", "TB"):
        if abs(count) < 1000 or unit == "TB":
            return f"{count:.3g} {unit}"
        count /= 1000
    raise AssertionError("unreachable")


def check_memory(estimate: float, *, what: str, remedy: str) -> None:
    """Refuse ``what`` if its ``estimate`` (bytes) is over `memory_limit`.

    Raises:
        LimitError: Naming the estimate, the limit and ``remedy``.
    """
    limit = memory_limit()
    if estimate > limit:
        raise LimitError(
            f"{what} needs about {format_bytes(estimate)}, over the limit of "
            f"{format_bytes(limit)} (EXOCHAIN_MEMORY_LIMIT; default half the memory): {remedy}"
        )
