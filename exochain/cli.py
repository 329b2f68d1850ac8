"""The ``exochain`` command line: ``main(argv)`` is registered in ``[project.scripts]``."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from typing import Any

from exochain.errors import ExochainError


def _parse_params(items: Sequence[str]) -> dict[str, Any]:
    params: dict[str, Any] = {}
    for item in items:
        name, sep, text = item.partition("=")
        if not sep or not name:
            raise ExochainError(f"--set {item!r}: accepted: NAME=VALUE, e.g. --set m1=12.5")
        try:
            params[name] = float(text)
        except ValueError:
            params[name] = text
    return params


def _cmd_equations(args: argparse.Namespace) -> int:
    from exochain.dynamics.closed_form import (
        closed_form,
        describe,
        format_equations,
        require_exact,
    )
    from exochain.models.loading import load_model

    chain = load_model(args.model, **_parse_params(args.set))
    form = closed_form(chain, coords=args.coords)
    print(f"# {chain.name}: equations of motion identified from Pinocchio")
    for line in describe(form).splitlines():
        print(f"# {line}")
    print(format_equations(form, latex=args.latex))
    require_exact(form)
    return 0


def _cmd_urdf(args: argparse.Namespace) -> int:
    from exochain.models.files import regenerate

    changed = regenerate(check=args.check)
    for path in changed:
        print(f"{'stale' if args.check else 'rendered'}: {path}")
    if args.check and changed:
        raise ExochainError(f"{len(changed)} rendered URDF(s) out of date; run: exochain urdf")
    if not changed:
        print("rendered URDFs are up to date")
    return 0


def _assignments(option: str, items: Sequence[str]) -> dict[str, float]:
    """``["a=1,b=2", "c=3"]`` as ``{"a": 1.0, "b": 2.0, "c": 3.0}``."""
    values: dict[str, float] = {}
    for item in (part for text in items for part in text.split(",") if part):
        name, sep, text = item.partition("=")
        try:
            values[name] = float(text)
        except ValueError:
            name = ""
        if not sep or not name:
            raise ExochainError(f"{option} {item!r}: accepted: NAME=NUMBER[,NAME=NUMBER...]")
    return values


def _cmd_run(args: argparse.Namespace) -> int:
    from exochain.forces import Relay
    from exochain.models.exoskeleton import exo_relay
    from exochain.models.limbs import mount
    from exochain.models.loading import load_model
    from exochain.models.reduction import reduce_chain
    from exochain.scenarios.run import run

    keep = [j for text in args.keep for j in text.split(",") if j]
    params = _parse_params(args.set)
    if (args.urdf is None) == (args.model is None):
        raise ExochainError("run: give either --urdf PATH (with --keep) or --model NAME")
    if args.urdf is not None:
        if not keep:
            raise ExochainError("run --urdf: --keep JOINTS is required (comma-separated)")
        options = {"base": args.base, "up": args.up, "limits": args.limits}
        posture = _assignments("--posture", args.posture)
        chain = mount(args.urdf, keep, posture=posture, **options, **params)
    else:
        chain = load_model(args.model, **params)
        if keep:
            chain = reduce_chain(chain, keep, posture=_assignments("--posture", args.posture))
    forces = []
    relay = _assignments("--relay", args.relay)
    if relay:
        forces.append(Relay(relay, coords=args.coords))
    actuators = []
    if args.exo_relay:
        gains: float | dict[str, float]
        if "=" in args.exo_relay:
            gains = _assignments("--exo-relay", [args.exo_relay])
        else:
            try:
                gains = float(args.exo_relay)
            except ValueError:
                raise ExochainError(
                    f"--exo-relay {args.exo_relay!r}: accepted: E or JOINT=E[,JOINT=E...]"
                ) from None
        actuators.append(exo_relay(chain, gains))
    pair = tuple(args.pair.split(",")) if args.pair else None
    if pair is not None and len(pair) != 2:
        raise ExochainError(f"--pair {args.pair!r}: accepted: two coordinates, A,B")
    result = run(
        chain,
        out=args.out,
        name=args.name,
        q0=_assignments("--q0", args.q0) or None,
        v0=_assignments("--v0", args.v0) or None,
        forces=forces,
        actuators=actuators,
        t_end=args.t_end,
        dt=args.dt,
        integrator=args.integrator,
        coords=args.coords,
        pair=pair,
        html=args.html,
    )
    print(f"{chain.name}: {chain.nv} DOF ({', '.join(chain.coordinate_names(args.coords))})")
    if result.pair is not None:
        mode = result.sync.mode.value if result.sync is not None else result.sync_error
        print(f"sync {result.pair[0]}, {result.pair[1]}: {mode}")
    if result.comfort is not None:
        for pair_comfort in result.comfort.pairs:
            print(
                f"comfort {pair_comfort.human}/{pair_comfort.exo}: lag "
                f"{pair_comfort.phase_lag_deg:.3g} deg, mismatch rms "
                f"{pair_comfort.mismatch_rms:.3g} rad"
            )
        print(f"exoskeleton actuators: {result.comfort.actuator_energy_j:.4g} J")
    for kind, path in result.files.items():
        print(f"wrote {kind}: {path}")
    return 0


def _run_parser(commands: Any) -> None:
    run = commands.add_parser(
        "run",
        help="simulate and analyse a limb URDF mounted on a base, or any model",
        description="Simulate a chain and write NAME.json (summary, sync, comfort), NAME.npz "
        "(trajectory) and NAME.png (figure) into --out.",
    )
    source = run.add_argument_group("model")
    source.add_argument("--urdf", help="a limb URDF (e.g. example-robot-data's human.urdf)")
    source.add_argument("--model", help="instead: model1 ... exo_strapped, or a .urdf.xacro path")
    source.add_argument(
        "--keep", action="append", default=[], metavar="JOINTS", help="joints kept, comma-separated"
    )
    source.add_argument("--base", choices=("slider", "planar", "fixed"), default="slider")
    source.add_argument("--up", default="auto", help="the limb's up axis: auto, x, y, z, -x ...")
    source.add_argument("--limits", choices=("free", "urdf"), default="free")
    source.add_argument(
        "--posture", action="append", default=[], metavar="J=V", help="a locked joint's value"
    )
    source.add_argument(
        "--set", action="append", default=[], metavar="NAME=VALUE", help="a model/base parameter"
    )
    sim = run.add_argument_group("simulation")
    sim.add_argument("--relay", action="append", default=[], metavar="C=E", help="relay gains")
    sim.add_argument("--exo-relay", metavar="E|J=E,...", help="the exoskeleton's relay gains")
    sim.add_argument("--q0", action="append", default=[], metavar="C=V", help="initial value")
    sim.add_argument("--v0", action="append", default=[], metavar="C=V", help="initial rate")
    sim.add_argument("--t-end", type=float, default=10.0, help="duration, s")
    sim.add_argument("--dt", type=float, default=1e-3, help="time step, s")
    sim.add_argument("--integrator", default="semi-implicit")
    sim.add_argument("--coords", choices=("paper", "joint"), default="paper")
    sim.add_argument("--pair", metavar="A,B", help="the two coordinates whose sync is measured")
    output = run.add_argument_group("output")
    output.add_argument("--out", required=True, help="output folder")
    output.add_argument("--name", help="file stem (default: the chain's name)")
    output.add_argument("--html", action="store_true", help="also write the HTML playback")
    run.set_defaults(run=_cmd_run)


def _names(text: str | None) -> list[str] | None:
    if text is None:
        return None
    names = [name.strip() for name in text.split(",") if name.strip()]
    if not names:
        raise ExochainError(f"--only {text!r}: accepted: scenario names, e.g. --only fig2,fig3")
    return names


def _cmd_reproduce(args: argparse.Namespace) -> int:
    import time

    from exochain.scenarios.reproduce import format_table, reproduce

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


def _cmd_sweep(args: argparse.Namespace) -> int:
    from exochain.scenarios.scenario import load_scenario
    from exochain.scenarios.sweep import parse_axis, sweep
    from exochain.scenarios.sweep_files import save

    scenario = load_scenario(args.scenario)
    x = parse_axis(scenario, args.x)
    y = None if args.y is None else parse_axis(scenario, args.y)
    result = sweep(
        scenario,
        x,
        y,
        t_end=args.t_end,
        dt=args.dt,
        integrator=args.integrator,
        threads=args.threads,
    )
    paths = save(result, args.out)
    counts = ", ".join(f"{mode}: {n}" for mode, n in result.counts().items())
    print(f"{scenario.name}: {result.modes.size} runs; {counts}")
    for path in paths.values():
        print(f"wrote {path}")
    return 0


def _cmd_play(args: argparse.Namespace) -> int:
    from pathlib import Path

    from exochain.output import playback, server

    source = str(args.source)
    if source.endswith(".npz"):
        from exochain.scenarios.reproduce import read_npz

        chain, traj = read_npz(source)
        name = Path(source).stem
    else:
        from exochain.scenarios.scenario_run import run_scenario

        run = run_scenario(source)
        chain, traj, name = run.chain, run.trajectory, run.scenario.name
    if args.serve:
        server.serve(
            chain, traj, port=args.port, fps=args.fps, speed=args.speed, open_browser=args.open
        )
        return 0
    path = playback.to_html(
        chain, traj, args.html or f"{name}.html", fps=args.fps, speed=args.speed
    )
    print(f"wrote {path}")
    return 0


def _figure_parsers(commands: Any) -> None:
    """The ``reproduce``, ``sweep`` and ``play`` commands (the paper's figures)."""
    reproduce = commands.add_parser(
        "reproduce", help="reproduce the paper's figures: figures, data, playbacks and a table"
    )
    reproduce.add_argument(
        "--out", default="exochain-output", metavar="DIR", help="output folder (./exochain-output)"
    )
    reproduce.add_argument("--only", metavar="NAMES", help="comma-separated, e.g. fig2,fig3")
    reproduce.add_argument("--no-html", action="store_true", help="skip the HTML playbacks")
    reproduce.add_argument("--fps", type=float, default=20.0, help="playback frame rate (20)")
    reproduce.add_argument(
        "--check", action="store_true", help="exit 1 if a figure disagrees with the paper's claim"
    )
    reproduce.set_defaults(run=_cmd_reproduce)

    sweep = commands.add_parser(
        "sweep", help="map the final synchronization mode over a grid of parameters"
    )
    sweep.add_argument("scenario", help="a scenario name (fig3) or a .toml path")
    sweep.add_argument(
        "--x",
        required=True,
        metavar="NAME=START:STOP:NUM[:log]",
        help="first axis, e.g. c_x=10:10000:13:log, phi1=-0.3:0.3:13 or E1+E2=0.2,0.5",
    )
    sweep.add_argument("--y", metavar="NAME=START:STOP:NUM[:log]", help="second axis")
    sweep.add_argument("--out", default="exochain-output", metavar="DIR")
    sweep.add_argument("--t-end", type=float, help="duration of each run, s (the scenario's)")
    sweep.add_argument("--dt", type=float, default=2e-3, help="time step, s (0.002)")
    sweep.add_argument(
        "--integrator",
        default="semi-implicit",
        choices=("semi-implicit", "implicit-damping", "rk4"),
    )
    sweep.add_argument("--threads", type=int, default=1, help="simulate_batch threads (1)")
    sweep.set_defaults(run=_cmd_sweep)

    play = commands.add_parser("play", help="play a scenario or a reproduced .npz in a browser")
    play.add_argument("source", help="a scenario name, a .toml path, or a NAME.npz of reproduce")
    where = play.add_mutually_exclusive_group()
    where.add_argument("--html", metavar="OUT.html", help="write a page (default: ./NAME.html)")
    where.add_argument("--serve", action="store_true", help="serve on localhost until Ctrl-C")
    play.add_argument("--fps", type=float, default=30.0, help="frame rate (30)")
    play.add_argument("--speed", type=float, default=1.0, help="simulation seconds per second")
    play.add_argument("--port", type=int, help="web port of --serve (default: the first free)")
    play.add_argument("--open", action="store_true", help="open a browser (with --serve)")
    play.set_defaults(run=_cmd_play)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="exochain",
        description="Dynamics and synchronization of human-plus-exoskeleton kinematic chains.",
    )
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    equations = commands.add_parser(
        "equations", help="print the closed-form equations of motion of a planar chain"
    )
    equations.add_argument("model", help="model1, model2, model3, or a .urdf/.urdf.xacro path")
    equations.add_argument("--coords", choices=("paper", "joint"), default="paper")
    equations.add_argument("--latex", action="store_true", help="print LaTeX (aligned)")
    equations.add_argument(
        "--set", action="append", default=[], metavar="NAME=VALUE", help="a model parameter"
    )
    equations.set_defaults(run=_cmd_equations)

    urdf = commands.add_parser("urdf", help="render the builtin models' URDFs from their xacro")
    urdf.add_argument("--check", action="store_true", help="only check that they are current")
    urdf.set_defaults(run=_cmd_urdf)
    _run_parser(commands)
    _figure_parsers(commands)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code (0 on success, 1 on a handled error)."""
    args = _parser().parse_args(argv)
    run: Callable[[argparse.Namespace], int] = args.run
    try:
        return run(args)
    except ExochainError as exc:
        print(f"exochain: error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("exochain: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
