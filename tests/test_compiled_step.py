"""The compiled plant step computes the Python path's numbers to the last bit, and a run it cannot carry takes the
Python path and says why.

Both paths run in every test here (``PINSMC_PLANT_STEP=python`` forces the reference); the rest of the suite runs on
whichever path a run takes (CI runs the fast tier once more with the Python path forced).
"""

from __future__ import annotations

import math
import os
import types

import numpy as np
import pinocchio as pin
import pytest

import pinsmc
from conftest import load
from pinsmc.plant import (
    Actuation,
    BiasFault,
    DeadZone,
    Disturbance,
    Effect,
    Friction,
    LossOfEffectiveness,
    Plant,
    Saturation,
    Stage,
    StuckActuator,
    Wiring,
)
from pinsmc.references import Sinusoid
from pinsmc.signals import Sine
from pinsmc.simulation import compiled
from robot_matrix import DURATION, MATRIX_ROBOTS, load_matrix_robot, plant, reference
from test_mimic import MIMIC

BUILT = compiled.missing() is None
needs_module = pytest.mark.skipif(not BUILT and not os.environ.get("CI"),
                                  reason="the compiled plant step is not built here (no C++ compiler at install); "
                                         "CI builds it and runs these tests")

# Windows that open and close on a sample, inside a sample and inside a sub-step (period 4 ms, dt 1 ms).
EFFECTS = {
    "saturation": [Saturation(limit=[40.0, 8.0])],
    "saturation_window": [Saturation(limit=[40.0, 8.0], start=0.1021, end=0.3)],
    "wiring": [Wiring([-1, 1], start=0.1505)],
    "loss_of_effectiveness": [LossOfEffectiveness([0.7, 0.4], start=0.2, end=0.33)],
    "stuck": [StuckActuator("elbow", 1.5, start=0.0302, end=0.41)],
    "bias": [BiasFault(Sine(offset=[2.0, 1.0], amplitude=1.0, frequency=3.0, phase=[0.0, math.pi / 2]),
                       start=0.05)],
    "bias_function": [BiasFault(lambda t: np.array([np.cos(7.0 * t), 0.5]), start=0.0, end=0.2503)],
    "friction": [Friction(viscous=[0.3, 0.2], coulomb=[0.5, 0.4])],
    "friction_window": [Friction(viscous=[0.3, 0.2], coulomb=[0.5, 0.4], start=0.1, end=0.2002)],
    "disturbance": [Disturbance(Sine(amplitude=0.5, frequency=2.0, phase=[0.0, math.pi / 2]), start=0.0707)],
    "all": [Disturbance(0.3, start=0.25), Friction(viscous=0.5, coulomb=1.0), Saturation(),
            LossOfEffectiveness(0.7, start=0.3), StuckActuator(0, 1.0, start=0.5, end=0.7),
            BiasFault(Sine(offset=0.1, amplitude=0.5, frequency=2.0)), Wiring([-1, 1], start=0.9)],
}


def run(robot: pinsmc.RobotModel, effects, path: str, monkeypatch: pytest.MonkeyPatch, kp: float = 400.0,
        kd: float = 40.0, **settings) -> pinsmc.SimulationResult:
    monkeypatch.setenv(compiled.ENVIRONMENT, path)
    ctrl = pinsmc.controllers.make("computed_torque", robot, kp=kp, kd=kd)
    ref = Sinusoid(amplitude=0.6, frequency=2.0, offset=robot.coordinates_from_configuration(robot.neutral()))
    return pinsmc.simulate(Plant(robot, effects), ctrl, ref, **{"duration": 1.0, "dt": 1e-3, **settings})


