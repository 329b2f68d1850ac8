"""``exochain urdf``: render the builtin models' URDFs from their xacro, or check them."""

from __future__ import annotations

import argparse

from exochain.errors import ExochainError
from exochain.models.files import regenerate

NAME = "urdf"
HELP = "render the builtin models' URDFs from their xacro"
DESCRIPTION: str | None = None
EXAMPLES: tuple[str, ...] = ("exochain urdf", "exochain urdf --check")


def configure(parser: argparse.ArgumentParser) -> None:
    """Add ``--check``."""
    parser.add_argument("--check", action="store_true", help="only check that they are current")


def handle(args: argparse.Namespace) -> int:
    """Render (or check) the URDFs and list those that changed (or are stale)."""
    changed = regenerate(check=args.check)
    for path in changed:
        print(f"{'stale' if args.check else 'rendered'}: {path}")
    if args.check and changed:
        raise ExochainError(f"{len(changed)} rendered URDF(s) out of date; run: exochain urdf")
    if not changed:
        print("rendered URDFs are up to date")
    return 0
