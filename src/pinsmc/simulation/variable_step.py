"""Continuous mode with scipy's error-controlled solvers (RK45, DOP853, LSODA, Radau), stepped one step at a time.

The state handed to the solver is ``y = (delta, v, z)``: ``delta`` [rad] is a tangent vector in a local chart
``q = base (+) delta`` around a base configuration, ``v`` [rad/s] the joint velocity and ``z`` the controller's
internal state. Its right-hand side is ``(dIntegrate_dv(base, delta)^-1 v, q'', z')``, exact on any joint's Lie
group (the identity for vector-space, revolute and continuous joints, whose groups commute: for them the chart is
global and never re-anchored). With a joint whose group does not commute (planar), when ``|delta|`` exceeds
:data:`CHART_LIMIT` the chart is re-anchored (``base <- base (+) delta``, ``delta <- 0``) and the solver restarts
from there. Configurations are never integrated as free (cos, sin) coordinates.

The plant's effects that switch on or off at a time (faults, disturbances) are breakpoints: the solver stops
exactly there and restarts, so no step straddles a jump in time.

Every accepted step is checked by a terminal divergence event, ``|v| = DIVERGENCE_LIMIT`` or the controller's
state at its limits (:class:`~pinsmc.simulation.log.DivergenceTest`), located on the step's dense output; the log
and the control-rate torque are the dense output evaluated on the grid ``k dt``.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin
from scipy import integrate, optimize

from pinsmc.controllers.base import ControlInput
from pinsmc.simulation.log import DIVERGENCE_LIMIT, DivergenceTest, Log
from pinsmc.simulation.settings import ERROR_CONTROLLED

if TYPE_CHECKING:
    from pinsmc.simulation.closed_loop import ClosedLoop

METHODS = {name: getattr(integrate, name) for name in ERROR_CONTROLLED}
"""scipy's error-controlled solvers accepted by ``simulate(mode="continuous", integrator=...)``."""
CHART_LIMIT = 1.0
"""Largest ``|delta|`` [rad] of the local chart before it is re-anchored (well inside the chart's pi)."""
_RADAU_NODES = 3  # Radau IIA of order 5: every attempt evaluates the right-hand side at three collocation times


class _Chart:
    """``q = base (+) delta`` and the tangent-space velocity ``delta' = dIntegrate_dv(base, delta)^-1 v``."""

    def __init__(self, setup: ClosedLoop, q0: np.ndarray) -> None:
        robot = setup.plant.robot
        self.base = q0.copy()
        self.euclidean = not robot.has_continuous_joints
        self._model = robot.pin_model
        # Revolute (SO(2)) and vector-space joints commute: dIntegrate_dv is the identity for them.
        self._identity = self.euclidean or all(j.nv == 1 for j in self._model.joints[1:])

    def configuration(self, delta: np.ndarray) -> np.ndarray:
        return self.base + delta if self.euclidean else pin.integrate(self._model, self.base, delta)

    def tangent_rate(self, delta: np.ndarray, v: np.ndarray) -> np.ndarray:
        if self._identity:
            return v
        jacobian = pin.dIntegrate(self._model, self.base, delta, pin.ArgumentPosition.ARG1)
        return np.linalg.solve(jacobian, v)

    def needs_anchor(self, delta: np.ndarray) -> bool:
        return not self._identity and float(np.max(np.abs(delta), initial=0.0)) > CHART_LIMIT


