"""Continuous mode with scipy's error-controlled solvers: conservation, agreement with RK4, events, statistics."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from scipy.integrate._ivp import rk

import pinsmc
from conftest import load
from pinsmc.controllers.base import Controller, ControlOutput
from pinsmc.errors import InvalidParameterError, UnknownNameError
from pinsmc.references import Sinusoid
from pinsmc.studies.paper000 import paper000_case

DATA = Path(__file__).resolve().parent / "data"


def free_swing(robot, v0, **kwargs):
    """The unforced, frictionless plant from the default configuration with velocity ``v0``."""
    start = robot.reference_configurations.get("default")
    if start is None:
        start = robot.configuration_from_coordinates(np.array([0.3, 0.5]))
    hold = Sinusoid(amplitude=0.0, offset=robot.coordinates_from_configuration(start))
    plant = pinsmc.Plant(robot)
    result = pinsmc.simulate(plant, pinsmc.controllers.make("open_loop", robot), hold, q0=start, v0=v0,
                             mode="continuous", **kwargs)
    energy = np.array([plant.energy(q, v) for q, v in zip(result.q, result.v, strict=True)])
    return result, energy


@pytest.mark.slow
@pytest.mark.parametrize("name", ["two_link", "panda"])
def test_dop853_conserves_energy_to_1e_9(name):
    robot = load(name)
    v0 = np.random.default_rng(3).uniform(-1.0, 1.0, robot.nv)
    result, energy = free_swing(robot, v0, duration=10.0, dt=1e-2, integrator="DOP853", rtol=1e-10, atol=1e-12)
    assert result.success and result.t.size == 1001 and np.ptp(result.q) > 0.5
    # measured: relative drift 4.4e-10 (two_link), 1.6e-10 (Panda, fingers locked, wrist up to ~100 rad/s)
    assert np.abs(energy - energy[0]).max() / abs(energy[0]) < 1e-9
    meta = result.metadata
    assert meta["integrator"] == "DOP853" and meta["rtol"] == 1e-10 and meta["max_step"] == 1e-2
    assert meta["accepted_steps"] >= 1000  # max_step = dt by default
    assert meta["rhs_evaluations"] >= 12 * (meta["accepted_steps"] + meta["rejected_steps"])  # 12 per attempt


@pytest.mark.slow
def test_continuous_joints_are_integrated_in_one_global_chart():
    """nq != nv, spun fast (about 10 turns): on the circle, energy kept, RK4's answer, and no re-anchoring
    (the circle's group commutes: the chart ``base (+) delta`` covers every angle)."""
    robot = load("double_pendulum_continuous")
    result, energy = free_swing(robot, [6.0, -8.0], duration=2.0, dt=1e-2, integrator="DOP853", rtol=1e-12,
                                atol=1e-12, max_step=np.inf)
    assert result.success and result.metadata["solver_restarts"] == 0
    assert np.ptp(result.joint_angles(), axis=0).max() > 10.0  # radians travelled: several charts' worth
    cos_sin = result.q.reshape(-1, 2, 2)
    np.testing.assert_allclose(np.linalg.norm(cos_sin, axis=2), 1.0, atol=1e-15)
    assert np.abs(energy - energy[0]).max() / abs(energy[0]) < 1e-9  # measured 6e-10 over 10 s
    rk4, _ = free_swing(robot, [6.0, -8.0], duration=2.0, dt=1e-4, log_every=100)
    gap = max(np.abs(pin.difference(robot.pin_model, a, b)).max() for a, b in zip(result.q, rk4.q, strict=True))
    assert gap < 1e-7  # measured 3.9e-9 (a chaotic swing: the two agree until the gap is amplified after ~3 s)


@pytest.mark.slow
def test_a_planar_joint_is_integrated_in_a_re_anchored_chart():
    """A planar joint (SE(2), whose group does not commute) mid-chain: the chart is re-anchored as delta grows,
    the rotation stays on its circle, energy is kept, and fixed-step RK4 converges to the same motion (at
    second order: its stage increments are exact only on commuting groups, see pinsmc.simulation.integrators)."""
    robot = pinsmc.load_robot(DATA / "planar_glide.urdf")
    start = pinsmc.load_robot(DATA / "planar_glide.urdf").neutral()
    plant = pinsmc.Plant(robot)
    hold = Sinusoid(amplitude=0.0, offset=robot.coordinates_from_configuration(start))
    v0 = np.array([1.0, 0.5, -0.3, 6.0])  # shoulder; the puck's x, y [m/s] and spin [rad/s]
    runs = {}
    for name, kwargs in {"dop853": dict(dt=1e-2, integrator="DOP853", rtol=1e-12, atol=1e-12, max_step=np.inf),
                         "rk4": dict(dt=1e-4, log_every=100), "rk4_half": dict(dt=5e-5, log_every=200)}.items():
        runs[name] = pinsmc.simulate(plant, pinsmc.controllers.make("open_loop", robot), hold, q0=start, v0=v0,
                                     duration=1.5, mode="continuous", **kwargs)
    result = runs["dop853"]
    assert result.success and result.metadata["solver_restarts"] >= 5  # the puck spins 9 rad, and glides
    np.testing.assert_allclose(np.linalg.norm(result.q[:, 3:5], axis=1), 1.0, atol=1e-14)  # (cos, sin) of the spin
    energy = np.array([plant.energy(q, v) for q, v in zip(result.q, result.v, strict=True)])
    assert np.abs(energy - energy[0]).max() / abs(energy[0]) < 1e-9
    gap = {name: max(np.abs(pin.difference(robot.pin_model, a, b)).max()
                     for a, b in zip(result.q, runs[name].q, strict=True)) for name in ("rk4", "rk4_half")}
    assert gap["rk4_half"] < 1.5e-7 and gap["rk4"] / gap["rk4_half"] > 3.5  # measured 3.7e-7, 9.2e-8: ratio 4.0


@pytest.mark.parametrize("method", ["RK45", "DOP853"])
def test_rejected_steps_are_counted_exactly_for_runge_kutta(method, monkeypatch):
    """Every attempt of an explicit RK step is one call of scipy's ``rk_step``: count the calls independently."""
    attempts = []
    original = rk.rk_step

    def counting(*args, **kwargs):
        attempts.append(1)
        return original(*args, **kwargs)

    monkeypatch.setattr(rk, "rk_step", counting)
    robot = load("two_link")
    result, _ = free_swing(robot, [3.0, -3.0], duration=2.0, dt=1e-2, integrator=method, rtol=1e-9, atol=1e-11,
                           max_step=np.inf)
    meta = result.metadata
    assert meta["rejected_steps"] > 0  # a first step that is too long, and more
    assert meta["accepted_steps"] + meta["rejected_steps"] == len(attempts)


@pytest.mark.parametrize("method", ["LSODA", "Radau"])
def test_implicit_and_multistep_methods_agree_with_dop853(method):
    robot = load("two_link")
    reference, _ = free_swing(robot, [1.0, -1.0], duration=2.0, dt=1e-2, integrator="DOP853", rtol=1e-11,
                              atol=1e-12)
    result, _ = free_swing(robot, [1.0, -1.0], duration=2.0, dt=1e-2, integrator=method, rtol=1e-8, atol=1e-10)
    assert result.success and result.metadata["rejected_steps"] >= 0 and result.metadata["accepted_steps"] > 0
    assert np.abs(result.q - reference.q).max() < 1e-5


class FiniteEscape(Controller):
    """Cancels the dynamics and commands q'' = v |v|: from v(0) = 1 the velocity is 1 / (1 - t), infinite at 1 s."""

    name = "test_finite_escape"

    def compute(self, x, z, log=False):
        return ControlOutput(pin.rnea(self._model, self._data, x.q, x.v, x.v * np.abs(x.v)), z, {})


@pytest.mark.slow
def test_a_blow_up_is_a_terminal_event_never_nan():
    robot = load("two_link")
    result = pinsmc.simulate(pinsmc.Plant(robot), FiniteEscape(robot), Sinusoid(amplitude=0.0, size=2),
                             duration=2.0, dt=1e-3, v0=[1.0, 0.0], mode="continuous", integrator="DOP853",
                             rtol=1e-10, atol=1e-12)
    assert result.status == "diverged"
    # the event |v| = 1e8 is crossed at t = 1 - 1e-8 s
    assert result.diverged_at == pytest.approx(1.0 - 1e-8, abs=1e-9)
    assert result.t[-1] == pytest.approx(0.999) and np.all(np.isfinite(result.v))
    np.testing.assert_allclose(result.v[:, 0], 1.0 / (1.0 - result.t), rtol=1e-6)


def test_log_grid_and_control_rate_do_not_depend_on_log_every():
    case = paper000_case("antsmc", mode="continuous")
    every_sample = case.run(duration=0.2, dt=1e-3, integrator="DOP853", rtol=1e-8)
    every_tenth = case.run(duration=0.2, dt=1e-3, integrator="DOP853", rtol=1e-8, log_every=10)
    np.testing.assert_allclose(every_sample.t, np.arange(201) * 1e-3, atol=1e-15)
    np.testing.assert_array_equal(every_tenth.q, every_sample.q[::10])
    np.testing.assert_array_equal(every_tenth.control_rate.tau_cmd, every_sample.control_rate.tau_cmd)
    np.testing.assert_array_equal(every_sample.control_rate.tau_cmd, every_sample.tau_cmd)


def test_bad_settings_are_refused():
    robot = load("two_link")
    plant, ctrl = pinsmc.Plant(robot), pinsmc.controllers.make("open_loop", robot)
    ref = Sinusoid(amplitude=0.0, size=2)
    with pytest.raises(InvalidParameterError, match="'DOP853' \\(error-controlled\\) needs mode='continuous'"):
        pinsmc.simulate(plant, ctrl, ref, duration=0.1, integrator="DOP853")
    with pytest.raises(InvalidParameterError, match="^rtol: expected a finite positive number, received 0.0"):
        pinsmc.simulate(plant, ctrl, ref, duration=0.1, mode="continuous", integrator="RK45", rtol=0.0)
    with pytest.raises(InvalidParameterError, match="^max_step: expected a positive number"):
        pinsmc.simulate(plant, ctrl, ref, duration=0.1, mode="continuous", integrator="RK45", max_step=-1.0)
    with pytest.raises(InvalidParameterError, match="by 'rk4' or one of"):
        pinsmc.simulate(plant, ctrl, ref, duration=0.1, mode="continuous", integrator="semi_implicit_euler")
    with pytest.raises(UnknownNameError, match="unknown integrator 'ode45'"):
        pinsmc.simulate(plant, ctrl, ref, duration=0.1, integrator="ode45")


@pytest.mark.slow
def test_antsmc_dop853_agrees_with_fixed_step_rk4_over_the_first_second():
    """Paper 000's ANTSMC, continuous, 0-1 s: DOP853 (rtol 1e-8) against fixed-step RK4 at 1e-5 s.

    Over 0-20 s (``benchmarks/solver_agreement.py --duration 20 --rk4 1e-5 5e-6``; DOP853 takes 231 666 accepted
    and 28 253 rejected steps, 3.18e6 right-hand sides, smallest step 1.3e-8 s) the two agree to 1.8e-8 rad until
    7.85 s, then RK4 at 1e-5 s departs (a burst of its b_hat in the stiff boundary layer of the squared
    chattering form, delta = 1e-5: the step is past RK4's stability limit there) and the gap reaches 0.105 rad at
    8.37 s, while RK4 at 5e-6 s agrees with DOP853 to 1.6e-8 rad over 0-8.2 s. The 0-20 s comparison takes
    tens of minutes per solver, too long for the suite; this test keeps the first second, where both are accurate.
    """
    case = paper000_case("antsmc", mode="continuous")
    adaptive = case.run(dt=1e-3, duration=1.0, integrator="DOP853", rtol=1e-8, atol=1e-10)
    fixed = case.run(dt=1e-5, duration=1.0, log_every=100)
    assert adaptive.success and fixed.success
    np.testing.assert_allclose(adaptive.t, fixed.t, atol=1e-12)
    assert np.abs(adaptive.q - fixed.q).max() <= 1e-6
    assert adaptive.metadata["rejected_steps"] > 0  # the switching law makes the error control work


@pytest.mark.slow
def test_paper_nussbaum_asmc_passes_the_zero_of_n_with_an_error_controlled_solver(make_run):
    """B = I: fixed-step RK4 (1e-4 s) diverges at 0.4221 s; DOP853 (rtol 1e-6) comes through and tracks at 0.5 s.

    The DOP853 run is the report's (conftest's ``make_run``): claims.NUSSBAUM_VARIABLE is this very case."""
    from pinsmc.studies.case import make_case
    from pinsmc.studies.claims import NUSSBAUM_VARIABLE, VARIABLE_STEP_SOLVER

    fixed = make_case("paper001", "nussbaum_asmc", mode="continuous", dt=1e-4, duration=0.5).run(log_every=10)
    assert fixed.status == "diverged" and fixed.diverged_at == pytest.approx(0.4221, abs=1e-4)
    adaptive = make_run.outcome.results[NUSSBAUM_VARIABLE]
    assert VARIABLE_STEP_SOLVER == {"integrator": "DOP853", "rtol": 1e-6, "atol": 1e-8}
    assert [adaptive.metadata[k] for k in ("controller_label", "mode", "integrator", "dt", "duration")] == [
        "nussbaum_asmc", "continuous", "DOP853", 1e-3, 0.5]
    assert adaptive.success
    # measured: zeta ends at (-3.176, -3.161, -3.179), past the zero of N at -1; max |e| 0.056 rad
    assert np.all(adaptive.signals["zeta"][-1] < -3.0) and np.all(adaptive.signals["N"][-1] > 0)
    assert np.abs(adaptive.error).max() <= 0.1


def test_a_law_with_discrete_transitions_is_refused_by_the_error_controlled_solvers():
    """A jump (monitoring_smc's switch) acts between fixed RK4 steps; scipy's solvers would silently drop it."""
    robot = pinsmc.load_robot("two_link")
    ctrl = pinsmc.controllers.make("monitoring_smc", robot, period=1e-3)
    ref = Sinusoid(amplitude=0.1, frequency=0.5, size=2)
    with pytest.raises(InvalidParameterError, match=r"integrator: 'DOP853' cannot apply the discrete transitions"):
        pinsmc.simulate(pinsmc.Plant(robot), ctrl, ref, duration=0.1, mode="continuous", integrator="DOP853")
