"""The designed laws' design: the workspace summary, the design rules, complete controllers, the sampled-data
warnings, bounded adaptation in both simulation modes, findings after a run, and ``pinsmc tune``."""

from __future__ import annotations

import math
import re
import warnings

import numpy as np
import pytest

import pinsmc
from conftest import load
from pinsmc.controllers import design as design_gains
from pinsmc.controllers import designable, make
from pinsmc.controllers.first_order import LAYER_GAIN_PERIOD
from pinsmc.controllers.terminal import TERMINAL_LAYER_PERIOD
from pinsmc.errors import GainWarning, InvalidParameterError, UnknownNameError
from pinsmc.model.posture import quiet_posture, sinusoid_amplitudes
from pinsmc.model.workspace import workspace
from pinsmc.references import Sinusoid
from pinsmc.simulation.findings import findings


def design(name, robot, period, **options):
    return design_gains(name, robot, period, **options)


def test_workspace_matches_the_two_link_closed_form():
    """Feng's arm: M22 = m2 r2^2 + J2 and M11 = (m1+m2) r1^2 + m2 r2^2 + 2 m2 r1 r2 cos q2 + J1."""
    space = workspace(load("two_link"), samples=400)
    m2, r1, r2 = 1.5, 1.0, 0.8
    np.testing.assert_allclose([space.mass_diag_min[1], space.mass_diag_max[1]], m2 * r2 ** 2 + 5.0)
    m11 = (0.5 + m2) * r1 ** 2 + m2 * r2 ** 2 + 5.0
    assert m11 + 2 * m2 * r1 * r2 == pytest.approx(space.mass_diag_max[0])  # the neutral posture is sampled
    assert m11 - 2 * m2 * r1 * r2 <= space.mass_diag_min[0] < m11 - 1.9 * m2 * r1 * r2  # cos q2 near -1 is drawn
    g = 9.8 * np.array([(0.5 + m2) * r1 + m2 * r2, m2 * r2])  # the largest |G_i|
    assert np.all(space.gravity_abs_max <= g + 1e-9) and np.all(space.gravity_abs_max > 0.99 * g)
    assert np.all(space.inverse_diag_max >= 1.0 / space.mass_diag_max)
    np.testing.assert_array_equal(space.effort_limit, [50.0, 50.0])
    again = workspace(load("two_link"), samples=400)
    np.testing.assert_array_equal(space.inverse_abs_max, again.inverse_abs_max)  # seeded


@pytest.mark.parametrize("controller", ["smc", "asmc", "ntsmc", "antsmc"])
@pytest.mark.parametrize("dt", [5e-4, 1e-3, 2e-3])
def test_designed_gains_respect_the_sampled_data_bounds(controller, dt):
    robot = load("ur5")
    result = design(controller, robot, dt)
    params = result.params
    assert set(result.reasons) >= set(params) and all(result.reasons.values())
    assert not make(controller, robot, period=dt, **params).gain_warnings(dt)
    linear = "linear_gain" if controller in ("smc", "asmc") else "stiffness"
    assert len(make(controller, robot, period=dt, **{**params, linear: 1e6}).gain_warnings(dt)) == robot.nv
    eta = np.asarray(params.get("switching_gain", params.get("switching_gain0")))
    if controller in ("smc", "asmc"):
        layer = np.asarray(params["boundary_layer"])
        np.testing.assert_allclose((params["linear_gain"] + eta / layer) * dt, LAYER_GAIN_PERIOD, rtol=1e-3)
        assert params["lam"] * dt < 0.1 and np.all(layer >= 5 * dt * eta)  # far below Nyquist; phi >= c dt eta
    else:
        layer = np.asarray(params["manifold_layer"])
        np.testing.assert_allclose(np.sqrt(params["stiffness"] + eta / layer) * dt, TERMINAL_LAYER_PERIOD, rtol=1e-3)
    space = workspace(robot)
    assert np.all(eta <= space.acceleration_authority * (1 + 1e-3))  # the effort limits bound the gains
    if controller == "asmc":
        assert np.all(np.asarray(params["switching_gain_max"]) <= space.acceleration_authority * (1 + 1e-3))


