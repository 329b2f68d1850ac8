"""``exochain sweep``: the final synchronization mode over a grid of one or two parameters."""

from __future__ import annotations

import argparse

from exochain.scenarios import sweep, sweep_files
from exochain.scenarios.reproduce import DEFAULT_OUT
from exochain.scenarios.scenario import load_scenario
from exochain.simulation import INTEGRATORS

NAME = "sweep"
HELP = "map the final synchronization mode over a grid of parameters"
DESCRIPTION: str | None = None
EXAMPLES: tuple[str, ...] = (
    "exochain sweep fig3 --x c_x=10:10000:13:log --y k0=0.3:300:13:log",
    "exochain sweep fig8 --x phi2=-0.3:0.3:9 --y phi4=-0.3:0.3:9 --t-end 30",
)


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the scenario, the axes and the run options."""
    parser.add_argument("scenario", help="a scenario name (fig3) or a .toml path")
    parser.add_argument(
        "--x",
        required=True,
        metavar="NAME=START:STOP:NUM[:log]",
        help="first axis, e.g. c_x=10:10000:13:log, phi1=-0.3:0.3:13 or E1+E2=0.2,0.5",
    )
    parser.add_argument(
        "--y", metavar="NAME=START:STOP:NUM[:log]", help="second axis (default: none, a line)"
    )
    parser.add_argument("--out", default=DEFAULT_OUT, metavar="DIR", help="output folder")
    parser.add_argument(
        "--t-end", type=float, help="duration of each run, s (default: the scenario's)"
    )
    parser.add_argument("--dt", type=float, default=2e-3, help="time step, s")
    parser.add_argument(
        "--integrator", default="semi-implicit", choices=INTEGRATORS, help="the time stepper"
    )
    parser.add_argument("--threads", type=int, default=1, help="simulate_batch threads")


def handle(args: argparse.Namespace) -> int:
    """Sweep, save the heatmap and the grid, print the counts per mode and the files."""
    scenario = load_scenario(args.scenario)
    x = sweep.parse_axis(scenario, args.x)
    y = None if args.y is None else sweep.parse_axis(scenario, args.y)
    result = sweep.sweep(
        scenario,
        x,
        y,
        t_end=args.t_end,
        dt=args.dt,
        integrator=args.integrator,
        threads=args.threads,
    )
    paths = sweep_files.save(result, args.out)
    counts = ", ".join(f"{mode}: {n}" for mode, n in result.counts().items())
    print(f"{scenario.name}: {result.modes.size} runs; {counts}")
    for path in paths.values():
        print(f"wrote {path}")
    return 0
