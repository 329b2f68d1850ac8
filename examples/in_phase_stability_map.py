"""Where in-phase synchronization is stable for model 1: the final mode over (c_x, k0).

Every run starts from Fig. 3's state (both legs on the same side, about 20 deg apart) with
Fig. 3's legs and relays; the base spring c_x and base damper k0 vary on a log grid. The script
writes the heatmap, the grid (.npz, .csv) and prints, per c_x, the largest k0 up to which the
legs end in phase (every smaller k0 of the grid too) and the smallest k0 that ends in opposite
phase.

    python examples/in_phase_stability_map.py [--out DIR] [--n 13] [--t-end 60]

The same map from the command line: ``exochain sweep fig3 --x c_x=10:10000:13:log
--y k0=0.3:300:13:log``.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from exochain.scenarios.scenario import load_scenario
from exochain.scenarios.sweep import SweepResult, parse_axis, sweep
from exochain.scenarios.sweep_files import save


def boundary(result: SweepResult) -> list[tuple[float, float | None, float | None]]:
    """Per c_x: (c_x, largest k0 keeping in-phase from the bottom, smallest anti-phase k0)."""
    assert result.y is not None
    rows = []
    for ix, c_x in enumerate(result.x.values):
        column = list(result.modes[:, ix])
        held = None
        for k0, mode in zip(result.y.values, column, strict=True):
            if mode != "in-phase":
                break
            held = k0
        anti = next(
            (k0 for k0, m in zip(result.y.values, column, strict=True) if m == "anti-phase"), None
        )
        rows.append((c_x, held, anti))
    return rows


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="exochain-output", help="output folder")
    parser.add_argument("--n", type=int, default=13, help="grid points per axis")
    parser.add_argument("--t-end", type=float, default=60.0, help="duration of each run, s")
    args = parser.parse_args(argv)

    scenario = load_scenario("fig3")
    c_x = parse_axis(scenario, f"c_x=10:10000:{args.n}:log")
    k0 = parse_axis(scenario, f"k0=0.3:300:{args.n}:log")
    result = sweep(scenario, c_x, k0, t_end=args.t_end)
    paths = save(result, args.out)

    print(f"model1, Fig. 3's start, {args.t_end:g} s runs: {result.counts()}")
    print("c_x (N/m) | in-phase up to k0 (N s/m) | anti-phase from k0 (N s/m)")
    for value, held, anti in boundary(result):
        held_text = "-" if held is None else f"{held:.3g}"
        anti_text = "-" if anti is None else f"{anti:.3g}"
        print(f"{value:9.4g} | {held_text:>25} | {anti_text:>26}")
    for path in paths.values():
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