def test_the_design_follows_the_period_and_the_uncertainty():
    robot = load("panda")
    fast, slow = design("smc", robot, 5e-4), design("smc", robot, 2e-3)
    assert fast.params["lam"] == pytest.approx(4 * slow.params["lam"], rel=1e-3)
    low, high = design("ntsmc", robot, 1e-3, uncertainty=0.01), design("ntsmc", robot, 1e-3, uncertainty=0.03)
    assert np.all(np.asarray(high.params["switching_gain"]) >= np.asarray(low.params["switching_gain"]))
    assert np.asarray(high.params["switching_gain"])[0] == pytest.approx(
        3 * np.asarray(low.params["switching_gain"])[0], rel=1e-3)


def test_design_rejects_what_it_cannot_design():
    with pytest.raises(UnknownNameError, match="computed_torque"):
        design("computed_torque", load("two_link"), 1e-3)
    with pytest.raises(InvalidParameterError, match=r"^period: expected a finite positive number, received 0"):
        design("smc", load("two_link"), 0.0)
    with pytest.raises(InvalidParameterError, match=r"unknown option\(s\) \['margin'\]"):
        design("smc", load("two_link"), 1e-3, margin=2.0)


def test_design_snippet_is_a_controllers_table():
    import tomllib

    result = design("antsmc", load("three_link"), 1e-3)
    table = tomllib.loads(result.to_toml())["controllers"][0]
    assert table == result.controller_table() and table["period"] == 1e-3
    built = make("antsmc", load("three_link"), **{k: v for k, v in table.items() if k not in ("label", "type")})
    again = make("antsmc", load("three_link"))
    assert built.parameters() == again.parameters()


def reference_for(robot):
    return Sinusoid(amplitude=sinusoid_amplitudes(robot), frequency=2 * math.pi * 0.25, offset=quiet_posture(robot))


def test_make_returns_a_complete_controller_that_no_run_changes():
    """Designed for the default period at construction; simulate leaves every parameter as it was."""
    robot = load("three_link")
    ctrl = make("asmc", robot)
    before = ctrl.parameters()
    expected = design("asmc", robot, pinsmc.controllers.DEFAULT_PERIOD).params
    assert before["period"] == pinsmc.controllers.DEFAULT_PERIOD and before["uncertainty"] == 0.5
    for key, value in expected.items():  # the designed gains, scalars broadcast per joint
        np.testing.assert_array_equal(np.broadcast_to(before[key], np.shape(before[key])),
                                      np.broadcast_to(value, np.shape(before[key])), err_msg=key)
    assert ctrl.state_layout() == {"switching_gain": 3, "integral": 3, "reaching": 6, "reaching_clock": 3}
    assert ctrl.logged_states() == ("switching_gain", "integral")  # the reaching offset is bookkeeping
    np.testing.assert_array_equal(ctrl.initial_state()[:3], expected["switching_gain0"])
    ref = reference_for(robot)
    result = pinsmc.simulate(pinsmc.Plant(robot), ctrl, ref, duration=0.05, dt=1e-3)
    assert ctrl.parameters() == before and result.metadata["controller_parameters"] == before
    rebuilt = make("asmc", robot, **result.metadata["controller_parameters"])  # the metadata rebuilds the run
    again = pinsmc.simulate(pinsmc.Plant(robot), rebuilt, ref, duration=0.05, dt=1e-3)
    np.testing.assert_array_equal(result.tau_cmd, again.tau_cmd)


