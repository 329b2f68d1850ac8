"""Playback without a browser: the HTML's scene and animation, bad input, the live server."""

from __future__ import annotations

import base64
import json
import os
import re
import shutil
import socket
import struct
import time
import urllib.error
import urllib.request
import uuid
import zlib
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import umsgpack

import exochain
from exochain.errors import ExochainError, OutputError, PlaybackError
from exochain.models import _resources
from exochain.output.playback import build_animation, to_html
from exochain.output.server import serve
from exochain.simulation.trajectory import Trajectory

HUMAN = "example-robot-data/robots/human_description/robots/human.urdf"

MESH_URDF = """<?xml version="1.0"?>
<robot name="meshed">
  <link name="world"/>
  <joint name="swing" type="revolute">
    <parent link="world"/><child link="leg"/><axis xyz="0 -1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <link name="leg">
    <inertial><origin xyz="0 0 -0.5"/><mass value="1"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <visual><geometry><mesh filename="{mesh}" scale="0.01 0.01 0.01"/></geometry></visual>
  </link>
</robot>
"""


def human_path() -> Path:
    share = _resources.example_robot_data_share()
    assert share is not None, "example-robot-data is not installed"
    return share / HUMAN


def load(name: str) -> exochain.Chain:
    return exochain.load_model(human_path() if name == "human" else name)


def swing(chain: exochain.Chain, duration: float = 2.0, n: int = 201) -> Trajectory:
    """Every joint swings sinusoidally, each with its own phase."""
    t = np.linspace(0.0, duration, n)
    phase = 2 * np.pi * t[:, None] / max(duration, 1e-9) + np.arange(chain.nv)
    q, v = 0.4 * np.sin(phase), 0.8 * np.pi / max(duration, 1e-9) * np.cos(phase)
    return Trajectory(t=t, q=q, v=v, tau=np.zeros_like(v), joint_names=chain.joint_names)


def commands_of(html: str) -> tuple[int, list[dict]]:
    """The page's frame count and its meshcat commands, decoded."""
    match = re.search(
        r'id="exochain-scene" type="application/json" data-frames="(\d+)">(.*?)<', html
    )
    assert match is not None
    blobs = json.loads(match.group(2))
    return int(match.group(1)), [umsgpack.unpackb(base64.b64decode(b)) for b in blobs]


def animation_of(commands: list[dict]) -> list[dict]:
    (animation,) = [c for c in commands if c["type"] == "set_animation"]
    return animation["animations"]


def visual_nodes(chain: exochain.Chain) -> set[str]:
    return {f"/meshcat/{chain.name}/visuals/{g.name}" for g in chain.visual_model.geometryObjects}


def png(width: int = 4, height: int = 3) -> bytes:
    """A tiny valid grey PNG."""

    def chunk(kind: bytes, data: bytes) -> bytes:
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    rows = b"".join(b"\x00" + b"\x80" * width for _ in range(height))
    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", header)
        + chunk(b"IDAT", zlib.compress(rows))
        + chunk(b"IEND", b"")
    )


@pytest.mark.parametrize("name", ["model1", "model2", "model3", "human"])
def test_html_holds_the_animation_of_every_visual_node(name: str, tmp_path: Path) -> None:
    chain = load(name)
    out = to_html(chain, swing(chain, duration=2.0), tmp_path / f"{name}.html", fps=30.0)
    assert out == tmp_path / f"{name}.html"
    assert [p.name for p in tmp_path.iterdir()] == [f"{name}.html"]
    html = out.read_text(encoding="utf-8")
    frames, commands = commands_of(html)
    assert frames == 61  # 2.0 s at 30 fps: frames at 0, 1/30, ..., 2.0 s
    clips = animation_of(commands)
    assert {c["path"] for c in clips} == visual_nodes(chain)
    assert len(clips) == len(chain.visual_model.geometryObjects)
    for clip in clips:
        assert clip["clip"]["fps"] == 30.0
        tracks = {t["name"]: [k["time"] for k in t["keys"]] for t in clip["clip"]["tracks"]}
        assert tracks == {".position": list(range(61)), ".quaternion": list(range(61))}
    colours = {
        c["path"]: c["object"]["materials"][0]["color"]
        for c in commands
        if c["type"] == "set_object" and c["path"].startswith(f"/meshcat/{chain.name}/")
    }
    assert colours == {  # the URDF's own colours, as Pinocchio's MeshcatVisualizer sets them
        f"/meshcat/{chain.name}/visuals/{g.name}": int(g.meshColor[0] * 255) * 65536
        + int(g.meshColor[1] * 255) * 256
        + int(g.meshColor[2] * 255)
        for g in chain.visual_model.geometryObjects
    }
    assert "MeshCat.Viewer" in html and "<script src" not in html and "<link" not in html


