"""One description of a run: RunSettings is what simulate takes and what a scenario's [simulation] table is."""

from __future__ import annotations

import dataclasses
import pickle

import numpy as np
import pytest

import pinsmc
from pinsmc.cli import main
from pinsmc.errors import InvalidParameterError, SettingsError, UnknownNameError
from pinsmc.references import Sinusoid
from pinsmc.scenarios import ScenarioError, load_scenario, parse_scenario, schema
from pinsmc.simulation import RunSettings, SimulationResult

SCENARIO = """
name = "solver"
[robot]
source = "two_link"
[reference]
type = "sinusoid"
amplitude = [0.3, 0.2]
[[controllers]]
type = "computed_torque"
[simulation]
duration = 0.05
dt = 1e-3
mode = "continuous"
"""
SOLVER = 'integrator = "DOP853"\nrtol = 1e-8\n'


def test_defaults_and_what_is_derived():
    settings = RunSettings(duration=0.1)
    assert (settings.dt, settings.period, settings.mode, settings.integrator) == (1e-3, None, "sampled", "rk4")
    assert (settings.control_period, settings.substeps, settings.samples) == (1e-3, 1, 100)
    sub = RunSettings(duration=0.1, dt=5e-4, period=2e-3)
    assert (sub.control_period, sub.substeps, sub.samples) == (2e-3, 4, 50)
    continuous = RunSettings(duration=0.1, dt=5e-4, period=2e-3, mode="continuous")
    assert (continuous.control_period, continuous.samples) == (5e-4, 200)  # no sampling: every step
    assert RunSettings(duration=0.1, dt=2e-3).solver_max_step == 2e-3
    with pytest.raises(dataclasses.FrozenInstanceError):
        settings.dt = 1.0  # type: ignore[misc]


@pytest.mark.parametrize("changes, key, fragment", [
    ({"duration": 0.0}, "duration", "expected a positive finite time [s], received 0.0"),
    ({"duration": float("nan")}, "duration", "expected a positive finite time"),
    ({"duration": "1"}, "duration", "expected a positive finite time [s], received '1'"),
    ({"dt": -1e-3}, "dt", "expected a positive finite time"),
    ({"dt": True}, "dt", "received True"),
    ({"period": 0.0}, "period", "expected a positive finite time"),
    ({"period": 1.5e-3}, "period", "expected a whole multiple of dt=0.001 s, received 0.0015 s (1.5 steps)"),
    ({"period": 5e-4}, "period", "expected a whole multiple of dt=0.001 s"),
    ({"duration": 0.0105}, "duration", "not a whole number of dt = 0.001 s periods"),
    ({"duration": 0.1, "period": 0.03}, "duration", "the run would end at 0.09 s"),
    ({"dt": 5e-324}, "dt", "duration / dt overflow"),
    ({"mode": "ode"}, "mode", "expected 'sampled' or 'continuous', received 'ode'"),
    ({"integrator": "DOP853"}, "integrator", "'DOP853' (error-controlled) needs mode='continuous'"),
    ({"integrator": "semi_implicit_euler", "mode": "continuous"}, "integrator", "by 'rk4' or one of"),
    ({"rtol": 0.0}, "rtol", "expected a finite positive number, received 0.0"),
    ({"atol": float("inf")}, "atol", "expected a finite positive number, received inf"),
    ({"max_step": -1.0}, "max_step", "expected a positive number of seconds or inf"),
    ({"log_every": 0}, "log_every", "expected a whole number >= 1, received 0"),
    ({"log_every": 2.0}, "log_every", "received 2.0"),
])
def test_a_bad_value_is_refused_naming_its_field(changes, key, fragment):
    with pytest.raises(SettingsError) as caught:
        RunSettings(**{"duration": 0.1, **changes})
    assert caught.value.key == key and str(caught.value).startswith(f"{key}: ") and fragment in str(caught.value)
    assert isinstance(caught.value, InvalidParameterError | ValueError)
    with pytest.raises(SettingsError, match=key):  # replace checks again
        RunSettings(duration=0.1).replace(**changes)


def test_an_unknown_integrator_lists_the_known_ones():
    with pytest.raises(UnknownNameError, match="unknown integrator 'ode45'; known integrators: DOP853, LSODA, RK45, "
                       "Radau, rk4, semi_implicit_euler"):
        RunSettings(duration=0.1, mode="continuous", integrator="ode45")


def test_the_error_pickles_with_its_key():
    error = SettingsError("expected 1, received 2", key="dt")
    copy = pickle.loads(pickle.dumps(error))
    assert (type(copy), copy.key, copy.reason, str(copy)) == (SettingsError, "dt", error.reason, str(error))


def test_the_scenario_table_is_derived_from_the_fields():
    assert list(schema.SIMULATION) == [f.name for f in dataclasses.fields(RunSettings)]
    kinds = {name: field.kinds for name, field in schema.SIMULATION.items()}
    assert kinds == {"duration": ("number",), "dt": ("number",), "period": ("number",), "mode": ("string",),
                     "integrator": ("string",), "rtol": ("number",), "atol": ("number",), "max_step": ("number",),
                     "log_every": ("integer",)}
    assert [name for name, field in schema.SIMULATION.items() if field.required] == ["duration"]
    quickstart = load_scenario("quickstart")
    assert quickstart.settings() == RunSettings(**quickstart.data["simulation"])


