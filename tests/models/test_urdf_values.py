"""Malformed numbers in a URDF are errors, never Pinocchio's silent zeros."""

from __future__ import annotations

import sys
import types
from pathlib import Path

import pinocchio as pin
import pytest

from exochain import ModelError, load_model
from exochain.models._urdf_values import check_tree
from exochain.models._xml import parse_urdf_root
from exochain.models.limbs import mount
from tests.hostile.payloads import BILLION_LAUGHS, urdf

MALFORMED = {
    "mass nan": ({"mass": "nan"}, "<mass value='nan'>: accepted: a finite decimal number >= 0"),
    "mass inf": ({"mass": "inf"}, "<mass value='inf'>"),
    "mass overflows": ({"mass": "1e400"}, "<mass value='1e400'>"),
    "mass hex": ({"mass": "0x10"}, "<mass value='0x10'>"),
    "mass underscores": ({"mass": "1_0"}, "<mass value='1_0'>"),
    "mass two numbers": ({"mass": "1 2"}, "<mass value='1 2'>"),
    "mass negative": ({"mass": "-2"}, "<mass value='-2'>: accepted: a finite decimal number >= 0"),
    "origin xyz nan": ({"xyz": "nan 0 0"}, "joint 'pivot' <origin xyz='nan 0 0'>: accepted: 3"),
    "origin xyz two": ({"xyz": "0 0"}, "<origin xyz='0 0'>: accepted: 3 finite decimal numbers"),
    "origin rpy inf": ({"rpy": "0 inf 0"}, "<origin rpy='0 inf 0'>"),
    "inertia nan": ({"ixx": "nan"}, "link 'bob' <inertia ixx='nan'>"),
    "inertia negative": ({"ixx": "-1"}, "non-physical inertia, principal moments [-1.0, 0.0"),
    "inertia triangle": (
        {"ixx": "0.1", "iyy": "0.1", "izz": "0.5"},
        "principal moments [0.1, 0.1, 0.5]; accepted: each >= 0 and <= the sum of the others",
    ),
    "limit lower > upper": ({"lower": "2", "upper": "-2"}, "accepted: lower <= upper"),
    "limit nan": ({"upper": "nan"}, "<limit upper='nan'>"),
    "effort negative": ({"effort": "-1"}, "<limit effort='-1'>: accepted: a finite decimal"),
    "zero axis": ({"axis": "0 0 0"}, "<axis xyz='0 0 0'>: accepted: a non-zero direction"),
    "axis nan": ({"axis": "0 nan 1"}, "<axis xyz='0 nan 1'>"),
    "no mass moved": ({"mass": "0"}, "joint 'pivot' moves no mass"),
}


@pytest.mark.parametrize("name", sorted(MALFORMED))
def test_malformed_numbers_are_refused(name: str) -> None:
    values, fragment = MALFORMED[name]
    with pytest.raises(ModelError) as info:
        load_model(urdf(**values))
    assert fragment in str(info.value)
    assert "\n" not in str(info.value)


def test_pinocchio_alone_turns_a_nan_mass_into_a_silent_zero() -> None:
    """Why the check exists: urdfdom drops the inertial it cannot parse, Pinocchio goes on."""
    model = pin.buildModelFromXML(urdf(mass="nan"))
    assert model.inertias[model.getJointId("pivot")].mass == 0.0
    model = pin.buildModelFromXML(urdf(lower="2", upper="-2"))
    assert model.lowerPositionLimit[0] > model.upperPositionLimit[0]


def test_physical_corner_cases_stay_legal() -> None:
    load_model(urdf())  # a point mass: exactly zero inertia
    chain = load_model("model3")  # massless carriages between the base joints
    assert chain.model.inertias[chain.model.getJointId("base_x")].mass == 0.0
    load_model(urdf(ixx="1", iyy="1", izz="2"))  # the triangle inequality holds with equality


