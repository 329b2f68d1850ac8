"""The files of an assistance run: ``NAME.json`` (the measures), ``.png``, ``.npz``, ``.html``.

All are computed before any is written (`exochain._io.write_files`: never a partial set).
"""

from __future__ import annotations

from pathlib import Path

from exochain._io import json_bytes, make_folder, output_path, safe_name, write_files
from exochain.analysis.assistance import columns, controller_torques, effort
from exochain.output.assist_figure import assist_png
from exochain.output.playback import page
from exochain.scenarios.assist import AssistResult, person_drive


def assist_summary(result: AssistResult) -> dict[str, object]:
    """The JSON summary: the measures and what ran."""
    setup = result.setup
    return {
        **result.measures.to_dict(),
        "assist": setup.assist,
        "person": setup.person,
        "chain": result.chain.name,
        "exo_joints": list(setup.exo_joints),
        "t_end": setup.t_end,
        "dt": setup.dt,
        "integrator": setup.integrator,
    }


def assist_figure(result: AssistResult) -> bytes:
    """The figure of `exochain.output.assist_figure` for a result."""
    chain, traj, measures = result.chain, result.assisted, result.measures
    controller = result.controller.bind(chain, 1)
    person = person_drive(result.setup, chain).bind(chain, 1)
    exo_torque = controller_torques(chain, traj, result.controller)
    human_torque = controller_torques(chain, traj, person_drive(result.setup, chain))
    assert traj.state is not None
    z = traj.state[:, columns(traj, controller.label)]
    learned = controller.learned_frequency(z[:, : len(controller.internal_names())])
    window = measures.window
    k = len(controller.joints)
    return assist_png(
        traj.t,
        {
            f"human {person.joints[0]}": traj.q[:, person.index[0]],
            f"exo {controller.joints[0]}": traj.q[:, controller.index[0]],
        },
        {
            f"human {person.joints[0]}": human_torque[:, 0],
            f"exo {controller.joints[0]}": exo_torque[:, 0],
        },
        None if learned is None else learned[:, 0] / (2 * 3.141592653589793),
        measures.measured_frequency_hz,
        {
            "human, unassisted": effort(result.unassisted, "human", window, k).positive_work,
            "human, assisted": measures.human_positive_work_J,
            "exoskeleton": effort(traj, "exo", window, k).positive_work,
        },
        title=f"{measures.controller}, assist {result.setup.assist:g}",
    )


def write_assist(
    result: AssistResult, out: str | Path, *, name: str | None = None, html: bool = False
) -> dict[str, Path]:
    """Write the run's files into ``out``; return them by kind."""
    stem = safe_name(name or f"{result.chain.name}_{result.setup.controller}", what="--name")
    folder = make_folder(out)
    data = {
        "npz": result.assisted.npz_bytes(chain=result.chain),
        "png": assist_figure(result),
    }
    if html:
        data["html"] = page(result.chain, result.assisted, overlay=data["png"]).encode("utf-8")
    data["json"] = json_bytes(assist_summary(result))
    paths = {kind: output_path(folder, f"{stem}.{kind}") for kind in data}
    write_files(folder, {paths[kind].name: value for kind, value in data.items()})
    return paths