def run_variable_step(s: ClosedLoop, q: np.ndarray, v: np.ndarray, z: np.ndarray) -> tuple[Log, dict[str, Any]]:
    """Integrate the closed loop with ``s.settings.integrator``; the log and the solver's statistics."""
    plant, controller, reference, robot = s.plant, s.controller, s.reference, s.plant.robot
    accel, actuator, joint = plant.acceleration, plant.actuator_torque, plant.joint_torque
    compute = controller.compute
    nv = plant.nv
    times = np.arange(s.settings.samples + 1) * s.settings.dt
    every = s.settings.log_every
    q_ref, v_ref, a_ref = s.reference_grid(times)
    environment = plant.has_environment_effects
    measured = s.sensing is not None  # continuous mode: the quantiser only (ClosedLoop refuses the rest)
    reading = s.reading
    log = Log(controller, times[::every], (q_ref[::every], v_ref[::every], a_ref[::every]), plant.nq, nv,
              environment, control_rows=times.size, measured=measured)
    chart = _Chart(s, q)
    continuous = robot.has_continuous_joints
    calls: list[float] = []
    divergence = DivergenceTest(controller)
    finite = divergence.finite
    causes: list[str] = []

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        calls.append(t)
        delta, v_, z_ = y[:nv], y[nv:2 * nv], y[2 * nv:]
        q_ = chart.configuration(delta)
        sample = reference.sample(t)
        q_d = robot.configuration_from_coordinates(sample.position) if continuous else sample.position
        out = compute(ControlInput(t, reading(t, q_) if measured else q_, v_, q_d, sample.velocity,
                                   sample.acceleration), z_, False)
        return np.concatenate((chart.tangent_rate(delta, v_), accel(t, q_, v_, out.tau), out.state_derivative))

    def record(k: int, y: np.ndarray) -> bool:
        """Feed grid point ``k`` (and log it on a log row); False when the torque is not finite there."""
        delta, v_, z_ = y[:nv], y[nv:2 * nv], y[2 * nv:]
        q_ = chart.configuration(delta)
        t = float(times[k])
        logging = k % every == 0
        q_read = reading(t, q_) if measured else q_
        out = compute(ControlInput(t, q_read, v_, q_ref[k], v_ref[k], a_ref[k]), z_, logging)
        if not finite(v_, z_, out.tau):
            causes.append(divergence.cause(v_, z_, out.tau))
            return False
        applied = actuator(t, q_, v_, out.tau)
        log.feed(out.tau, applied)
        if logging:
            if measured:
                log.record_measured(q_read, v_)
            log.record(q_, v_, z_, out, applied, joint(t, q_, v_, applied) if environment else None)
        return True

    method = METHODS[s.settings.integrator]
    stats = {"accepted_steps": 0, "rejected_steps": 0, "restarts": 0, "smallest_step": math.inf,
             "largest_step": 0.0}
    breakpoints = _breakpoints(plant, times[-1])
    y = np.concatenate((np.zeros(nv), v, z))
    nfev = 0
    next_k, first_step = 0, None
    last_z = z
    with np.errstate(all="ignore"):
        if not record(0, y):
            return log.diverged(0.0, controller, z, causes[-1]), _statistics(s, stats, nfev)
        next_k = 1
        t0 = 0.0
        for t_bound in breakpoints:
            solver = _start(method, rhs, t0, y, t_bound, s, first_step)
            while solver.status == "running":
                calls.clear()
                evaluated_before = solver.nfev
                t_old = solver.t
                message = solver.step()
                stats["rejected_steps"] += _rejections(solver, evaluated_before, calls, t_old)
                if solver.status == "failed":
                    nfev += solver.nfev
                    log.diverged(solver.t, controller, last_z)
                    log.message = (f"diverged: {s.settings.integrator} stopped at t = {solver.t:.6g} s ({message}); "
                                   f"last finite sample at {log.last_time()}")
                    return log, _statistics(s, stats, nfev)
                h = solver.t - t_old
                stats["accepted_steps"] += 1
                stats["smallest_step"] = min(stats["smallest_step"], h)
                stats["largest_step"] = max(stats["largest_step"], h)
                t_new = solver.t
                crossing = _divergence_time(solver, nv, t_old, divergence)
                t_end = t_new if crossing is None else crossing
                stop = int(np.searchsorted(times, t_end, side="right"))
                if stop > next_k:
                    dense = solver.dense_output()
                    points = dense(times[next_k:stop]) if stop - next_k > 1 else dense(times[next_k])[:, None]
                    for i, k in enumerate(range(next_k, stop)):
                        if not record(k, points[:, i]):
                            nfev += solver.nfev
                            return log.diverged(times[k], controller, points[2 * nv:, i], causes[-1]), \
                                _statistics(s, stats, nfev)
                        last_z = points[2 * nv:, i]
                        if s.progress is not None and k % s.progress_stride == 0:
                            s.progress(k / s.settings.samples)
                    next_k = stop
                if crossing is not None:
                    nfev += solver.nfev
                    end = solver.y
                    cause = divergence.cause(end[nv:2 * nv], end[2 * nv:], np.zeros(0))
                    return log.diverged(crossing, controller, last_z, cause), _statistics(s, stats, nfev)
                if solver.status == "running" and chart.needs_anchor(solver.y[:nv]):
                    y, first_step = _anchor(chart, solver.y, nv), h
                    nfev += solver.nfev
                    stats["restarts"] += 1
                    solver = _start(method, rhs, t_new, y, t_bound, s, first_step)
            nfev += solver.nfev
            y, t0, first_step = solver.y, solver.t, solver.step_size
            if t_bound < times[-1]:
                stats["restarts"] += 1
    return log.completed(y[2 * nv:]), _statistics(s, stats, nfev)