@pytest.mark.parametrize("name", sorted(pinsmc.controllers.available()))
def test_every_law_is_complete_when_built_and_unchanged_by_a_run(name):
    """parameters() and state_layout() before any run; a run (at another period too) changes neither."""
    robot = load("two_link")
    ctrl = make(name, robot)
    parameters, layout = ctrl.parameters(), ctrl.state_layout()
    assert "period" in parameters and None not in [v for k, v in parameters.items() if k != "b_max"]
    assert sum(layout.values()) == ctrl.initial_state().size
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GainWarning)
        for period in (1e-3, 2e-3):
            pinsmc.simulate(pinsmc.Plant(robot), ctrl, reference_for(robot), duration=0.02, dt=1e-3, period=period)
    assert ctrl.parameters() == parameters and ctrl.state_layout() == layout
    assert make(name, robot, **{k: v for k, v in parameters.items() if name != "open_loop" or k == "period"}
                ).parameters() == parameters


def test_a_designed_law_run_at_another_period_warns_and_keeps_its_gains():
    robot = load("two_link")
    ctrl = make("smc", robot, period=1e-3)
    designed = ctrl.parameters()
    with pytest.warns(GainWarning, match=r"smc: gains designed for period=0\.001 s, run every 0\.002 s"):
        result = pinsmc.simulate(pinsmc.Plant(robot), ctrl, reference_for(robot), duration=0.02, dt=2e-3)
    assert result.metadata["controller_parameters"] == designed == ctrl.parameters()
    with warnings.catch_warnings():
        warnings.simplefilter("error", GainWarning)  # at its own period: no warning
        pinsmc.simulate(pinsmc.Plant(robot), ctrl, reference_for(robot), duration=0.02, dt=1e-3)
        pinsmc.simulate(pinsmc.Plant(robot), make("smc", robot, period=2e-3), reference_for(robot), duration=0.02,
                        dt=1e-3, period=2e-3)


def test_given_parameters_win_and_foreign_ones_are_named():
    robot = load("two_link")
    ctrl = make("smc", robot, period=1e-3, lam=3.0)
    k = design("smc", robot, 1e-3).params["linear_gain"]
    assert ctrl.parameters()["lam"] == [3.0, 3.0] and ctrl.parameters()["linear_gain"] == [k, k]
    with pytest.raises(InvalidParameterError, match=r"asmc: unknown parameter\(s\) \['eps1'\]"):
        make("asmc", robot, eps1=1e-3)
    with pytest.raises(InvalidParameterError, match=r"feng_ntsmc: unknown parameter\(s\) \['switching_gain'\]"):
        make("feng_ntsmc", robot, switching_gain=1.0)
    with pytest.raises(InvalidParameterError, match=r"antsmc: unknown parameter\(s\) \['form'\]"):
        make("antsmc", robot, form="paper")


TABLE2 = {"lam": 10.0, "k": 3.0}
TABLE2_ADAPTIVE = {**TABLE2, "eps1": 1e-3, "kappa1": 1e-2, "kappa2": 5e-4}


@pytest.mark.parametrize(("kind", "params"), [
    ("han_smc", {**TABLE2, "eta": 15.0}), ("han_asmc", TABLE2_ADAPTIVE),
    ("han_direction_asmc", TABLE2_ADAPTIVE), ("nussbaum_asmc", TABLE2_ADAPTIVE)])
def test_han_gains_on_the_stress_arm_warn_before_the_run(kind, params):
    """k T (M^-1)_jj = 3 x 1e-3 x 5110 = 15 on the light wrist: the warning names the joint and the bound.

    Table 2's gains, on four joints (the per-joint diag(2, 1, 1) factors are for the paper's three), for every
    law built on Han, Tran & Tran's torque-level sliding law."""
    robot = pinsmc.load_robot("stress_arm")
    message = (r"joint 'wrist_roll' \(index 3\) violates the sampled-data bound k period \(M\^-1\)_jj <= 1: "
               r"k = 3 N m s/rad, period = 0\.001 s, max \(M\^-1\)_jj = 5\d{3}(\.\d+)? 1/\(kg m\^2\) gives "
               r"15\.\d")
    ctrl = make(kind, robot, period=1e-3, **params)
    caught = ctrl.gain_warnings(1e-3)
    assert len(caught) == 1 and re.search(message, caught[0])  # only the light wrist
    computed = []
    law = ctrl.compute
    ctrl.compute = lambda *args, **kwargs: computed.append(1) or law(*args, **kwargs)  # type: ignore[method-assign]
    with warnings.catch_warnings():
        warnings.simplefilter("error", GainWarning)
        with pytest.raises(GainWarning, match="wrist_roll"):
            pinsmc.simulate(pinsmc.Plant(robot), ctrl, reference_for(robot), duration=1.0, dt=1e-3)
    assert computed == []  # raised before the first sample


