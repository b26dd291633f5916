"""MuJoCo as a peer: the same URDF, the same computed-torque law written in Python, RK4 at the same step.

MuJoCo compiles the robot's URDF with its visuals and collisions removed (inertials only), joint damping
and friction zeroed, contacts and constraints disabled, the locked joints welded, pinsmc's armature and
gravity copied, and ``mjINT_RK4`` at ``dt``. Each step the controller needs M(q) and the bias forces at
the current state: ``mj_fwdPosition`` + ``mj_fwdVelocity`` compute them (the least MuJoCo offers; a
``mj_step`` with RK4 leaves the last stage's quantities in ``mjData``, not the new state's), then
``mj_fullM`` expands M, the law and the saturation run in numpy and ``qfrc_applied`` carries the torque.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np

try:
    import mujoco
except ImportError:  # the peer is optional: pip install 'pinsmc[bench]'
    mujoco = None


def available() -> bool:
    """True when the ``mujoco`` package is importable (the ``bench`` extra)."""
    return mujoco is not None


def _inertial_urdf(urdf_xml: str, locked: set[str]) -> str:
    """The URDF with only what the dynamics need: no visuals, collisions, dynamics; locked joints fixed."""
    root = ET.fromstring(urdf_xml)
    for link in root.iter("link"):
        for tag in ("visual", "collision"):
            for child in link.findall(tag):
                link.remove(child)
    for joint in root.iter("joint"):
        for child in joint.findall("dynamics"):
            joint.remove(child)
        if joint.get("name") in locked:
            joint.set("type", "fixed")
    extension = ET.SubElement(root, "mujoco")
    ET.SubElement(extension, "compiler", discardvisual="true", fusestatic="false", balanceinertia="true",
                  boundinertia="1e-12")
    return ET.tostring(root, encoding="unicode")


class MujocoComputedTorque:
    """A MuJoCo model of ``robot`` (a :class:`pinsmc.RobotModel`) and a Python computed-torque loop on it."""

    def __init__(self, robot, dt: float, mass_scale: float = 1.0) -> None:
        xml = _inertial_urdf(robot.source.urdf_xml, set(robot.source.locked_joints))
        model = mujoco.MjModel.from_xml_string(xml)
        if model.nv != robot.nv:
            raise ValueError(f"MuJoCo model has nv={model.nv}, pinsmc's {robot.nv}")
        model.body_mass[:] *= mass_scale
        model.body_inertia[:] *= mass_scale
        model.dof_armature[:] = robot.armature
        model.dof_damping[:] = 0.0
        model.dof_frictionloss[:] = 0.0
        model.opt.gravity[:] = robot.gravity_vector
        model.opt.timestep = dt
        model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
        model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT | mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
        self.model, self.data = model, mujoco.MjData(model)
        self.limit = np.asarray(robot.effort_limit, dtype=float)
        self.mass = np.zeros((model.nv, model.nv))

    def run(self, q0: np.ndarray, position: np.ndarray, velocity: np.ndarray, acceleration: np.ndarray,
            kp: float, kd: float) -> np.ndarray:
        """Track the sampled reference (one row per step) from ``q0`` at rest; returns the final q."""
        model, data, mass, limit = self.model, self.data, self.mass, self.limit
        mujoco.mj_resetData(model, data)
        data.qpos[:] = q0
        fwd_position, fwd_velocity, full_m, step = (mujoco.mj_fwdPosition, mujoco.mj_fwdVelocity,
                                                    mujoco.mj_fullM, mujoco.mj_step)
        qpos, qvel, applied, bias = data.qpos, data.qvel, data.qfrc_applied, data.qfrc_bias
        for k in range(position.shape[0]):
            fwd_position(model, data)
            fwd_velocity(model, data)
            full_m(model, data, mass)
            a = acceleration[k] + kp * (position[k] - qpos) + kd * (velocity[k] - qvel)
            tau = mass @ a + bias
            np.clip(tau, -limit, limit, out=tau)
            applied[:] = tau
            step(model, data)
        return qpos.copy()
