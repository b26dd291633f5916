"""simulate: close the loop between a controller (nominal model) and a plant (true model).

Two modes (:class:`~pinsmc.simulation.settings.RunSettings` describes a run):

* ``"sampled"`` (default; a digital controller): the controller runs every ``period`` [s], its torque is held
  (zero-order hold) and its internal state advanced by :meth:`Controller.update`; the plant is integrated
  between samples with ``period / dt`` sub-steps of the chosen integrator.
* ``"continuous"`` (a Simulink model with continuous blocks, a MATLAB ODE script): the controller and its
  internal state are evaluated inside every RK4 stage and integrated together with the plant; with ``integrator``
  one of scipy's error-controlled solvers (``"RK45"``, ``"DOP853"``, ``"LSODA"``, ``"Radau"``: MATLAB's ode45 and
  its kin) the step is chosen by ``rtol``/``atol`` instead (:mod:`pinsmc.simulation.variable_step`).

In both modes :meth:`Controller.jump` (a hybrid law's discrete transitions) is applied at every sample or
at the end of every step, before the controller is evaluated there.

Pacing for real-time display never lives here: the simulator runs as fast as it can.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from pinsmc.controllers.base import ControlInput, Controller
from pinsmc.errors import InvalidParameterError, ShapeError
from pinsmc.plant import Plant
from pinsmc.plant.drive import Drive
from pinsmc.references.base import Reference
from pinsmc.sensing import MeasurementChain
from pinsmc.simulation import variable_step
from pinsmc.simulation.closed_loop import ClosedLoop, overrides
from pinsmc.simulation.findings import findings
from pinsmc.simulation.log import DIVERGENCE_LIMIT, DivergenceTest, Log
from pinsmc.simulation.result import SimulationResult
from pinsmc.simulation.settings import Mode, RunSettings

__all__ = ["DIVERGENCE_LIMIT", "Mode", "simulate"]


def simulate(plant: Plant, controller: Controller, reference: Reference, settings: RunSettings | None = None, *,
             q0: np.ndarray | None = None, v0: np.ndarray | None = None,
             progress: Callable[[float], None] | None = None, duration: float | None = None,
             dt: float | None = None, period: float | None = None, mode: Mode | None = None,
             integrator: str | None = None, rtol: float | None = None, atol: float | None = None,
             max_step: float | None = None, log_every: int | None = None,
             sensing: MeasurementChain | None = None) -> SimulationResult:
    """Simulate the closed loop and return the logged result.

    Args:
        plant: the true system.
        controller: acts on its own nominal model, from its initial state (the run is repeatable); the run
            never changes it. A designed law run in sampled mode at a period other than its own, or gains that
            break a sampled-data bound at the run's period, give a :class:`pinsmc.errors.GainWarning`.
        reference: desired joint trajectory (``size`` must equal the plant's nv).
        settings: how to simulate (:class:`~pinsmc.simulation.settings.RunSettings`: duration, plant step,
            control period, mode, integrator, tolerances, logging).
        q0: initial configuration (default: the reference's start on the manifold); v0 likewise [rad/s].
        progress: called with the fraction of simulated time done (0 to 1), about a hundred times.
        duration, dt, period, mode, integrator, rtol, atol, max_step, log_every: the fields of
            :class:`RunSettings`; each one given replaces that field of ``settings`` (without ``settings``,
            they make the settings: ``simulate(plant, controller, reference, duration=2.0, dt=5e-4)``).
        sensing: what the controller reads of the true state (:class:`pinsmc.sensing.MeasurementChain`:
            noise, quantisation, delay, velocity estimation); default: the true state. The result logs the true
            state and, with a chain, the measured one (signals ``q_measured``, ``v_measured``).

    Returns:
        A :class:`SimulationResult`; ``status`` is ``"diverged"`` once the velocity or the torque reached
        :data:`DIVERGENCE_LIMIT`, or the controller's state its limits (:class:`~pinsmc.simulation.log.DivergenceTest`).
    """
    fields: dict[str, Any] = {"duration": duration, "dt": dt, "period": period, "mode": mode, "integrator": integrator,
                              "rtol": rtol, "atol": atol, "max_step": max_step, "log_every": log_every}
    given = {name: value for name, value in fields.items() if value is not None}
    if settings is None:
        if "duration" not in given:
            raise InvalidParameterError("duration: expected the simulated time [s] (or settings=RunSettings(...))")
        settings = RunSettings(**given)
    elif not isinstance(settings, RunSettings):
        raise InvalidParameterError(f"settings: expected a RunSettings, received {type(settings).__name__}")
    elif given:
        settings = settings.replace(**given)
    loop = ClosedLoop(plant, controller, reference, settings, progress, sensing)
    q, v = _initial_state(plant, reference, q0, v0)
    controller.check_period(settings.control_period, sampled=settings.mode == "sampled")  # warns; changes nothing
    z = controller.initial_state()
    solver: dict[str, object] = {}
    if settings.mode == "sampled":
        log = _run_sampled(loop, q, v, z)
    elif settings.error_controlled:
        log, solver = variable_step.run_variable_step(loop, q, v, z)
    else:
        log = _run_continuous(loop, q, v, z)
    if progress is not None:
        progress(1.0)
    result = log.result({**loop.metadata(), **solver}, plant.robot)
    result.robot = plant.robot
    result.controller_state = log.final_controller_state
    control = result.control_rate
    assert control is not None  # a simulated result keeps the control-rate torque
    result.metadata["findings"] = findings(control.tau_cmd, plant.saturation_limit, result.t, result.signals,
                                           controller.ADAPTIVE_STATES, plant.robot.joint_names)
    return result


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


def _run_sampled(s: ClosedLoop, q: np.ndarray, v: np.ndarray, z: np.ndarray) -> Log:
    plant, controller, step, advance, settings = s.plant, s.controller, s.step, s.advance, s.settings
    joint, hold = plant.joint_torque, plant.hold_schedule().hold
    q_next = v_next = q
    environment = plant.has_environment_effects
    compute, update, project, jump = controller.compute, controller.update, controller.project_state, controller.jump
    jumps = overrides(controller, "jump")  # a law without discrete transitions pays no call per sample
    stateful = z.size > 0 or overrides(controller, "update") or overrides(controller, "project_state")
    divergence = DivergenceTest(controller)
    finite = divergence.finite
    times = np.arange(settings.samples + 1) * settings.control_period
    q_ref, v_ref, a_ref = s.reference_grid(times)
    every = settings.log_every
    log = Log(controller, times[::every], (q_ref[::every], v_ref[::every], a_ref[::every]), plant.nq,
              plant.nv, environment, times.size, measured=s.sensing is not None)
    sensor = None if s.sensing is None else s.sensing.sensor(q, v, settings.control_period)
    if s.actuated:
        hold = Drive(plant, settings.control_period).hold
    # The held samples in C++, writing each sample's torques and each row's state and torques into the log.
    compiled = s.compiled.logged(log) if s.compiled is not None else None
    rest = log.has_rest  # a row holds more than the compiled step writes (besides a law's signals)
    h, substeps, period, last = settings.dt, settings.substeps, settings.control_period, settings.samples
    progress, stride = s.progress, s.progress_stride
    rows = zip(times.tolist(), q_ref, v_ref, a_ref, strict=True)  # Python floats and row views: cheap to index
    with np.errstate(all="ignore"):
        for k, (t, q_d, v_d, a_d) in enumerate(rows):
            if sensor is None:
                x = ControlInput(t, q, v, q_d, v_d, a_d)
            else:
                x = ControlInput(t, *sensor.measure(t, q, v), q_d, v_d, a_d)
            logging = k % every == 0
            if jumps:
                z = jump(x, z, period)
            out = compute(x, z, logging)
            tau = out.tau
            if not finite(v, z, tau):
                if compiled is not None:
                    log.written(k, every)
                return log.diverged(t, controller, z, divergence.cause(v, z, tau))
            if compiled is not None:  # the same numbers and rows as the hold, log and sub-steps below
                row = k // every if logging else -1
                applied, q_next, v_next = compiled(k, row, t, t + period, q, v, tau)
                if logging:
                    if sensor is not None:
                        log.record_measured(x.q, x.v, row)
                    if rest or out.signals:
                        log.record_rest(row, z, out, joint(t, q, v, applied) if environment else None)
            else:
                held = hold(t, t + period, q, v, tau)  # zero-order hold of the sampled command
                applied = held.tau_applied
                log.feed(tau, applied)
                if logging:
                    if sensor is not None:
                        log.record_measured(x.q, x.v)
                    log.record(q, v, z, out, applied, joint(t, q, v, applied) if environment else None)
            if k == last:
                break
            if progress is not None and k % stride == 0:
                progress(k / last)
            if stateful:
                z = project(update(x, z, out, period), z)
            if compiled is not None:
                q, v = q_next, v_next
                continue
            accel = held.acceleration
            for i in range(substeps):
                q, v = step(accel, advance, t + i * h, q, v)
    if compiled is not None:
        log.written(last + 1, every)
    return log.completed(z)


def _run_continuous(s: ClosedLoop, q: np.ndarray, v: np.ndarray, z: np.ndarray) -> Log:
    plant, controller, advance, settings = s.plant, s.controller, s.advance, s.settings
    accel, torques, response = plant.acceleration, plant.torques, plant.response
    compute, project, jump = controller.compute, controller.project_state, controller.jump
    jumps = overrides(controller, "jump")
    divergence = DivergenceTest(controller)
    finite = divergence.finite
    h, steps = settings.dt, settings.samples
    half_times = np.arange(2 * steps + 1) * (0.5 * h)  # t_k and t_k + h/2
    q_ref, v_ref, a_ref = s.reference_grid(half_times)
    every = settings.log_every
    environment = plant.has_environment_effects
    measured = s.sensing is not None
    reading = s.reading
    log = Log(controller, half_times[::2][::every],
              (q_ref[::2][::every], v_ref[::2][::every], a_ref[::2][::every]), plant.nq, plant.nv, environment,
              steps + 1, measured=measured)

    def derivative(j: int, q_: np.ndarray, v_: np.ndarray, z_: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        t_ = float(half_times[j])
        out = compute(ControlInput(t_, reading(t_, q_) if measured else q_, v_, q_ref[j], v_ref[j], a_ref[j]), z_,
                      False)
        return accel(t_, q_, v_, out.tau), out.state_derivative

    half, full, sixth, two = np.array(0.5 * h), np.array(h), np.array(h / 6.0), np.array(2.0)  # see integrators
    with np.errstate(all="ignore"):
        for k in range(steps + 1):
            j = 2 * k
            logging = k % every == 0
            t = float(half_times[j])
            x = ControlInput(t, reading(t, q) if measured else q, v, q_ref[j], v_ref[j], a_ref[j])
            if jumps:  # at the previous step's end
                z = jump(x, z, h)
            out = compute(x, z, logging)
            if not finite(v, z, out.tau):
                return log.diverged(t, controller, z, divergence.cause(v, z, out.tau))
            tau_applied, tau_joint = torques(t, q, v, out.tau)  # the first stage's effects, applied once
            log.feed(out.tau, tau_applied)
            if logging:
                if measured:
                    log.record_measured(x.q, x.v)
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
