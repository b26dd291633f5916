"""Mimic joints are modelled, not ignored: q3 = 2 q2 + 0.1 on the three-link arm, checked against the same arm
built with joint3 independent (the coupling is q_full = (q1, q2, 2 q2 + 0.1), so v_full = J v with J below)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import pinsmc
from pinsmc.cli import main

ARM = (pinsmc.model.loading.ROBOTS_DIR / "three_link.urdf").read_text()
LIMIT3 = '<limit lower="-6.2832" upper="6.2832" effort="150" velocity="10"/>'
MIMIC = ARM.replace(LIMIT3, LIMIT3 + '<mimic joint="joint2" multiplier="2" offset="0.1"/>')
J = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 2.0]])


@pytest.fixture(scope="module")
def robots() -> tuple[pinsmc.RobotModel, pin.Model]:
    return pinsmc.load_robot(MIMIC), pin.buildModelFromXML(ARM)


def full_configuration(q: np.ndarray) -> np.ndarray:
    return np.array([q[0], q[1], 2.0 * q[1] + 0.1])


def test_the_mimic_joint_is_not_a_degree_of_freedom(robots):
    robot, _ = robots
    assert (robot.nq, robot.nv) == (2, 2) and robot.joint_names == ["joint1", "joint2"]
    assert [str(r) for r in robot.mimic_joints] == ["joint3 = 2 * joint2 + 0.1"]
    assert robot.body_joint_names == ["joint1", "joint2", "joint3"] and robot.total_mass == pytest.approx(6.0)
    with pytest.raises(pinsmc.errors.UnknownNameError, match="unknown joint 'joint3'"):
        robot.joint_index("joint3")


def test_dynamics_match_the_coupled_full_model(robots, rng):
    robot, full = robots
    data = full.createData()
    for _ in range(5):
        q, v, a = rng.uniform(-2, 2, 2), rng.uniform(-1, 1, 2), rng.uniform(-1, 1, 2)
        qf, vf = full_configuration(q), J @ v
        mass_full = pin.crba(full, data, qf)
        mass_full = np.triu(mass_full) + np.triu(mass_full, 1).T
        np.testing.assert_allclose(robot.mass_matrix(q), J.T @ mass_full @ J, atol=1e-10)
        np.testing.assert_allclose(robot.gravity(q), J.T @ pin.computeGeneralizedGravity(full, data, qf), atol=1e-10)
        # tau = J^T (M_full (J a) + h_full): the mimic's acceleration is 2 a2 (no J' term: J is constant)
        tau = J.T @ pin.rnea(full, data, qf, vf, J @ a)
        np.testing.assert_allclose(robot.inverse_dynamics(q, v, a), tau, atol=1e-9)
        np.testing.assert_allclose(robot.forward_dynamics(q, v, tau), a, atol=1e-9)
        assert robot.potential_energy(q) == pytest.approx(pin.computePotentialEnergy(full, data, qf), abs=1e-10)
        assert robot.kinetic_energy(q, v) == pytest.approx(pin.computeKineticEnergy(full, data, qf, vf), abs=1e-10)


LIMIT2 = '<limit lower="-6.2832" upper="6.2832" effort="300" velocity="10"/>'
MIDDLE = ARM.replace(LIMIT2, LIMIT2 + '<mimic joint="joint1" multiplier="2" offset="0.1"/>')
"""The mimic joint not last: joint2 follows joint1 (q2 = 2 q1 + 0.1) and joint3 hangs after it."""


def test_a_mimic_joint_with_joints_after_it(rng):
    """M, forward dynamics and their repeated calls on one RobotModel (its data reused) against the full arm:
    Pinocchio 4.1's CRBA on reused data gives this model a wrong coupling term (pinsmc uses fresh data)."""
    assert MIDDLE.count("<mimic") == 1 and MIDDLE.index("<mimic") < MIDDLE.index('name="joint3"')
    robot, full = pinsmc.load_robot(MIDDLE), pin.buildModelFromXML(ARM)
    assert robot.joint_names == ["joint1", "joint3"]
    jac = np.array([[1.0, 0.0], [2.0, 0.0], [0.0, 1.0]])
    data = full.createData()
    for _ in range(6):
        q, v, a = rng.uniform(-2, 2, 2), rng.uniform(-1, 1, 2), rng.uniform(-1, 1, 2)
        qf = np.array([q[0], 2.0 * q[0] + 0.1, q[1]])
        robot.inverse_dynamics(q, v, a)  # leave the data of another call behind
        mass_full = pin.crba(full, data, qf)
        mass_full = np.triu(mass_full) + np.triu(mass_full, 1).T
        np.testing.assert_allclose(robot.mass_matrix(q), jac.T @ mass_full @ jac, atol=1e-10)
        tau = jac.T @ pin.rnea(full, data, qf, jac @ v, jac @ a)
        np.testing.assert_allclose(robot.forward_dynamics(q, v, tau), a, atol=1e-9)


