"""A person of given mass and height walking in an exoskeleton strapped to both legs.

The person's thighs and shanks come from de Leva's segment tables (exochain.models.anthropometry, as
distributed segments); the exoskeleton is a two-link bar leg on each side with its own hip and
knee joints, strapped to the thigh and the shank by cuffs (exo_strapped). The exoskeleton's hip
actuators are relays, the paper's control law; the person's legs have viscous resistance. The
script writes, into the output folder:

- person_in_exoskeleton.png: the human and exoskeleton thigh angles (a), the angle mismatch at
  each cuff (b) and the strap torques (c) over time;
- person_in_exoskeleton.html: the 3D playback (meshcat), the figure as an overlay;
- comfort.json: the comfort measures (phase lag, mismatch, strap torque, actuator energy).

Run: python examples/exoskeleton_person.py --mass 80 --height 1.8 --out /tmp/exo
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

import numpy as np

import exochain
from exochain.analysis.comfort import comfort
from exochain.forces import exo_relay
from exochain.models.people import load_person
from exochain.output.playback import to_html


def main(argv: list[str] | None = None) -> Path:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mass", type=float, default=80.0, help="body mass, kg")
    parser.add_argument("--height", type=float, default=1.8, help="stature, m")
    parser.add_argument("--sex", choices=("male", "female"), default="male")
    parser.add_argument("--exo-mass", type=float, default=5.0, help="one exoskeleton leg, kg")
    parser.add_argument("--strap", type=float, default=300.0, help="cuff stiffness, N m/rad")
    parser.add_argument("--hip-torque", type=float, default=2.0, help="relay gain E, N m")
    parser.add_argument("--t-end", type=float, default=20.0, help="duration, s")
    default_out = Path(tempfile.gettempdir()) / "exochain-exoskeleton-person"
    parser.add_argument("--out", type=Path, default=default_out, help="output folder")
    args = parser.parse_args(argv)

    chain = load_person(
        "exo_strapped",
        mass=args.mass,
        height=args.height,
        sex=args.sex,
        m_exo1=0.6 * args.exo_mass,  # thigh bar and shank bar
        m_exo2=0.4 * args.exo_mass,
        c_strap1=args.strap,
        c_strap2=args.strap,
        k1=3.0,  # the person's resistance on the thighs' and shanks' absolute angles
        k2=1.0,
    )
    actuators = [exo_relay(chain, {"hip_a_exo": args.hip_torque, "hip_b_exo": args.hip_torque})]
    # Straight legs in anti-phase, each exoskeleton bar on its segment: the paper's start.
    start = {"phi1": 0.3, "phi2": 0.3, "phi3": -0.25, "phi4": -0.25}
    p0 = [start.get(name.removesuffix("_exo"), 0.0) for name in chain.paper.names]
    traj = exochain.simulate(
        chain, p0, np.zeros(chain.nv), forces=actuators, t_end=args.t_end, dt=1e-3
    )
    measures = comfort(chain, traj, actuators=actuators)

    args.out.mkdir(parents=True, exist_ok=True)
    figure = plot(chain, traj, args.out / "person_in_exoskeleton.png")
    to_html(chain, traj, args.out / "person_in_exoskeleton.html", overlay=figure)
    summary = {
        "person": {"mass": args.mass, "height": args.height, "sex": args.sex},
        "model": dict(chain.params),
        "comfort": measures.to_dict(),
    }
    (args.out / "comfort.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    for pair in measures.pairs:
        print(
            f"{pair.exo:>9} vs {pair.human}: lag {pair.phase_lag_deg:6.2f} deg, mismatch rms "
            f"{pair.mismatch_rms:.4f} rad, strap torque rms {pair.strap_torque_rms:.3f} N m"
        )
    print(f"exoskeleton actuators injected {measures.actuator_energy_j:.2f} J; wrote {args.out}")
    return args.out


def plot(chain: exochain.Chain, traj: exochain.Trajectory, path: Path) -> Path:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    names = list(chain.paper.names)
    q, v = traj.q_paper, traj.v_paper
    assert q is not None and v is not None
    fig = Figure(figsize=(7.0, 6.5), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(3, 1, sharex=True)
    for human, exo in (("phi1", "phi1_exo"), ("phi3", "phi3_exo")):
        axes[0].plot(traj.t, q[:, names.index(human)], ":", label=f"{human} (human thigh)")
        axes[0].plot(traj.t, q[:, names.index(exo)], "-", linewidth=0.8, label=exo)
    for pair in chain.exoskeleton.pairs:
        h, e = names.index(pair.human), names.index(pair.exo)
        mismatch, rate = q[:, e] - q[:, h], v[:, e] - v[:, h]
        axes[1].plot(traj.t, mismatch, linewidth=0.8, label=f"{pair.exo} - {pair.human}")
        torque = -pair.stiffness * mismatch - pair.damping * rate
        axes[2].plot(traj.t, torque, linewidth=0.8, label=pair.exo)
    labels = ("a) thigh angles (rad)", "b) cuff mismatch (rad)", "c) strap torque (N m)")
    for axis, label in zip(axes, labels, strict=True):
        axis.set_ylabel(label)
        axis.grid(alpha=0.3)
        axis.legend(loc="upper right", fontsize="x-small", ncol=2)
    axes[2].set_xlabel("t (s)")
    fig.savefig(path, dpi=110)
    return path


if __name__ == "__main__":
    main()
