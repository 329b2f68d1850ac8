"""``exochain export``: a trajectory ``.npz`` as an OpenSim motion file (``.sto``, ``.mot``) or CSV.

The ``.npz`` is read as data (`exochain.simulation.trajectory.read_trajectory`): its chain,
rebuilt from the URDF text it carries, says which coordinates are angles (written in degrees)
and which translations (metres).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from exochain.errors import ParameterError
from exochain.simulation.motion_file import FORMATS
from exochain.simulation.trajectory import read_trajectory

NAME = "export"
HELP = "write a trajectory .npz (of run or reproduce) as an OpenSim .sto/.mot or a .csv"
DESCRIPTION: str | None = (
    "Write the coordinates of a run over time in OpenSim's storage format (a header with "
    "inDegrees=yes, a time column in s, angles in degrees, translations in metres; .mot is "
    "the same format) or the same columns as CSV."
)
EXAMPLES: tuple[str, ...] = (
    "exochain export exochain-output/fig2.npz --format sto",
    "exochain export runs/model1.npz --format csv --coords paper --out model1-paper.csv",
)


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the source, ``--format``, ``--coords`` and ``--out``."""
    parser.add_argument("run", metavar="RUN.npz", help="a NAME.npz of exochain run or reproduce")
    parser.add_argument("--format", choices=FORMATS, default="sto", help="the file format")
    parser.add_argument(
        "--coords",
        choices=("joint", "paper"),
        default="joint",
        help="joint coordinates (OpenSim's) or the paper's absolute angles",
    )
    parser.add_argument(
        "--out", metavar="FILE", help="the file (default: RUN with the format's suffix)"
    )


def handle(args: argparse.Namespace) -> int:
    """Read the run, write its motion file."""
    source = Path(args.run)
    if source.suffix != ".npz":
        raise ParameterError(
            f"export {str(source)!r}: accepted: a .npz of exochain run or reproduce"
        )
    target = Path(args.out) if args.out else source.with_suffix(f".{args.format}")
    if target.suffix != f".{args.format}":
        raise ParameterError(f"--out {str(target)!r}: accepted: a path ending in .{args.format}")
    chain, traj = read_trajectory(source)
    if traj.batch_size is not None:
        raise ParameterError(f"export {str(source)!r}: a batch; accepted: a single run")
    path = traj.to_sto(target, chain=chain, coords=args.coords, name=source.stem)
    print(f"wrote {path}")
    return 0
