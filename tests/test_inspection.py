"""``pinsmc inspect``'s warnings on suspicious kinematics (pinsmc.model.inspection)."""

from __future__ import annotations

from pathlib import Path

import pytest

import pinsmc
from pinsmc.model.inspection import summarize

TWO_LINK = Path(__file__).parents[1] / "robots" / "two_link.urdf"
ELBOW_ORIGIN = '<origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/>'


def coaxial_two_link(offset: str) -> pinsmc.RobotModel:
    """The two-link arm with its elbow moved onto the shoulder's axis (the y axis), ``offset`` off it."""
    text = TWO_LINK.read_text()
    assert text.count(ELBOW_ORIGIN) == 1
    return pinsmc.load_robot(text.replace(ELBOW_ORIGIN, f'<origin xyz="{offset} 0.3 0"/><axis xyz="0 -1 0"/>'),
                             side_file=TWO_LINK.with_suffix(".side.toml"))


def test_a_joint_on_its_parents_axis_is_flagged() -> None:
    """A SolidWorks export of the SO-100 put its shoulder pitch on the shoulder rotation's axis (0.1 mm apart);
    the same defect on the two-link arm: the elbow 0.3 m along the shoulder's axis."""
    warnings = [w for w in summarize(coaxial_two_link("0.0")).warnings if "same line" in w]
    assert warnings == ["elbow: turns about the same line as its parent joint shoulder (0 mm apart at the neutral "
                        "posture): fine for a gripper's drive on a wrist, but two arm joints never do (a misplaced "
                        "joint frame in an export?)"]
    assert not [w for w in summarize(coaxial_two_link("0.002")).warnings if "same line" in w]  # 2 mm: parallel


@pytest.mark.parametrize("name", ["two_link", "three_link", "stress_arm", "ur5", "panda", "kinova", "xarm7", "z1",
                                  "double_pendulum"])
def test_no_shipped_or_example_arm_is_flagged(name: str) -> None:
    assert not [w for w in summarize(pinsmc.load_robot(name)).warnings if "same line" in w]
