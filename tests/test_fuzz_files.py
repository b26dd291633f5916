"""Fuzzing the shipped scenario and sweep files (hypothesis): loading a mutated file either gives a valid
scenario (every object of a run builds) or raises a PinsmcError, never anything else.

Mutations: values replaced (any TOML type, huge, tiny, non-finite, wrong lengths, other registry names),
keys deleted or added, containers emptied, text truncated, lines deleted, duplicated or swapped, numbers
rewritten, random text or bytes inserted. No simulation runs inside a property. The runs are derandomized
(a fixed seed, no example database) so that the suite is deterministic.
"""

from __future__ import annotations

import copy
import math
import re
import tempfile
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pinsmc.errors import PinsmcError
from pinsmc.scenarios import load_scenario, parse_scenario, schema
from pinsmc.sweep import load_sweep, parse_sweep
from profiles import examples

SCENARIOS = {p.name: p.read_text() for p in resources.files("pinsmc.scenarios.data").iterdir()
             if p.name.endswith(".toml")}
SWEEPS = {p.name: p.read_text() for p in resources.files("pinsmc.sweep.data").iterdir() if p.name.endswith(".toml")}
SCENARIO_DIR = Path(str(resources.files("pinsmc.scenarios.data")))
SWEEP_DIR = Path(str(resources.files("pinsmc.sweep.data")))
FUZZ = settings(max_examples=examples(500), deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

KEYS = sorted({*schema.TOP, *schema.ROBOT, *schema.SIMULATION, *schema.INITIAL, *schema.METRICS,
               *schema.PERTURBATION, *schema.PAYLOAD, "type", "label", "start", "end", "limit", "kp", "kd",
               "effectiveness", "amplitude", "frequency", "gamma", "bound", "samples", "seed", "tolerance",
               "target", "distribution", "low", "high", "num", "values", "fixed", "parameters", "scenario"})
NAMES = ["two_link", "three_link", "ur5", "panda", "paper000", "paper001", "quickstart", "sinusoid", "paper000",
         "computed_torque", "antsmc", "smc", "saturation", "bias", "loss_of_effectiveness", "wiring", "rk4",
         "continuous", "sampled", "uniform", "grid", "choice", "robot.true.mass_scale", "simulation.duration",
         "initial.offset", "effects.saturation.limit", "", ".", "/", "../x", "\u00e9\u4e2d\U0001f600"]
NUMBERS = st.one_of(st.integers(-10, 10), st.integers(-2**70, 2**70), st.sampled_from(
    [0.0, -0.0, 1e-300, 5e-324, 1e300, 1e9, 1e6, -1.0, 0.3, 2e-3, math.inf, -math.inf, math.nan]),
    st.floats(allow_nan=True, allow_infinity=True))
SCALARS = st.one_of(NUMBERS, st.booleans(), st.sampled_from(NAMES), st.text(max_size=12), st.dates())
VALUES = st.recursive(SCALARS, lambda inner: st.one_of(
    st.lists(inner, max_size=5), st.lists(NUMBERS, min_size=0, max_size=8),
    st.dictionaries(st.one_of(st.sampled_from(KEYS), st.text(min_size=1, max_size=6)), inner, max_size=3)),
    max_leaves=10)


def places(node: Any, trail: tuple = ()) -> list[tuple]:
    """Every (path to a container, key or index) in the tree."""
    found = []
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for key, value in items:
        found.append((*trail, key))
        found.extend(places(value, (*trail, key)))
    return found


def mutate(data: dict[str, Any], draw: Any) -> dict[str, Any]:
    data = copy.deepcopy(data)
    for _ in range(draw(st.integers(1, 3))):
        spots = places(data)
        if not spots:
            break
        spot = draw(st.sampled_from(spots))
        parent = data
        for key in spot[:-1]:
            parent = parent[key]
        last = spot[-1]
        action = draw(st.sampled_from(["replace", "replace", "delete", "add", "empty", "duplicate"]))
        if action == "replace":
            parent[last] = draw(VALUES)
        elif action == "delete":
            del parent[last]
        elif action == "add" and isinstance(parent[last], dict):
            parent[last][draw(st.sampled_from(KEYS))] = draw(VALUES)
        elif action == "empty" and isinstance(parent[last], dict | list):
            parent[last].clear()
        elif action == "duplicate" and isinstance(parent[last], list) and parent[last]:
            parent[last].append(copy.deepcopy(parent[last][0]))
        else:
            parent[last] = draw(VALUES)
    return data


def mutate_text(text: str, draw: Any) -> str:
    lines = text.splitlines(keepends=True)
    action = draw(st.sampled_from(["truncate", "insert", "delete_line", "duplicate_line", "swap_lines",
                                   "number"]))
    if action == "truncate":
        return text[:draw(st.integers(0, len(text)))]
    if action == "insert":
        at = draw(st.integers(0, len(text)))
        return text[:at] + draw(st.text(max_size=20)) + text[at:]
    if action in ("delete_line", "duplicate_line", "swap_lines") and lines:
        i, j = draw(st.integers(0, len(lines) - 1)), draw(st.integers(0, len(lines) - 1))
        if action == "delete_line":
            del lines[i]
        elif action == "duplicate_line":
            lines.insert(j, lines[i])
        else:
            lines[i], lines[j] = lines[j], lines[i]
        return "".join(lines)
    numbers = list(re.finditer(r"(?<![\w.])-?\d+(\.\d+)?(e-?\d+)?", text))
    if not numbers:
        return text
    match = draw(st.sampled_from(numbers))
    replacement = draw(st.sampled_from(["0", "-1", "1e9", "1e-9", "nan", "inf", "-inf", "3.3", "1e400", "7",
                                        "99999999999999999999", '"x"', "[]", "{}", "true"]))
    return text[:match.start()] + replacement + text[match.end():]


def build(scenario) -> None:
    robot = scenario.robot()
    reference = scenario.reference()
    scenario.plant(robot)
    for label in scenario.labels:
        scenario.controller(label, robot)
    scenario.simulate_kwargs(reference, robot)


def check_scenario_text(text: str, name: str) -> None:
    try:
        build(parse_scenario(text, SCENARIO_DIR / name))
    except PinsmcError:
        pass


def dump(data: dict[str, Any]) -> str | None:
    try:
        return tomli_w.dumps(data)
    except (TypeError, ValueError):  # not expressible in TOML (e.g. a mixed list tomli_w refuses)
        return None


@FUZZ
@given(st.sampled_from(sorted(SCENARIOS)), st.data())
def test_a_scenario_with_mutated_values_and_keys_loads_or_raises_a_pinsmc_error(name, data):
    text = dump(mutate(tomllib.loads(SCENARIOS[name]), data.draw))
    if text is not None:
        check_scenario_text(text, name)


@FUZZ
@given(st.sampled_from(sorted(SCENARIOS)), st.data())
def test_a_scenario_with_mutated_text_loads_or_raises_a_pinsmc_error(name, data):
    check_scenario_text(mutate_text(SCENARIOS[name], data.draw), name)


@FUZZ
@given(st.sampled_from(sorted(SCENARIOS)), st.integers(0, 10**6), st.binary(min_size=1, max_size=16))
def test_a_scenario_file_with_random_bytes_loads_or_raises_a_pinsmc_error(name, position, noise):
    raw = SCENARIOS[name].encode()
    at = position % (len(raw) + 1)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / name
        path.write_bytes(raw[:at] + noise + raw[at:])
        try:
            build(load_scenario(path))
        except PinsmcError:
            pass


@FUZZ
@given(st.sampled_from(sorted(SWEEPS)), st.data())
def test_a_mutated_sweep_file_loads_or_raises_a_pinsmc_error(name, data):
    original = SWEEPS[name]
    if data.draw(st.booleans()):
        text = dump(mutate(tomllib.loads(original), data.draw))
    else:
        text = mutate_text(original, data.draw)
    if text is None:
        return
    try:
        sweep = parse_sweep(text, SWEEP_DIR / name)
        sweep.scenario(sweep.draw(0))
    except PinsmcError:
        pass


def test_the_shipped_files_themselves_load():
    for name, text in SCENARIOS.items():
        build(parse_scenario(text, SCENARIO_DIR / name))
    for name in SWEEPS:
        load_sweep(SWEEP_DIR / name)