def test_an_entity_standing_for_a_mass_is_refused() -> None:
    text = urdf(mass="&m;").replace(
        '<?xml version="1.0"?>', '<?xml version="1.0"?>\n<!DOCTYPE robot [<!ENTITY m "nan">]>'
    )
    with pytest.raises(ModelError, match=r"<string>:2: a DOCTYPE/ENTITY declaration"):
        load_model(text)


def test_a_billion_laughs_is_refused_at_once(tmp_path: Path) -> None:
    path = tmp_path / "laughs.urdf"
    path.write_text(BILLION_LAUGHS, encoding="utf-8")
    # Refused by the declaration check, before any expansion (which would need gigabytes).
    for source in (BILLION_LAUGHS, path):
        with pytest.raises(ModelError, match="DOCTYPE"):
            load_model(source)
    with pytest.raises(ModelError, match="DOCTYPE"):
        mount(BILLION_LAUGHS, ["pivot"])


def test_a_limb_is_checked_before_it_is_turned_upright() -> None:
    with pytest.raises(ModelError, match=r"<string>: link 'bob' <mass value='nan'>"):
        mount(urdf(mass="nan"), ["pivot"], base="fixed")


def _edit(old: str, new: str) -> str:
    text = urdf()
    assert old in text
    return text.replace(old, new)


TREES = {
    "missing parent link": (('<parent link="frame"/>', '<parent link="nope"/>'), "joins 'nope'"),
    "unknown joint type": (('type="revolute"', 'type="hinge"'), "has type 'hinge'; accepted:"),
    "no limit": (
        ('<limit lower="-6" upper="6" effort="100" velocity="100"/>', ""),
        "needs <limit effort=... velocity=...>",
    ),
    "link named twice": (('<link name="bob">', '<link name="frame">'), "named 'frame' twice"),
    "two roots": (('<link name="frame"/>', '<link name="frame"/><link name="extra"/>'), "2 root"),
    "unnamed link": (('<link name="frame"/>', '<link name="frame"/><link/>'), "without a name"),
    "two parents": (
        (
            "</robot>",
            '<joint name="j2" type="fixed"><parent link="frame"/><child link="bob"/>'
            "</joint></robot>",
        ),
        "link 'bob' has two parent joints",
    ),
    "cycle": (
        (
            "</robot>",
            '<link name="a"/><link name="b"/>'
            '<joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>'
            '<joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint></robot>',
        ),
        "form a cycle",
    ),
}


@pytest.mark.parametrize("name", sorted(TREES))
def test_a_malformed_tree_is_one_line_before_pinocchio_prints_to_stderr(
    name: str, capfd: pytest.CaptureFixture[str]
) -> None:
    (old, new), fragment = TREES[name]
    with pytest.raises(ModelError) as info:
        load_model(_edit(old, new))
    assert fragment in str(info.value) and "\n" not in str(info.value)
    assert capfd.readouterr().err == ""  # urdfdom never saw it


def _lines_run_checking_a_chain(n_links: int) -> int:
    """Python lines executed inside ``check_tree`` for a straight chain of ``n_links``."""
    links = "".join(f'<link name="l{i}"/>' for i in range(n_links))
    joints = "".join(
        f'<joint name="j{i}" type="fixed"><parent link="l{i}"/><child link="l{i + 1}"/></joint>'
        for i in range(n_links - 1)
    )
    root = parse_urdf_root(f"<robot name='deep'>{links}{joints}</robot>", "deep")
    count = 0

    def local(frame: types.FrameType, event: str, arg: object) -> object:
        nonlocal count
        count += event == "line"
        return local

    def outer(frame: types.FrameType, event: str, arg: object) -> object:
        return local if frame.f_code is check_tree.__code__ else None

    sys.settrace(outer)
    try:
        check_tree(root, "deep")
    finally:
        sys.settrace(None)
    return count


def test_a_deep_chain_is_checked_in_linear_time() -> None:
    # Counted, not timed: a walk from every link up to the root would run ~n^2/2 lines
    # (16x for 4x the links); the check must stay linear (4x), whatever the machine's load.
    small, large = (_lines_run_checking_a_chain(n) for n in (5000, 20000))
    assert 3.9 < large / small < 4.1, (small, large)