def _start(method: Any, rhs: Any, t0: float, y: np.ndarray, t_bound: float, s: ClosedLoop,
           first_step: float | None) -> Any:
    settings = s.settings
    step = None if first_step is None else min(first_step, settings.solver_max_step, t_bound - t0)
    return method(rhs, t0, y, t_bound, rtol=settings.rtol, atol=settings.atol, max_step=settings.solver_max_step,
                  first_step=step or None)


def _anchor(chart: _Chart, y: np.ndarray, nv: int) -> np.ndarray:
    """Move the chart's base to the current configuration; the new state has ``delta = 0``."""
    chart.base = chart.configuration(y[:nv])
    y = y.copy()
    y[:nv] = 0.0
    return y


def _rejections(solver: Any, evaluated_before: int, calls: list[float], t_old: float) -> int:
    """Rejected attempts inside one ``solver.step()``.

    Explicit Runge-Kutta (RK45, DOP853): every attempt evaluates the right-hand side exactly ``n_stages`` times,
    so attempts = evaluations / n_stages (exact). Radau: every attempt evaluates it at its three collocation
    times; LSODA: at its trial end time; so attempts = distinct evaluation times after the step's start (divided by
    three for Radau). A step that does not complete counts every attempt as rejected.
    """
    if isinstance(solver, integrate.RK45 | integrate.DOP853):
        attempts = (solver.nfev - evaluated_before) // solver.n_stages
    else:
        later = len({t for t in calls if t > t_old})
        attempts = later // _RADAU_NODES if isinstance(solver, integrate.Radau) else later
    accepted = 1 if solver.status != "failed" else 0
    return max(attempts - accepted, 0)


def _excess(y: np.ndarray, nv: int, divergence: DivergenceTest) -> float:
    """How far the state ``y`` is past its limits: ``max(|v|^2 / DIVERGENCE_LIMIT^2, |z / limit|^2) - 1``.

    Negative inside; NaN (or inf) when not finite.
    """
    velocity = y[nv:2 * nv]
    state = divergence.state_excess(y[2 * nv:])
    speed = float(velocity.dot(velocity)) / (DIVERGENCE_LIMIT * DIVERGENCE_LIMIT) - 1.0
    return max(state, speed) if state == state and speed == speed else math.nan  # NaN stays NaN


def _divergence_time(solver: Any, nv: int, t_old: float, divergence: DivergenceTest) -> float | None:
    """The time the step crossed the divergence limits (terminal event), or None when it stayed inside."""
    end = _excess(solver.y, nv, divergence)
    if end < 0.0:  # NaN and inf fail this comparison
        return None
    if not math.isfinite(end):
        return float(t_old)
    dense = solver.dense_output()

    def event(t: float) -> float:
        return _excess(dense(t), nv, divergence)

    return float(optimize.brentq(event, t_old, solver.t)) if event(t_old) < 0 else float(t_old)


def _breakpoints(plant: Any, end: float) -> list[float]:
    """Times in ``(0, end]`` [s] where a plant effect switches on or off, then ``end``: the solver stops there."""
    inside = {float(t) for e in plant.effects for t in (e.start, e.end) if 0.0 < t < end and math.isfinite(t)}
    return [*sorted(inside), float(end)]


def _statistics(s: ClosedLoop, stats: dict[str, Any], nfev: int) -> dict[str, Any]:
    settings = s.settings
    counted = ("exact: evaluations per attempt = the method's stage count" if settings.integrator in ("RK45", "DOP853")
               else "distinct trial times of the right-hand side per step")
    return {"rtol": settings.rtol, "atol": settings.atol, "max_step": settings.solver_max_step,
            "rhs_evaluations": int(nfev),
            "accepted_steps": stats["accepted_steps"], "rejected_steps": stats["rejected_steps"],
            "rejected_steps_counted_by": counted, "solver_restarts": stats["restarts"],
            "smallest_step": float(stats["smallest_step"]) if stats["accepted_steps"] else None,
            "largest_step": float(stats["largest_step"]) if stats["accepted_steps"] else None}
