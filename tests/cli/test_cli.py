from __future__ import annotations

import pytest

import exochain
from exochain.cli import main


def test_equations_prints_the_residual_and_exits_zero(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["equations", "model1", "--set", "c_x=50"]) == 0
    out = capsys.readouterr().out
    assert "identification residual on fresh samples" in out
    assert "(exact)" in out
    assert "+ 50 x = Q_x" in out


def test_equations_latex(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["equations", "model3", "--latex"]) == 0
    assert "\\begin{aligned}" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["equations", "model7"], "unknown builtin model 'model7'"),
        (["equations", "model1", "--set", "m1=-2"], "m1=-2.0: accepted: a finite number > 0"),
        (["equations", "model1", "--set", "nope=1"], "unknown parameter 'nope'"),
        (["equations", "model1", "--set", "m1"], "accepted: NAME=VALUE"),
        (["equations", "missing.urdf"], "'missing.urdf' not found"),
    ],
)
def test_bad_input_exits_non_zero_with_one_line(
    argv: list[str], fragment: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert err.startswith("exochain: error: ")
    assert fragment in err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_urdf_check_passes_on_a_clean_checkout(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["urdf", "--check"]) == 0
    assert "up to date" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "accepted"),
    [
        (["run", "--model", "model1", "--out", "x"], exochain.INTEGRATORS),
        (["sweep", "fig3", "--x", "c_x=10,20"], exochain.INTEGRATORS),
    ],
)
def test_integrator_choices_are_the_simulations(
    argv: list[str], accepted: tuple[str, ...], capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as info:
        main([*argv, "--integrator", "euler"])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert "invalid choice: 'euler'" in err
    choices = err.split("choose from")[1].split(")")[0]
    listed = choices.replace("'", "").strip().split(", ")
    assert listed == list(accepted)
