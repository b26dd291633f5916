"""The command line: files written by ``run``, exit codes, messages without tracebacks, help texts."""

from __future__ import annotations

import json
import os
import shlex
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from pinsmc import metrics
from pinsmc.cli import build_parser, main
from pinsmc.scenarios import load_scenario, shipped_scenarios
from pinsmc.simulation import SimulationResult

SRC = Path(__file__).resolve().parent.parent / "src"
WRIST = Path(__file__).resolve().parent / "data" / "continuous_wrist.urdf"
STRESS_ARM = SRC.parent / "robots" / "stress_arm.urdf"
CONTINUOUS_ARMS = [WRIST, *([STRESS_ARM] if STRESS_ARM.is_file() else [])]  # the stress arm ships with the gain design
SUBCOMMANDS = {
    "list": ["what"],
    "inspect": ["robot", "--lock", "--package-dir"],
    "run": ["scenario", "--out", "--controllers", "--no-figures", "--html", "--fps", "--set"],
    "compare": ["--controllers", "--out"],
    "plot": ["--out"],
    "report": ["--out", "--html"],
    "sweep": ["sweep", "--out", "--executor", "--scheduler", "--workers", "--samples", "--no-figures", "--set"],
}


def check_run_folder(folder, label):
    result = SimulationResult.load(folder / label / "result.npz")
    summary = json.loads((folder / label / "metrics.json").read_text())
    n, nv = result.t.size, result.v.shape[1]
    assert result.q_ref.shape == result.q.shape and result.tau_cmd.shape == (n, nv)
    with np.load(folder / label / "result.npz") as archive:
        units = json.loads(str(archive["header"]))["units"]
    assert units["t"] == "s" and units["tau_cmd"] == "N m" and units["error"] == "rad"
    assert summary["units"]["rms_error"] == "rad" and summary["units"]["torque_total_variation"] == "N m"
    start, end = summary["window_s"]
    if result.t[-1] < start:  # diverged before the window: no metrics, said so by the status
        assert summary["status"] == "diverged" and summary["metrics"] == {}
    else:
        recomputed = metrics.summary(result, start, end, allow_diverged=True)
        assert summary["metrics"].pop("torque_grid") == recomputed.pop("torque_grid") == "control"
        rounding = float(np.finfo(np.float32).eps * np.abs(result.tau_cmd).max())  # [N m]: float32 on disk
        for key, values in recomputed.items():
            # the torque's RMS above the cut-off can be as small as the stored torque's rounding
            atol = rounding if key == "torque_high_frequency_rms" else 1e-9
            np.testing.assert_allclose(summary["metrics"][key], values, rtol=1e-4, atol=atol)
    assert summary["status"] == result.status
    assert (folder / label / "tracking.png").stat().st_size > 10_000
    return result


@pytest.mark.slow
def test_run_quickstart_writes_results_metrics_and_figures(tmp_path):
    assert main(["run", "quickstart", "--out", str(tmp_path)]) == 0
    folder = tmp_path / "quickstart"
    check_run_folder(folder, "computed_torque")
    assert (folder / "comparison_error.png").is_file()


@pytest.mark.slow
@pytest.mark.parametrize("name", [n for n in shipped_scenarios() if n != "quickstart"])
def test_run_every_shipped_scenario(tmp_path, name):
    code = main(["-q", "run", name, "--out", str(tmp_path)])
    folder = tmp_path / name
    labels = [p.name for p in folder.iterdir() if p.is_dir()]
    assert labels
    statuses = [check_run_folder(folder, label).status for label in labels]
    assert code == (0 if all(s == "completed" for s in statuses) else 1)
    assert json.loads((folder / "metrics.json").read_text()).keys() == set(labels)


@pytest.mark.slow
def test_run_html_writes_the_playback_next_to_the_results(tmp_path):
    assert main(["-q", "run", "quickstart", "--out", str(tmp_path), "--no-figures", "--html", "--fps", "10"]) == 0
    page = (tmp_path / "quickstart" / "computed_torque" / "playback.html").read_text()
    assert "<html" in page.lower() and "http://" not in page.split("<body", 1)[0].lower()