@pytest.mark.slow
def test_a_mimic_robot_simulates_and_conserves_energy(robots):
    robot, _ = robots
    plant = pinsmc.Plant(robot)
    result = pinsmc.simulate(plant, pinsmc.controllers.make("open_loop", robot),
                             pinsmc.references.Sinusoid(amplitude=0.0, offset=[0.3, 0.2]), duration=1.0, dt=1e-3,
                             q0=np.array([0.3, 0.2]), v0=np.array([0.5, -0.5]), integrator="rk4")
    assert result.success
    energy = np.array([plant.energy(q, v) for q, v in zip(result.q, result.v, strict=True)])
    assert np.ptp(result.q) > 0.1 and np.abs(energy - energy[0]).max() < 1e-6 * abs(energy[0])


def test_controllers_that_invert_m_run_on_a_mimic_robot(robots):
    robot, _ = robots
    reference = pinsmc.references.Sinusoid(amplitude=0.2, offset=[0.3, 0.2], size=2)
    for name in ("ntsmc", "antsmc"):
        result = pinsmc.simulate(pinsmc.Plant(robot), pinsmc.controllers.make(name, robot), reference,
                                 duration=0.3, dt=1e-3)
        assert result.success, name


def test_locking_the_mimicked_joint_locks_its_mimic(robots):
    robot = pinsmc.load_robot(MIMIC, lock_joints={"joint2": 0.5})
    assert robot.joint_names == ["joint1"] and robot.mimic_joints == []
    assert robot.source.locked_joints == {"joint2": 0.5, "joint3": pytest.approx(1.1)}
    tool = robot.frame_placement(np.array([0.0]), "tool").translation
    # links of 1 m about -y: link 2 at 0.5 rad, link 3 at 0.5 + (2 * 0.5 + 0.1) = 1.6 rad from the horizontal
    np.testing.assert_allclose(tool[[0, 2]], [1.0 + np.cos(0.5) + np.cos(1.6), np.sin(0.5) + np.sin(1.6)], atol=1e-12)
    with pytest.raises(pinsmc.errors.InvalidParameterError, match="joint 'joint3' mimics 'joint2'.*lock 'joint2'"):
        pinsmc.load_robot(MIMIC, lock_joints=["joint3"])


def test_inspect_shows_the_relation(tmp_path, capsys):
    urdf = tmp_path / "mimic.urdf"
    urdf.write_text(MIMIC)
    assert main(["inspect", str(urdf)]) == 0
    out = capsys.readouterr().out
    assert "robot three_link: 2 DOF" in out
    assert "mimic joint (not a DOF): joint3 = 2 * joint2 + 0.1" in out


def test_a_side_file_entry_for_a_mimic_joint_is_refused(tmp_path):
    urdf = tmp_path / "mimic.urdf"
    urdf.write_text(MIMIC)
    (tmp_path / "mimic.side.toml").write_text("[armature]\njoint3 = 0.1\n")
    with pytest.raises(pinsmc.errors.InvalidParameterError, match=r"side file \[armature\]: joint 'joint3' is a "
                       r"mimic joint \(joint3 = 2 \* joint2 \+ 0.1\), not a degree of freedom; give the value to "
                       r"'joint2'"):
        pinsmc.load_robot(urdf)


def test_the_workspace_of_a_mimic_arm_uses_its_true_mass_matrix():
    """model.workspace (the gains' design) on the arm with the mimic joint mid-chain: |M^-1| over the samples
    equals the one from RobotModel.mass_matrix on the same configurations (CRBA on reused data would not)."""
    from pinsmc.model.workspace import workspace

    robot = pinsmc.load_robot(MIDDLE)
    space = workspace(robot, samples=16, seed=3)
    rng = np.random.default_rng(3)
    configurations = [robot.neutral()] + [robot.random_configuration(rng) for _ in range(15)]
    expected = np.max([np.abs(np.linalg.inv(robot.mass_matrix(q))) for q in configurations], axis=0)
    np.testing.assert_allclose(space.inverse_abs_max, expected, rtol=1e-12)