def test_keywords_build_the_same_settings_as_the_object():
    robot = pinsmc.load_robot("two_link")
    ctrl = pinsmc.controllers.make("computed_torque", robot)
    ref = Sinusoid(amplitude=0.2, size=2)
    by_keywords = pinsmc.simulate(pinsmc.Plant(robot), ctrl, ref, duration=0.1, dt=5e-4, period=1e-3)
    settings = RunSettings(duration=0.1, dt=5e-4, period=1e-3)
    by_object = pinsmc.simulate(pinsmc.Plant(robot), ctrl, ref, settings)
    np.testing.assert_array_equal(by_keywords.q, by_object.q)
    changed = pinsmc.simulate(pinsmc.Plant(robot), ctrl, ref, settings, duration=0.05)  # a keyword replaces a field
    assert changed.t[-1] == pytest.approx(0.05) and changed.metadata["period"] == 1e-3
    assert (by_object.metadata["dt"], by_object.metadata["period"]) == (5e-4, 1e-3)
    with pytest.raises(InvalidParameterError, match="duration: expected the simulated time"):
        pinsmc.simulate(pinsmc.Plant(robot), ctrl, ref, dt=1e-3)
    with pytest.raises(InvalidParameterError, match="settings: expected a RunSettings, received dict"):
        pinsmc.simulate(pinsmc.Plant(robot), ctrl, ref, {"duration": 0.1})  # type: ignore[arg-type]


def test_an_error_controlled_solver_and_its_tolerance_run_from_a_scenario_file(tmp_path):
    path = tmp_path / "solver.toml"
    path.write_text(SCENARIO + SOLVER)
    scenario = load_scenario(path)
    assert scenario.settings().integrator == "DOP853" and scenario.settings().rtol == 1e-8
    result = scenario.run()["computed_torque"]
    assert result.success and result.metadata["integrator"] == "DOP853" and result.metadata["rtol"] == 1e-8
    assert result.metadata["accepted_steps"] > 0  # the error-controlled solver ran
    assert main(["-q", "run", str(path), "--out", str(tmp_path / "out"), "--no-figures"]) == 0
    saved = SimulationResult.load(tmp_path / "out" / "solver" / "computed_torque" / "result.npz")
    assert (saved.metadata["integrator"], saved.metadata["rtol"]) == ("DOP853", 1e-8)


def test_an_error_controlled_solver_and_its_tolerance_run_with_set(tmp_path):
    path = tmp_path / "solver.toml"
    path.write_text(SCENARIO)
    out = tmp_path / "out"
    assert main(["-q", "run", str(path), "--out", str(out), "--no-figures", "--set", "simulation.integrator=DOP853",
                 "--set", "simulation.rtol=1e-8"]) == 0
    saved = SimulationResult.load(out / "solver" / "computed_torque" / "result.npz")
    assert (saved.metadata["integrator"], saved.metadata["rtol"]) == ("DOP853", 1e-8)
    assert saved.metadata["accepted_steps"] > 0


@pytest.mark.parametrize("line, key, fragment", [
    ("rtol = -1.0", "rtol", "expected a finite positive number, received -1.0"),
    ("atol = 0.0", "atol", "expected a finite positive number"),
    ('integrator = "dop853"', "integrator", "unknown integrator 'dop853'"),
    ("max_step = -0.1", "max_step", "expected a positive number of seconds or inf"),
    ("period = 1.5e-3", "period", "expected a whole multiple of dt"),
    ('rtol = "tight"', "rtol", "must be a number"),
])
def test_a_bad_setting_in_a_file_is_refused_naming_key_and_line(tmp_path, line, key, fragment):
    path = tmp_path / "bad.toml"
    mode = 'mode = "sampled"' if key == "period" else 'mode = "continuous"'  # continuous mode has no period
    path.write_text(SCENARIO.replace('mode = "continuous"', mode) + line + "\n")
    with pytest.raises(ScenarioError) as caught:
        load_scenario(path)
    error = caught.value
    assert error.key == f"simulation.{key}" and error.line == 14 and fragment in str(error)


def test_a_bad_setting_given_with_set_is_refused_naming_key(tmp_path, capsys):
    path = tmp_path / "solver.toml"
    path.write_text(SCENARIO)
    code = main(["-q", "run", str(path), "--out", str(tmp_path / "out"), "--no-figures", "--set",
                 "simulation.integrator=DOP853", "--set", "simulation.rtol=0"])
    err = capsys.readouterr().err
    assert code == 2 and "key 'simulation.rtol': expected a finite positive number, received 0" in err
    assert "Traceback" not in err


def test_the_period_named_in_a_scenario_is_the_controllers_period():
    text = SCENARIO.replace('mode = "continuous"', "period = 5e-3")
    result = parse_scenario(text).run()["computed_torque"]
    assert result.control_rate.period == 5e-3 and result.metadata["period"] == 5e-3
    np.testing.assert_allclose(np.diff(result.t), 5e-3)
