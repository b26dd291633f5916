"""One contract over every registered controller, on every test robot."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import pinsmc
from conftest import ROBOT_NAMES, load
from pinsmc.controllers import available, make
from pinsmc.controllers.base import ControlInput, clamp, sat
from pinsmc.controllers.documentation import parameter_docs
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
    assert {"ntsmc", "antsmc", "smc", "asmc", "nussbaum_asmc", "computed_torque", "feng_ntsmc", "mpe2021_antsmc",
            "han_smc", "han_asmc", "han_direction_asmc", "monitoring_smc", "direction_asmc"} <= set(CONTROLLERS)


GLOSSARY = Path(__file__).resolve().parents[1] / "docs" / "glossary.md"
_ROW = re.compile(r"^\| ((?:`\w+`(?:, )?)+) \| ((?:\[[^\]]+\](?:, )?)+) \|")


def glossary_units() -> dict[str, str]:
    """The glossary's parameter table: name -> unit (a row of several names gives one unit each, or one for all)."""
    table = {}
    for line in GLOSSARY.read_text().splitlines():
        match = _ROW.match(line)
        if match:
            names = re.findall(r"`(\w+)`", match.group(1))
            units = re.findall(r"\[([^\]]+)\]", match.group(2))
            for name, unit in zip(names, units if len(units) == len(names) else units * len(names), strict=False):
                assert name not in table, f"the glossary lists {name!r} twice"
                table[name] = unit
    return table


@pytest.mark.parametrize("name", CONTROLLERS)
def test_every_parameter_has_a_real_default_and_the_glossarys_unit(name):
    table = glossary_units()
    for doc in parameter_docs(name):
        assert doc.default not in ("None", "(required)", ""), f"{name}.{doc.name}: no default"
        assert doc.unit, f"{name}.{doc.name}: no unit in its docstring"
        assert doc.name in table, f"{name}.{doc.name}: not in the glossary's table"
        assert table[doc.name] == doc.unit, f"{name}.{doc.name}: [{doc.unit}], the glossary says [{table[doc.name]}]"


def test_no_parameter_name_has_two_units_in_the_package():
    units: dict[str, set[str]] = {}
    for name in CONTROLLERS:
        for doc in parameter_docs(name):
            units.setdefault(doc.name, set()).add(doc.unit)
    assert {k: v for k, v in units.items() if len(v) > 1} == {}
    assert len(units) > 40  # every law's parameters were read


def test_list_controllers_prints_a_default_and_a_unit_for_every_parameter(capsys):
    from pinsmc.cli import main

    assert main(["list", "controllers"]) == 0
    out = capsys.readouterr().out
    blocks = re.split(r"(?m)^  (\w+)$", out)
    printed = dict(zip(blocks[1::2], blocks[2::2], strict=True))
    assert sorted(printed) == sorted(CONTROLLERS)
    for name in CONTROLLERS:
        rows = {line.split()[0]: line.split() for line in printed[name].splitlines()[1:] if line.strip()}
        for doc in parameter_docs(name):
            row = rows[doc.name]
            assert row[-1].startswith("[") and row[-1].endswith("]") or "[" in " ".join(row[2:]), (name, row)
            assert "None" not in row and len(row) >= 3, (name, row)


@pytest.mark.parametrize("robot_name", ROBOT_NAMES)
@pytest.mark.parametrize("name", CONTROLLERS)
def test_contract(name, robot_name):
    robot = load(robot_name)
    ctrl = make(name, robot, period=1e-3)  # a designed law designs its gains for the period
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
    ctrl = make(name, robot, period=1e-3)
    assert ctrl.robot is robot and ctrl._data is not robot._data


PAPER_CONTROLLERS = ["feng_ntsmc", "mpe2021_antsmc", "han_smc", "han_asmc", "nussbaum_asmc", "han_direction_asmc"]


@pytest.mark.parametrize("name", PAPER_CONTROLLERS)
def test_docstring_gives_equations_numbers_and_whose_parameters(name):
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
