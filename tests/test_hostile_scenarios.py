"""The hostile corpus of scenario and sweep files (tests/hostile/scenarios/manifest.toml): each is refused.

Every case names the error class and a fragment of its message, and where the file has them the key and
the line; the message always names the file. Stage ``build`` also builds every object ``pinsmc run``
builds before simulating (robot, plant, reference, controllers, simulation arguments).
"""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from pinsmc import errors
from pinsmc.scenarios import ScenarioError, load_scenario
from pinsmc.sweep import SweepError, load_sweep

HERE = Path(__file__).parent / "hostile" / "scenarios"
CASES = tomllib.loads((HERE / "manifest.toml").read_text())["case"]
CLASSES = {"ScenarioError": ScenarioError, "SweepError": SweepError}


def build(scenario) -> None:
    robot = scenario.robot()
    reference = scenario.reference()
    scenario.plant(robot)
    for label in scenario.labels:
        scenario.controller(label, robot)
    scenario.simulate_kwargs(reference, robot)


def test_the_corpus_is_large_enough():
    kinds = [c["kind"] for c in CASES]
    assert len(CASES) >= 60 and kinds.count("sweep") >= 15
    assert len({c["file"] for c in CASES}) == len(CASES)


@pytest.mark.parametrize("case", CASES, ids=[c["file"] for c in CASES])
def test_a_hostile_file_is_refused_naming_file_key_and_line(case):
    path = HERE / case["file"]
    with pytest.raises(errors.PinsmcError) as caught:
        if case["kind"] == "sweep":
            load_sweep(path)
        else:
            scenario = load_scenario(path)
            assert case["stage"] == "build", "the file loaded"
            build(scenario)
    exc = caught.value
    assert type(exc) is CLASSES[case["error"]], f"{type(exc).__name__}: {exc}"
    message = str(exc)
    assert case["fragment"] in message
    assert "\n" not in message.strip() or case["file"] == "deep_dotted_keys.toml"
    if "line" in case:
        assert exc.line == case["line"], message
        assert f"line {case['line']}:" in message
    if "key" in case:
        assert exc.key == case["key"], message
    assert Path(str(exc.file)).name in message and Path(str(exc.file)).suffix == ".toml"
    assert len(message) < 2000, len(message)  # a long value is shown by its start (errors.echo)


def test_a_scenario_file_over_a_mebibyte_is_not_read(tmp_path):
    path = tmp_path / "big.toml"
    path.write_text("# padding\n" * 200_000)
    with pytest.raises(ScenarioError, match=r"big\.toml: the file is 2000000 bytes; a scenario or sweep file is"):
        load_scenario(path)
