from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from exochain import (
    OutputError,
    ParameterError,
    Relay,
    Trajectory,
    load_model,
    simulate,
    simulate_batch,
)


@pytest.fixture(scope="module")
def traj() -> Trajectory:
    chain = load_model("model2", c_x=300.0, k0=5.0)
    return simulate(
        chain,
        [0, 0.2, 0.1, -0.2, -0.1],
        np.zeros(5),
        forces=[Relay([0, 1, 0, 1, 0])],
        t_end=0.5,
        dt=1e-3,
        record_every=5,
    )


def test_npz_round_trip(traj: Trajectory, tmp_path: Path) -> None:
    path = traj.save(tmp_path / "run.npz")
    loaded = Trajectory.load(path)
    for name in ("t", "q", "v", "tau", "q_paper", "v_paper", "kinetic", "potential"):
        np.testing.assert_array_equal(getattr(loaded, name), getattr(traj, name))
    assert loaded.paper_names == ("x", "phi1", "phi2", "phi3", "phi4")
    assert loaded.joint_names == traj.joint_names
    assert loaded.meta["integrator"] == "semi-implicit" and loaded.meta["dt"] == 1e-3
    assert not list(tmp_path.glob("*.part*"))


def test_csv_has_a_header_and_one_row_per_sample(traj: Trajectory, tmp_path: Path) -> None:
    path = traj.to_csv(tmp_path / "run.csv")
    rows = list(csv.reader(path.open()))
    assert rows[0] == [
        "t",
        "x",
        "phi1",
        "phi2",
        "phi3",
        "phi4",
        "x_dot",
        "phi1_dot",
        "phi2_dot",
        "phi3_dot",
        "phi4_dot",
    ]
    assert len(rows) == 1 + traj.t.size
    np.testing.assert_array_equal(np.array(rows[-1], dtype=float)[1:6], traj.q_paper[-1])


def test_arrays_are_read_only(traj: Trajectory) -> None:
    with pytest.raises(ValueError, match="read-only"):
        traj.q[0, 0] = 1.0


def test_energy_is_kinetic_plus_potential(traj: Trajectory) -> None:
    np.testing.assert_array_equal(traj.energy, traj.kinetic + traj.potential)


def test_batch_indexing() -> None:
    chain = load_model("model1")
    q0s = np.tile([0.0, 0.1, 0.2], (3, 1))
    batch = simulate_batch(chain, q0s, np.zeros((3, 3)), t_end=0.1, dt=1e-2)
    assert batch.batch_size == 3
    assert batch[1].q.shape == (11, 3) and batch[1].meta["batch_index"] == 1
    with pytest.raises(ParameterError, match="batch index 3 out of range for B=3"):
        batch[3]
    with pytest.raises(ParameterError, match="recorded without energies"):
        _ = batch.energy
    with pytest.raises(ParameterError, match="to_csv writes a single run"):
        batch.to_csv("x.csv")


@pytest.mark.parametrize(
    ("target", "error", "fragment"),
    [
        ("run.txt", ParameterError, "accepted: a .npz path"),
        ("missing/run.npz", OutputError, "cannot write .*: No such file or directory"),
        ("file.txt/run.npz", OutputError, "cannot write .*: Not a directory"),
    ],
)
def test_bad_output_paths_leave_nothing(
    traj: Trajectory, tmp_path: Path, target: str, error: type[Exception], fragment: str
) -> None:
    (tmp_path / "file.txt").write_text("a file")
    with pytest.raises(error, match=fragment):
        traj.save(tmp_path / target)
    if error is OutputError:
        with pytest.raises(OutputError, match=fragment):
            traj.to_csv(tmp_path / target.replace(".npz", ".csv"))
    assert [p.name for p in tmp_path.rglob("*")] == ["file.txt"]


def test_loading_a_non_trajectory_file_is_an_error(tmp_path: Path) -> None:
    bogus = tmp_path / "bogus.npz"
    bogus.write_bytes(b"not a zip")
    with pytest.raises(ParameterError, match=r"bogus\.npz': not a readable \.npz archive"):
        Trajectory.load(bogus)
