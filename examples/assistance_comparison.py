"""Every exoskeleton controller on one person in exo_strapped, and the adaptive oscillator's
assistance fraction swept: lock time, phase lag, effort reduction, as a table.

The exoskeleton's hips (``hip_a_exo``, ``hip_b_exo``, 40 N m saturation) assist two people:

- ``oscillator``: hips that follow an intrinsic rhythm (0.8 Hz, 0.3 rad, legs in anti-phase)
  through muscle impedance (200 N m/rad, 5 N m s/rad): the person wants a motion and pays for
  what the exoskeleton does not give;
- ``relay``: the paper's relay, 2 N m on each hip: it pushes whatever the motion.

Each controller runs at assist 0.5 and each person once without assistance (the controller at
0); the measures are `exochain.analysis.assistance`'s over the last third of the run. Then the
adaptive oscillator's assist fraction is swept on the oscillator person.

Run: python examples/assistance_comparison.py [--t-end 30] [--readme README.md]
(``--readme`` rewrites the table between the ``<!-- assistance table -->`` markers.)
"""

from __future__ import annotations

import argparse
import re
import time
from pathlib import Path

from exochain.control import CONTROLLER_NAMES
from exochain.errors import SimulationDiverged
from exochain.scenarios.assist import AssistSetup, chain_of, run_assist, simulate_assist

PEOPLE = {
    "oscillator": {"amplitude": 0.3, "frequency": 0.8, "stiffness": 200.0, "damping": 5.0},
    "relay": {"gain": 2.0},
}
SWEEP = (0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0)
MARKER = "<!-- assistance table -->"


def setup(person: str, controller: str, assist: float, t_end: float) -> AssistSetup:
    return AssistSetup(
        controller=controller,
        assist=assist,
        person=person,
        person_options=PEOPLE[person],
        q0={"hip_a": 0.3, "hip_a_exo": 0.3, "hip_b": -0.3, "hip_b_exo": -0.3},
        t_end=t_end,
    )


def number(value: object, form: str) -> str:
    return "-" if value is None else format(value, form)


def diverged(error: SimulationDiverged) -> str:
    """The cause of a divergence, as `SimulationDiverged` tells it."""
    cause = "energy pumping" if "energy pumping" in str(error) else "integrator instability"
    t = str(error).split("t=")[1].split(" s")[0]
    return f"diverged at {t} s ({cause})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--t-end", type=float, default=30.0, help="duration of each run, s")
    parser.add_argument("--readme", type=Path, help="rewrite the table in this README")
    args = parser.parse_args()
    start = time.time()
    rows = [
        "| controller | person | lock (s) | learned / measured (Hz) | phase lag (deg) "
        "| effort reduction | strap torque RMS (N m) | synchronized |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for person in PEOPLE:
        base = setup(person, "relay", 0.0, args.t_end)
        chain = chain_of(base)
        unassisted, _ = simulate_assist(base, chain, 0.0)
        for name in CONTROLLER_NAMES:
            try:
                m = run_assist(setup(person, name, 0.5, args.t_end), unassisted=unassisted).measures
            except SimulationDiverged as error:
                rows.append(f"| {name} | {person} | {diverged(error)} | | | | | no |")
                print(rows[-1], flush=True)
                continue
            rows.append(
                f"| {name} | {person} | {number(m.time_to_lock_s, '.1f')} "
                f"| {number(m.learned_frequency_hz, '.3f')} / {m.measured_frequency_hz:.3f} "
                f"| {number(m.phase_lag_deg, '.0f')} | {number(m.effort_reduction, '+.0%')} "
                f"| {number(m.strap_torque_rms, '.1f')} | {'yes' if m.synchronized else 'no'} |"
            )
            print(rows[-1], flush=True)
        if person == "oscillator":
            sweep = ["", "| assist | effort reduction | exo positive work (J) | synchronized |"]
            sweep.append("|---|---|---|---|")
            for assist in SWEEP:
                run = setup(person, "adaptive-oscillator", assist, args.t_end)
                try:
                    m = run_assist(run, unassisted=unassisted).measures
                except SimulationDiverged as error:
                    sweep.append(f"| {assist:g} | {diverged(error)} | | no |")
                    print(sweep[-1], flush=True)
                    continue
                sweep.append(
                    f"| {assist:g} | {number(m.effort_reduction, '+.0%')} "
                    f"| {m.exo_positive_work_J:.0f} | {'yes' if m.synchronized else 'no'} |"
                )
                print(sweep[-1], flush=True)
    table = "\n".join([*rows, *sweep])
    print(table)
    print(f"({time.time() - start:.0f} s)")
    if args.readme is not None:
        text = args.readme.read_text(encoding="utf-8")
        pattern = re.compile(f"{re.escape(MARKER)}.*?{re.escape(MARKER)}", re.S)
        if not pattern.search(text):
            raise SystemExit(f"{args.readme}: no {MARKER} markers")
        args.readme.write_text(pattern.sub(f"{MARKER}\n{table}\n{MARKER}", text), encoding="utf-8")


if __name__ == "__main__":
    main()
