"""Fuzzing the URDF loader: mutated shipped arms either load as a valid model or raise a PinsmcError.

The mutations: an attribute's value replaced (numbers of any size and sign, NaN, inf, text, lists), a joint's
type, an element deleted or duplicated, the file truncated, random bytes written into it, and one to three
such edits combined. "Valid" means a finite, symmetric positive-definite mass matrix and forward dynamics that
inverse dynamics undoes, at a configuration drawn within the limits.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import pinsmc
from pinsmc.errors import PinsmcError
from profiles import examples

ROBOTS = Path(__file__).resolve().parent.parent / "robots"
SOURCES = [(ROBOTS / name).read_text() for name in ("two_link.urdf", "three_link.urdf")]
ATTRIBUTE = re.compile(r'(\w+)="([^"]*)"')

numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(min_value=-10, max_value=10),
    st.sampled_from([0.0, -0.0, 1e-300, -1e-300, 1e308, -1e308, 1e200, 1e-12]),
).map(repr)
values = st.one_of(
    numbers,
    st.lists(numbers, min_size=1, max_size=4).map(" ".join),
    st.sampled_from(["", "nan", "inf", "-inf", "0 0 0", "1 0", "0,0,1", "pi", "1e400", "true", "link1", "base",
                     "joint2", "revolute", "continuous", "prismatic", "fixed", "floating", "planar", "hinge"]),
    st.text(max_size=12).map(lambda s: s.replace('"', "").replace("&", "").replace("<", "")),
)


@st.composite
def attribute_edit(draw: st.DrawFn, text: str) -> str:
    matches = list(ATTRIBUTE.finditer(text))
    if not matches:
        return text
    match = draw(st.sampled_from(matches))
    return text[:match.start(2)] + draw(values) + text[match.end(2):]


@st.composite
def element_edit(draw: st.DrawFn, text: str) -> str:
    """Delete or duplicate one element below the root (serialized back by ElementTree)."""
    try:
        root = ET.fromstring(text)
    except ET.ParseError:
        return text
    parents = [(parent, child) for parent in root.iter() for child in parent]
    if not parents:
        return text
    parent, child = draw(st.sampled_from(parents))
    if draw(st.booleans()):
        parent.remove(child)
    else:
        parent.append(child)
    return ET.tostring(root, encoding="unicode")


@st.composite
def mutated(draw: st.DrawFn) -> bytes:
    text = draw(st.sampled_from(SOURCES))
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["attribute", "attribute", "attribute", "element", "truncate", "bytes"]))
        if kind == "attribute":
            text = draw(attribute_edit(text))
        elif kind == "element":
            text = draw(element_edit(text))
        elif kind == "truncate":
            text = text[:draw(st.integers(0, len(text)))]
        else:
            data, at = text.encode("utf-8", "surrogatepass"), draw(st.integers(0, len(text)))
            return data[:at] + draw(st.binary(min_size=1, max_size=16)) + data[at:]
    return text.encode("utf-8", "surrogatepass")


def assert_valid(robot: pinsmc.RobotModel, seed: int) -> None:
    rng = np.random.default_rng(seed)
    assert robot.nv > 0
    q = robot.random_configuration(rng)
    mass = robot.mass_matrix(q)
    assert np.all(np.isfinite(mass)) and np.array_equal(mass, mass.T)
    assert np.linalg.eigvalsh(mass).min() > 0
    v, tau = rng.uniform(-1, 1, robot.nv), rng.uniform(-1, 1, robot.nv)
    a = robot.forward_dynamics(q, v, tau)
    scale = max(1.0, float(np.abs(mass).max()) * float(np.abs(a).max()))
    np.testing.assert_allclose(robot.inverse_dynamics(q, v, a), tau, atol=1e-8 * scale)


@pytest.fixture(scope="module")
def urdf_path(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("fuzz") / "mutant.urdf"


# Derandomized (the same examples every run, no example database): the suite stays deterministic.
@settings(max_examples=examples(500), deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=mutated(), seed=st.integers(0, 2**32 - 1))
def test_a_mutated_urdf_loads_as_a_valid_model_or_raises_a_pinsmc_error(urdf_path, data, seed):
    urdf_path.write_bytes(data)
    try:
        robot = pinsmc.load_robot(urdf_path)
    except PinsmcError as exc:
        assert str(exc) and "\n" not in str(exc)
        return
    assert_valid(robot, seed)
