"""Bad input gets one error hierarchy, deriving from the matching built-in, with messages pinned."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import pinsmc
from conftest import load
from pinsmc.errors import (
    FloatingBaseError,
    InvalidParameterError,
    PinsmcError,
    RobotFileNotFoundError,
    ShapeError,
    SingularMassMatrixError,
    UnknownNameError,
    URDFParseError,
    URDFPhysicsError,
    check_vector,
)
from pinsmc.model import ModelSource
from pinsmc.scenarios import ScenarioError, load_scenario

ONE_JOINT = """<robot name="r"><link name="base"/>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
<limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
<link name="l1"><inertial><mass value="{mass}"/><inertia ixx="{izz}" iyy="{izz}" izz="{izz}" ixy="0" ixz="0" iyz="0"/>
</inertial></link></robot>"""


def test_hierarchy_derives_from_builtins():
    assert issubclass(InvalidParameterError, ValueError) and issubclass(ShapeError, ValueError)
    assert issubclass(RobotFileNotFoundError, FileNotFoundError)
    assert issubclass(UnknownNameError, KeyError) and issubclass(URDFParseError, ValueError)
    assert issubclass(SingularMassMatrixError, np.linalg.LinAlgError)
    for cls in (InvalidParameterError, RobotFileNotFoundError, UnknownNameError, URDFParseError,
                FloatingBaseError, SingularMassMatrixError):
        assert issubclass(cls, PinsmcError)


def test_missing_file(tmp_path):
    with pytest.raises(RobotFileNotFoundError, match=r"source: URDF file '.*nowhere\.urdf' does not exist"):
        pinsmc.load_robot(tmp_path / "nowhere.urdf")


def test_malformed_xml():
    with pytest.raises(URDFParseError, match=r"URDF <robot.*malformed XML \(mismatched tag: line 1"):
        pinsmc.load_robot("<robot name='x'><link name='a'></robot>")


def test_unknown_robot_name_lists_known_ones():
    with pytest.raises(UnknownNameError, match=r"unknown robot 'pandaa'; known robots: .*panda.*two_link.*ur5"):
        pinsmc.load_robot("pandaa")


def test_unknown_joint_to_lock():
    with pytest.raises(UnknownNameError, match=r"unknown joint 'finger'; known joints: panda_finger_joint1"):
        pinsmc.load_robot("panda", lock_joints={"finger": 0.0})


def test_wrong_array_shape():
    robot = load("two_link")
    with pytest.raises(ShapeError, match=r"q: expected shape \(2,\) for robot 'two_link', received shape \(3,\)"):
        robot.mass_matrix(np.zeros(3))
    with pytest.raises(ShapeError, match=r"kp: expected shape \(2,\) or a scalar, received shape \(3,\)"):
        pinsmc.controllers.make("computed_torque", robot, kp=[1.0, 2.0, 3.0])


def test_non_positive_mass():
    with pytest.raises(InvalidParameterError, match=r"link 'l1' has mass -1 kg, expected a non-negative mass"):
        pinsmc.load_robot(ONE_JOINT.format(mass=-1, izz=0.1))
    with pytest.raises(InvalidParameterError, match=r"kp: expected positive values, received \[0.0, 1.0\]"):
        pinsmc.controllers.make("computed_torque", load("two_link"), kp=[0.0, 1.0])


def test_singular_mass_matrix_names_the_massless_joint():
    with pytest.raises(URDFPhysicsError, match=r"joint\(s\) \['j1'\] move a subtree with zero mass and no rotor "
                       r"inertia \(singular mass matrix\)"):
        pinsmc.load_robot(ONE_JOINT.format(mass=0, izz=0))
    # A model built around load_robot's checks still names the massless joint when M is factorized.
    xml = ONE_JOINT.format(mass=0, izz=0)
    robot = pinsmc.RobotModel(pin.buildModelFromXML(xml), name="r", source=ModelSource(xml))
    with pytest.raises(SingularMassMatrixError, match=r"mass matrix of robot 'r' is singular .* joints carrying "
                       r"no mass: j1 \(give their links mass or rotor inertia"):
        robot.check_mass_matrix(np.zeros(1))
    with pytest.raises(SingularMassMatrixError):
        robot.forward_dynamics(np.zeros(1), np.zeros(1), np.ones(1))


def test_floating_base_says_how_to_fix_it():
    floating = ONE_JOINT.format(mass=1, izz=0.1).replace(
        '<link name="base"/>', '<link name="world"/><joint name="float" type="floating"><parent link="world"/>'
        '<child link="base"/></joint><link name="base"/>')
    with pytest.raises(FloatingBaseError, match=r"root joint\(s\) \['float'\] are floating.*fix_base=True"):
        pinsmc.load_robot(floating)
    assert pinsmc.load_robot(floating, fix_base=True).nv == 1
    with pytest.raises(FloatingBaseError, match="robot 'anymal' has a floating base.*fix_base=True"):
        pinsmc.load_robot("anymal")


def test_unknown_controller_and_parameter():
    robot = load("two_link")
    with pytest.raises(UnknownNameError, match="unknown controller 'pid'; known controllers: .*computed_torque"):
        pinsmc.controllers.make("pid", robot)
    with pytest.raises(InvalidParameterError, match=r"computed_torque: unknown parameter\(s\) \['ki'\]; accepted"):
        pinsmc.controllers.make("computed_torque", robot, ki=1.0)


def test_side_file_unknown_key(tmp_path):
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(ONE_JOINT.format(mass=1, izz=0.1))
    (tmp_path / "arm.side.toml").write_text("[armature]\nj1 = 0.1\n[rotor]\nj1 = 1\n")
    with pytest.raises(URDFParseError, match=r"side file .*arm.side.toml: unknown key 'rotor'; allowed keys: armature"):
        pinsmc.load_robot(urdf)
    (tmp_path / "arm.side.toml").write_text("[armature]\nj9 = 0.1\n")
    with pytest.raises(UnknownNameError, match=r"unknown joint 'j9'; known joints: j1. Check the side file table"):
        pinsmc.load_robot(urdf)


SCENARIO_BESIDE = """
[robot]
source = "myarm.urdf"
[reference]
type = "sinusoid"
amplitude = [0.1]
[[controllers]]
type = "computed_torque"
[simulation]
duration = 0.05
"""


def test_a_scenario_beside_its_urdf_is_not_a_side_file(tmp_path):
    urdf = tmp_path / "myarm.urdf"
    urdf.write_text(ONE_JOINT.format(mass=1, izz=0.1))
    (tmp_path / "myarm.toml").write_text(SCENARIO_BESIDE)  # the case: once read as the side file
    assert pinsmc.load_robot(urdf).armature.tolist() == [0.0]
    assert load_scenario(tmp_path / "myarm.toml").run()["computed_torque"].success
    (tmp_path / "myarm.side.toml").write_text("[armature]\nj1 = 0.25\n")
    assert pinsmc.load_robot(urdf).armature.tolist() == [0.25]


def test_side_file_and_scenario_refuse_each_other(tmp_path):
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(ONE_JOINT.format(mass=1, izz=0.1))
    (tmp_path / "arm.side.toml").write_text(SCENARIO_BESIDE)
    with pytest.raises(URDFParseError, match=r"arm.side.toml: this looks like a scenario \(it has robot, "
                       r"simulation, reference, controllers\)"):
        pinsmc.load_robot(urdf)
    (tmp_path / "arm.side.toml").unlink()
    (tmp_path / "arm.toml").write_text("[armature]\nj1 = 0.1\n")  # a side file under the old name
    with pytest.raises(URDFParseError, match=r"arm.toml: side files are named <urdf stem>.side.toml .* rename it "
                       r"to arm.side.toml"):
        pinsmc.load_robot(urdf)
    with pytest.raises(ScenarioError, match=r"arm.toml: this looks like a URDF's side file"):
        load_scenario(tmp_path / "arm.toml")


def test_simulation_settings_are_checked():
    robot = load("two_link")
    plant, ctrl = pinsmc.Plant(robot), pinsmc.controllers.make("computed_torque", robot)
    ref = pinsmc.references.Sinusoid(0.1, size=2)
    with pytest.raises(InvalidParameterError, match=r"period: expected a whole multiple of dt=0.001"):
        pinsmc.simulate(plant, ctrl, ref, duration=1.0, dt=1e-3, period=1.5e-3)
    with pytest.raises(InvalidParameterError, match="mode: expected 'sampled' or 'continuous', received 'ode'"):
        pinsmc.simulate(plant, ctrl, ref, duration=1.0, mode="ode")
    with pytest.raises(ShapeError, match=r"reference: size 3 does not match the plant's nv=2"):
        pinsmc.simulate(plant, ctrl, pinsmc.references.Sinusoid(0.1, size=3), duration=1.0)
    with pytest.raises(UnknownNameError, match="unknown integrator 'rk45'"):
        pinsmc.simulate(plant, ctrl, ref, duration=1.0, integrator="rk45")


def test_continuous_mode_refuses_another_integrator():
    robot = load("two_link")
    plant, ctrl = pinsmc.Plant(robot), pinsmc.controllers.make("computed_torque", robot)
    with pytest.raises(InvalidParameterError, match=r"integrator: continuous mode .* by 'rk4' or one of "
                       r"\['DOP853', 'LSODA', 'RK45', 'Radau'\]; received 'semi_implicit_euler'"):
        pinsmc.simulate(plant, ctrl, pinsmc.references.Sinusoid(0.1, size=2), duration=0.1, mode="continuous",
                        integrator="semi_implicit_euler")
    with pytest.raises(UnknownNameError, match="unknown integrator 'rk45'"):
        pinsmc.simulate(plant, ctrl, pinsmc.references.Sinusoid(0.1, size=2), duration=0.1, mode="continuous",
                        integrator="rk45")


def test_every_error_survives_pickling_with_its_message():
    """Errors raised in a worker process (the report's, the sweep's) come back whole, not as a broken pool."""
    import inspect
    import pickle

    import pinsmc.errors as errors

    classes = [c for _, c in inspect.getmembers(errors, inspect.isclass)
               if issubclass(c, BaseException) and c.__module__ == errors.__name__]
    assert errors.UnknownNameError in classes and len(classes) > 10
    for cls in classes:
        error = cls("robot", "wrist", ["elbow", "shoulder"], "see docs") if cls is errors.UnknownNameError \
            else cls("field: expected 1, received 2")
        copy = pickle.loads(pickle.dumps(error))
        assert type(copy) is cls and str(copy) == str(error)
        if cls is errors.UnknownNameError:
            assert (copy.kind, copy.name, copy.known) == ("robot", "wrist", ["elbow", "shoulder"])


@pytest.mark.parametrize("cls", ["ScenarioError", "SweepError"])
def test_file_errors_survive_pickling_with_their_message(cls):
    import pickle

    from pinsmc.scenarios.schema import ScenarioError
    from pinsmc.sweep.schema import SweepError

    error = {"ScenarioError": ScenarioError, "SweepError": SweepError}[cls]("bad value", file="x.toml",
                                                                          key="reference.amplitude", line=3)
    copy = pickle.loads(pickle.dumps(error))
    assert type(copy) is type(error) and str(copy) == str(error) == "x.toml, line 3: bad value"
    assert (copy.file, copy.key, copy.line, copy.reason) == ("x.toml", "reference.amplitude", 3, "bad value")


def test_a_long_value_is_echoed_by_its_start_and_its_size():
    from pinsmc.errors import MAX_ECHO, echo

    assert echo([1.5, 2.0]) == "[1.5, 2.0]" and echo("arm") == "'arm'"
    long = echo([0.25] * 100_000)
    assert long.startswith("[0.25, 0.25") and long.endswith("... (100000 items, 600000 characters)")
    assert len(long) < MAX_ECHO + 50
    assert echo("x" * 10_000).endswith("... (10002 characters)")
    nested: list = []
    for _ in range(100_000):
        nested = [nested]
    assert echo(nested) == "<a list nested too deeply to show>"
    with pytest.raises(InvalidParameterError) as caught:
        check_vector("offset", np.full(100_000, np.nan), 100_000)
    assert len(str(caught.value)) < 400 and "(100000 items" in str(caught.value)


def test_non_finite_physical_inputs_are_refused_by_name():
    from pinsmc.model import Payload
    from pinsmc.plant import Friction, Saturation

    robot = load("two_link")
    with pytest.raises(InvalidParameterError, match=r"Friction.coulomb: expected finite numbers, received \[0.5, "):
        Friction(coulomb=[0.5, np.inf]).bind(robot)
    with pytest.raises(InvalidParameterError, match="Friction.viscous: expected finite numbers, received nan"):
        Friction(viscous=np.nan).bind(robot)
    assert np.isinf(Saturation(limit={"elbow": 10.0}).bind(robot).limit[0])  # an infinite limit clips nothing
    with pytest.raises(InvalidParameterError, match="Saturation.limit: expected numbers"):
        Saturation(limit=[np.nan, 1.0]).bind(robot)
    with pytest.raises(InvalidParameterError, match=r"payload.com: expected 3 finite coordinates \[m\]"):
        Payload(1.0, "link2", com=(0.0, np.nan, 0.0))
    with pytest.raises(InvalidParameterError, match="payload.mass: expected a positive mass \\[kg\\], received nan"):
        Payload(np.nan, "link2")
    with pytest.raises(InvalidParameterError, match=r"com_offset\[link1\]: expected 3 finite coordinates"):
        robot.perturbed(com_offset={"link1": [np.nan, 0.0, 0.0]})
