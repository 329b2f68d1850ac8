"""``exochain reproduce``: the paper's figures, their data, playbacks and the table."""

from __future__ import annotations

import argparse
import sys
import time

from exochain.errors import ExochainError
from exochain.scenarios.reproduce import DEFAULT_OUT, format_table, reproduce

NAME = "reproduce"
HELP = "reproduce the paper's figures: figures, data, playbacks and a table"
DESCRIPTION: str | None = None
EXAMPLES: tuple[str, ...] = (
    "exochain reproduce",
    "exochain reproduce --only fig2,fig3 --no-html --out figs",
)


def configure(parser: argparse.ArgumentParser) -> None:
    """Add ``--out``, ``--only``, ``--no-html``, ``--fps`` and ``--check``."""
    parser.add_argument("--out", default=DEFAULT_OUT, metavar="DIR", help="output folder")
    parser.add_argument(
        "--only",
        metavar="NAMES",
        help="scenarios to run, comma-separated, e.g. fig2,fig3 (default: all)",
    )
    parser.add_argument("--no-html", action="store_true", help="skip the HTML playbacks")
    parser.add_argument("--fps", type=float, default=20.0, help="playback frame rate, frames per s")
    parser.add_argument(
        "--check", action="store_true", help="exit 1 if a figure disagrees with the paper's claim"
    )


def handle(args: argparse.Namespace) -> int:
    """Reproduce, print the table (stdout) and the agreement (stderr); ``--check`` it."""
    start = time.perf_counter()
    rows = reproduce(args.out, only=_names(args.only), html=not args.no_html, fps=args.fps)
    print(format_table(rows))
    seconds = time.perf_counter() - start
    agree = sum(row.agrees for row in rows)
    print(
        f"{agree} of {len(rows)} figures agree with the paper's claim; "
        f"wrote {args.out} in {seconds:.1f} s",
        file=sys.stderr,
    )
    if args.check and agree < len(rows):
        names = ", ".join(row.figure for row in rows if not row.agrees)
        raise ExochainError(f"measured mode or checks disagree with the claim: {names}")
    return 0


def _names(text: str | None) -> list[str] | None:
    if text is None:
        return None
    names = [name.strip() for name in text.split(",") if name.strip()]
    if not names:
        raise ExochainError(f"--only {text!r}: accepted: scenario names, e.g. --only fig2,fig3")
    return names