def test_bad_scenario_exits_2_with_the_message_and_no_traceback(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text('[robot]\nsource = "two_link"\nwheels = 4\n'
                   '[reference]\ntype = "paper000"\n[[controllers]]\ntype = "computed_torque"\n'
                   '[simulation]\nduration = 1.0\n')
    assert main(["run", str(bad), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "bad.toml, line 3: unknown key 'robot.wheels'" in err and "Traceback" not in err


def test_unknown_scenario_and_robot_exit_2(capsys):
    assert main(["run", "nope"]) == 2
    assert "unknown scenario 'nope'" in capsys.readouterr().err
    assert main(["inspect", "nope"]) == 2
    assert "unknown robot 'nope'" in capsys.readouterr().err


UNSTABLE = """
[robot]
source = "two_link"
[reference]
type = "sinusoid"
amplitude = [0.5, 0.5]
[[controllers]]
type = "computed_torque"
kp = 1e5
kd = 1e3
[simulation]
duration = 2.0
dt = 1e-3
period = 2e-2
[initial]
offset = [0.1, 0.0]
"""


def test_diverged_run_exits_1(tmp_path):
    scenario = tmp_path / "unstable.toml"
    scenario.write_text(UNSTABLE)
    assert main(["-q", "run", str(scenario), "--out", str(tmp_path), "--no-figures"]) == 1
    summary = json.loads((tmp_path / "unstable" / "computed_torque" / "metrics.json").read_text())
    result = load_scenario(scenario).run()["computed_torque"]  # the library's own run of the same file
    assert result.status == "diverged" and 0 < result.diverged_at < 2.0
    assert summary["status"] == "diverged" and summary["diverged_at"] == result.diverged_at


def test_list_and_inspect_print_on_stdout(capsys):
    assert main(["list"]) == 0
    out, err = capsys.readouterr()
    assert "paper000_faults" in out and "antsmc" in out and "ur5" in out and "loss_of_effectiveness" in out
    assert err == ""
    assert main(["inspect", "panda", "--lock", "panda_finger_joint1", "panda_finger_joint2"]) == 0
    out = capsys.readouterr().out
    assert "robot panda: 7 DOF" in out and "total mass" in out


def test_list_robots_groups_the_arms_usable_as_they_are(capsys):
    assert main(["list", "robots"]) == 0
    lines = capsys.readouterr().out.splitlines()
    heading = {line.strip().rstrip(":"): i for i, line in enumerate(lines) if line.startswith("  ") and
               not line.startswith("    ")}
    def group(title):
        start = heading[title]
        end = min([i for i in heading.values() if i > start], default=len(lines))
        return [line.split()[0] for line in lines[start + 1:end]]

    arms = group("fixed-base arms, usable as they are")
    assert {"two_link", "three_link", "ur5", "double_pendulum_continuous"} <= set(arms)
    gripper = next(t for t in heading if t.startswith("fixed-base arms ending in a gripper"))
    panda = next(line for line in lines if line.strip().startswith("panda ("))
    assert "panda" in group(gripper) and "lock: panda_finger_joint1 panda_finger_joint2" in panda
    assert "go1" in group(next(t for t in heading if t.startswith("quadrupeds")))
    assert "talos" in group(next(t for t in heading if t.startswith("humanoids")))
    assert "baxter" in group(next(t for t in heading if t.startswith("fixed base, branched")))
    assert not {"go1", "talos", "baxter", "panda"} & set(arms)


def test_list_controllers_shows_defaults_and_units(capsys):
    assert main(["list", "controllers"]) == 0
    lines = capsys.readouterr().out.splitlines()
    start = lines.index("  computed_torque")
    kp = next(line.split() for line in lines[start:] if line.split()[:1] == ["kp"])
    assert kp == ["kp", "100.0", "[1/s^2]"]  # the signature's default and the docstring's unit


def test_inspect_says_continuous_for_a_continuous_joint(capsys):
    assert main(["inspect", str(WRIST)]) == 0
    rows = {line.split()[0]: line.split() for line in capsys.readouterr().out.splitlines()[2:]}
    assert rows["wrist"][1:4] == ["continuous", "continuous", "continuous"]
    assert rows["shoulder"][1:4] == ["revolute", "-3.142", "3.142"]


def shell(command):
    env = {**os.environ, "PYTHONPATH": str(SRC) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    pinsmc = f"{shlex.quote(sys.executable)} -m pinsmc.cli"
    return subprocess.run(command.format(pinsmc=pinsmc), shell=True, capture_output=True, text=True, env=env,
                          timeout=300)


@pytest.mark.slow
def test_list_through_a_shell_pipe():
    """Results are on stdout: grep in a real pipe finds them."""
    listed = shell("{pinsmc} list | grep paper000")
    assert listed.returncode == 0 and "  paper000_faults" in listed.stdout.splitlines()
    silent = shell("{pinsmc} list robots 2>/dev/null | grep -c DOF")
    assert int(silent.stdout) > 20


@pytest.mark.slow
@pytest.mark.parametrize("urdf", CONTINUOUS_ARMS, ids=lambda p: p.stem)
def test_inspect_through_a_shell_pipe(urdf):
    """``pinsmc inspect ARM | grep continuous`` prints the continuous joint's line."""
    inspected = shell(f"{{pinsmc}} inspect {shlex.quote(str(urdf))} | grep continuous")
    assert inspected.returncode == 0
    joint = next(j.get("name") for j in ET.parse(urdf).getroot().iter("joint") if j.get("type") == "continuous")
    assert inspected.stdout.splitlines()[-1].split()[:4] == [joint, "continuous", "continuous", "continuous"]


def test_run_table_has_a_row_per_joint_and_the_divergence_time(tmp_path, capsys):
    scenario = tmp_path / "unstable.toml"
    scenario.write_text(UNSTABLE)
    assert main(["-q", "run", str(scenario), "--out", str(tmp_path), "--no-figures",
                 "--set", "simulation.duration=1.0"]) == 1
    out, err = capsys.readouterr()
    summary = json.loads((tmp_path / "unstable" / "computed_torque" / "metrics.json").read_text())
    row = next(line for line in out.splitlines() if line.startswith("computed_torque"))
    assert row.endswith(f"diverged at {summary['diverged_at']:.4g} s") and err == ""
    assert summary["window_s"] == [0.0, 1.0]  # --set changed the duration
    assert main(["-q", "run", "paper001", "--out", str(tmp_path), "--no-figures", "--controllers", "smc",
                 "--set", "simulation.duration=0.2", "--set", "metrics.window=[0.0, 0.2]"]) == 0
    lines = capsys.readouterr().out.splitlines()
    header, rows = lines[0], [line for line in lines if line.startswith("smc ")]
    assert [r.split()[1] for r in rows] == ["joint1", "joint2", "joint3"]
    columns = [header.index(title) + len(title) for title in ("RMS e [rad]", "max |e| [rad]")]
    for r in rows:  # right-aligned numbers end under their heading, whatever the joint count
        assert all(r[c - 1] != " " and (c == len(r) or r[c] == " ") for c in columns)


def test_set_errors_name_the_key(tmp_path, capsys):
    out = ["--out", str(tmp_path), "--no-figures"]
    assert main(["run", "quickstart", *out, "--set", "simulation.durationx=1"]) == 2
    assert "unknown key 'simulation.durationx'" in capsys.readouterr().err
    assert main(["run", "quickstart", *out, "--set", "simulation.duration=[1"]) == 2
    assert "--set simulation.duration: value '[1' is not a TOML value" in capsys.readouterr().err
    assert main(["run", "quickstart", *out, "--set", "simulation.duration"]) == 2
    assert "--set: expected KEY=VALUE" in capsys.readouterr().err
    assert main(["run", "quickstart", *out, "--set", "controllers.nope.kp=1"]) == 2
    assert "--set controllers.nope.kp: " in capsys.readouterr().err


def test_inspect_refuses_implausible_inertia_unless_allowed(tmp_path, capsys):
    urdf = tmp_path / "bad.urdf"
    urdf.write_text("""<robot name="bad"><link name="base"/>
<joint name="j" type="revolute"><parent link="base"/><child link="l"/><axis xyz="0 0 1"/>
<limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
<link name="l"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.5" ixy="0" ixz="0" iyz="0"/>
</inertial></link></robot>""")
    assert main(["inspect", str(urdf)]) == 2
    error = capsys.readouterr().err
    assert "link 'l' has principal moments [0.01, 0.01, 0.5] kg m^2 that violate the triangle" in error
    assert main(["inspect", str(urdf), "--allow-unphysical-inertia"]) == 0
    assert "violate the triangle inequality" in capsys.readouterr().out


@pytest.mark.slow
def test_plot_saved_results(tmp_path):
    assert main(["-q", "run", "quickstart", "--out", str(tmp_path), "--no-figures"]) == 0
    result = tmp_path / "quickstart" / "computed_torque" / "result.npz"
    assert main(["-q", "plot", str(result), "--out", str(tmp_path / "figs")]) == 0
    assert (tmp_path / "figs" / "tracking_computed_torque.png").stat().st_size > 10_000
    assert main(["-q", "plot", str(tmp_path / "missing.npz")]) == 2


@pytest.mark.parametrize("command", ["", *SUBCOMMANDS])
def test_help_lists_options(command, capsys):
    argv = [command, "--help"] if command else ["--help"]
    assert main(argv) == 0
    text = capsys.readouterr().out
    expected = SUBCOMMANDS.get(command, list(SUBCOMMANDS) + ["--quiet"])
    for option in expected:
        assert option in text, f"{option} missing from 'pinsmc {command} --help'"
    assert build_parser().prog == "pinsmc"


PLANAR_MID_CHAIN = """
name = "planar"
[robot]
source = "{urdf}"
[reference]
type = "sinusoid"
amplitude = [0.1, 0.02, 0.02, 0.1, 0.1]
[[controllers]]
type = "computed_torque"
kp = 100.0
[simulation]
duration = 0.2
dt = 1e-3
"""


def test_a_joint_of_several_dof_mid_chain_labels_every_coordinate(tmp_path, capsys):
    """A planar joint in the middle of the arm: metrics.json, the table, the figures and a sweep's columns name
    each of its coordinates (joint2:x, joint2:y, joint2:theta), never 3 names for 5 columns."""
    urdf = Path(__file__).parent / "hostile" / "urdf" / "ok_planar_mid_chain.urdf"
    labels = ["joint1", "joint2:x", "joint2:y", "joint2:theta", "joint3"]
    scenario = tmp_path / "planar.toml"
    scenario.write_text(PLANAR_MID_CHAIN.format(urdf=urdf))
    assert main(["run", str(scenario), "--out", str(tmp_path / "out"), "--no-figures"]) == 0
    table = capsys.readouterr().out.splitlines()
    assert [line.split()[1] for line in table[1:6]] == labels
    written = json.loads((tmp_path / "out" / "planar" / "computed_torque" / "metrics.json").read_text())
    assert written["joint_names"] == labels and all(len(v) == 5 for v in written["metrics"].values()
                                                    if isinstance(v, list))
    result = SimulationResult.load(tmp_path / "out" / "planar" / "computed_torque" / "result.npz")
    assert result.dof_names == labels  # from the file's joint layout (no robot in memory)
    sweep = tmp_path / "sweep.toml"
    sweep.write_text(f'scenario = "{scenario}"\nsamples = 1\nseed = 1\ntolerance = 1.0\n')
    assert main(["sweep", str(sweep), "--out", str(tmp_path / "sweep"), "--executor", "serial", "--no-figures"]) == 0
    from pinsmc.sweep import read_rows

    assert [c for c in read_rows(tmp_path / "sweep").column_names if c.startswith("rms_error.")] == \
        [f"rms_error.{label}" for label in labels]


def test_a_broken_pipe_that_is_not_stdout_is_an_error_and_a_long_message_is_cut(monkeypatch, capsys):
    from pinsmc.cli import MAX_MESSAGE, inspecting
    from pinsmc.errors import InvalidParameterError

    def broken(args):
        raise BrokenPipeError(32, "Broken pipe")  # a worker's pipe, say: stdout is still there

    monkeypatch.setattr(inspecting, "list_command", broken)
    assert main(["list"]) == 2
    assert capsys.readouterr().err.strip() == "pinsmc list: error: [Errno 32] Broken pipe"

    def verbose(args):
        raise InvalidParameterError("x" * 100_000)

    monkeypatch.setattr(inspecting, "list_command", verbose)
    assert main(["list"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.endswith("... (100000 characters)") and len(err) < MAX_MESSAGE + 100