def test_human_meshes_are_embedded(tmp_path: Path) -> None:
    chain = load("human")
    html = to_html(chain, swing(chain, 0.5), tmp_path / "human.html").read_text(encoding="utf-8")
    meshes = [
        c["object"]["geometries"][0]
        for c in commands_of(html)[1]
        if c["type"] == "set_object" and c["object"]["geometries"]
    ]
    stl = [g for g in meshes if g["type"].startswith("_meshfile") and g["format"] == "stl"]
    assert len(stl) == len(chain.visual_model.geometryObjects) == 23
    sizes = sorted(len(g["data"].data) for g in stl)
    expected = sorted(Path(g.meshPath).stat().st_size for g in chain.visual_model.geometryObjects)
    assert sizes == expected


@pytest.mark.parametrize(
    ("duration", "fps", "speed", "frames"),
    [
        (2.0, 30.0, 1.0, 61),
        (2.0, 60.0, 1.0, 121),
        (2.0, 30.0, 2.0, 31),
        (2.0, 30.0, 0.5, 121),
        (1.99, 30.0, 1.0, 60),
        (0.0, 30.0, 1.0, 1),
    ],
)
def test_frame_count(duration: float, fps: float, speed: float, frames: int) -> None:
    chain = load("model1")
    traj = swing(chain, duration, n=1 if duration == 0 else 201)
    anim = build_animation(chain, traj, fps=fps, speed=speed)
    assert anim.n_frames == frames
    np.testing.assert_allclose(anim.times, np.arange(frames) * speed / fps, atol=1e-12)
    assert set(anim.nodes) == visual_nodes(chain)


def test_frames_interpolate_q_and_place_the_geometry() -> None:
    chain = load("model2")
    t = np.array([0.0, 0.5, 1.0])
    q = np.array([[0.0, 0.1, 0.2, 0.3, 0.4], [0.2, -0.1, 0.0, 0.5, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0]])
    traj = Trajectory(t=t, q=q, v=np.zeros_like(q), tau=np.zeros_like(q))  # unnamed joints
    anim = build_animation(chain, traj, fps=4.0)
    np.testing.assert_allclose(anim.q[1], (q[0] + q[1]) / 2)
    np.testing.assert_allclose(anim.q[3], (q[1] + q[2]) / 2)
    data, geom = chain.model.createData(), pin.GeometryData(chain.visual_model)
    pin.forwardKinematics(chain.model, data, anim.q[1])
    pin.updateGeometryPlacements(chain.model, data, chain.visual_model, geom)
    clips = {path.lower(): clip for path, clip in anim.animation.clips.items()}
    for index, obj in enumerate(chain.visual_model.geometryObjects):
        clip = clips[f"/meshcat/{chain.name}/visuals/{obj.name}"]
        position, quaternion = (
            clip.tracks["position"].values[1],
            clip.tracks["quaternion"].values[1],
        )
        np.testing.assert_allclose(position, geom.oMg[index].translation, atol=1e-12)
        x, y, z, w = quaternion
        rotation = pin.Quaternion(w, x, y, z).toRotationMatrix()
        np.testing.assert_allclose(rotation, geom.oMg[index].rotation, atol=1e-9)


def test_scaled_meshes_keep_unit_quaternions() -> None:
    chain = load("human")
    anim = build_animation(chain, swing(chain, 0.2), fps=30.0)
    for clip in anim.animation.clips.values():
        norms = np.linalg.norm(np.array(clip.tracks["quaternion"].values), axis=1)
        np.testing.assert_allclose(norms, 1.0, atol=1e-9)


def test_configuration_manifold_is_interpolated_on_it() -> None:
    urdf = MESH_URDF.replace('type="revolute"', 'type="continuous"').replace(
        '<visual><geometry><mesh filename="{mesh}" scale="0.01 0.01 0.01"/></geometry></visual>',
        '<visual><geometry><sphere radius="0.1"/></geometry></visual>',
    )
    chain = exochain.load_model(urdf)
    assert (chain.nq, chain.nv) == (2, 1)
    angle = np.array([0.0, 2.0])
    q = np.column_stack([np.cos(angle), np.sin(angle)])
    traj = Trajectory(t=np.array([0.0, 1.0]), q=q, v=np.zeros((2, 1)), tau=np.zeros((2, 1)))
    anim = build_animation(chain, traj, fps=10.0)
    assert anim.n_frames == 11
    np.testing.assert_allclose(np.arctan2(anim.q[:, 1], anim.q[:, 0]), np.linspace(0, 2, 11))


