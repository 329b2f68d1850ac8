"""Hostile and careless CLI arguments: every one a one-line error, no traceback, no stray file."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.hostile.harness import Case, run_hostile

CASES = {
    "unknown model": Case(["run", "--model", "model9", "--out", "{out}"], "model9"),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_cli_arguments(name: str, tmp_path: Path) -> None:
    run_hostile(CASES[name], tmp_path)