def test_designed_gains_on_the_stress_arm_do_not_warn():
    robot = pinsmc.load_robot("stress_arm")
    with warnings.catch_warnings():
        warnings.simplefilter("error", GainWarning)
        for name in designable():
            ctrl = make(name, robot, period=1e-3)
            assert ctrl.gain_warnings(1e-3) == []
            pinsmc.simulate(pinsmc.Plant(robot), ctrl, reference_for(robot), duration=0.01, dt=1e-3)


@pytest.mark.parametrize("mode", ["sampled", "continuous"])
def test_adaptive_estimates_are_projected_in_both_modes(mode):
    """The projection lives in project_state, which both loops call: the gain never passes its ceiling.

    The thin layer under the ceiling breaks the sampled-data bound, and the run says so."""
    robot = load("three_link")
    ceiling = 2.0
    # switching_gain_max / layer = 2e4 /s
    bound = r"\(linear_gain \+ switching_gain / boundary_layer\) period <= 1: 20\.1 at period = 0\.001 s"
    ctrl = make("asmc", robot, period=1e-3, switching_gain0=1.0, switching_gain_max=ceiling, adaptation=500.0,
                leakage=0.0, boundary_layer=1e-4)
    assert all(re.search(bound, m) for m in ctrl.gain_warnings(1e-3)) and len(ctrl.gain_warnings(1e-3)) == 3
    plant = pinsmc.Plant(robot, [pinsmc.plant.BiasFault(bias=[20.0, 10.0, 5.0])])
    with pytest.warns(GainWarning, match=bound):
        result = pinsmc.simulate(plant, ctrl, reference_for(robot), duration=0.3, dt=1e-3, mode=mode)
    gain = result.signals["switching_gain"]
    assert gain.max() == pytest.approx(ceiling) and np.all(gain <= ceiling)


def test_findings_name_saturation_wind_up_and_chattering():
    t = np.arange(200) * 1e-3
    limit = np.array([10.0, 10.0, np.inf])
    tau = np.zeros((200, 3))
    tau[:50, 0] = 10.0  # 25 % of the run at the limit
    tau[:, 1] = np.where(np.arange(200) % 2, 3.0, -3.0)  # reverses every sample
    estimates = {"eta_hat": np.linspace(1.0, 50.0, 200)[:, None] * np.ones((1, 3))}
    found = findings(tau, limit, t, estimates, ["eta_hat"], ["a", "b", "c"])
    assert any(f.startswith("saturated: joint 'a'") for f in found)
    assert any(f.startswith("chattering: joint 'b'") for f in found)
    assert sum(f.startswith("wind-up: adaptive estimate eta_hat") for f in found) == 0  # grew 2x in the 2nd half
    estimates["eta_hat"][-1] = 1e4
    assert sum(f.startswith("wind-up: adaptive estimate eta_hat") for f in findings(
        tau, limit, t, estimates, ["eta_hat"], ["a", "b", "c"])) == 3
    assert findings(np.zeros((200, 3)), limit, t, {}, [], ["a", "b", "c"]) == []


