"""The scenario ``pinsmc tune --out`` writes is a robustness study: a perturbed plant, each joint its own phase,
the frequency in Hz as its help says, the URDF named relative to the file."""

from __future__ import annotations

import json
import shutil
import tomllib
from pathlib import Path

import numpy as np
import pytest

from pinsmc.cli import main
from pinsmc.errors import InvalidParameterError
from pinsmc.references import Sinusoid
from pinsmc.scenarios import load_scenario

ROBOTS = Path(__file__).resolve().parents[1] / "robots"


@pytest.fixture(scope="module")
def tuned(tmp_path_factory):
    root = tmp_path_factory.mktemp("tuned")
    (root / "robots").mkdir()
    shutil.copy(ROBOTS / "three_link.urdf", root / "robots" / "arm.urdf")
    path = root / "studies" / "arm.toml"
    assert main(["-q", "tune", str(root / "robots" / "arm.urdf"), "--controller", "antsmc", "--period", "1e-3",
                 "--out", str(path)]) == 0
    return path


def test_the_plant_is_perturbed_and_the_file_says_how(tuned):
    text = tuned.read_text()
    data = tomllib.loads(text)
    assert data["robot"]["true"] == {"mass_scale": 1.2}
    assert "20 % heavier" in text and "5 % and 10 % of each joint's largest nominal torque" in text
    friction = next(e for e in data["effects"] if e["type"] == "friction")
    assert len(friction["viscous"]) == len(friction["coulomb"]) == 3
    assert min(friction["viscous"]) > 0 and min(friction["coulomb"]) > 0
    assert any(e["type"] == "saturation" for e in data["effects"])
    scenario = load_scenario(tuned)
    robot = scenario.robot()
    assert scenario.true_robot(robot).total_mass == pytest.approx(1.2 * robot.total_mass)


def test_each_joint_has_its_own_phase_and_the_frequency_reads_in_hz(tuned, capsys):
    text = tuned.read_text()
    reference = tomllib.loads(text)["reference"]
    assert reference["frequency_hz"] == 0.25 and "\nfrequency_hz = 0.25" in text and "\nfrequency =" not in text
    assert len(set(reference["phase"])) == len(reference["amplitude"]) == 3
    built = load_scenario(tuned).reference()
    np.testing.assert_allclose(built.frequencies, 2 * np.pi * 0.25)
    start = built.sample(0.0).position - np.asarray(reference["offset"])
    assert len(set(np.round(start, 6))) == 3  # the joints start at different points of their sinusoids
    assert main(["tune", "--help"]) == 0
    assert "0.25 Hz sinusoid per joint (frequency_hz = 0.25)" in " ".join(capsys.readouterr().out.split())


def test_the_urdf_is_named_relative_to_the_scenario(tuned):
    assert tomllib.loads(tuned.read_text())["robot"]["source"] == "../robots/arm.urdf"
    moved = tuned.parents[1].parent / f"{tuned.parents[1].name}_moved"  # the folder moved: the file still runs
    shutil.copytree(tuned.parents[1], moved)
    assert load_scenario(moved / "studies" / "arm.toml").robot().nv == 3


def test_the_design_tracks_the_perturbed_plant_but_not_to_machine_precision(tuned, tmp_path):
    assert main(["-q", "run", str(tuned), "--out", str(tmp_path), "--no-figures",
                 "--set", "simulation.duration=4"]) == 0
    summary = json.loads((tmp_path / load_scenario(tuned).name / "antsmc" / "metrics.json").read_text())
    worst = max(summary["metrics"]["max_error"])
    assert summary["window_s"] == [2.0, 4.0] and 1e-6 < worst < 0.02  # a nominal plant gave 1e-8 rad


def test_a_sinusoid_takes_its_frequency_in_hz_or_in_rad_per_s():
    np.testing.assert_allclose(Sinusoid(0.3, frequency_hz=0.25, size=2).frequencies, 0.5 * np.pi)
    np.testing.assert_allclose(Sinusoid(0.3, size=2).frequencies, 1.0)  # the default: 1 rad/s
    with pytest.raises(InvalidParameterError, match=r"frequency \[rad/s\] or frequency_hz \[Hz\], not both"):
        Sinusoid(0.3, frequency=1.0, frequency_hz=0.25, size=2)