def test_overlay_image_is_embedded(tmp_path: Path) -> None:
    chain, image = load("model1"), png()
    (tmp_path / "phase.png").write_bytes(image)
    encoded = base64.b64encode(image).decode()
    for overlay in (image, tmp_path / "phase.png", str(tmp_path / "phase.png")):
        html = to_html(chain, swing(chain), tmp_path / "o.html", overlay=overlay).read_text()
        assert f'id="exochain-overlay" alt="overlay" src="data:image/png;base64,{encoded}"' in html


def _mismatched(chain: exochain.Chain) -> list[tuple[Trajectory, str]]:
    good = swing(chain)
    other = swing(load("model3"))  # nv=5 like model2, other joints
    nan_q = np.array(good.q)
    nan_q[3, 1] = np.nan
    v, none = good.v, np.zeros((0, 5))
    return [
        (swing(load("model1")), "does not match model2"),
        (other, "does not match model2"),
        (Trajectory(t=np.zeros(0), q=none, v=none, tau=none), "n_t >= 1"),
        (Trajectory(t=good.t, q=nan_q, v=v, tau=v, joint_names=good.joint_names), "non-finite"),
        (Trajectory(t=good.t[::-1], q=good.q, v=v, tau=v), "not increasing"),
        (Trajectory(t=good.t, q=good.q[None], v=v[None], tau=v[None]), "index a batch"),
    ]


@pytest.mark.parametrize("case", range(6))
def test_bad_trajectory_raises_and_writes_nothing(case: int, tmp_path: Path) -> None:
    chain = load("model2")
    traj, fragment = _mismatched(chain)[case]
    with pytest.raises(PlaybackError, match=re.escape(fragment)) as info:
        to_html(chain, traj, tmp_path / "out.html")
    assert "\n" not in str(info.value)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("options", "fragment"),
    [
        ({"fps": 0.0}, "fps=0.0: accepted: a number in [1, 120]"),
        ({"fps": 500}, "fps=500"),
        ({"fps": True}, "fps=True"),
        ({"speed": -1.0}, "speed=-1.0: accepted: a number > 0"),
        ({"speed": float("nan")}, "speed=nan"),
        ({"overlay": b"GIF89a"}, "overlay: accepted: a PNG image"),
        ({"overlay": "/nonexistent/phase.png"}, "cannot read overlay '/nonexistent/phase.png'"),
    ],
)
def test_bad_options_raise(options: dict, fragment: str, tmp_path: Path) -> None:
    chain = load("model1")
    with pytest.raises(PlaybackError, match=re.escape(fragment)):
        to_html(chain, swing(chain), tmp_path / "out.html", **options)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("where", ["/proc/x/out.html", "<dir>", "<missing>/out.html"])
def test_unwritable_path_raises_naming_it(where: str, tmp_path: Path) -> None:
    chain = load("model1")
    target = where.replace("<dir>", str(tmp_path)).replace("<missing>", str(tmp_path / "no"))
    before = sorted(tmp_path.iterdir())
    with pytest.raises(OutputError, match=re.escape(f"cannot write {target!r}")) as info:
        to_html(chain, swing(chain), target)
    assert "\n" not in str(info.value)
    assert sorted(tmp_path.iterdir()) == before


