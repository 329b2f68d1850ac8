"""Each figure's scenario, run in full: the measured synchronization equals the paper's claim.

The claim is the scenario file's ``[claim]``: the mode over the analysis window and every bound
it gives (time to sync, whole-record locking, amplitude fractions). The model-1 anti-phase
figures run in the default test run; the others (slower to converge, or bigger models) are
marked slow and run by CI with ``pytest -m slow``.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from exochain.analysis.sync import SyncMode
from exochain.scenarios.scenario import available_scenarios, load_scenario
from exochain.scenarios.scenario_run import ScenarioRun, run_scenario

FAST = ("fig2", "fig4", "fig5ab", "fig6")
SLOW = ("fig3", "fig5cd", "fig8", "fig9", "fig10", "fig10_joint")


def check_claim(run: ScenarioRun) -> None:
    claim, s = run.scenario.claim, run.sync
    assert s.mode is claim.mode, f"{run.scenario.name}: measured {s.mode.value}"
    if claim.max_time_to_sync_s is not None:
        assert s.time_to_sync_s is not None and s.time_to_sync_s <= claim.max_time_to_sync_s
    if claim.max_record_locking is not None:
        assert run.record_locking <= claim.max_record_locking
    if claim.max_amplitude_fraction is not None:
        assert max(run.amplitude_fraction) <= claim.max_amplitude_fraction
    if claim.min_amplitude_fraction is not None:
        assert min(run.amplitude_fraction) >= claim.min_amplitude_fraction
    assert run.agrees and all(run.checks.values())


def test_the_split_covers_every_scenario() -> None:
    assert sorted(FAST + SLOW) == sorted(available_scenarios())


@pytest.mark.parametrize("name", FAST)
def test_claim_fast(name: str) -> None:
    check_claim(run_scenario(name))


@pytest.mark.slow
@pytest.mark.parametrize("name", SLOW)
def test_claim_slow(name: str) -> None:
    check_claim(run_scenario(name))


def test_fig6_is_anti_phase_at_the_end_but_poorly_locked_over_the_record() -> None:
    run = run_scenario("fig6")
    assert run.sync.mode is SyncMode.ANTI_PHASE
    assert run.sync.locking_value > 0.95  # well locked in the last third ...
    assert run.record_locking < 0.95  # ... not over the whole record (others: > 0.97)
    assert run.sync.time_to_sync_s is not None and run.sync.time_to_sync_s > 10.0


def test_fig4_decays_but_is_not_yet_decayed() -> None:
    run = run_scenario("fig4")
    assert run.sync.mode is SyncMode.ANTI_PHASE
    assert all(0.05 < f < 0.5 for f in run.amplitude_fraction)
    # Twice as long, the window holds a dead record: the classifier says so.
    longer = dataclasses.replace(load_scenario("fig4"), t_end=80.0)
    assert run_scenario(longer).sync.mode is SyncMode.DECAYED


@pytest.mark.slow
@pytest.mark.parametrize("name", FAST + SLOW)
def test_claims_do_not_depend_on_the_time_step(name: str) -> None:
    scenario = load_scenario(name)
    finer = dataclasses.replace(
        scenario, dt=scenario.dt / 2, record_every=2 * scenario.record_every
    )
    run, fine = run_scenario(scenario), run_scenario(finer)
    assert fine.sync.mode is run.sync.mode
    assert fine.sync.phase_difference_deg == pytest.approx(run.sync.phase_difference_deg, abs=1.0)
    assert fine.agrees


@pytest.mark.slow
def test_in_phase_needs_the_lightly_damped_base() -> None:
    # The boundary the sweep shows: fig3's start on a damped base ends in opposite phase.
    scenario = load_scenario("fig3")
    damped = dataclasses.replace(scenario, damping=(100.0, *scenario.damping[1:]))
    assert run_scenario(damped).sync.mode is SyncMode.ANTI_PHASE


@pytest.mark.slow
def test_fig10s_hip_actuators_turn_the_base_but_keep_the_anti_phase() -> None:
    # fig10's relays act on absolute angles (eq 21): nothing turns the base, which stays at
    # rest. As hip torques (fig10_joint) their reactions turn it, slightly: in anti-phase the
    # two legs' reactions are opposite.
    paper, joint = run_scenario("fig10"), run_scenario("fig10_joint")
    assert (paper.scenario.relay_coords, joint.scenario.relay_coords) == ("paper", "joint")
    base, _ = paper.series("phi")
    assert np.abs(base).max() < 1e-12
    turning, _ = joint.series("phi")
    late = joint.trajectory.t > 40.0
    assert 1e-3 < np.ptp(turning[late]) / 2 < 1e-2  # rad: about 0.2 deg
    assert joint.sync.mode is paper.sync.mode is SyncMode.ANTI_PHASE
    assert joint.sync.phase_difference_deg == pytest.approx(paper.sync.phase_difference_deg, abs=1)
