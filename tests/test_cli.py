"""The command line: files written by ``run``, exit codes, messages without tracebacks, help texts."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pinsmc import metrics
from pinsmc.cli import build_parser, main
from pinsmc.scenarios import shipped_scenarios
from pinsmc.simulation import SimulationResult

SUBCOMMANDS = {
    "list": ["what"],
    "inspect": ["robot", "--lock", "--package-dir"],
    "run": ["scenario", "--out", "--controllers", "--no-figures", "--html", "--fps"],
    "compare": ["--controllers", "--out"],
    "plot": ["--out"],
    "report": ["--out", "--html"],
    "sweep": ["sweep", "--out", "--executor", "--scheduler", "--workers", "--samples", "--no-figures"],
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
        for key, values in recomputed.items():
            np.testing.assert_allclose(np.array(summary["metrics"][key], float), np.array(values, float), rtol=1e-12)
    assert summary["status"] == result.status
    assert (folder / label / "tracking.png").stat().st_size > 10_000
    return result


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


def test_diverged_run_exits_1(tmp_path):
    scenario = tmp_path / "unstable.toml"
    scenario.write_text("""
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
dt_control = 2e-2
[initial]
offset = [0.1, 0.0]
""")
    assert main(["-q", "run", str(scenario), "--out", str(tmp_path), "--no-figures"]) == 1
    summary = json.loads((tmp_path / "unstable" / "computed_torque" / "metrics.json").read_text())
    assert summary["status"] == "diverged" and summary["diverged_at"] > 0


def test_list_and_inspect(caplog):
    caplog.set_level("INFO")
    assert main(["list"]) == 0
    text = caplog.text
    assert "paper000_faults" in text and "antsmc" in text and "ur5" in text and "loss_of_effectiveness" in text
    caplog.clear()
    assert main(["inspect", "panda", "--lock", "panda_finger_joint1", "panda_finger_joint2"]) == 0
    assert "robot panda: 7 DOF" in caplog.text and "total mass" in caplog.text


def test_inspect_warns_about_implausible_inertia(tmp_path, caplog):
    caplog.set_level("INFO")
    urdf = tmp_path / "bad.urdf"
    urdf.write_text("""<robot name="bad"><link name="base"/>
<joint name="j" type="revolute"><parent link="base"/><child link="l"/><axis xyz="0 0 1"/>
<limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
<link name="l"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.5" ixy="0" ixz="0" iyz="0"/>
</inertial></link></robot>""")
    assert main(["inspect", str(urdf)]) == 0
    assert "violate the triangle inequality" in caplog.text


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
