"""Scenario files: strict validation with file and line, shipped scenarios, round trip."""

from __future__ import annotations

import numpy as np
import pytest

from pinsmc.scenarios import ScenarioError, load_scenario, parse_scenario, shipped_scenarios

GOOD = """\
name = "test"
[robot]
source = "two_link"
true = { mass_scale = 1.1 }

[[effects]]
type = "saturation"

[[effects]]
type = "loss_of_effectiveness"
effectiveness = [0.8, 0.7]
start = 0.2

[reference]
type = "sinusoid"
amplitude = [0.3, 0.2]

[[controllers]]
type = "computed_torque"
kp = 100.0

[simulation]
duration = 0.5
dt = 1e-3

[initial]
offset = [0.1, 0.0]
"""


def write(tmp_path, text, name="case.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.mark.parametrize("edit, message", [
    # unknown key: named, with the file, its line and the keys allowed
    (("dt = 1e-3", "dt = 1e-3\nstep = 2"),
     r"case\.toml, line 25: unknown key 'simulation\.step'; allowed keys in \[simulation\]: atol, dt, "
     r"duration, integrator, log_every, max_step, mode, period, rtol"),
    # wrong type
    (("duration = 0.5", 'duration = "long"'),
     r"case\.toml, line 23: key 'simulation\.duration' must be a number, received 'long' \(string\)"),
    # missing required key
    (('source = "two_link"\n', ""),
     r"case\.toml, line 2: missing required key 'robot\.source' in \[robot\]; allowed keys: fix_base"),
    # unknown controller
    (('type = "computed_torque"', 'type = "pid"'),
     r"case\.toml, line 19: key 'controllers\[0\]\.type': unknown controller type 'pid'; known types: .*antsmc"),
    # unknown controller parameter
    (("kp = 100.0", "kp = 100.0\nki = 3.0"),
     r"case\.toml, line 21: unknown key 'controllers\[0\]\.ki' for controller type 'computed_torque'; allowed "
     r"keys: kd, kp, label, period, type"),
    # bad fault time
    (("start = 0.2", "start = 7.0"),
     r"case\.toml, line 12: key 'effects\[1\]\.start' \(loss_of_effectiveness onset\) must be a time in "
     r"\[0, duration=0.5\) s, received 7\.0"),
    # unknown effect
    (('type = "saturation"', 'type = "backlash"'),
     r"case\.toml, line 7: key 'effects\[0\]\.type': unknown effect type 'backlash'; known types: bias"),
])
def test_bad_scenarios_name_key_file_and_line(tmp_path, edit, message):
    old, new = edit
    assert old in GOOD
    with pytest.raises(ScenarioError, match=message):
        load_scenario(write(tmp_path, GOOD.replace(old, new, 1)))


def test_unknown_robot_is_named_with_the_known_ones(tmp_path):
    path = write(tmp_path, GOOD.replace('source = "two_link"', 'source = "ur55"'))
    scenario = load_scenario(path)  # the schema is fine; building the robot fails
    with pytest.raises(ScenarioError, match=r"case\.toml.*\[robot\]: unknown robot 'ur55'; known robots: .*ur5"):
        scenario.run()


def test_bad_parameter_value_is_reported_with_its_table(tmp_path):
    scenario = load_scenario(write(tmp_path, GOOD.replace("kp = 100.0", "kp = -1.0")))
    with pytest.raises(ScenarioError, match=r"line 18: \[controllers\[0\]\]: kp: expected positive values"):
        scenario.run()


def test_invalid_toml_and_unknown_scenario_name(tmp_path):
    with pytest.raises(ScenarioError, match=r"case\.toml: invalid TOML"):
        load_scenario(write(tmp_path, "[robot\nsource = 1"))
    with pytest.raises(KeyError, match="unknown scenario 'paper999'; known scenarios: .*paper000"):
        load_scenario("paper999")


def test_scenario_errors_are_value_errors():
    assert issubclass(ScenarioError, ValueError)


def test_shipped_scenarios_all_validate():
    names = shipped_scenarios()
    assert {"quickstart", "paper000", "paper000_faults", "feng2002"} <= set(names)
    for name in names:
        scenario = load_scenario(name)
        scenario.plant(), scenario.reference()
        for label in scenario.labels:
            scenario.controller(label)


def test_round_trip_gives_the_same_simulation(tmp_path):
    original = load_scenario(write(tmp_path, GOOD))
    copy_path = original.save(tmp_path / "elsewhere" / "copy.toml")
    copy = load_scenario(copy_path)
    assert copy.data == original.data
    a, b = original.run(), copy.run()
    for label in a:
        np.testing.assert_array_equal(a[label].q, b[label].q)
        np.testing.assert_array_equal(a[label].tau_applied, b[label].tau_applied)


def test_relative_urdf_paths_are_anchored_to_the_scenario(tmp_path):
    from pinsmc.model.loading import ROBOTS_DIR

    (tmp_path / "arm.urdf").write_text((ROBOTS_DIR / "two_link.urdf").read_text())
    path = write(tmp_path, GOOD.replace('source = "two_link"', 'source = "./arm.urdf"'))
    scenario = load_scenario(path)
    assert scenario.robot().nv == 2
    assert str(tmp_path / "arm.urdf") in scenario.to_toml()


def test_parse_without_a_file_names_the_scenario():
    with pytest.raises(ScenarioError, match=r"^scenario: missing required key 'simulation'"):
        parse_scenario(GOOD.split("[simulation]")[0])