def test_failed_write_leaves_the_old_file_and_no_part(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    chain, out = load("model1"), tmp_path / "out.html"
    out.write_text("old")

    def fail(self: Path, target: Path) -> Path:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(Path, "replace", fail)
    with pytest.raises(OutputError, match="No space left on device"):
        to_html(chain, swing(chain), out)
    assert [p.name for p in tmp_path.iterdir()] == ["out.html"]
    assert out.read_text() == "old"


def test_missing_mesh_gives_one_line_errors(tmp_path: Path) -> None:
    # At load time, Pinocchio's mesh loader fails: a ModelError.
    urdf = tmp_path / "missing.urdf"
    urdf.write_text(MESH_URDF.format(mesh=tmp_path / "nowhere.stl"))
    with pytest.raises(ExochainError) as info:
        exochain.load_model(urdf)
    assert "\n" not in str(info.value)
    # A mesh that disappears after loading: a PlaybackError naming the file, and no page.
    mesh = tmp_path / "foot.stl"
    shutil.copy(Path(load("human").visual_model.geometryObjects[4].meshPath), mesh)
    urdf.write_text(MESH_URDF.format(mesh=mesh))
    chain = exochain.load_model(urdf)
    mesh.unlink()
    with pytest.raises(
        PlaybackError, match=re.escape(f"mesh file {str(mesh)!r} (leg_0) not found")
    ):
        to_html(chain, swing(chain), tmp_path / "out.html")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["missing.urdf"]


def test_chain_without_visuals_plays_an_empty_animation(tmp_path: Path) -> None:
    from tests.conftest import PENDULUM_URDF

    chain = exochain.load_model(PENDULUM_URDF)
    html = to_html(chain, swing(chain, 1.0), tmp_path / "p.html").read_text()
    assert commands_of(html)[0] == 31
    assert animation_of(commands_of(html)[1]) == []


def _server_children() -> list[int]:
    """Our child processes that run a meshcat server."""
    pids = []
    for entry in Path("/proc").iterdir():
        try:
            stat = (entry / "stat").read_text()
            cmdline = (entry / "cmdline").read_bytes()
        except OSError:
            continue
        if int(stat.rsplit(")", 1)[1].split()[1]) == os.getpid() and b"ZMQWebSocket" in cmdline:
            pids.append(int(entry.name))
    return pids


def _get(url: str) -> str:
    with urllib.request.urlopen(url, timeout=10) as response:
        assert response.status == 200
        return response.read().decode("utf-8")


def test_serve_loads_the_animation_and_stops(capsys: pytest.CaptureFixture[str]) -> None:
    chain = load("model1")
    server = serve(chain, swing(chain), block=False)
    try:
        assert server.url.startswith("http://127.0.0.1:") and server.url.endswith("/static/")
        assert f"meshcat playback of model1: {server.url}" in capsys.readouterr().out
        assert "MeshCat" in _get(server.url)
        assert _server_children() == [server.process.pid]
        scene = server.visualizer.static_html()  # the server's own scene, as meshcat holds it
        blobs = re.findall(r'fetch\("data:application/octet-binary;base64,([^"]+)"', scene)
        commands = [umsgpack.unpackb(base64.b64decode(b)) for b in blobs]
        clips = animation_of(commands)
        assert {c["path"] for c in clips} == visual_nodes(chain)
        assert all(len(c["clip"]["tracks"][0]["keys"]) == 61 for c in clips)
    finally:
        server.close()
    assert server.process.poll() is not None
    assert _server_children() == []
    with pytest.raises(ProcessLookupError):
        os.kill(server.process.pid, 0)
    with pytest.raises(urllib.error.URLError):
        _get(server.url)
    server.close()  # twice is harmless


def test_serve_blocks_until_interrupted(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    chain, pages = load("model1"), []
    real_sleep = time.sleep

    def interrupt_once(seconds: float) -> None:  # Ctrl-C while serving
        if pages:
            return real_sleep(seconds)
        pages.append(_get(capsys.readouterr().out.split()[-1]))
        raise KeyboardInterrupt

    monkeypatch.setattr(time, "sleep", interrupt_once)  # the sleep of the serving loop
    server = serve(chain, swing(chain))  # block=True: returns once interrupted, closed
    assert "MeshCat" in pages[0]
    assert server.process.poll() is not None
    assert _server_children() == []


def test_serve_on_a_taken_port_raises() -> None:
    chain = load("model1")
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        with pytest.raises(PlaybackError, match=f"port {port} on 127.0.0.1 is in use"):
            serve(chain, swing(chain), port=port, block=False)
    assert _server_children() == []


@pytest.mark.parametrize("port", [0, 70000, "7000", True, 7000.0])
def test_serve_rejects_bad_ports(port: object) -> None:
    chain = load("model1")
    with pytest.raises(PlaybackError, match="accepted: None or an integer in"):
        serve(chain, swing(chain), port=port, block=False)  # type: ignore[arg-type]


UUID1 = re.compile(r"[0-9a-f]{8}-[0-9a-f]{4}-1[0-9a-f]{3}-[0-9a-f]{4}-[0-9a-f]{12}")


def test_pages_hold_stable_ids_and_nothing_of_the_machine(tmp_path: Path) -> None:
    chain = load("model2")
    traj = swing(chain)
    first, second = tmp_path / "a.html", tmp_path / "b.html"
    to_html(chain, traj, first, fps=10)
    to_html(chain, traj, second, fps=10)  # a new scene: meshcat made new uuid1s
    assert first.read_bytes() == second.read_bytes()
    _, commands = commands_of(first.read_text())
    text = json.dumps([str(c) for c in commands])
    assert not UUID1.search(text)  # no MAC address, no time stamp
    ids = re.findall(r"'uuid': '([0-9a-f-]{36})'", text)
    assert ids and all(uuid.UUID(i).version == 5 for i in ids)
    for command in commands:  # a mesh names its geometry and material by the stable ids
        if command["type"] == "set_object":
            obj = command["object"]
            assert obj["object"]["geometry"] == obj["geometries"][0]["uuid"]
            assert obj["object"]["material"] == obj["materials"][0]["uuid"]
