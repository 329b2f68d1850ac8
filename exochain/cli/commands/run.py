"""``exochain run``: simulate and analyse a limb URDF mounted on a base, or any model."""

from __future__ import annotations

import argparse

from exochain.chain import Chain
from exochain.cli import assist
from exochain.cli.options import TRUST_HELP, assignments, parse_params
from exochain.errors import ExochainError
from exochain.forces import Force, Relay, exo_relay
from exochain.models.limbs import mount
from exochain.models.loading import load_model
from exochain.models.reduction import reduce_chain
from exochain.scenarios.run import RunResult, run
from exochain.simulation import INTEGRATORS

NAME = "run"
HELP = "simulate and analyse a limb URDF mounted on a base, or any model"
DESCRIPTION: str | None = (
    "Simulate a chain and write NAME.json (summary, sync, comfort), NAME.npz "
    "(trajectory) and NAME.png (figure) into --out."
)


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the model, simulation and output options."""
    source = parser.add_argument_group("model")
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
    source.add_argument("--trust-xacro", action="store_true", help=TRUST_HELP)
    sim = parser.add_argument_group("simulation")
    sim.add_argument("--relay", action="append", default=[], metavar="C=E", help="relay gains")
    sim.add_argument("--exo-relay", metavar="E|J=E,...", help="the exoskeleton's relay gains")
    sim.add_argument("--q0", action="append", default=[], metavar="C=V", help="initial value")
    sim.add_argument("--v0", action="append", default=[], metavar="C=V", help="initial rate")
    sim.add_argument("--t-end", type=float, help="duration, s (default 10; with --controller 30)")
    sim.add_argument("--dt", type=float, help="time step, s (default 1e-3; with --controller 2e-3)")
    sim.add_argument("--integrator", default="semi-implicit", choices=INTEGRATORS)
    sim.add_argument("--coords", choices=("paper", "joint"), default="paper")
    sim.add_argument("--pair", metavar="A,B", help="the two coordinates whose sync is measured")
    output = parser.add_argument_group("output")
    output.add_argument("--out", required=True, help="output folder")
    output.add_argument("--name", help="file stem (default: the chain's name)")
    output.add_argument("--html", action="store_true", help="also write the HTML playback")
    assist.configure(parser)


def handle(args: argparse.Namespace) -> int:
    """Build the chain and its forces, `run` it and print the summary and the files."""
    if assist.wanted(args):
        given = args.model is not None or args.urdf is not None
        return assist.handle(args, _chain(args) if given else None)
    chain = _chain(args)
    forces: list[Force] = []
    relay = assignments("--relay", args.relay)
    if relay:
        forces.append(Relay(relay, coords=args.coords))
    actuators = _actuators(args, chain)
    pair = tuple(args.pair.split(",")) if args.pair else None
    if pair is not None and len(pair) != 2:
        raise ExochainError(f"--pair {args.pair!r}: accepted: two coordinates, A,B")
    result = run(
        chain,
        out=args.out,
        name=args.name,
        q0=assignments("--q0", args.q0) or None,
        v0=assignments("--v0", args.v0) or None,
        forces=forces,
        actuators=actuators,
        t_end=10.0 if args.t_end is None else args.t_end,
        dt=1e-3 if args.dt is None else args.dt,
        integrator=args.integrator,
        coords=args.coords,
        pair=pair,
        html=args.html,
    )
    _report(chain, result, args.coords)
    return 0


def _chain(args: argparse.Namespace) -> Chain:
    """The mounted ``--urdf`` limb, or the ``--model`` (reduced to ``--keep`` if given)."""
    keep = [j for text in args.keep for j in text.split(",") if j]
    params = parse_params(args.set)
    if (args.urdf is None) == (args.model is None):
        raise ExochainError("run: give either --urdf PATH (with --keep) or --model NAME")
    if args.urdf is not None:
        if not keep:
            raise ExochainError("run --urdf: --keep JOINTS is required (comma-separated)")
        options = {"base": args.base, "up": args.up, "limits": args.limits}
        posture = assignments("--posture", args.posture)
        trusted = args.trust_xacro
        return mount(args.urdf, keep, posture=posture, trusted=trusted, **options, **params)
    chain = load_model(args.model, trusted=args.trust_xacro, **params)
    if keep:
        chain = reduce_chain(chain, keep, posture=assignments("--posture", args.posture))
    return chain


def _actuators(args: argparse.Namespace, chain: Chain) -> list[Force]:
    """The exoskeleton's relay of ``--exo-relay``: one gain for all its joints, or by joint."""
    if not args.exo_relay:
        return []
    gains: float | dict[str, float]
    if "=" in args.exo_relay:
        gains = assignments("--exo-relay", [args.exo_relay])
    else:
        try:
            gains = float(args.exo_relay)
        except ValueError:
            raise ExochainError(
                f"--exo-relay {args.exo_relay!r}: accepted: E or JOINT=E[,JOINT=E...]"
            ) from None
    return [exo_relay(chain, gains)]


def _report(chain: Chain, result: RunResult, coords: str) -> None:
    print(f"{chain.name}: {chain.nv} DOF ({', '.join(chain.coordinate_names(coords))})")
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
