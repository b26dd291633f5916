"""The hostile URDF corpus (tests/hostile/urdf/cases.toml): each file raises its error class with its message,
or, marked "ok", loads as a valid model; ``pinsmc inspect`` answers each with exit 2 and one line, no traceback."""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import pinsmc
from pinsmc import errors
from pinsmc.cli import main

CORPUS = Path(__file__).parent / "hostile" / "urdf"
CASES = tomllib.loads((CORPUS / "cases.toml").read_text())["case"]


def test_the_corpus_is_large_and_every_file_is_listed():
    assert len([c for c in CASES if c["error"] != "ok"]) >= 40
    assert sorted(c["file"] for c in CASES) == sorted(p.name for p in CORPUS.glob("*.urdf*"))


def assert_valid_model(robot: pinsmc.RobotModel) -> None:
    rng = np.random.default_rng(7)
    for q in (robot.neutral(), robot.random_configuration(rng)):
        mass = robot.mass_matrix(q)
        assert np.all(np.isfinite(mass)) and np.linalg.eigvalsh(mass).min() > 0
        v, tau = rng.uniform(-1, 1, robot.nv), rng.uniform(-1, 1, robot.nv)
        a = robot.forward_dynamics(q, v, tau)
        np.testing.assert_allclose(robot.inverse_dynamics(q, v, a), tau, atol=1e-9)


@pytest.mark.parametrize("case", CASES, ids=[c["file"] for c in CASES])
def test_hostile_urdf(case):
    path = CORPUS / case["file"]
    if case["error"] == "ok":
        robot = pinsmc.load_robot(path)
        assert_valid_model(robot)
        assert case["fragment"] in " ".join(str(m) for m in robot.mimic_joints)
        assert robot.dof_names == case.get("dof_names", robot.joint_names) and len(robot.dof_names) == robot.nv
        for given in (path.read_text(encoding="utf-8"), path.read_bytes()):  # the text, or its bytes (BOM kept)
            again = pinsmc.load_robot(given)
            assert (again.nq, again.nv, again.dof_names) == (robot.nq, robot.nv, robot.dof_names)
        return
    cls = getattr(errors, case["error"])
    with pytest.raises(cls) as caught:
        pinsmc.load_robot(path)
    message = str(caught.value)
    assert case["fragment"] in message
    assert "\n" not in message and str(path) in message


@pytest.mark.parametrize("case", CASES, ids=[c["file"] for c in CASES])
def test_inspect_answers_each_file_in_one_line(case, capsys):
    code = main(["inspect", str(CORPUS / case["file"])])
    err = capsys.readouterr().err
    if case["error"] == "ok":
        assert code == 0
        return
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("pinsmc inspect: error: ") and "Traceback" not in err
    assert case["fragment"] in err


def test_nothing_to_control_is_refused_however_it_arises():
    with pytest.raises(errors.URDFStructureError, match=r"two_link.urdf: the robot has no degree of freedom to "
                       r"control \(nv = 0\): every joint is fixed \(or locked\)"):
        pinsmc.load_robot("two_link", lock_joints=["shoulder", "elbow"])
    fixed = pinsmc.load_robot("two_link").pin_model.copy()
    welded = pin.buildReducedModel(fixed, [1, 2], np.zeros(2))
    with pytest.raises(errors.URDFStructureError, match="robot 'welded' has no degree of freedom to control"):
        pinsmc.RobotModel(welded, name="welded", source=pinsmc.model.ModelSource(""))


def test_urdfdom_complaints_on_stderr_are_not_lost(capfd):
    with pytest.raises(errors.URDFParseError, match=r"joint \[shoulder\]: limit has no effort"):
        pinsmc.load_robot(CORPUS / "limit_without_effort.urdf")
    assert "limit has no effort" not in capfd.readouterr().err  # in the message, not printed as well
    pinsmc.load_robot("two_link")
    assert capfd.readouterr().err == ""
