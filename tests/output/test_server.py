"""The meshcat server subprocess dies with the ``exochain play --serve`` that started it."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from exochain import load_model, simulate

REPO = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.skipif(not Path("/proc").is_dir(), reason="reads /proc (Linux)")


def children(pid: int) -> list[int]:
    """The live (not zombie) processes whose parent is ``pid``."""
    found = []
    for entry in Path("/proc").iterdir():
        try:
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except (OSError, IndexError):
            continue
        if int(fields[1]) == pid and fields[0] != "Z":
            found.append(int(entry.name))
    return found


def alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"  # a zombie has exited; its new parent has not reaped it yet


def listening(port: int) -> bool:
    with socket.socket() as probe:
        probe.settimeout(0.5)
        return probe.connect_ex(("127.0.0.1", port)) == 0


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM])
def test_the_server_dies_with_play_serve(sig: signal.Signals, tmp_path: Path) -> None:
    chain = load_model("model1")
    traj = simulate(chain, [0.0, 0.3, -0.25], np.zeros(3), t_end=1.0, dt=1e-2)
    path = traj.save(tmp_path / "run.npz", chain=chain)
    play = subprocess.Popen(
        [sys.executable, "-m", "exochain", "play", str(path), "--serve", "--fps", "5"],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(REPO)},
    )
    try:
        assert play.stdout is not None
        line = play.stdout.readline()  # "meshcat playback of model1: http://127.0.0.1:PORT/..."
        assert "meshcat playback of model1: http://127.0.0.1:" in line, line
        port = int(line.rsplit(":", 1)[1].split("/")[0])
        (server,) = children(play.pid)
        assert listening(port)
        play.send_signal(sig)
        play.wait(timeout=10)
        deadline = time.monotonic() + 5.0
        while (alive(server) or listening(port)) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not alive(server), f"the server {server} outlived play --serve ({sig.name})"
        assert not listening(port), f"port {port} is still served"
    finally:
        if play.poll() is None:
            play.kill()
            play.wait()