def test_findings_read_the_control_rate_torque_whatever_the_log_keeps():
    """A law alternating every sample chatters however sparsely the run is logged (every 2nd row: no reversal)."""
    robot = pinsmc.load_robot("two_link")
    ctrl = pinsmc.controllers.make("han_smc", robot, boundary_layer=0.0)
    ref = reference_for(robot)
    every = [pinsmc.simulate(pinsmc.Plant(robot), ctrl, ref, duration=0.5, dt=1e-3, log_every=k).metadata["findings"]
             for k in (1, 2, 10)]
    assert any(f.startswith("chattering:") for f in every[0])
    assert every[1] == every[0] and every[2] == every[0]


def test_tune_writes_a_scenario_that_pinsmc_runs(tmp_path, monkeypatch, capsys):
    from pinsmc.cli import main

    monkeypatch.chdir(tmp_path)
    assert main(["tune", "ur5", "--controller", "antsmc", "--period", "1e-3", "--out", "f.toml"]) == 0
    tuned_text = (tmp_path / "f.toml").read_text()
    assert "\nleakage = 0.2  #" in tuned_text
    (tmp_path / "f.toml").write_text(tuned_text.replace("\nleakage = 0.2  #", "\nleakage = 0.25  #"))  # a user's edit
    (tmp_path / "g.toml").write_text('extends = "f.toml"\nname = "heavier"\n\n[robot]\ntrue = { mass_scale = 1.2 }\n'
                                     '\n[simulation]\nduration = 2.0\n\n[metrics]\nwindow = [1.0, 2.0]\n')
    assert main(["run", "g.toml", "--out", "out", "--no-figures"]) == 0
    import json

    metrics = json.loads((tmp_path / "out" / "heavier" / "antsmc" / "metrics.json").read_text())
    assert metrics["status"] == "completed"
    assert max(metrics["metrics"]["max_error"]) < 0.02
    import tomllib

    tuned = tomllib.loads((tmp_path / "f.toml").read_text())["controllers"][0]
    used = pinsmc.SimulationResult.load(tmp_path / "out" / "heavier" / "antsmc" / "result.npz").metadata[
        "controller_parameters"]
    assert tuned["leakage"] == 0.25
    for name, value in tuned.items():  # the run used the file's gains (the edit too), not a fresh design
        if name not in ("label", "type"):
            np.testing.assert_allclose(np.broadcast_to(used[name], np.shape(used[name])),
                                       np.broadcast_to(value, np.shape(used[name])), rtol=1e-12, err_msg=name)


def test_the_cli_prints_gain_warnings_and_findings(tmp_path, capsys):
    from pinsmc.cli import main

    scenario = tmp_path / "light_wrist.toml"
    scenario.write_text('''name = "light_wrist"
[robot]
source = "stress_arm"
[reference]
type = "sinusoid"
amplitude = 0.1
frequency = 1.0
size = 4
[[controllers]]
type = "han_smc"
lam = 10.0
k = 3.0
eta = 15.0
[simulation]
duration = 0.2
dt = 1e-3
''')
    main(["run", str(scenario), "--out", str(tmp_path / "out"), "--no-figures"])
    err = capsys.readouterr().err
    assert "pinsmc run: warning: han_smc: joint 'wrist_roll' (index 3) violates the sampled-data bound" in err
    assert "Traceback" not in err and "GainWarning" not in err  # one line, not Python's warning format
    assert "pinsmc: han_smc: chattering: joint 'elbow'" in err  # a finding of the run, printed after it


def test_the_terminal_bound_goes_to_every_terminal_sliding_mode_whatever_its_name(monkeypatch):
    """The bound is the law's class's: a user's NTSMC registered under its own name is terminal."""
    from pinsmc.controllers.ntsmc import NTSMC
    from pinsmc.controllers.registry import REGISTRY

    class MyTerminal(NTSMC):
        name = "my_terminal"

    monkeypatch.setitem(REGISTRY, "my_terminal", MyTerminal)
    robot = load("two_link")
    # sqrt(4e5) T = 0.63 > 0.5 (terminal); first order: 400 T = 0.4 + 1e-9 ... > 1 only with T = 1e-2
    terminal = make("my_terminal", robot, manifold_layer=1e-3, switching_gain=400.0, stiffness=0.0).gain_warnings(1e-3)
    assert len(terminal) == 2 and all("sqrt(stiffness + switching_gain / manifold_layer) period <= 0.5: 0.632" in m
                                      for m in terminal)
    first_order = make("smc", robot, boundary_layer=1e-3, switching_gain=400.0, linear_gain=1e-9).gain_warnings(1e-3)
    assert len(first_order) == 2 and all(
        "violates the sampled-data bound (linear_gain + switching_gain / boundary_layer) period <= 1: 400" in m
        for m in first_order)


