"""simulate: close the loop between a controller (nominal model) and a plant (true model).

Two modes:

* ``"sampled"`` (default; a digital controller): the controller runs every ``dt_control`` [s], its
  torque is held (zero-order hold) and its internal state advanced by :meth:`Controller.update`; the
  plant is integrated between samples with ``dt_control / dt`` sub-steps of the chosen integrator.
* ``"continuous"`` (a Simulink model with continuous blocks, a MATLAB ODE script): the controller and
  its internal state are evaluated inside every RK4 stage and integrated together with the plant; with
  ``integrator`` one of scipy's error-controlled solvers (``"RK45"``, ``"DOP853"``, ``"LSODA"``,
  ``"Radau"``: MATLAB's ode45 and its kin) the step is chosen by ``rtol``/``atol`` instead
  (:mod:`pinsmc.simulation.variable_step`).

In both modes :meth:`Controller.jump` (a hybrid law's discrete transitions) is applied at every sample or
at the end of every step, before the controller is evaluated there.

Pacing for real-time display never lives here: the simulator runs as fast as it can.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Literal

import numpy as np
import pinocchio as pin

from pinsmc.controllers.base import ControlInput, Controller
from pinsmc.errors import InvalidParameterError, ShapeError, UnknownNameError, check_positive
from pinsmc.model import RobotModel
from pinsmc.plant import Plant
from pinsmc.references.base import Reference, ReferenceSample
from pinsmc.simulation import variable_step
from pinsmc.simulation.budget import check_run_size
from pinsmc.simulation.findings import findings
from pinsmc.simulation.integrators import INTEGRATORS, get_integrator
from pinsmc.simulation.log import DIVERGENCE_LIMIT, Log
from pinsmc.simulation.log import finite as _finite
from pinsmc.simulation.result import SimulationResult

Mode = Literal["sampled", "continuous"]
__all__ = ["DIVERGENCE_LIMIT", "Mode", "simulate"]


def simulate(plant: Plant, controller: Controller, reference: Reference, *, duration: float,
             dt: float = 1e-3, dt_control: float | None = None, q0: np.ndarray | None = None,
             v0: np.ndarray | None = None, mode: Mode = "sampled", integrator: str = "rk4",
             log_every: int = 1, progress: Callable[[float], None] | None = None,
             rtol: float = variable_step.DEFAULT_RTOL, atol: float = variable_step.DEFAULT_ATOL,
             max_step: float | None = None) -> SimulationResult:
    """Simulate the closed loop for ``duration`` [s] and return the logged result.

    Args:
        plant: the true system.
        controller: acts on its own nominal model, from its initial state (the run is repeatable); the run
            never changes it. A designed law run in sampled mode at a period other than its own, or gains that
            break a sampled-data bound at the run's period, give a :class:`pinsmc.errors.GainWarning`.
        reference: desired joint trajectory (``size`` must equal the plant's nv).
        duration: simulated time [s].
        dt: plant integration step [s]; with an error-controlled ``integrator``, the spacing of the output
            grid (the log and the control-rate torque) [s].
        dt_control: controller period [s] (sampled mode), a whole multiple of ``dt``; default ``dt``.
        q0: initial configuration (default: the reference's start on the manifold); v0 likewise [rad/s].
        mode: ``"sampled"`` or ``"continuous"``.
        integrator: ``"rk4"`` or ``"semi_implicit_euler"`` (continuous mode: ``"rk4"``), or in continuous mode
            one of scipy's error-controlled solvers ``"RK45"``, ``"DOP853"``, ``"LSODA"``, ``"Radau"``.
        log_every: log every k-th control sample (sampled) or step (continuous).
        progress: called with the fraction of simulated time done (0 to 1), about a hundred times.
        rtol, atol: relative and absolute tolerances of an error-controlled solver.
        max_step: its largest step [s]; default ``dt``, so no step jumps over a sign change of a switching
            law by more than one output sample (see docs/simulation.md).

    Returns:
        A :class:`SimulationResult`; ``status`` is ``"diverged"`` if the state stopped being finite.
    """
    setup = _Setup(plant, controller, reference, duration, dt, dt_control, mode, integrator, log_every, progress)
    setup.tolerances(rtol, atol, max_step)
    q, v = _initial_state(plant, reference, q0, v0)
    controller.check_period(setup.dt_control, sampled=mode == "sampled")  # warns; never changes the controller
    z = controller.initial_state()
    solver: dict[str, object] = {}
    if mode == "sampled":
        log = _run_sampled(setup, q, v, z)
    elif setup.variable_step:
        log, solver = variable_step.run_variable_step(setup, q, v, z)
    else:
        log = _run_continuous(setup, q, v, z)
    if progress is not None:
        progress(1.0)
    result = log.result({**setup.metadata(), **solver}, plant.robot)
    result.robot = plant.robot
    result.controller_state = log.final_controller_state
    control = result.control_rate
    assert control is not None  # a simulated result keeps the control-rate torque
    result.metadata["findings"] = findings(control.tau_cmd, plant.saturation_limit, result.t, result.signals,
                                           controller.ADAPTIVE_STATES, plant.robot.joint_names)
    return result


class _Setup:
    """Validated settings and the precomputed reference grid of one run."""

    def __init__(self, plant: Plant, controller: Controller, reference: Reference, duration: float,
                 dt: float, dt_control: float | None, mode: str, integrator: str, log_every: int,
                 progress: Callable[[float], None] | None) -> None:
        if not isinstance(plant, Plant):
            raise InvalidParameterError(f"plant: expected a Plant, received {type(plant).__name__}")
        if not isinstance(controller, Controller):
            raise InvalidParameterError(f"controller: expected a Controller, received "
                                        f"{type(controller).__name__}")
        if not isinstance(reference, Reference):
            raise InvalidParameterError(f"reference: expected a Reference, received {type(reference).__name__}")
        if controller.robot.nq != plant.nq or controller.nv != plant.nv:
            raise ShapeError(f"controller: its nominal robot has nq={controller.robot.nq}, nv={controller.nv}; "
                             f"the plant has nq={plant.nq}, nv={plant.nv}")
        if reference.size != plant.nv:
            raise ShapeError(f"reference: size {reference.size} does not match the plant's nv={plant.nv}")
        if mode not in ("sampled", "continuous"):
            raise InvalidParameterError(f"mode: expected 'sampled' or 'continuous', received {mode!r}")
        if mode == "continuous" and not controller.continuous:
            raise InvalidParameterError(f"mode: controller {controller.name!r} has a discrete-time law only; "
                                        "use mode='sampled'")
        if not (isinstance(log_every, int) and log_every >= 1):
            raise InvalidParameterError(f"log_every: expected a whole number >= 1, received {log_every!r}")
        self.duration = check_positive("duration", duration)
        self.dt = check_positive("dt", dt)
        self.dt_control = self.dt if dt_control is None or mode == "continuous" else \
            check_positive("dt_control", dt_control)
        substeps = self.dt_control / self.dt
        if abs(substeps - round(substeps)) > 1e-9 * substeps or round(substeps) < 1:
            raise InvalidParameterError(f"dt_control: expected a whole multiple of dt={self.dt}, "
                                        f"received {dt_control}")
        self.substeps = round(substeps)
        self.samples = round(self.duration / self.dt_control)
        if self.samples < 1:
            raise InvalidParameterError(f"duration: expected at least one period {self.dt_control} s, "
                                        f"received {duration}")
        check_run_size(self.duration, self.dt, self.dt_control, mode, log_every, plant.nq, plant.nv)
        self.plant, self.controller, self.reference = plant, controller, reference
        self.mode, self.integrator_name, self.log_every = mode, integrator, log_every
        self.progress = progress
        self.progress_stride = max(1, self.samples // 100)
        self.variable_step = integrator in variable_step.METHODS
        if not self.variable_step and integrator not in INTEGRATORS:
            raise UnknownNameError("integrator", integrator, [*INTEGRATORS, *variable_step.METHODS])
        if self.variable_step and mode != "continuous":
            raise InvalidParameterError(f"integrator: {integrator!r} (error-controlled) needs mode='continuous'; "
                                        f"sampled mode steps the plant with 'rk4' or 'semi_implicit_euler'")
        if self.variable_step and _overrides(controller, "jump"):
            raise InvalidParameterError(f"integrator: {integrator!r} cannot apply the discrete transitions (jump) of "
                                        f"controller {controller.name!r}; use integrator='rk4' (its jumps act between "
                                        "steps) or mode='sampled'")
        # the sampled loop's plant step
        self.step = get_integrator("rk4" if self.variable_step else integrator, self.dt)
        if mode == "continuous" and not self.variable_step and integrator != "rk4":
            raise InvalidParameterError(f"integrator: continuous mode integrates the controller with the plant "
                                        f"by 'rk4' or one of {sorted(variable_step.METHODS)}; received {integrator!r}")
        self.rtol, self.atol, self.max_step = variable_step.DEFAULT_RTOL, variable_step.DEFAULT_ATOL, self.dt
        robot = plant.robot
        if robot.has_continuous_joints:
            model = robot.pin_model
            self.advance = lambda q, dq: pin.integrate(model, q, dq)
        else:
            self.advance = np.add

    def tolerances(self, rtol: float, atol: float, max_step: float | None) -> None:
        """Check and keep the error-controlled solver's settings (unused by the fixed-step modes)."""
        if self.variable_step:
            self.rtol, self.atol, self.max_step = variable_step.check_tolerances(rtol, atol, max_step, self.dt)

    def reference_grid(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Reference configurations ``(N, nq)``, velocities and accelerations ``(N, nv)`` at ``times``."""
        grid: ReferenceSample = self.reference.sample_grid(times)
        robot = self.plant.robot
        if robot.has_continuous_joints:
            q_ref = np.array([robot.configuration_from_coordinates(p) for p in grid.position])
        else:
            q_ref = np.ascontiguousarray(grid.position)
        return q_ref, np.ascontiguousarray(grid.velocity), np.ascontiguousarray(grid.acceleration)

    def metadata(self) -> dict[str, object]:
        """Settings of the run, for the result."""
        robot = self.plant.robot
        return {
            "robot": robot.name, "joint_names": robot.joint_names, "nq": robot.nq, "nv": robot.nv,
            "joint_layout": joint_layout(robot),
            "robot_source": {"name": robot.source.registry_name, "urdf_path": robot.source.urdf_path,
                             "package_dirs": list(robot.source.package_dirs),
                             "locked_joints": dict(robot.source.locked_joints)},
            "controller": self.controller.name or type(self.controller).__name__,
            "controller_parameters": self.controller.parameters(),
            "plant_effects": self.plant.describe(),
            "perturbation": robot.perturbation.as_dict() if robot.perturbation else None,
            "reference": self.reference.describe(),
            "mode": self.mode, "integrator": self.integrator_name,
            "dt": self.dt, "dt_control": self.dt_control, "duration": self.duration, "log_every": self.log_every,
            "saturation_limit": self.plant.saturation_limit.tolist(),
        }


def joint_layout(robot: RobotModel) -> list[dict[str, object]]:
    """Where each joint sits in the configuration (``idx_q``, ``nq``) and velocity (``idx_v``, ``nv``)."""
    model = robot.pin_model
    return [{"name": name, "idx_q": int(model.joints[i].idx_q), "nq": int(model.joints[i].nq),
             "idx_v": int(model.joints[i].idx_v), "nv": int(model.joints[i].nv)}
            for i, name in enumerate(robot.joint_names, 1)]


def _initial_state(plant: Plant, reference: Reference, q0: np.ndarray | None,
                   v0: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    robot = plant.robot
    start = reference.sample(0.0)
    if q0 is None:
        q = robot.configuration_from_coordinates(start.position)
    else:
        q = np.array(q0, dtype=float)
        if q.shape != (robot.nq,):
            raise ShapeError(f"q0: expected shape ({robot.nq},), received {q.shape}")
    v = start.velocity.copy() if v0 is None else np.array(v0, dtype=float)
    if v.shape != (robot.nv,):
        raise ShapeError(f"v0: expected shape ({robot.nv},), received {v.shape}")
    if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v))):
        raise InvalidParameterError(f"q0, v0: expected finite values, received q0={q.tolist()}, v0={v.tolist()}")
    return q, v


def _overrides(controller: Controller, method: str) -> bool:
    """True when ``controller``'s class replaces the base's default ``method``."""
    return getattr(type(controller), method) is not getattr(Controller, method)


def _run_sampled(s: _Setup, q: np.ndarray, v: np.ndarray, z: np.ndarray) -> Log:
    plant, controller, step, advance = s.plant, s.controller, s.step, s.advance
    joint, hold = plant.joint_torque, plant.hold_schedule().hold
    environment = plant.has_environment_effects
    compute, update, project, jump = controller.compute, controller.update, controller.project_state, controller.jump
    jumps = _overrides(controller, "jump")  # a law without discrete transitions pays no call per sample
    stateful = z.size > 0 or _overrides(controller, "update") or _overrides(controller, "project_state")
    times = np.arange(s.samples + 1) * s.dt_control
    q_ref, v_ref, a_ref = s.reference_grid(times)
    every = s.log_every
    log = Log(controller, times[::every], (q_ref[::every], v_ref[::every], a_ref[::every]), plant.nq,
              plant.nv, environment, times.size)
    h, substeps, dt_control, last = s.dt, s.substeps, s.dt_control, s.samples
    progress, stride = s.progress, s.progress_stride
    rows = zip(times.tolist(), q_ref, v_ref, a_ref, strict=True)  # Python floats and row views: cheap to index
    with np.errstate(all="ignore"):
        for k, (t, q_d, v_d, a_d) in enumerate(rows):
            x = ControlInput(t, q, v, q_d, v_d, a_d)
            logging = k % every == 0
            if jumps:
                z = jump(x, z, dt_control)
            out = compute(x, z, logging)
            tau = out.tau
            if not _finite(v, z, tau):
                return log.diverged(t, controller, z)
            held = hold(t, t + dt_control, q, v, tau)  # zero-order hold of the sampled command
            applied = held.tau_applied
            log.feed(tau, applied)
            if logging:
                log.record(q, v, z, out, applied, joint(t, q, v, applied) if environment else None)
            if k == last:
                break
            if progress is not None and k % stride == 0:
                progress(k / last)
            if stateful:
                z = project(update(x, z, out, dt_control), z)
            accel = held.acceleration
            for i in range(substeps):
                q, v = step(accel, advance, t + i * h, q, v)
    return log.completed(z)


def _run_continuous(s: _Setup, q: np.ndarray, v: np.ndarray, z: np.ndarray) -> Log:
    plant, controller, advance = s.plant, s.controller, s.advance
    accel, torques, response = plant.acceleration, plant.torques, plant.response
    compute, project, jump = controller.compute, controller.project_state, controller.jump
    jumps = _overrides(controller, "jump")
    h = s.dt
    steps = s.samples
    half_times = np.arange(2 * steps + 1) * (0.5 * h)  # t_k and t_k + h/2
    q_ref, v_ref, a_ref = s.reference_grid(half_times)
    every = s.log_every
    environment = plant.has_environment_effects
    log = Log(controller, half_times[::2][::every],
              (q_ref[::2][::every], v_ref[::2][::every], a_ref[::2][::every]), plant.nq, plant.nv, environment,
              steps + 1)

    def derivative(j: int, q_: np.ndarray, v_: np.ndarray, z_: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        t_ = float(half_times[j])
        out = compute(ControlInput(t_, q_, v_, q_ref[j], v_ref[j], a_ref[j]), z_, False)
        return accel(t_, q_, v_, out.tau), out.state_derivative

    half, full, sixth, two = np.array(0.5 * h), np.array(h), np.array(h / 6.0), np.array(2.0)  # see integrators
    with np.errstate(all="ignore"):
        for k in range(steps + 1):
            j = 2 * k
            logging = k % every == 0
            t = float(half_times[j])
            x = ControlInput(t, q, v, q_ref[j], v_ref[j], a_ref[j])
            if jumps:  # at the previous step's end
                z = jump(x, z, h)
            out = compute(x, z, logging)
            if not _finite(v, z, out.tau):
                return log.diverged(t, controller, z)
            tau_applied, tau_joint = torques(t, q, v, out.tau)  # the first stage's effects, applied once
            log.feed(out.tau, tau_applied)
            if logging:
                log.record(q, v, z, out, tau_applied, tau_joint if environment else None)
            if k == steps:
                break
            if s.progress is not None and k % s.progress_stride == 0:
                s.progress(k / steps)
            a1, dz1 = response(q, v, tau_joint), out.state_derivative
            v2, z2 = v + half * a1, z + half * dz1
            a2, dz2 = derivative(j + 1, advance(q, half * v), v2, z2)
            v3, z3 = v + half * a2, z + half * dz2
            a3, dz3 = derivative(j + 1, advance(q, half * v2), v3, z3)
            v4, z4 = v + full * a3, z + full * dz3
            a4, dz4 = derivative(j + 2, advance(q, full * v3), v4, z4)
            q = advance(q, sixth * (v + two * (v2 + v3) + v4))
            v = v + sixth * (a1 + two * (a2 + a3) + a4)
            z = project(z + sixth * (dz1 + two * (dz2 + dz3) + dz4), z)
    return log.completed(z)
