"""``exochain play``: play a scenario or a trajectory ``.npz`` in a browser (a page or a server).

An ``.npz`` is read as data (`exochain.simulation.trajectory.read_trajectory`): its chain is
rebuilt from the URDF text it carries, nothing it names is loaded or run.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from exochain._io import output_path
from exochain.output import playback, server
from exochain.scenarios.scenario_run import run_scenario
from exochain.simulation.trajectory import read_trajectory

NAME = "play"
HELP = "play a scenario or a trajectory .npz (of reproduce or run) in a browser"
DESCRIPTION: str | None = None
EXAMPLES: tuple[str, ...] = (
    "exochain play fig3 --html fig3.html",
    "exochain play exochain-output/fig2.npz --serve --open",
)


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the source, ``--html`` or ``--serve``, and the playback options."""
    parser.add_argument(
        "source", help="a scenario name, a .toml path, or a NAME.npz of reproduce or run"
    )
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--html", metavar="OUT.html", help="write a page (default: ./NAME.html)")
    where.add_argument("--serve", action="store_true", help="serve on localhost until Ctrl-C")
    parser.add_argument("--fps", type=float, default=30.0, help="frame rate, frames per s")
    parser.add_argument(
        "--speed", type=float, default=1.0, help="simulated seconds per wall-clock second"
    )
    parser.add_argument("--port", type=int, help="web port of --serve (default: the first free)")
    parser.add_argument("--open", action="store_true", help="open a browser (with --serve)")


def handle(args: argparse.Namespace) -> int:
    """Read the ``.npz`` or run the scenario; write its page or serve it."""
    source = str(args.source)
    if source.endswith(".npz"):
        chain, traj = read_trajectory(source)
        name = Path(source).stem
    else:
        run = run_scenario(source)
        chain, traj, name = run.chain, run.trajectory, run.scenario.name
    if args.serve:
        server.serve(
            chain, traj, port=args.port, fps=args.fps, speed=args.speed, open_browser=args.open
        )
        return 0
    target = args.html or output_path(".", f"{name}.html")  # the default: a plain name, here
    path = playback.to_html(chain, traj, target, fps=args.fps, speed=args.speed)
    print(f"wrote {path}")
    return 0
