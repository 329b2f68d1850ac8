"""The figures: one phase convention (unwrapped panel ending at the quoted value), labels."""

from __future__ import annotations

import math

import numpy as np
import pytest
from matplotlib.text import Text

from exochain.analysis.phase import wrap
from exochain.output.figures import phase_series, scenario_figure, unwrapped
from exochain.scenarios.scenario_run import run_scenario


def test_unwrapped_has_no_jumps_and_ends_at_the_quoted_value() -> None:
    t = np.linspace(0.0, 10.0, 2001)
    true = np.radians(170.0 + 30.0 * np.sin(t))  # crosses +-180 deg again and again
    dphi = wrap(true)
    dphi[100:120] = np.nan  # an undefined stretch stays undefined
    window = t >= 8.0
    quoted = math.degrees(float(np.angle(np.mean(np.exp(1j * true[window])))))
    out = unwrapped(dphi, window, quoted)
    assert np.isnan(out[100:120]).all() and np.isfinite(np.delete(out, range(100, 120))).all()
    defined = out[np.isfinite(out)]
    assert np.abs(np.diff(defined)).max() < 5.0  # deg (at most ~3 across the gap): no turn
    turns = (out - np.degrees(true))[np.isfinite(out)] / 360.0
    np.testing.assert_allclose(turns, np.round(turns[0]), atol=1e-9)  # whole turns off, once
    assert abs(np.mean(out[window]) - quoted) < 180.0  # the window sits at the quoted value
    assert -180.0 < quoted <= 180.0
    # No quoted value (decayed): the last defined value lies in (-180, 180].
    ended = unwrapped(wrap(true + 4 * np.pi), window, math.nan)
    assert -180.0 < ended[-1] <= 180.0
    np.testing.assert_allclose(ended, np.degrees(wrap(true[-1])) + np.degrees(true - true[-1]))
    assert np.isnan(unwrapped(np.full(5, np.nan), np.ones(5, bool), 0.0)).all()


@pytest.fixture(scope="module")
def fig6():  # type: ignore[no-untyped-def]
    return run_scenario("fig6")


def test_fig6_panel_ends_at_the_title_s_value(fig6) -> None:  # type: ignore[no-untyped-def]
    s = fig6.sync
    dphi = phase_series(fig6, fig6.scenario.pair, s)
    t = np.asarray(fig6.trajectory.t)
    inside = (t >= s.window[0]) & (t <= s.window[1])
    assert -180.0 < s.phase_difference_deg <= 180.0
    assert np.nanmean(dphi[inside]) == pytest.approx(s.phase_difference_deg, abs=2.0)
    assert np.abs(np.diff(dphi[np.isfinite(dphi)])).max() < 90.0  # never a wrap across the plot


def test_the_figure_labels_what_it_draws(fig6) -> None:  # type: ignore[no-untyped-def]
    figure = scenario_figure(fig6)
    a, b, c = figure.axes
    assert [ax.get_title(loc="left") for ax in (a, b, c)] == ["a)", "b)", "c)"]  # above, not on
    legend = [text.get_text() for text in c.get_legend().get_texts()]
    s = fig6.sync
    assert legend[0] == "analysis window 40-60 s"
    assert f"phi1 - phi2: {s.phase_difference_deg:.1f} deg, R = {s.locking_value:.3f}" in legend
    assert "in-phase band (+-20 deg)" in legend and "anti-phase band (+-20 deg)" in legend
    assert f"time to sync: {s.time_to_sync_s:.1f} s" in legend
    assert any(label.startswith("sync band ") for label in legend)
    lines = [text.get_text() for text in a.get_legend().get_texts()]
    assert lines == ["phi1 (first link, driven)", "phi2 (second link, passive)"]
    words = " ".join(t.get_text() for t in figure.findobj(Text))
    assert "R (locking value) = |mean of exp(i Δφ)|" in words
    assert f"Δφ = {s.phase_difference_deg:.1f} deg" in figure.get_suptitle()
    assert "driven: phi1" in figure.get_suptitle()
    (marker,) = [line for line in c.get_lines() if line.get_label().startswith("time to sync")]
    synced = float(fig6.trajectory.t[0]) + s.time_to_sync_s
    assert marker.get_xdata()[0] == pytest.approx(synced)
