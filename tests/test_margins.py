"""Robustness margins: the search against closed forms, its honesty (non-monotone, no margin), its faces, and that
it is the same on every executor and resumes without repeating a finished run."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from pinsmc.controllers.sampled_loop import gain_margin, loop_matrix, spectral_radius
from pinsmc.errors import InvalidParameterError, UnknownNameError
from pinsmc.margins import (
    AXES,
    FAILS_AT_NOMINAL,
    MARGIN,
    NO_MARGIN,
    NON_MONOTONE,
    Axis,
    Judgement,
    Margin,
    Specification,
    make_setup,
    plan,
    read_margins,
    register_axis,
    robot_scenario,
    run_margins,
)
from pinsmc.scenarios import ScenarioError, parse_scenario, validate_scenario_data

ONE_JOINT = """<robot name="one"><link name="base"/>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
<limit effort="5" velocity="10" lower="-3" upper="3"/></joint>
<link name="l1"><inertial><origin xyz="0.2 0 0"/><mass value="1.0"/>
<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>"""
"""A joint about the vertical: no gravity torque, a constant inertia; the computed torque's loop is exactly
``e'' = kappa a`` with ``kappa`` the nominal-to-true inertia ratio (its masses' scale: ``1 / mass_lighter``)."""
KP, KD = 100.0, 20.0
OFFSET = 0.1
"""[rad]: the initial error, also the tolerance: a stable loop brings it below, an unstable one does not."""
LOOSE = Specification(tolerance=OFFSET, saturated_share=1.0, high_frequency_rms=1e9)
"""Only completion and the error judged: near the stability limit the torque alternates at the sampling rate."""


@pytest.fixture(scope="module")
def one_joint(tmp_path_factory):
    path = tmp_path_factory.mktemp("one_joint") / "one.urdf"
    path.write_text(ONE_JOINT)
    return path


def one_joint_scenario(urdf, period, duration=20.0):
    data = {"name": "one_joint", "robot": {"source": str(urdf)},
            "reference": {"type": "sinusoid", "amplitude": [0.0]},
            "controllers": [{"type": "computed_torque", "kp": KP, "kd": KD}],
            "simulation": {"duration": duration, "dt": period, "period": period},
            "initial": {"offset": [OFFSET], "v0": [0.0]}, "metrics": {"window": [duration / 2, duration]}}
    return validate_scenario_data(data, "one_joint")


def pd_loop(period, kappa):
    return loop_matrix(np.array([-KP, -KD]), None, period, kappa)


# ------------------------------------------------------------------------------------------------ closed forms
@pytest.mark.slow
def test_the_lighter_mass_margin_of_sampled_computed_torque_is_its_discrete_gain_margin(one_joint, tmp_path):
    """A lighter plant is a larger loop gain kappa = 1 / s: the margin is 1 / (the ZOH loop's gain margin)."""
    period = 0.02
    analytic = 1.0 / gain_margin(lambda k: pd_loop(period, k))
    assert analytic == pytest.approx(KD * period / 2, rel=1e-6)  # a root leaves through z = -1 at kappa = 2 / (kd T)
    setup = make_setup(one_joint_scenario(one_joint, period), axes=["mass_lighter"], specification=LOOSE,
                       resolutions={"mass_lighter": 0.002})
    (margin,) = run_margins(setup, tmp_path, executor="serial", progress=False, figures=False).margins
    assert margin.verdict == MARGIN
    assert margin.first_fail < analytic < margin.last_pass == margin.margin
    assert margin.last_pass - margin.first_fail <= 0.002 * (1 + 1e-9)
    assert abs(margin.margin - analytic) <= 0.002


@pytest.mark.slow
def test_the_control_period_margin_of_sampled_computed_torque_is_its_discrete_stability_limit(one_joint, tmp_path):
    """The period at which the ZOH loop's spectral radius reaches 1 (kappa = 1), by bisection on the closed form."""
    stable, unstable = 0.01, 0.5
    while unstable - stable > 1e-12:
        middle = 0.5 * (stable + unstable)
        stable, unstable = (middle, unstable) if spectral_radius(pd_loop(middle, 1.0)) < 1 else (stable, middle)
    assert stable == pytest.approx(2 / KD, rel=1e-6)
    setup = make_setup(one_joint_scenario(one_joint, 0.01, duration=40.0), axes=["control_period"],
                       specification=LOOSE, resolutions={"control_period": 0.001})
    (margin,) = run_margins(setup, tmp_path, executor="serial", progress=False, figures=False).margins
    assert margin.verdict == MARGIN and margin.unit == "s"
    assert margin.last_pass < stable < margin.first_fail
    assert margin.first_fail - margin.last_pass <= 0.001 * (1 + 1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("period", [0.02, 0.005])
def test_the_delay_margin_of_sampled_computed_torque_is_the_last_stable_delay_of_its_discrete_loop(one_joint, tmp_path,
                                                                                                  period):
    """With d samples of computation delay the ZOH loop has d more states (the commands on their way): the first
    unstable d of its spectral radius is the first fail, one sample below it the margin."""
    radius = [spectral_radius(loop_matrix(np.array([-KP, -KD]), None, period, 1.0, delay)) for delay in range(65)]
    unstable = next(delay for delay, r in enumerate(radius) if r >= 1.0)
    assert radius[unstable - 1] < 1.0 and unstable == {0.02: 3, 0.005: 13}[period]
    setup = make_setup(one_joint_scenario(one_joint, period), axes=["delay"], specification=LOOSE)
    (margin,) = run_margins(setup, tmp_path, executor="serial", progress=False, figures=False).margins
    assert margin.verdict == MARGIN and margin.unit == "samples" and margin.resolution == 1.0
    assert (margin.last_pass, margin.first_fail) == (unstable - 1, unstable)


@pytest.mark.slow
def test_the_encoder_margin_of_computed_torque_lies_between_its_dead_reading_and_its_resting_bound(one_joint, tmp_path):
    """Rest to rest from an error of OFFSET, |e| <= tolerance = OFFSET / 2: with b bits (a count 2 pi / 2**b) the
    arm can rest only where its reading is zero, |e| <= count / 2, which meets the tolerance once count / 2 <=
    tolerance; an encoder whose count / 2 exceeds OFFSET reads zero from the start and the arm never moves."""
    tolerance = OFFSET / 2
    resting = math.ceil(math.log2(math.pi / tolerance))  # the fewest bits with count / 2 <= tolerance: 6
    dead = math.floor(math.log2(math.pi / OFFSET) - 1e-12)  # the most bits with count / 2 > OFFSET: 4
    assert (resting, dead) == (6, 4)
    spec = Specification(tolerance=tolerance, saturated_share=1.0, high_frequency_rms=1e9)
    setup = make_setup(one_joint_scenario(one_joint, 0.01, duration=10.0), axes=["encoder"], specification=spec)
    (margin,) = run_margins(setup, tmp_path, executor="serial", progress=False, figures=False).margins
    assert margin.verdict == MARGIN and margin.unit == "bits" and margin.nominal == 32.0
    assert dead < margin.last_pass <= resting and margin.first_fail == margin.last_pass - 1
    assert "max |e|" in margin.reason


def test_a_delay_of_d_samples_in_the_loop_matrix_is_d_more_states_and_none_is_the_held_loop():
    gains = np.array([-KP, -KD])
    assert np.array_equal(loop_matrix(gains, None, 0.01, 1.0, 0), loop_matrix(gains, None, 0.01, 1.0))
    delayed = loop_matrix(gains, None, 0.01, 1.0, 2)
    x = np.array([0.1, 0.0, 0.0, 0.0])  # e = 0.1 at rest, no command on its way
    first = delayed @ x
    assert first[:2] == pytest.approx([0.1, 0.0]) and first[2] == pytest.approx(-KP * 0.1)  # the command, queued
    second = delayed @ first
    assert second[1] == 0.0 and second[3] == pytest.approx(-KP * 0.1)  # still on its way, a sample older
    assert (delayed @ second)[1] < 0.0  # two samples after it was computed it has reached the plant
    with pytest.raises(InvalidParameterError, match="delay"):
        loop_matrix(gains, None, 0.01, 1.0, -1)


# ------------------------------------------------------------------------------------------------ the search
def judge_by(passes):
    runs = []

    def lookup(value):
        runs.append(value)
        return Judgement(passes(value), "" if passes(value) else f"fails at {value:g}")

    return lookup, runs


AXIS = Axis("test", "1", 0.0, 1.0, 0.01, lambda data, value: None)


def test_the_search_brackets_then_bisects_to_the_resolution():
    lookup, _ = judge_by(lambda value: value < 0.437)
    margin = plan("law", AXIS, 0.01, lookup)
    assert isinstance(margin, Margin) and margin.verdict == MARGIN
    assert margin.last_pass < 0.437 <= margin.first_fail and margin.first_fail - margin.last_pass <= 0.01
    assert margin.reason.startswith("fails at") and margin.margin == margin.last_pass


def test_a_law_that_passes_at_the_end_has_no_margin_found_and_one_failing_at_nominal_none():
    lookup, _ = judge_by(lambda value: True)
    margin = plan("law", AXIS, 0.01, lookup)
    assert margin.verdict == NO_MARGIN and margin.margin == 1.0 and margin.first_fail is None
    lookup, runs = judge_by(lambda value: False)
    margin = plan("law", AXIS, 0.01, lookup)
    assert margin.verdict == FAILS_AT_NOMINAL and margin.margin is None and runs == [0.0]


def test_a_failure_below_the_bracket_makes_the_search_non_monotone():
    """Pass below 0.8 except in [0.35, 0.45]: bracketing (1/16, 1/8, 1/4, 1/2, 1) and bisection never land in the
    band, the checks below the last pass (k / 4 of it) do."""
    lookup, runs = judge_by(lambda value: value < 0.8 and not 0.35 <= value <= 0.45)
    margin = plan("law", AXIS, 0.01, lookup)
    assert margin.verdict == NON_MONOTONE and margin.margin is None
    assert margin.failed_checks and all(0.35 <= v <= 0.45 for v in margin.failed_checks)
    assert margin.last_pass == pytest.approx(0.8, abs=0.01)
    lookup, _ = judge_by(lambda value: value < 0.8 and not 0.35 <= value <= 0.45)
    assert plan("law", AXIS, 0.01, lookup, checks=0).verdict == MARGIN  # without the checks it would be hidden


def test_an_integer_axis_stops_at_adjacent_values_and_a_decreasing_one_runs_towards_its_end():
    bits = Axis("bits", "bits", 24.0, 2.0, 0.5, lambda data, value: None, integer=True)
    lookup, runs = judge_by(lambda value: value >= 9)
    margin = plan("law", bits, 0.5, lookup)
    assert margin.verdict == MARGIN and (margin.last_pass, margin.first_fail) == (9.0, 8.0)
    assert all(float(v).is_integer() for v in runs)


def test_the_search_asks_only_for_what_it_lacks():
    known = {0.0: Judgement(True)}
    assert plan("law", AXIS, 0.01, known.get) == [1 / 16]


# ------------------------------------------------------------------------------------------------ non-monotone
def test_a_constructed_axis_failing_inside_the_bracket_is_reported_non_monotone(tmp_path):
    """A disturbance that only acts on a band of the axis: the spec fails there, below what bisection finds."""
    def banded(scenario, robot, qualifier):
        def apply(data, value):
            torque = 40.0 if 0.35 <= value <= 0.45 or value >= 0.8 else 0.0
            data.setdefault("effects", []).append({"type": "disturbance", "torque": torque})

        return Axis("banded", "1", 0.0, 1.0, 0.02, apply)

    register_axis("banded", banded)
    try:
        scenario = robot_scenario("two_link", ["computed_torque"], period=2e-3, duration=1.5)
        setup = make_setup(scenario, axes=["banded"], specification=Specification(tolerance=0.02))
        (margin,) = run_margins(setup, tmp_path, executor="serial", progress=False, figures=False).margins
    finally:
        del AXES["banded"]
    assert margin.verdict == NON_MONOTONE and margin.margin is None
    assert margin.failed_checks and all(0.35 <= v <= 0.45 for v in margin.failed_checks)
    assert "max |e|" in margin.reason


# ------------------------------------------------------------------------------------------------ executors
def small_setup():
    scenario = robot_scenario("two_link", ["computed_torque", "smc"], period=2e-3, duration=1.5)
    return make_setup(scenario, axes=["mass_heavier", "effectiveness"], resolutions={"mass_heavier": 0.5,
                                                                                      "effectiveness": 0.05})


@pytest.mark.slow
def test_margins_are_bit_identical_on_every_executor_and_worker_count(tmp_path):
    setup = small_setup()
    files = {}
    for name, executor, workers in (("serial", "serial", None), ("local1", "local", 1), ("local2", "local", 2),
                                    ("dask", "dask-local", 2)):
        outcome = run_margins(setup, tmp_path / name, executor=executor, workers=workers, progress=False,
                              figures=False)
        assert outcome.ran == outcome.runs > 0
        files[name] = ((tmp_path / name / "margins.json").read_bytes(),
                       (tmp_path / name / "margins.parquet").read_bytes())
    assert all(value == files["serial"] for value in files.values())
    assert {m["verdict"] for m in json.loads(files["serial"][0])["margins"]} <= {MARGIN, NO_MARGIN}


def test_an_interrupted_study_resumes_without_repeating_a_finished_run(tmp_path):
    setup = small_setup()
    seen = []

    def interrupt(key, record):
        seen.append(key)
        if len(seen) == 7:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_margins(setup, tmp_path, executor="serial", progress=False, figures=False, on_run=interrupt)
    saved = {path.name: path.stat().st_mtime_ns for path in (tmp_path / "runs").glob("*.json")}
    assert len(saved) == 7 and not (tmp_path / "margins.json").exists()
    again = []
    outcome = run_margins(setup, tmp_path, executor="serial", progress=False, figures=False,
                          on_run=lambda key, record: again.append(key))
    assert outcome.ran == outcome.runs - 7 and not set(again) & set(seen)
    assert {name: (tmp_path / "runs" / name).stat().st_mtime_ns for name in saved} == saved
    fresh = run_margins(setup, tmp_path / "fresh", executor="serial", progress=False, figures=False)
    assert [m.as_dict() for m in fresh.margins] == [m.as_dict() for m in outcome.margins]
    assert read_margins(tmp_path) == outcome.margins
    assert list(outcome.to_pandas()["law"]) == ["computed_torque", "computed_torque", "smc", "smc"]


def test_a_damaged_run_file_runs_again(tmp_path):
    setup = small_setup()
    first = run_margins(setup, tmp_path, executor="serial", progress=False, figures=False)
    victim = sorted((tmp_path / "runs").glob("*.json"))[0]
    victim.write_text("{")
    again = run_margins(setup, tmp_path, executor="serial", progress=False, figures=False)
    assert again.ran == 1 and again.margins == first.margins


# ------------------------------------------------------------------------------------------------ axes, inputs
def test_every_axis_changes_the_scenario_as_documented():
    scenario = robot_scenario("two_link", ["computed_torque"], period=2e-3, duration=1.5)
    robot = scenario.robot()
    setup = make_setup(scenario, axes=["mass", "payload", "friction", "effectiveness", "effectiveness:elbow",
                                       "bias", "control_period", "delay", "encoder", "disturbance"])
    axes = {axis.name: axis for axis in setup.axes}
    assert setup.run_data(axes["bias"], 0.0) == dict(scenario.data)  # the nominal is the base, for every axis
    assert setup.run_data(axes["mass_heavier"], 2.0)["robot"]["true"]["mass_scale"] == 2.0
    assert axes["mass_lighter"].end < 1.0 < axes["mass_heavier"].end
    payload = setup.run_data(axes["payload"], 1.5)["robot"]["true"]["payload"]
    assert payload["mass"] == 1.5 and axes["payload"].end == pytest.approx(robot.total_mass, rel=1e-3)
    assert setup.run_data(axes["effectiveness:elbow"], 0.5)["effects"][-1] == {
        "type": "loss_of_effectiveness", "effectiveness": {"elbow": 0.5}}
    bias = setup.run_data(axes["bias"], 0.5)["effects"][-1]["bias"]
    assert bias == pytest.approx(0.5 * robot.effort_limit)
    timing = setup.run_data(axes["control_period"], 3e-3)["simulation"]
    assert timing["period"] == timing["dt"] == 3e-3 and timing["duration"] == pytest.approx(1.5)
    friction = setup.run_data(axes["friction"], 2.0)["effects"][-1]
    assert friction["type"] == "friction" and min(friction["viscous"]) > 0
    for axis in setup.axes:
        validate_scenario_data(setup.run_data(axis, axis.at(axis.span / 2)), "check")  # each a valid scenario


def test_the_delay_and_encoder_axes_change_the_chain_the_runs_simulate(one_joint):
    """A run of the delay axis at d applies the command of d samples ago; one of the encoder axis at b bits reads
    whole counts of 2 pi / 2**b and differentiates them backwards (the base states no estimator)."""
    period = 0.01
    scenario = one_joint_scenario(one_joint, period, duration=1.0)
    setup = make_setup(scenario, axes=["delay", "encoder"])
    delay, bits = setup.axes
    assert (delay.nominal, delay.end, delay.integer, delay.unit) == (0.0, 64.0, True, "samples")
    assert (bits.nominal, bits.end, bits.integer, bits.unit) == (32.0, 1.0, True, "bits")
    assert setup.run_data(delay, 0.0) == setup.run_data(bits, 32.0) == dict(scenario.data)

    def simulate(data):
        run = validate_scenario_data(data, "check")
        return run.run()["computed_torque"]

    delayed = simulate(setup.run_data(delay, 3.0))
    assert delayed.metadata["actuation"]["delay_samples"] == 3
    assert np.array_equal(delayed.tau_applied[3:], delayed.tau_cmd[:-3])
    assert np.array_equal(delayed.tau_applied[:3], np.repeat(delayed.tau_cmd[:1], 3, axis=0))
    data = setup.run_data(bits, 8.0)
    assert data["sensing"] == {"counts_per_revolution": 256.0, "velocity": "backward_difference"}
    read = simulate(data)
    step = 2 * np.pi / 256
    q, v = read.signals["q_measured"][:, 0], read.signals["v_measured"][:, 0]
    assert np.allclose(q / step, np.rint(q / step), rtol=0, atol=1e-9) and len(np.unique(q)) > 1
    assert np.allclose(v[1:], np.diff(q) / period)
    assert not np.array_equal(read.q, simulate(dict(scenario.data)).q)


def test_the_encoder_axis_starts_from_the_base_encoder_and_keeps_its_estimator(one_joint):
    base = dict(one_joint_scenario(one_joint, 0.01, duration=1.0).data)
    stated = validate_scenario_data({**base, "sensing": {"counts_per_revolution": 4096, "velocity": "first_order",
                                                          "time_constant": 0.02},
                                     "actuation": {"delay_samples": 1, "delay_time": 0.02}}, "stated")
    setup = make_setup(stated, axes=["encoder", "delay"])
    bits, delay = setup.axes
    assert bits.nominal == 12.0 and delay.nominal == 3.0  # 1 sample + 0.02 s at 10 ms
    assert setup.run_data(bits, 9.0)["sensing"] == {"counts_per_revolution": 512.0, "velocity": "first_order",
                                                    "time_constant": 0.02}
    assert setup.run_data(delay, 5.0)["actuation"] == {"delay_samples": 3, "delay_time": 0.02}  # 5 in all
    by_step = validate_scenario_data({**base, "sensing": {"resolution": 0.001}}, "by_step")
    with pytest.raises(InvalidParameterError, match="axis 'encoder'.*sensing.resolution.*counts_per_revolution"):
        make_setup(by_step, axes=["encoder"])
    uneven = validate_scenario_data({**base, "sensing": {"counts_per_revolution": 1000}}, "uneven")
    with pytest.raises(InvalidParameterError, match="counts_per_revolution = 1000.*2\\*\\*bits"):
        make_setup(uneven, axes=["encoder"])
    continuous = validate_scenario_data({**base, "simulation": {"duration": 1.0, "dt": 0.01,
                                                                "mode": "continuous"}}, "continuous")
    with pytest.raises(InvalidParameterError, match="axis 'delay' needs a sampled run"):
        make_setup(continuous, axes=["delay"])
    with pytest.raises(InvalidParameterError, match="axis 'encoder' needs a sampled run.*backward_difference"):
        make_setup(continuous, axes=["encoder"])


def test_bad_inputs_name_what_is_wrong():
    scenario = robot_scenario("two_link", ["computed_torque"], period=2e-3, duration=1.5)
    with pytest.raises(UnknownNameError, match="unknown axis 'mas'.*mass"):
        make_setup(scenario, axes=["mas"])
    with pytest.raises(UnknownNameError, match="unknown joint 'wrist'"):
        make_setup(scenario, axes=["effectiveness:wrist"])
    with pytest.raises(InvalidParameterError, match="controllers: .*'smc'.* labels: computed_torque"):
        make_setup(scenario, ["smc"], ["mass"])
    with pytest.raises(InvalidParameterError, match="tolerance: expected a positive error"):
        Specification(tolerance=-1.0)
    with pytest.raises(InvalidParameterError, match="resolution: 'bias' is not an axis"):
        make_setup(scenario, axes=["mass"], resolutions={"bias": 0.1})


def test_a_scenario_margins_table_gives_the_defaults_and_its_errors_name_the_line(tmp_path):
    text = "\n".join([
        'name = "m"', "[robot]", 'source = "two_link"', "[reference]", 'type = "sinusoid"', "amplitude = [0.1, 0.1]",
        "[[controllers]]", 'type = "computed_torque"', "[simulation]", "duration = 1.5", "dt = 0.002",
        "[margins]", 'axes = ["mass_heavier", "bias"]', "tolerance = 0.02", "checks = 2",
        "resolution = { bias = 0.05 }", ""])
    setup = make_setup(parse_scenario(text, tmp_path / "m.toml"))
    assert [a.name for a in setup.axes] == ["mass_heavier", "bias"] and setup.specification.tolerance == 0.02
    assert setup.checks == 2 and setup.resolution(setup.axes[1]) == 0.05 and setup.laws == ("computed_torque",)
    path = tmp_path / "bad.toml"
    path.write_text(text.replace("tolerance = 0.02", "tolerance = -2.0"))
    from pinsmc.scenarios import load_scenario

    with pytest.raises(ScenarioError, match=r"bad\.toml, line 14: \[margins\] tolerance: expected a positive"):
        make_setup(load_scenario(path))
    path.write_text(text.replace("checks = 2", 'checks = "two"'))
    with pytest.raises(ScenarioError, match="margins.checks"):
        load_scenario(path)


def test_the_cli_prints_the_table_on_stdout_and_writes_the_files(tmp_path):
    out = tmp_path / "out"
    command = [sys.executable, "-m", "pinsmc.cli", "margins", "two_link", "--controller", "computed_torque",
               "--axis", "effectiveness", "--resolution", "effectiveness=0.05", "--period", "0.002", "--duration",
               "1.5", "--executor", "serial", "--out", str(out)]
    done = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert "computed_torque" in done.stdout and "effectiveness" in done.stdout and "margins round" in done.stderr
    (margin,) = read_margins(out)
    assert f"({margin.last_pass:.4g}, {margin.first_fail:.4g})" in done.stdout
    assert (out / "margins.parquet").is_file() and (out / "figures" / "margins.png").is_file()
    bad = subprocess.run([*command[:7], "--axis", "nope"], capture_output=True, text=True, timeout=600)
    assert bad.returncode == 2 and "unknown axis 'nope'" in bad.stderr and "Traceback" not in bad.stderr


def test_the_report_section_is_a_background_job_per_study_and_law_and_states_its_settings():
    from pinsmc.studies import report
    from pinsmc.studies.margins_report import CHECKS, RESOLUTION, STUDIES, MarginsJob, gather, margin_jobs

    jobs = margin_jobs()
    assert [(key.study.source, key.law) for key in jobs] == [(s.source, law) for s in STUDIES for law in s.laws]
    assert "margins" not in report.SECTION_JOBS  # no single job holding every study
    fake = {key: {"runs": i + 1, "margins": [{"law": key.law, "study": key.study.source}]}
            for i, key in enumerate(jobs)}
    found = gather(fake)
    assert [entry["runs"] for entry in found] == [1 + 2, 3 + 4, 5 + 6, 7 + 8]
    assert [[m["law"] for m in entry["margins"]] for entry in found] == [list(s.laws) for s in STUDIES]
    assert all(f"--resolution=effectiveness={RESOLUTION:g}" in entry["command"] and f"--checks={CHECKS}" in
               entry["command"] for entry in found)
    assert MarginsJob(STUDIES[0], "antsmc") in jobs and report._job_label(MarginsJob(STUDIES[0], "antsmc")) == \
        "margins: antsmc on paper000"


@pytest.mark.slow
@pytest.mark.parametrize("index", [0, 2], ids=["scenario", "robot"])
def test_the_report_section_gives_the_numbers_the_cli_gives(index, tmp_path):
    from pinsmc.studies.margins_report import STUDIES, margins_section, report_margins

    (found,) = report_margins(STUDIES[index:index + 1])
    command = found["command"]
    assert command[:2] == ["pinsmc", "margins"]
    done = subprocess.run([sys.executable, "-m", "pinsmc.cli", *command[1:], "--out", str(tmp_path), "--executor",
                           "serial", "--no-figures"], capture_output=True, text=True, timeout=900)
    assert done.returncode in (0, 1), done.stderr
    assert json.loads((tmp_path / "margins.json").read_text())["margins"] == found["margins"]
    section = "\n".join(margins_section({"margins": [found]}))
    assert " ".join(command) in section and all(m["law"] in section for m in found["margins"])
