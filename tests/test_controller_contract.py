"""One contract over every registered controller, on every test robot (issue 3)."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import pinsmc
from conftest import ROBOT_NAMES, load
from pinsmc.controllers import available, make
from pinsmc.controllers.base import ControlInput, clamp, sat
from profiles import examples

CONTROLLERS = available()
SRC = Path(pinsmc.__file__).parent / "controllers"


def inputs(robot, rng, n=6):
    """A short sequence of measured states and references (configurations on the manifold)."""
    for k in range(n):
        q = robot.random_configuration(rng)
        q_ref = robot.integrate(q, rng.uniform(-0.2, 0.2, robot.nv))
        yield ControlInput(0.01 * k, q, rng.uniform(-1, 1, robot.nv), q_ref, rng.uniform(-1, 1, robot.nv),
                           rng.uniform(-1, 1, robot.nv))


def run_steps(ctrl, robot, seed):
    taus, signals = [], []
    for x in inputs(robot, np.random.default_rng(seed)):
        out = ctrl.compute(x, ctrl.state, log=True)
        taus.append(out.tau.copy())
        signals.append({k: np.array(v, copy=True) for k, v in out.signals.items()})
        ctrl.state = ctrl.update(x, ctrl.state, out, 1e-3)
    return np.array(taus), signals


def test_every_controller_is_registered():
    assert {"ntsmc", "antsmc", "smc", "asmc", "nussbaum_asmc", "computed_torque"} <= set(CONTROLLERS)


@pytest.mark.parametrize("robot_name", ROBOT_NAMES)
@pytest.mark.parametrize("name", CONTROLLERS)
def test_contract(name, robot_name):
    robot = load(robot_name)
    ctrl = make(name, robot, dt=1e-3)  # the period completes a designed form's gains
    taus, signals = run_steps(ctrl, robot, seed=1)
    assert taus.shape == (6, robot.nv) and np.all(np.isfinite(taus))
    for logged in signals:
        assert all(np.all(np.isfinite(v)) for v in logged.values())
    assert ctrl.state.shape == (sum(ctrl.state_layout().values()),) and np.all(np.isfinite(ctrl.state))
    ctrl.reset()
    np.testing.assert_array_equal(ctrl.state, ctrl.initial_state())
    again, _ = run_steps(ctrl, robot, seed=1)
    np.testing.assert_array_equal(taus, again)  # identical after reset()
    parts = ctrl.split_state(ctrl.state)
    assert list(parts) == list(ctrl.state_layout())


@pytest.mark.parametrize("name", CONTROLLERS)
def test_parameters_are_reported_and_unknown_ones_named(name):
    robot = load("three_link")
    ctrl = make(name, robot)
    assert ctrl.parameters()  # JSON-friendly parameters for the logs
    with pytest.raises(pinsmc.errors.InvalidParameterError, match=f"{name}: unknown parameter"):
        make(name, robot, not_a_gain=1.0)


def test_no_controller_module_can_reach_the_plant():
    for path in SRC.glob("*.py"):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module:
                assert not node.module.startswith(("pinsmc.plant", "pinsmc.simulation")), path.name
            if isinstance(node, ast.Attribute):
                assert node.attr not in ("plant", "true_robot"), f"{path.name} touches .{node.attr}"


@pytest.mark.parametrize("name", CONTROLLERS)
def test_controllers_use_their_own_model_data(name):
    robot = load("two_link")
    ctrl = make(name, robot, dt=1e-3)
    assert ctrl.robot is robot and ctrl._data is not robot._data


PAPER_CONTROLLERS = ["ntsmc", "antsmc", "smc", "asmc", "nussbaum_asmc", "direction_asmc"]


@pytest.mark.parametrize("name", PAPER_CONTROLLERS)
def test_docstring_gives_equations_numbers_and_whose_parameters(name):
    import re

    from pinsmc.controllers.registry import REGISTRY

    doc = REGISTRY[name].__doc__ or ""
    assert re.search(r"eqs?\. ?\d+", doc), f"{name}: no equation numbers"
    assert re.search(r"[=']", doc) and ("::" in doc or "``" in doc), f"{name}: no equations"
    assert re.search(r"paper'?s", doc, re.IGNORECASE), f"{name}: does not say which parameters are the paper's"
    assert re.search(r"\[C\]|our choice|\bours\b", doc, re.IGNORECASE), f"{name}: does not name our choices"


@settings(max_examples=examples(200), deadline=None)
@given(values=st.lists(st.floats(allow_nan=True, allow_infinity=True) | st.sampled_from([-0.0, 0.0, -1.0, 1.0]),
                       min_size=1, max_size=8),
       bounds=st.tuples(st.floats(-10, 0), st.floats(0, 10)))
def test_clamp_and_sat_give_the_values_of_np_clip(values, bounds):
    """The controllers' cheap clip gives np.clip's values: NaN stays NaN, infinities are clipped (a zero's sign
    at a zero bound may differ: -0.0 == 0.0)."""
    x = np.array(values)
    lower, upper = bounds
    np.testing.assert_array_equal(clamp(x, lower, upper), np.clip(x, lower, upper), strict=True)
    np.testing.assert_array_equal(sat(x), np.clip(x, -1.0, 1.0), strict=True)
    into = x.copy()
    assert clamp(into, lower, upper, out=into) is into
    np.testing.assert_array_equal(into, np.clip(x, lower, upper))