def assert_same(a: pinsmc.SimulationResult, b: pinsmc.SimulationResult) -> None:
    assert (a.status, a.metadata["plant_step"], b.metadata["plant_step"]) == (b.status, "python", "compiled")
    for name in ("t", "q", "v", "tau_cmd", "tau_applied", "tau_joint"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert a.signals.keys() == b.signals.keys()
    for name in a.signals:
        np.testing.assert_array_equal(a.signals[name], b.signals[name], err_msg=name)
    for name in ("tau_cmd", "tau_applied"):  # every control sample's torques, whatever log_every
        np.testing.assert_array_equal(getattr(a.control_rate, name), getattr(b.control_rate, name), err_msg=name)
    assert (a.message, a.diverged_at) == (b.message, b.diverged_at)
    np.testing.assert_array_equal(a.controller_state, b.controller_state)


@needs_module
@pytest.mark.parametrize("integrator, period", [("rk4", 4e-3), ("semi_implicit_euler", 4e-3), ("rk4", 1e-3)])
@pytest.mark.parametrize("name", EFFECTS)
def test_every_effect_and_integrator_gives_the_python_paths_numbers_bit_for_bit(name, integrator, period,
                                                                               monkeypatch):
    robot = load("two_link")
    effects = EFFECTS[name]
    python = run(robot, effects, "python", monkeypatch, integrator=integrator, period=period)
    fast = run(robot, effects, "compiled", monkeypatch, integrator=integrator, period=period)
    assert_same(python, fast)
    assert fast.metadata["plant_step_reason"] is None
    assert python.metadata["plant_step_reason"] == "PINSMC_PLANT_STEP=python"


@needs_module
@pytest.mark.parametrize("name", ["double_pendulum_continuous", "ur5", "panda"])
def test_continuous_joints_and_arms_give_the_python_paths_numbers(name, monkeypatch):
    """nq != nv (continuous joints: q advances through Pinocchio's integrate), and two real arms."""
    robot = load(name)
    assert_same(run(robot, EFFECTS["all"][:-1], "python", monkeypatch, period=2e-3),
                run(robot, EFFECTS["all"][:-1], "compiled", monkeypatch, period=2e-3))


@needs_module
@pytest.mark.slow
@pytest.mark.parametrize("name", MATRIX_ROBOTS)
def test_the_robot_matrix_gives_the_same_rows_on_both_paths(name, monkeypatch):
    """Each matrix arm's plant (masses x1.2, friction, saturation, loss of effectiveness from 5 s) under smc."""
    robot = load_matrix_robot(name)
    ref = reference(robot)
    results = []
    for path in ("python", "compiled"):
        monkeypatch.setenv(compiled.ENVIRONMENT, path)
        ctrl = pinsmc.controllers.make("smc", robot, period=1e-3)
        results.append(pinsmc.simulate(plant(robot, ref), ctrl, ref, duration=DURATION, dt=1e-3))
    assert_same(*results)


@needs_module
@pytest.mark.parametrize("every", [1, 3])
@pytest.mark.parametrize("law, effects", [("asmc", "all"), ("antsmc", "all"), ("feng_ntsmc", "saturation")])
def test_decimated_rows_with_states_signals_and_joint_torque_are_the_same_on_both_paths(law, effects, every,
                                                                                        monkeypatch):
    """The compiled step writes the log's torques and states; the loop the law's states, signals and tau_joint
    (feng_ntsmc: signals only, no state and no tau_joint)."""
    robot = load("two_link")
    results = []
    for path in ("python", "compiled"):
        monkeypatch.setenv(compiled.ENVIRONMENT, path)
        ctrl = pinsmc.controllers.make(law, robot, period=2e-3)
        ref = Sinusoid(amplitude=0.6, frequency=2.0, offset=robot.coordinates_from_configuration(robot.neutral()))
        results.append(pinsmc.simulate(Plant(robot, EFFECTS[effects]), ctrl, ref, duration=0.5, dt=1e-3,
                                       period=2e-3, log_every=every))
    assert_same(*results)
    assert results[1].t.size == 250 // every + 1 and "s" in results[1].signals


@needs_module
@pytest.mark.parametrize("every", [1, 3, 4])
def test_a_diverging_run_stops_at_the_same_sample_with_the_same_rows_on_both_paths(every, monkeypatch):
    robot = load("two_link")
    effects = [Saturation(limit=[1e6, 1e6]), Friction(viscous=0.1, coulomb=0.0)]
    python = run(robot, effects, "python", monkeypatch, period=2e-2, log_every=every, kp=1e6, kd=2e3)
    fast = run(robot, effects, "compiled", monkeypatch, period=2e-2, log_every=every, kp=1e6, kd=2e3)
    assert python.status == "diverged" and 0.0 < python.diverged_at < 1.0
    assert_same(python, fast)


class _Halve(Effect):
    """An effect of the test's own: the compiled step does not know it."""

    stage = Stage.DISTURBANCE

    def apply(self, t, q, v, tau):
        return 0.5 * tau


class _SaturationTwice(Saturation):
    """A subclass acts otherwise than its class: only the exact classes are compiled."""

    def apply(self, t, q, v, tau):
        return super().apply(t, q, v, super().apply(t, q, v, tau))


@pytest.mark.parametrize("effects, reason", [
    ([Saturation(), _Halve()], "the effect _Halve has no compiled form"),
    ([_SaturationTwice()], "the effect _SaturationTwice has no compiled form"),
    ([Friction(viscous=0.3, coulomb=0.5, velocity_scale=0.01)],
     "the effect Friction with these parameters has no compiled form"),
])
def test_a_plant_the_compiled_step_does_not_carry_takes_the_python_path(effects, reason, monkeypatch):
    robot = load("two_link")
    fallback = run(robot, effects, "", monkeypatch)
    reference_run = run(robot, effects, "python", monkeypatch)
    if BUILT:
        assert (fallback.metadata["plant_step"], fallback.metadata["plant_step_reason"]) == ("python", reason)
    np.testing.assert_array_equal(fallback.q, reference_run.q)


@pytest.mark.parametrize("actuation, effects, reason", [
    (Actuation(delay_samples=1), [Saturation()],
     "the actuation chain (computation delay, rate limit, lag) has no compiled form"),
    (Actuation(bandwidth=50.0), [Saturation()],
     "the actuation chain (computation delay, rate limit, lag) has no compiled form"),
    (Actuation(), [DeadZone(band=0.5), Saturation()], "the effect DeadZone has no compiled form"),
])
def test_an_actuation_chain_or_a_dead_zone_takes_the_python_path(actuation, effects, reason, monkeypatch):
    robot = load("two_link")
    ctrl = pinsmc.controllers.make("computed_torque", robot, kp=400.0, kd=40.0)
    ref = Sinusoid(amplitude=0.6, frequency=2.0, offset=robot.coordinates_from_configuration(robot.neutral()))
    results = []
    for path in ("", "python"):
        monkeypatch.setenv(compiled.ENVIRONMENT, path)
        results.append(pinsmc.simulate(Plant(robot, effects, actuation=actuation), ctrl, ref, duration=0.5, dt=1e-3))
    chosen, reference_run = results
    if BUILT:
        assert (chosen.metadata["plant_step"], chosen.metadata["plant_step_reason"]) == ("python", reason)
    np.testing.assert_array_equal(chosen.q, reference_run.q)


def test_continuous_mode_and_mimic_joints_take_the_python_path(monkeypatch):
    robot = load("two_link")
    continuous = run(robot, [Saturation()], "", monkeypatch, mode="continuous")
    assert continuous.metadata["plant_step"] == "python"
    assert continuous.metadata["plant_step_reason"].startswith("continuous mode")
    mimic = run(pinsmc.load_robot(MIMIC), [Saturation()], "", monkeypatch, duration=0.1)
    assert mimic.metadata["plant_step"] == "python"
    if BUILT:
        assert mimic.metadata["plant_step_reason"].startswith("mimic joints")


def test_without_the_module_runs_take_the_python_path_and_say_so_once(monkeypatch, capsys):
    robot = load("two_link")
    monkeypatch.setattr(compiled, "_extension", None)
    monkeypatch.setattr(compiled, "_MISSING", "the compiled plant step is not built (no module)")
    monkeypatch.setattr(compiled, "_said", False)
    first = run(robot, [Saturation()], "", monkeypatch, duration=0.05)
    second = run(robot, [Saturation()], "", monkeypatch, duration=0.05)
    err = capsys.readouterr().err
    assert err.count("pinsmc: the compiled plant step is not built (no module); runs take the Python path") == 1
    assert first.metadata["plant_step"] == second.metadata["plant_step"] == "python"
    assert second.metadata["plant_step_reason"] == "the compiled plant step is not built (no module)"
    monkeypatch.setenv(compiled.ENVIRONMENT, "python")  # the reference path asked for: nothing said
    monkeypatch.setattr(compiled, "_said", False)
    run(robot, [Saturation()], "python", monkeypatch, duration=0.05)
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("outcome, reason", [
    (ModuleNotFoundError("No module named 'pinsmc.simulation._plant_step'"),
     "the compiled plant step is not built (No module named 'pinsmc.simulation._plant_step')"),
    (ImportError("numpy's C API did not load: too old"),
     "the compiled plant step does not load (numpy's C API did not load: too old); reinstall pinsmc to rebuild it"),
    (types.SimpleNamespace(PINOCCHIO_VERSION="0.1.0", INTERFACE=compiled.INTERFACE),
     f"the compiled plant step was built against Pinocchio 0.1.0, this is {pin.__version__}; reinstall pinsmc to "
     "rebuild it"),
    (types.SimpleNamespace(PINOCCHIO_VERSION=pin.__version__),  # a module built before INTERFACE existed
     f"the compiled plant step was built from other pinsmc source (interface 1, this pinsmc calls "
     f"{compiled.INTERFACE}); reinstall pinsmc to rebuild it"),
])
def test_a_module_not_built_not_loading_or_built_from_other_source_says_which(outcome, reason, monkeypatch):
    def import_module(name):
        assert name == "pinsmc.simulation._plant_step"
        if isinstance(outcome, Exception):
            raise outcome
        return outcome

    monkeypatch.setattr(compiled.importlib, "import_module", import_module)
    assert compiled._load() == (None, reason)


@needs_module
def test_the_step_refuses_states_of_the_wrong_size():
    step = compiled.CompiledStep(Plant(load("two_link"), [Saturation()]), "rk4", 1e-3, 1)
    with pytest.raises(ValueError, match="q: expected size 2, received 3"):
        step.sample(0.0, 1e-3, np.zeros(3), np.zeros(2), np.zeros(2))
    with pytest.raises(ValueError, match=r"tau: expected size 2, received shape \(1, 2\)"):
        step.sample(0.0, 1e-3, np.zeros(2), np.zeros(2), np.zeros((1, 2)))


@needs_module
def test_the_step_reads_strided_and_integer_arrays_as_their_float64_copies():
    step = compiled.CompiledStep(Plant(load("two_link"), [Saturation(limit=[3.0, 3.0])]), "rk4", 1e-3, 2)
    wide = np.array([[0.3, 9.0, -0.2, 9.0], [0.5, 9.0, 1.5, 9.0]])
    strided = (wide[0, ::2], wide[1, ::2], np.array([4, -1]))  # q, v views with a stride; an integer torque
    copies = tuple(np.array(x, dtype=float) for x in strided)
    for a, b in zip(step.sample(0.0, 2e-3, *strided), step.sample(0.0, 2e-3, *copies), strict=True):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(strided[0], [0.3, -0.2])  # the inputs are not changed


@needs_module
def test_a_measured_run_gives_the_python_paths_rows_with_what_the_controller_read(monkeypatch):
    """A noisy encoder with a measurement delay: the compiled path logs the same true and measured rows."""
    from pinsmc.sensing import measurement_chain

    robot = load("two_link")
    chain = measurement_chain(counts_per_revolution=2.0 ** 12, position_std=1e-4, delay_samples=1,
                              velocity="first_order", time_constant=0.005, seed=7)
    ctrl = pinsmc.controllers.make("smc", robot)
    ref = Sinusoid(amplitude=0.6, frequency=2.0, offset=robot.coordinates_from_configuration(robot.neutral()))
    results = []
    for path in ("python", ""):
        monkeypatch.setenv(compiled.ENVIRONMENT, path)
        results.append(pinsmc.simulate(Plant(robot, [Saturation()]), ctrl, ref, duration=0.5, dt=1e-3, log_every=3,
                                       sensing=chain))
    assert_same(*results)
    assert np.any(results[1].signals["q_measured"] != results[1].q)
