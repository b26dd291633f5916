"""The robot matrix of docs/design.md: one designed controller on one arm against a perturbed, faulty plant.

Plant: masses x1.2, viscous + Coulomb friction of 5 % / 10 % of each joint's largest nominal torque along the
reference, saturation at the URDF effort limits, a 30 % loss of effectiveness on the second joint from 5 s.
Reference: per joint a 0.25 Hz sinusoid of min(0.3 rad, range / 6) around the posture chosen by
:func:`pinsmc.model.posture.quiet_posture` (the rule is the robot's, never per robot by hand). Sampled at ``dt``, 10 s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

import pinsmc
from pinsmc import metrics
from pinsmc.model.posture import quiet_posture, sinusoid_amplitudes
from pinsmc.plant import Actuation, Friction, LossOfEffectiveness, Plant, Saturation
from pinsmc.references import Sinusoid
from pinsmc.sensing import MeasurementChain, encoder

PANDA_FINGERS = ["panda_finger_joint1", "panda_finger_joint2"]
MATRIX_ROBOTS = ["two_link", "three_link", "ur5", "panda", "ur10", "stress_arm", "double_pendulum", "kinova", "xarm7",
                 "z1"]
MATRIX_CONTROLLERS = ["smc", "asmc", "ntsmc", "antsmc", "direction_asmc"]  # direction_asmc: B = I here
"""Extend by name: any registered controller whose defaults are designed."""
OFFSET = (0.2, 0.05)
"""``run_case``'s large initial offset on every joint: 0.2 rad (revolute, continuous), 0.05 m (prismatic)."""
OFFSET_CONTROLLERS = [*MATRIX_CONTROLLERS, "monitoring_smc"]
"""The laws run from OFFSET: the matrix's and the monitoring-function law."""
FREQUENCY = 2 * np.pi * 0.25  # [rad/s]
DURATION = 10.0
FAULT_START = 5.0
TORQUE_SHARE = 0.4


def realistic_chain(bits: int = 16, velocity: str = "backward_difference",
                    computation_delay: int = 1) -> tuple[MeasurementChain, Actuation]:
    """An encoder of ``bits`` bits, velocity by ``velocity``, a computation delay of whole samples.

    ``run_case``'s ``sensing`` and ``actuation``: ``sensing, actuation = realistic_chain()``,
    ``run_case("ur5", "smc", sensing=sensing, actuation=actuation)``.
    """
    return encoder(bits, velocity), Actuation(delay_samples=computation_delay)


def sensed_case(robot_name: str, controller: str, bits: int, budget: float,
                dt: float = 1e-3) -> tuple[Outcome, pinsmc.controllers.SensorDesign]:
    """One case with :func:`realistic_chain` (``bits``, one-sample delay), the gains and the velocity estimator
    designed for it within ``budget`` (a share of each joint's effort)."""
    robot = load_matrix_robot(robot_name)
    sensing, actuation = realistic_chain(bits)
    design = pinsmc.controllers.design(controller, robot, dt, sensing=sensing, actuation=actuation, budget=budget)
    assert isinstance(design, pinsmc.controllers.SensorDesign)
    chain = sensing.with_velocity(design.velocity, **design.velocity_options)
    return run_case(robot_name, controller, dt, robot, sensing=chain, actuation=actuation, params=design.params), design


def load_matrix_robot(name: str) -> pinsmc.RobotModel:
    return pinsmc.load_robot(name, lock_joints=PANDA_FINGERS if name == "panda" else ())


def reference(robot: pinsmc.RobotModel) -> Sinusoid:
    return Sinusoid(amplitude=sinusoid_amplitudes(robot), frequency=FREQUENCY, offset=quiet_posture(robot))


def nominal_torques(robot: pinsmc.RobotModel, ref: Sinusoid) -> np.ndarray:
    """|M(q_d) q_d'' + C q_d' + G| along the reference, on a 10 ms grid, shape (N, nv) [N m]."""
    grid = ref.sample_grid(np.arange(0.0, DURATION, 0.01))
    return np.array([np.abs(robot.inverse_dynamics(robot.configuration_from_coordinates(p), v, a))
                     for p, v, a in zip(grid.position, grid.velocity, grid.acceleration, strict=True)])


def plant(robot: pinsmc.RobotModel, ref: Sinusoid, actuation: Actuation | None = None) -> Plant:
    peak = nominal_torques(robot, ref).max(axis=0)
    speed = np.abs(ref.sample_grid(np.arange(0.0, DURATION, 0.01)).velocity).max(axis=0)
    effectiveness = np.ones(robot.nv)
    effectiveness[1] = 0.7
    effects = [Saturation(), Friction(viscous=0.05 * peak / speed, coulomb=0.10 * peak),
               LossOfEffectiveness(effectiveness=effectiveness, start=FAULT_START)]
    return Plant(robot.perturbed(mass_scale=1.2), effects, actuation)


@dataclass
class Outcome:
    status: str
    max_error: np.ndarray  # over 6-10 s [rad]
    saturated: np.ndarray  # fraction of the run per joint
    growth: dict[str, np.ndarray]  # estimate at 10 s / at 5 s
    result: object


def offset_start(robot: pinsmc.RobotModel, ref: Sinusoid, offset: tuple[float, float]) -> np.ndarray:
    """The reference's start moved by ``offset = (rad, m)`` on every joint: the angle on revolute and continuous
    joints, the length on prismatic ones (on the manifold)."""
    model = robot.pin_model
    delta = np.zeros(robot.nv)
    for joint in model.joints[1:]:
        prismatic = "Prismatic" in joint.shortname()
        delta[joint.idx_v:joint.idx_v + joint.nv] = offset[1] if prismatic else offset[0]
    start = robot.configuration_from_coordinates(ref.sample(0.0).position)
    return pin.integrate(model, start, delta)


def run_case(robot_name: str, controller: str, dt: float = 1e-3, robot: pinsmc.RobotModel | None = None, *,
             sensing: MeasurementChain | None = None, actuation: Actuation | None = None,
             params: dict[str, object] | None = None,
             initial_offset: tuple[float, float] | None = None) -> Outcome:
    """One case; ``sensing`` and ``actuation`` (default: perfect) are the measurement and actuation chains,
    ``params`` given gains (default: the designed ones).

    ``initial_offset``: the run starts this far from the reference on every joint, ``(rad, m)`` (revolute,
    prismatic; :func:`offset_start`); default on it.
    """
    robot = robot or load_matrix_robot(robot_name)
    ref = reference(robot)
    ctrl = pinsmc.controllers.make(controller, robot, period=dt, **(params or {}))
    q0 = None if initial_offset is None else offset_start(robot, ref, initial_offset)
    result = pinsmc.simulate(plant(robot, ref, actuation), ctrl, ref, duration=DURATION, dt=dt, period=dt,
                             sensing=sensing, q0=q0)
    if result.status != "completed":
        return Outcome(result.status, np.full(robot.nv, np.inf), np.ones(robot.nv), {}, result)
    growth = {}
    estimates = [name for name in ctrl.ADAPTIVE_STATES if name in ctrl.state_layout()]  # every one is logged
    for name in estimates + (["gain_hat"] if "gain_hat" in result.signals else []):  # direction_asmc's b_i
        values = np.abs(result.signals[name])
        at5 = values[np.searchsorted(result.t, FAULT_START)]
        growth[name] = values[-1] / np.maximum(at5, 1e-300)
    saturated = metrics.time_in_saturation(result) / DURATION
    return Outcome(result.status, metrics.max_error(result, 6.0, DURATION), saturated, growth, result)
