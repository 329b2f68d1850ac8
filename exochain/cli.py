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
    from exochain.equations import closed_form, describe, format_equations, require_exact
    from exochain.loading import load_model

    chain = load_model(args.model, **_parse_params(args.set))
    form = closed_form(chain, coords=args.coords)
    print(f"# {chain.name}: equations of motion identified from Pinocchio")
    for line in describe(form).splitlines():
        print(f"# {line}")
    print(format_equations(form, latex=args.latex))
    require_exact(form)
    return 0


def _cmd_urdf(args: argparse.Namespace) -> int:
    from exochain.model_files import regenerate

    changed = regenerate(check=args.check)
    for path in changed:
        print(f"{'stale' if args.check else 'rendered'}: {path}")
    if args.check and changed:
        raise ExochainError(f"{len(changed)} rendered URDF(s) out of date; run: exochain urdf")
    if not changed:
        print("rendered URDFs are up to date")
    return 0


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
