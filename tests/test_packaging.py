from __future__ import annotations

import os
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.slow
def test_wheel_carries_the_urdf_folder_and_finds_it(tmp_path: Path) -> None:
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", str(ROOT), "--no-deps", "-q", "-w", str(tmp_path)],
        check=True,
    )
    (wheel,) = tmp_path.glob("exochain-*.whl")
    with zipfile.ZipFile(wheel) as archive:
        names = set(archive.namelist())
        archive.extractall(tmp_path / "site")
    for model in ("model1", "model2", "model3"):
        assert f"exochain/urdf/{model}.urdf.xacro" in names
        assert f"exochain/urdf/{model}.urdf" in names
    assert "exochain/urdf/macros/legs.xacro" in names
    # The unpacked wheel, not the source tree, must answer.
    code = (
        "import exochain; from exochain._resources import urdf_dir; "
        "exochain.load_model('model2'); print(urdf_dir())"
    )
    env = {**os.environ, "PYTHONPATH": str(tmp_path / "site")}
    out = subprocess.run(
        [sys.executable, "-c", code],
        env=env,
        check=True,
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert Path(out.stdout.strip()) == tmp_path / "site" / "exochain" / "urdf"


def test_errata_cite_tests_that_exist() -> None:
    text = (ROOT / "docs" / "errata.md").read_text(encoding="utf-8")
    cited = set(re.findall(r"(tests/[\w/]+\.py)::(\w+)", text))
    assert len(cited) >= 5
    for path, name in cited:
        source = (ROOT / path).read_text(encoding="utf-8")
        assert f"def {name}(" in source, (
            f"docs/errata.md cites {path}::{name}, which does not exist"
        )
