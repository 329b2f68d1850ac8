"""Comfort of a human-plus-exoskeleton motion: how well the exoskeleton keeps up with the leg.

The paper: "the movement of the exoskeleton must minimally keep up with the endoskeleton,
otherwise the person in the exoskeleton will be uncomfortable". For each human segment and the
exoskeleton segment beside it (the chain's `exochain.elements.SegmentPair`):

- the phase lag, ``phase(human) - phase(exo)`` by `exochain.analysis.sync.analyze` (positive: the
  exoskeleton lags), in degrees and in seconds (``lag / (360 f)``), with the sync mode;
- the angle mismatch ``phi_exo - phi_human``: its RMS (over time) and largest magnitude, rad;
- the strap torque ``-c s - d s'`` on the exoskeleton segment: its RMS and peak magnitude, N m
  (None where no strap couples the pair).

and for the exoskeleton's actuators (any forces: relays, user torque laws), the energy they
inject, ``int Q . q' dt`` in each force's own coordinates, J: the net work over the whole record,
and the mean power over the window, W. The RMS, peaks, phases and power are taken over the
analysis window (default: `exochain.analyze`'s, the last third of the record or the slower
link's last period if longer): the steady motion, not the start-up.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from scipy.integrate import trapezoid

from exochain.analysis import phase
from exochain.analysis.sync import analyze
from exochain.chain import Chain
from exochain.errors import ExochainError, ParameterError
from exochain.forces import Force
from exochain.simulation.trajectory import Trajectory


@dataclass(frozen=True)
class PairComfort:
    """Comfort measures of one human segment and its exoskeleton segment.

    Attributes:
        human: The human segment's paper coordinate.
        exo: The exoskeleton segment's paper coordinate.
        phase_lag_deg: Circular mean of ``phase(human) - phase(exo)``, deg (positive: the
            exoskeleton lags); NaN if either segment does not oscillate in the window.
        time_lag_s: The phase lag as a time, ``lag / (360 f_human)``, s; NaN as above.
        sync_mode: `exochain.analysis.sync.SyncMode` value of the pair, or the reason it has none.
        mismatch_rms: RMS of ``phi_exo - phi_human`` over the window, rad.
        mismatch_max: Largest ``|phi_exo - phi_human|`` over the window, rad.
        strap_torque_rms: RMS strap torque over the window, N m (None: no strap).
        strap_torque_peak: Largest strap torque magnitude over the window, N m (None: no strap).
    """

    human: str
    exo: str
    phase_lag_deg: float
    time_lag_s: float
    sync_mode: str
    mismatch_rms: float
    mismatch_max: float
    strap_torque_rms: float | None
    strap_torque_peak: float | None


@dataclass(frozen=True)
class Comfort:
    """Comfort measures of a human-plus-exoskeleton trajectory.

    Attributes:
        pairs: One `PairComfort` per human/exoskeleton segment pair.
        actuator_energy_j: Net work of the exoskeleton's actuators over the record, J.
        actuator_positive_work_j: Their positive work only (energy put in, none taken back), J.
        actuator_mean_power_w: Their mean power over the window, W.
        window: (start, end) of the analysis window, s.
    """

    pairs: tuple[PairComfort, ...]
    actuator_energy_j: float
    actuator_positive_work_j: float
    actuator_mean_power_w: float
    window: tuple[float, float]

    def to_dict(self) -> dict[str, Any]:
        """Return the measures as JSON-ready plain types (NaN as None)."""

        def plain(value: Any) -> Any:
            if isinstance(value, list | tuple):
                return [plain(v) for v in value]
            if isinstance(value, dict):
                return {k: plain(v) for k, v in value.items()}
            return None if isinstance(value, float) and math.isnan(value) else value

        return plain(asdict(self))


def comfort(
    chain: Chain,
    traj: Trajectory,
    *,
    actuators: Sequence[Force] = (),
    window: tuple[float, float] | None = None,
    method: str = "fundamental",
) -> Comfort:
    """Compute the comfort measures of a single-run trajectory of a human-plus-exoskeleton chain.

    Args:
        chain: The chain, with an ``<exoskeleton>`` element (`exochain.models.extensions`).
        traj: A single run of ``chain`` (with paper coordinates).
        actuators: The exoskeleton's actuator forces, as passed to `exochain.simulate`.
        window: (start, end) analysis window, s (default: `exochain.analysis.sync.analyze`'s).
        method: The phase method of `exochain.analysis.sync.analyze`.

    Raises:
        ParameterError: A batch trajectory, one of another chain, or a bad window.
    """
    if traj.batch_size is not None:
        raise ParameterError("comfort needs a single run; index the batch first: traj[i]")
    if traj.q_paper is None or traj.paper_names != chain.paper.names:
        raise ParameterError(
            f"the trajectory's coordinates {list(traj.paper_names)} are not those of "
            f"{chain.name} ({', '.join(chain.paper.names)})"
        )
    t, q, v = traj.t, traj.q_paper, traj.v_paper
    assert v is not None
    names = list(chain.paper.names)
    pairs = chain.exoskeleton.pairs
    signals = [(q[:, names.index(n)], n) for p in pairs for n in (p.human, p.exo)]
    w0, w1 = _window(t, window, signals)
    inside = (t >= w0) & (t <= w1)
    if np.count_nonzero(inside) < 2:
        raise ParameterError(f"window=({w0:.6g}, {w1:.6g}) s holds fewer than two samples")
    results = []
    for pair in pairs:
        h, e = names.index(pair.human), names.index(pair.exo)
        lag, lag_s, mode = _phase_lag(t, q[:, h], q[:, e], v[:, h], v[:, e], (w0, w1), method)
        mismatch = (q[:, e] - q[:, h])[inside]
        rate = (v[:, e] - v[:, h])[inside]
        torque_rms = torque_peak = None
        if pair.strapped:
            torque = -pair.stiffness * mismatch - pair.damping * rate
            torque_rms, torque_peak = _rms(torque, t[inside]), float(np.max(np.abs(torque)))
        results.append(
            PairComfort(
                human=pair.human,
                exo=pair.exo,
                phase_lag_deg=lag,
                time_lag_s=lag_s,
                sync_mode=mode,
                mismatch_rms=_rms(mismatch, t[inside]),
                mismatch_max=float(np.max(np.abs(mismatch))),
                strap_torque_rms=torque_rms,
                strap_torque_peak=torque_peak,
            )
        )
    power = actuator_power(chain, traj, actuators)
    mean_power = float(trapezoid(power[inside], t[inside]) / (t[inside][-1] - t[inside][0]))
    return Comfort(
        pairs=tuple(results),
        actuator_energy_j=float(trapezoid(power, t)),
        actuator_positive_work_j=float(trapezoid(np.maximum(power, 0.0), t)),
        actuator_mean_power_w=mean_power,
        window=(w0, w1),
    )


def actuator_power(chain: Chain, traj: Trajectory, forces: Sequence[Force]) -> np.ndarray:
    """Return the power ``Q . q'`` of ``forces`` at each sample of a single run, (n_t,), W.

    Each force is evaluated at the recorded states in its own coordinates (a hard relay at an
    exactly zero rate gives zero power either way).
    """
    power = np.zeros(len(traj.t))
    for force in forces:
        bound = force.bind(chain, 1)
        if bound.coords == "paper":
            q, v = traj.q_paper, traj.v_paper
        else:
            q, v = traj.q, traj.v
        assert q is not None and v is not None
        for k, (tk, qk, vk) in enumerate(zip(traj.t, q, v, strict=True)):
            power[k] += float(bound(float(tk), qk[None, :], vk[None, :])[0] @ vk)
    return power


def _window(
    t: np.ndarray, window: tuple[float, float] | None, signals: list[tuple[np.ndarray, str]]
) -> tuple[float, float]:
    """The window sync.analyze would take for the human segments (checked if given)."""
    start, end = float(t[0]), float(t[-1])
    if window is not None:
        w0, w1 = (float(w) for w in window)
        if not (start <= w0 < w1 <= end):
            raise ParameterError(
                f"window={window!r} is invalid; (start, end) in [{start:.6g}, {end:.6g}] s accepted"
            )
        return w0, w1
    period = 0.0
    for q, _ in signals:
        try:
            period = max(period, 1.0 / phase.frequency(t, q))
        except ExochainError:  # at rest or too short: no period to respect
            continue
    return max(start, end - max((end - start) / 3, period)), end


def _phase_lag(
    t: np.ndarray,
    q_human: np.ndarray,
    q_exo: np.ndarray,
    v_human: np.ndarray,
    v_exo: np.ndarray,
    window: tuple[float, float],
    method: str,
) -> tuple[float, float, str]:
    try:
        result = analyze(t, q_human, q_exo, v1=v_human, v2=v_exo, window=window, method=method)
    except ExochainError as exc:
        return math.nan, math.nan, f"undefined: {exc}"
    lag = result.phase_difference_deg
    frequency = result.frequency_hz[0]
    lag_s = lag / (360.0 * frequency) if frequency > 0 else math.nan
    return lag, lag_s, result.mode.value


def _rms(values: np.ndarray, t: np.ndarray) -> float:
    """Root mean square over time (trapezoidal: uneven samples weigh by their spacing)."""
    return float(np.sqrt(trapezoid(np.square(values), t) / (t[-1] - t[0])))