# ------------------------------------------------------------------------------ the predicted accuracy
@pytest.mark.parametrize("controller", ["smc", "asmc", "ntsmc", "antsmc", "direction_asmc"])
def test_the_design_predicts_its_accuracy_for_the_uncertainty_reference_and_period(controller):
    """The l1 bound of the sampled loop times the uncertainty: it grows with the reference and the period."""
    robot = load("ur5")
    reference = Sinusoid(amplitude=0.3, frequency=1.0, size=robot.nv)
    at_rest = design_gains(controller, robot, 1e-3)
    moving = design_gains(controller, robot, 1e-3, reference=reference)
    slow = design_gains(controller, robot, 4e-3, reference=reference)
    assert len(at_rest.accuracy) == robot.nv and min(at_rest.accuracy) > 0.0
    assert np.all(np.array(moving.disturbance) > np.array(at_rest.disturbance))  # + u max |q_d''|
    np.testing.assert_allclose(np.array(moving.accuracy) / np.array(at_rest.accuracy),
                               np.array(moving.disturbance) / np.array(at_rest.disturbance), rtol=1e-3)
    growth = np.array(slow.accuracy) / np.array(moving.accuracy)
    if controller != "direction_asmc":  # gains in 1 / T: the error goes as T^2
        np.testing.assert_allclose(growth, 16.0, rtol=0.01)
    assert np.all(growth > 1.5)
    assert "predicted max |e|" in moving.to_toml()


def test_the_predicted_accuracy_is_the_l1_norm_of_the_sampled_loop():
    """smc's loop (e, e', int e) under a held unit disturbance, summed by hand over 20 s of samples."""
    robot, period = load("two_link"), 1e-3
    design = design_gains("smc", robot, period)
    law = make("smc", robot, period=period, **design.params)
    matrix = law.sampled_loop(1.0, joint=0, resting=True)
    x, total = np.array([0.5 * period ** 2, period, 0.0]), 0.0
    for _ in range(20000):
        total, x = total + abs(x[0]), matrix @ x
    assert design.accuracy[0] == pytest.approx(total * design.disturbance[0], rel=1e-3)


def test_a_tolerance_the_period_cannot_meet_warns_with_a_period_that_would():
    robot = load("ur5")
    reference = Sinusoid(amplitude=0.3, frequency=0.25, size=robot.nv)
    predicted = max(design_gains("antsmc", robot, 4e-3, reference=reference).accuracy)
    with pytest.warns(GainWarning, match=r"above the tolerance .*; period = ([0-9.e-]+) s") as record:
        design_gains("antsmc", robot, 4e-3, reference=reference, tolerance=predicted / 10)
    named = float(re.search(r"period = ([0-9.e-]+) s \(", str(record[0].message)).group(1))
    assert named < 4e-3
    with warnings.catch_warnings():
        warnings.simplefilter("error", GainWarning)  # the named period meets the tolerance: no warning
        assert max(design_gains("antsmc", robot, named, reference=reference,
                                tolerance=predicted / 10).accuracy) <= predicted / 10
        design_gains("antsmc", robot, 4e-3, reference=reference, tolerance=predicted)  # met: no warning
    with pytest.raises(InvalidParameterError, match="tolerance"):
        design_gains("antsmc", robot, 4e-3, tolerance=-1.0)
