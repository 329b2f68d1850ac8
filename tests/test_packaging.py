from __future__ import annotations

import os
import re
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest

import exochain

ROOT = Path(__file__).resolve().parent.parent


FIGURES = (
    "fig2",
    "fig3",
    "fig4",
    "fig5ab",
    "fig5cd",
    "fig6",
    "fig8",
    "fig9",
    "fig10",
    "fig10_joint",
)


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> tuple[set[str], Path]:
    """Build the wheel once; return its file names and the folder it is unpacked in."""
    folder = tmp_path_factory.mktemp("wheel")
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", str(ROOT), "--no-deps", "-q", "-w", str(folder)],
        check=True,
    )
    (built,) = folder.glob("exochain-*.whl")
    with zipfile.ZipFile(built) as archive:
        archive.extractall(folder / "site")
        return set(archive.namelist()), folder / "site"


def _run_from(site: Path, code: str) -> list[str]:
    """Run ``code`` with the unpacked wheel, not the source tree, first on the path."""
    env = {**os.environ, "PYTHONPATH": str(site)}
    return subprocess.run(
        [sys.executable, "-c", code],
        env=env,
        check=True,
        capture_output=True,
        text=True,
        cwd=site.parent,
    ).stdout.splitlines()


@pytest.mark.slow
def test_wheel_carries_the_urdf_folder_and_finds_it(wheel: tuple[set[str], Path]) -> None:
    names, site = wheel
    for model in ("model1", "model2", "model3"):
        assert f"exochain/urdf/{model}.urdf.xacro" in names
        assert f"exochain/urdf/{model}.urdf" in names
    assert "exochain/urdf/macros/legs.xacro" in names
    out = _run_from(
        site,
        "import exochain; from exochain.models._resources import urdf_dir; "
        "exochain.load_model('model2'); print(urdf_dir())",
    )
    assert Path(out[0]) == site / "exochain" / "urdf"


@pytest.mark.slow
def test_wheel_ships_the_scenarios(wheel: tuple[set[str], Path]) -> None:
    names, site = wheel
    assert {f"exochain/scenarios/data/{n}.toml" for n in FIGURES} <= names
    out = _run_from(
        site,
        "from exochain.scenarios.scenario import available_scenarios, scenario_dir; "
        "print(scenario_dir()); print(','.join(available_scenarios()))",
    )
    assert Path(out[0]) == site / "exochain" / "scenarios" / "data"
    assert out[1] == ",".join(FIGURES)


def test_errata_cite_tests_that_exist() -> None:
    text = (ROOT / "docs" / "errata.md").read_text(encoding="utf-8")
    cited = set(re.findall(r"(tests/[\w/]+\.py)::(\w+)", text))
    assert len(cited) >= 5
    for path, name in cited:
        source = (ROOT / path).read_text(encoding="utf-8")
        assert f"def {name}(" in source, (
            f"docs/errata.md cites {path}::{name}, which does not exist"
        )


def test_version_is_the_one_in_pyproject() -> None:
    with (ROOT / "pyproject.toml").open("rb") as handle:
        assert exochain.__version__ == tomllib.load(handle)["project"]["version"]
