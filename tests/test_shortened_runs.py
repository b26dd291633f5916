"""A shortened run: the metrics window written for the longer run is clipped to the new end (with a note), a window
or a fault onset that no longer fits is an error naming the key to change; the same through ``--set``,
``extends``, a sweep's ``[fixed]`` table and a scenario written by ``pinsmc tune``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pinsmc.cli import main
from pinsmc.cli.output import set_quiet
from pinsmc.cli.overrides import scenario_with, sweep_with
from pinsmc.scenarios import ScenarioError, load_scenario, parse_scenario
from pinsmc.sweep import SweepError, parse_sweep


def test_set_duration_clips_the_window_the_file_gave_for_the_longer_run(capsys):
    set_quiet(False)  # as `pinsmc run` without -q (an earlier command may have left it on)
    scenario = scenario_with(load_scenario("paper000"), ["simulation.duration=5"])
    assert scenario.metrics_window == (2.0, 5.0) and scenario.data["simulation"]["duration"] == 5
    err = capsys.readouterr().err
    assert "metrics.window [2.0, 20.0] ends after the run, shortened to 5 s by --set simulation.duration" in err
    assert "clipped to [2, 5] s" in err


def test_a_window_given_with_the_duration_is_checked_not_clipped():
    with pytest.raises(ScenarioError, match=r"key 'metrics.window' must be \[start, end\]"):
        scenario_with(load_scenario("paper000"), ["simulation.duration=5", "metrics.window=[2.0, 20.0]"])


def test_a_window_that_starts_after_the_new_end_is_an_error_naming_the_key(tmp_path, capsys):
    assert main(["run", "paper000", "--out", str(tmp_path), "--set", "simulation.duration=1.5"]) == 2
    err = capsys.readouterr().err
    assert "key 'metrics.window' = [2.0, 20.0] starts at or after the end of the run, shortened to 1.5 s by --set " \
           "simulation.duration" in err and "metrics.window = [0, 1.5]" in err
    assert err.count("\n") == 1 and not list(tmp_path.iterdir())  # refused before anything ran


def test_a_fault_onset_past_the_new_end_is_an_error_naming_the_key():
    with pytest.raises(ScenarioError) as caught:
        scenario_with(load_scenario("paper000_faults"), ["simulation.duration=5"])
    assert caught.value.key == "effects[1].start"
    assert "must be a time in [0, duration=5) s, received 10.0; move the onset (effects[1].start) inside the run, " \
           "or lengthen simulation.duration" in str(caught.value)


def test_extends_with_a_shorter_duration_clips_the_base_window(tmp_path):
    path = tmp_path / "short.toml"
    path.write_text('extends = "paper000"\n[simulation]\nduration = 5.0\n')
    assert load_scenario(path).metrics_window == (2.0, 5.0)
    path.write_text('extends = "paper000"\n[simulation]\nduration = 1.0\n')
    with pytest.raises(ScenarioError, match=r"short.toml, line 3: key 'metrics.window' = \[2.0, 20.0\] starts at or "
                       r"after the end of the run, shortened to 1 s by simulation.duration of short.toml"):
        load_scenario(path)
    text = 'extends = "paper000"\n[simulation]\nduration = 5.0\n[metrics]\nwindow = [2.0, 20.0]\n'
    with pytest.raises(ScenarioError, match=r"key 'metrics.window' must be"):  # given with the duration: checked
        parse_scenario(text)


def test_a_sweep_shortened_in_fixed_or_by_set_clips_the_window():
    sweep = parse_sweep('scenario = "paper000"\nsamples = 1\nseed = 0\ntolerance = 0.1\n'
                        '[fixed]\n"simulation.duration" = 4.0\n')
    assert sweep.scenario_data["metrics"]["window"] == [2.0, 4.0]
    shortened = sweep_with("sweep_paper000", ["simulation.duration=5"])  # the file's [fixed] window is [2, 8]
    assert shortened.scenario_data["metrics"]["window"] == [2.0, 5.0]
    assert shortened.scenario_data["simulation"]["duration"] == 5


def test_a_sweep_parameter_range_past_the_new_end_is_an_error_naming_the_parameter():
    # fault_onset is uniform on [3, 5) s: every draw fits 5 s, the draws above 4.5 s do not fit 4.5 s
    with pytest.raises(SweepError) as caught:
        sweep_with("sweep_paper000", ["simulation.duration=4.5"])
    message = str(caught.value)
    assert caught.value.key == "parameters[5].high" and "sweep_paper000.toml, line" in message
    assert "parameter 'fault_onset' draws values up to its high = 5.0, where the scenario is invalid: key " \
           "'effects[1].start' (loss_of_effectiveness onset) must be a time in [0, duration=4.5) s" in message


def test_a_tuned_scenario_can_be_shortened(tmp_path, capsys):
    tuned = tmp_path / "arm.toml"
    assert main(["tune", "two_link", "--controller", "antsmc", "--period", "1e-3", "--out", str(tuned)]) == 0
    assert main(["run", str(tuned), "--out", str(tmp_path / "out"), "--no-figures",
                 "--set", "simulation.duration=3"]) == 0
    assert "clipped to" in capsys.readouterr().err
    name = load_scenario(tuned).name
    summary = json.loads((tmp_path / "out" / name / "antsmc" / "metrics.json").read_text())
    assert summary["status"] == "completed" and summary["window_s"][1] == 3.0
    shorter = tmp_path / "shorter.toml"
    shorter.write_text(f'extends = "{Path(tuned).name}"\n[simulation]\nduration = 3.0\n')
    assert load_scenario(shorter).metrics_window[1] == 3.0
