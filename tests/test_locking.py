"""Locking joints (``load_robot(..., lock_joints=...)``): continuous joints at an angle, links named like joints."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import pinsmc
from pinsmc.errors import InvalidParameterError

INERTIA = '<inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/>'
SPIN = f"""<robot name="spin_arm">
  <link name="base"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="5"/></joint>
  <link name="upper"><inertial><origin xyz="0.3 0 0"/><mass value="1.0"/>{INERTIA}</inertial></link>
  <joint name="spin" type="continuous"><parent link="upper"/><child link="wheel"/><origin xyz="0.6 0 0"/>
    <axis xyz="1 0 0"/><limit effort="5" velocity="5"/></joint>
  <link name="wheel"><inertial><origin xyz="0.1 0 0.2"/><mass value="0.5"/>{INERTIA}</inertial>
    <visual><origin xyz="0.1 0 0.2"/><geometry><box size="0.05 0.05 0.05"/></geometry></visual></link>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="0.6 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="50" velocity="5"/></joint>
  <link name="fore"><inertial><origin xyz="0.2 0 0"/><mass value="0.4"/>{INERTIA}</inertial></link>
</robot>"""
"""A wheel on a continuous joint along the upper arm, its mass 0.2 m off the axis: its angle moves the load."""
CLASH = f"""<robot name="clash">
  <link name="base"/>
  <joint name="wrist" type="revolute"><parent link="base"/><child link="gripper"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="5"/></joint>
  <link name="gripper"><inertial><origin xyz="0.1 0 0"/><mass value="1.0"/>{INERTIA}</inertial></link>
  <joint name="gripper" type="revolute"><parent link="gripper"/><child link="jaw"/><origin xyz="0.2 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="10" velocity="5"/></joint>
  <link name="jaw"><inertial><origin xyz="0.05 0 0"/><mass value="0.2"/>{INERTIA}</inertial>
    <visual><origin xyz="0.05 0 0"/><geometry><box size="0.02 0.02 0.02"/></geometry></visual></link>
</robot>"""
"""The SO-100's naming: the joint ``gripper`` hangs from the link ``gripper``."""


def test_a_continuous_joint_is_locked_at_an_angle() -> None:
    full = pinsmc.load_robot(SPIN)
    locked = pinsmc.load_robot(SPIN, lock_joints={"spin": 0.7})
    assert locked.joint_names == ["shoulder", "elbow"] and locked.nq == 2
    assert locked.source.locked_joints == {"spin": 0.7}
    assert full.joint_names == ["shoulder", "elbow", "spin"]  # Pinocchio's depth-first order
    for shoulder, elbow in ((0.0, 0.0), (0.4, -0.3)):
        q_full = full.configuration_from_coordinates(np.array([shoulder, elbow, 0.7]))
        np.testing.assert_allclose(locked.gravity(np.array([shoulder, elbow])), full.gravity(q_full)[:2],
                                   atol=1e-12)
    at_zero = pinsmc.load_robot(SPIN, lock_joints=["spin"])  # the list form: at the reference posture, 0 rad
    tilted = np.array([0.4, 0.0])  # the arm tilted: the wheel's offset now has a lever about the shoulder
    assert abs(at_zero.gravity(tilted)[0] - locked.gravity(tilted)[0]) > 0.05  # measured 0.09 N m


def test_a_link_named_like_the_locked_joint() -> None:
    full = pinsmc.load_robot(CLASH)
    for lock in (["gripper"], {"gripper": 0.0}):
        robot = pinsmc.load_robot(CLASH, lock_joints=lock)
        assert robot.joint_names == ["wrist"]
        frame = robot.pin_model.frames[robot.frame_id("gripper")]
        assert frame.type == pin.FrameType.BODY  # the name means the link
        for wrist in (0.0, 0.8):
            np.testing.assert_allclose(robot.frame_placement(np.array([wrist]), "gripper").homogeneous,
                                       full.frame_placement(np.array([wrist, 0.0]), "gripper").homogeneous,
                                       atol=1e-12)
            np.testing.assert_allclose(robot.gravity(np.array([wrist])), full.gravity(np.array([wrist, 0.0]))[:1],
                                       atol=1e-12)


FIXED_CLASH = f"""<robot name="fixed_clash">
  <link name="base"/>
  <joint name="wrist" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="5"/></joint>
  <link name="arm"><inertial><origin xyz="0.1 0 0"/><mass value="1.0"/>{INERTIA}</inertial></link>
  <joint name="tool" type="fixed"><parent link="arm"/><child link="tool"/><origin xyz="0.3 0 0"/></joint>
  <link name="tool"><inertial><origin xyz="0.02 0 0"/><mass value="0.1"/>{INERTIA}</inertial></link>
  <joint name="j3" type="revolute"><parent link="arm"/><child link="l3"/><origin xyz="0.2 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="10" velocity="5"/></joint>
  <link name="l3"><inertial><origin xyz="0.05 0 0"/><mass value="0.2"/>{INERTIA}</inertial></link>
</robot>"""
"""A fixed joint named like its child link, and another joint to lock."""


def test_a_fixed_joint_named_like_its_link_does_not_stop_locking() -> None:
    full = pinsmc.load_robot(FIXED_CLASH)
    robot = pinsmc.load_robot(FIXED_CLASH, lock_joints=["j3"])
    assert robot.joint_names == ["wrist"]
    np.testing.assert_allclose(robot.frame_placement(np.array([0.6]), "tool").homogeneous,
                               full.frame_placement(np.array([0.6, 0.0]), "tool").homogeneous, atol=1e-12)


@pytest.mark.parametrize(("urdf", "lock", "full_q"), [
    (SPIN, {"spin": 0.7}, lambda q: np.r_[q, 0.7]), (CLASH, ["gripper"], lambda q: np.r_[q, 0.0])],
    ids=["continuous-at-0.7", "link-named-like-joint"])
def test_the_visual_model_of_a_locked_robot_is_placed_as_the_full_robots(urdf, lock, full_q) -> None:
    """The 3-D viewer rebuilds the locked robot from the URDF: the same welds (angle, names) as the dynamics."""
    from pinsmc.viz.visuals import build_visual_model

    full, robot = pinsmc.load_robot(urdf), pinsmc.load_robot(urdf, lock_joints=lock)
    ours, theirs = build_visual_model(robot), build_visual_model(full)
    assert [item.geometry_name for item in ours.items] == [item.geometry_name for item in theirs.items]
    for coordinates in (np.zeros(robot.nv), np.full(robot.nv, 0.5)):
        q = robot.configuration_from_coordinates(coordinates)
        q_full = full.configuration_from_coordinates(full_q(coordinates))
        np.testing.assert_allclose(ours.placements(q), theirs.placements(q_full), atol=1e-12)


def test_a_joint_of_several_degrees_of_freedom_is_refused_by_name() -> None:
    planar = Path(__file__).parent / "data" / "planar_glide.urdf"
    with pytest.raises(InvalidParameterError, match="joint 'glide' has 3 degrees of freedom; only one-degree"):
        pinsmc.load_robot(planar, lock_joints={"glide": 0.0})
