"""URDF validation before Pinocchio sees a file: encoding, numbers, the kinematic tree, inertial data.

``check_urdf`` parses the text with yourdfpy (after a strict pass over every numeric attribute, which yourdfpy
and urdfdom read leniently: urdfdom turns ``nan`` into 0 kg) and raises a :class:`~pinsmc.errors.URDFError`
naming the link or joint, the value and what is expected. ``check_dynamics`` looks at the built model: at least
one degree of freedom, and a finite, positive-definite mass matrix. What is checked and why: docs/validation.md.
"""

from __future__ import annotations

import functools
import io
import math
import re
import xml.etree.ElementTree as ET
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from pinsmc.errors import URDFParseError, URDFPhysicsError, URDFStructureError, echo
from pinsmc.model.limits import position_limits
from pinsmc.model.mimic import symmetric_mass_matrix

JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
_MOVING_1DOF = ("revolute", "continuous", "prismatic")
_LIMITED = ("revolute", "prismatic")
_XML_DECLARATION = re.compile(r"^\s*<\?xml[^>]*\?>")
_XACRO_EXPRESSION = re.compile(r"\$\{[^}]*\}|\$\((?:arg|find|env|optenv|eval|dirname)\b[^)]*\)")
"""A xacro ``${...}`` expression or ``$(arg ...)`` substitution in an attribute."""
XACRO_NAMESPACE = "http://www.ros.org/wiki/xacro"
_INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
_TOLERANCE = 1e-6  # relative, for the inertia eigenvalue and triangle checks
_ABSOLUTE_INERTIA = 1e-12  # [kg m^2]: moments below this are numerical noise (e.g. -2e-35 in a rotated tensor)
MAX_LINK_MASS = 1e5
"""[kg]: the heaviest plausible link (100 t); a larger mass is a unit error or a placeholder, and its products
overflow double precision long before any motion is computed [C]."""
MAX_LINK_INERTIA = 1e6
"""[kg m^2]: the largest plausible entry of a link's inertia tensor (100 t spread over about 3 m) [C]."""


@dataclass(frozen=True)
class CheckedURDF:
    """What the checks learnt that the build needs: the robot name and the (mimic, mimicked) joint pairs."""

    name: str
    mimics: tuple[tuple[str, str], ...]


def decode(data: bytes, origin: str) -> str:
    """UTF-8 text of a URDF file; raise URDFParseError naming the byte offset and line of an undecodable byte."""
    try:
        return data.decode("utf-8-sig")  # a byte-order mark is dropped
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        raise URDFParseError(f"URDF {origin}: byte {data[exc.start]:#04x} at offset {exc.start} (line {line}) is "
                             "not UTF-8; expected a UTF-8 text file") from exc


@functools.lru_cache(maxsize=64)
def check_urdf(xml: str, origin: str, *, check_inertia: bool = True) -> CheckedURDF:
    """Check the URDF text ``xml`` (``origin`` names it in messages); raise a URDFError on the first problem.

    ``check_inertia=False`` skips the physical-consistency test of the moving links' inertia tensors. A text that
    passed is remembered (the last 64), so loading the same robot again does not parse it again.
    """
    _check_numbers(_parse_xml(xml, origin), origin)
    robot = _parse_yourdfpy(xml, origin)
    links = _check_links(robot, origin)
    joints = _check_joints(robot, links, origin)
    root_link = _check_tree(robot, links, origin)
    if check_inertia:
        _check_moving_inertias(robot, links, root_link, origin)
    _check_mimics(robot, joints, origin)
    return CheckedURDF(str(robot.name), tuple((str(j.name), str(j.mimic.joint)) for j in robot.joints
                                              if j.mimic is not None and j.type != "fixed"))


# --------------------------------------------------------------------------------------- text and numbers
def _parse_xml(xml: str, origin: str) -> ET.Element:
    if "\x00" in xml:
        raise URDFParseError(f"URDF {origin}: contains a NUL character at offset {xml.index(chr(0))}; expected text")
    try:
        root = ET.fromstring(xml)
    except ET.ParseError as exc:
        line, column = exc.position
        lines = xml.splitlines()
        text = lines[line - 1][column:] if 0 < line <= len(lines) else ""
        if "unbound prefix" in str(exc) and re.match(r"<\s*xacro:", text):  # <xacro:...> without the namespace
            raise _unexpanded(origin, f"the element {text.split()[0].rstrip('>/')[:60]}> at line {line}") from exc
        raise URDFParseError(f"URDF {origin}: malformed XML ({exc})") from exc
    _check_expanded(root, origin)
    if root.tag != "robot":
        raise URDFParseError(f"URDF {origin}: root element is <{root.tag}>, expected <robot>")
    if not root.get("name"):
        raise URDFStructureError(f"URDF {origin}: <robot> has no name; expected <robot name=\"...\">")
    return root


def _check_expanded(root: ET.Element, origin: str) -> None:
    """Refuse a xacro file: urdfdom would skip its macros silently, so the parts they add would be missing.

    A xacro element (in the xacro namespace, under any prefix) or a ``${...}``/``$(arg ...)`` in an attribute is
    refused; comments are not looked at, and the namespace declaration alone (kept by xacro's output) is harmless.
    """
    for element in root.iter():
        if str(element.tag).startswith(f"{{{XACRO_NAMESPACE}}}"):
            raise _unexpanded(origin, f"the element <xacro:{element.tag.split('}')[1]}>")
        for key, value in element.attrib.items():
            expression = _XACRO_EXPRESSION.search(value)
            if expression is not None:
                raise _unexpanded(origin, f"<{element.tag} {key}=...> holds {echo(expression.group(0))}")


def _unexpanded(origin: str, what: str) -> URDFParseError:
    return URDFParseError(f"URDF {origin}: unexpanded xacro ({what}): this is a xacro file, not a URDF; expand it "
                          "first (ROS's 'xacro robot.urdf.xacro > robot.urdf') and load the result")


def _check_numbers(root: ET.Element, origin: str) -> None:
    """Every numeric attribute urdfdom reads must parse as finite numbers (of the right count and sign)."""
    for link in root.findall("link"):
        where = f"link {link.get('name')!r}"
        if link.get("name") is None:
            raise URDFStructureError(f"URDF {origin}: a <link> has no name; expected <link name=\"...\">")
        inertial = link.find("inertial")
        if inertial is not None:
            _origin_numbers(inertial, f"{where} <inertial>", origin)
            mass = inertial.find("mass")
            if mass is None:
                raise URDFStructureError(f"URDF {origin}: {where} has <inertial> without <mass>; expected "
                                         "<mass value=\"...\"/> [kg]")
            value = _numbers(mass, "value", 1, f"{where} <mass>", origin)[0]
            if value < 0:
                raise URDFPhysicsError(f"URDF {origin}: {where} has mass {mass.get('value')} kg, expected a "
                                       "non-negative mass")
            if value > MAX_LINK_MASS:
                raise URDFPhysicsError(f"URDF {origin}: {where} has mass {mass.get('value')} kg, outside the "
                                       f"plausible range [0, {MAX_LINK_MASS:g}] kg of a robot link; expected a "
                                       "mass in kilograms")
            inertia = inertial.find("inertia")
            if inertia is None:
                raise URDFStructureError(f"URDF {origin}: {where} has <inertial> without <inertia>; expected "
                                         "<inertia ixx=... ixy=... ixz=... iyy=... iyz=... izz=.../> [kg m^2]")
            for key in _INERTIA_KEYS:
                moment = _numbers(inertia, key, 1, f"{where} <inertia>", origin)[0]
                if abs(moment) > MAX_LINK_INERTIA:
                    raise URDFPhysicsError(f"URDF {origin}: {where} <inertia> {key}={inertia.get(key)} kg m^2, "
                                           f"outside the plausible range [-{MAX_LINK_INERTIA:g}, "
                                           f"{MAX_LINK_INERTIA:g}] kg m^2 of a robot link; expected an inertia "
                                           "in kg m^2")
        for kind in ("visual", "collision"):
            for element in link.findall(kind):
                _origin_numbers(element, f"{where} <{kind}>", origin)
                _geometry_numbers(element, f"{where} <{kind}>", origin)
    for material in root.iter("material"):
        color = material.find("color")
        if color is not None:
            _numbers(color, "rgba", 4, f"material {material.get('name')!r} <color>", origin, default="1 1 1 1")
    for joint in root.findall("joint"):
        where = f"joint {joint.get('name')!r}"
        for key in ("name", "type"):
            if joint.get(key) is None:
                raise URDFStructureError(f"URDF {origin}: a <joint> ({where}) has no {key!r} attribute; expected "
                                         f"<joint name=\"...\" type=\"...\">")
        for role in ("parent", "child"):
            end = joint.find(role)
            if end is None or end.get("link") is None:
                raise URDFStructureError(f"URDF {origin}: {where} has no <{role} link=\"...\"/>; expected the name "
                                         "of a link")
        _origin_numbers(joint, where, origin)
        axis = joint.find("axis")
        if axis is not None:
            _numbers(axis, "xyz", 3, f"{where} <axis>", origin, default="1 0 0")
        limit = joint.find("limit")
        if limit is not None:
            for key in ("lower", "upper"):
                _numbers(limit, key, 1, f"{where} <limit>", origin, default="0")
            for key in ("effort", "velocity"):
                if _numbers(limit, key, 1, f"{where} <limit>", origin, default="0")[0] < 0:
                    raise URDFPhysicsError(f"URDF {origin}: {where} <limit> {key}={limit.get(key)!r}, expected a "
                                           f"non-negative {key} limit")
        dynamics = joint.find("dynamics")
        if dynamics is not None:
            for key in ("damping", "friction"):
                if _numbers(dynamics, key, 1, f"{where} <dynamics>", origin, default="0")[0] < 0:
                    raise URDFPhysicsError(f"URDF {origin}: {where} <dynamics> {key}={dynamics.get(key)!r}, "
                                           f"expected a non-negative {key}")
        mimic = joint.find("mimic")
        if mimic is not None:
            _numbers(mimic, "multiplier", 1, f"{where} <mimic>", origin, default="1")
            _numbers(mimic, "offset", 1, f"{where} <mimic>", origin, default="0")


def _geometry_numbers(parent: ET.Element, where: str, origin: str) -> None:
    """Shape sizes [m] must be finite and non-negative; a mesh needs a file name."""
    geometry = parent.find("geometry")
    if geometry is None:
        raise URDFStructureError(f"URDF {origin}: {where} has no <geometry>; expected a box, cylinder, sphere or mesh")
    for shape, keys in (("box", (("size", 3),)), ("cylinder", (("radius", 1), ("length", 1))),
                        ("sphere", (("radius", 1),))):
        for element in geometry.findall(shape):
            for key, count in keys:
                if min(_numbers(element, key, count, f"{where} <{shape}>", origin)) < 0:
                    raise URDFPhysicsError(f"URDF {origin}: {where} <{shape}> {key}={element.get(key)!r}, expected "
                                           "non-negative sizes [m]")
    for mesh in geometry.findall("mesh"):
        if not mesh.get("filename"):
            raise URDFStructureError(f"URDF {origin}: {where} <mesh> has no 'filename'; expected a mesh file name")
        if mesh.get("scale") is not None:
            _numbers(mesh, "scale", 3, f"{where} <mesh>", origin)


def _origin_numbers(parent: ET.Element, where: str, origin: str) -> None:
    element = parent.find("origin")
    if element is not None:
        _numbers(element, "xyz", 3, f"{where} <origin>", origin, default="0 0 0")
        _numbers(element, "rpy", 3, f"{where} <origin>", origin, default="0 0 0")


def _numbers(element: ET.Element, key: str, count: int, where: str, origin: str,
             default: str | None = None) -> list[float]:
    text = element.get(key, default)
    if text is None:
        raise URDFStructureError(f"URDF {origin}: {where} has no {key!r} attribute; expected "
                                 f"{'a number' if count == 1 else f'{count} numbers'}")
    expected = "a finite number" if count == 1 else f"{count} finite numbers separated by spaces"
    try:
        values = [float(token) for token in text.split()]
    except ValueError:
        values = []
    if len(values) != count or not all(math.isfinite(v) for v in values):
        raise URDFParseError(f"URDF {origin}: {where} {key}={echo(text)}, expected {expected}")
    return values


# --------------------------------------------------------------------------------------- links and joints
def _parse_yourdfpy(xml: str, origin: str) -> Any:
    import yourdfpy

    try:
        body = _XML_DECLARATION.sub("", xml, count=1)  # already decoded; lxml would re-read version and encoding
        urdf = yourdfpy.URDF.load(io.BytesIO(body.encode("utf-8")), build_scene_graph=False, load_meshes=False,
                                  build_collision_scene_graph=False, load_collision_meshes=False)
    except Exception as exc:  # yourdfpy raises anything from AttributeError to lxml errors on odd input
        raise URDFParseError(f"URDF {origin}: yourdfpy could not parse it ({type(exc).__name__}: {exc})") from exc
    return urdf.robot


def _check_links(robot: Any, origin: str) -> dict[str, Any]:
    links: dict[str, Any] = {}
    for link in robot.links:
        if not link.name:
            raise URDFStructureError(f"URDF {origin}: a <link> has no name; expected a unique name")
        if link.name in links:
            raise URDFStructureError(f"URDF {origin}: link name {link.name!r} is used twice; expected unique names")
        links[link.name] = link
    if not links:
        raise URDFStructureError(f"URDF {origin}: no <link>; expected at least one link")
    return links


def _check_moving_inertias(robot: Any, links: dict[str, Any], root: str, origin: str) -> None:
    """Inertia tensors of the links that move; those welded to the root never enter the dynamics."""
    welded, stack = {root}, [root]
    while stack:
        parent = stack.pop()
        for joint in robot.joints:
            if joint.parent == parent and joint.type == "fixed" and joint.child not in welded:
                welded.add(joint.child)
                stack.append(joint.child)
    for name, link in links.items():
        if name not in welded and link.inertial is not None and link.inertial.inertia is not None:
            _check_inertia(name, np.asarray(link.inertial.inertia, float), origin)


def _check_inertia(name: str, inertia: np.ndarray, origin: str) -> None:
    where = f"URDF {origin}: link {name!r}"
    principal = np.linalg.eigvalsh(inertia)
    scale = max(float(np.abs(principal).max()), _ABSOLUTE_INERTIA)
    if principal.min() < -_TOLERANCE * scale:
        raise URDFPhysicsError(f"{where} has an inertia tensor with principal moments {_g(principal)} kg m^2; "
                               "expected a positive semi-definite tensor (no negative moment); fix the URDF, or pass "
                               "allow_unphysical_inertia=True (pinsmc inspect --allow-unphysical-inertia) to accept it")
    a, b, c = sorted(principal)
    if c > (a + b) + _TOLERANCE * c + _ABSOLUTE_INERTIA:
        raise URDFPhysicsError(f"{where} has principal moments {_g(principal)} kg m^2 that violate the triangle "
                               f"inequality ({c:.4g} > {a:.4g} + {b:.4g}); expected each moment at most the sum "
                               "of the other two (a physical rigid body); fix the URDF, or pass "
                               "allow_unphysical_inertia=True (pinsmc inspect --allow-unphysical-inertia) to accept it")


def _check_joints(robot: Any, links: dict[str, Any], origin: str) -> dict[str, Any]:
    joints: dict[str, Any] = {}
    for joint in robot.joints:
        where = f"URDF {origin}: joint {joint.name!r}"
        if not joint.name:
            raise URDFStructureError(f"URDF {origin}: a <joint> has no name; expected a unique name")
        if joint.name in joints:
            raise URDFStructureError(f"URDF {origin}: joint name {joint.name!r} is used twice; expected unique names")
        joints[joint.name] = joint
        if joint.type not in JOINT_TYPES:
            raise URDFStructureError(f"{where} has type {joint.type!r}; expected one of {', '.join(JOINT_TYPES)}")
        for role in ("parent", "child"):
            link = getattr(joint, role)
            if link is None:
                raise URDFStructureError(f"{where} has no <{role} link=\"...\"/>; expected the name of a link")
            if link not in links:
                raise URDFStructureError(f"{where} names {role} link {link!r}, which is not defined; expected one "
                                         f"of the links: {_names(links)}")
        if joint.parent == joint.child:
            raise URDFStructureError(f"{where} has link {joint.parent!r} as both parent and child; expected two "
                                     "different links")
        if joint.type in _MOVING_1DOF + ("planar",):
            norm = float(np.linalg.norm(joint.axis))
            if not norm > 1e-12:
                raise URDFPhysicsError(f"{where} has axis {np.asarray(joint.axis).tolist()} of length {norm:.3g}; "
                                       "expected a non-zero axis")
        if joint.type in _LIMITED:
            if joint.limit is None:
                raise URDFStructureError(f"{where} is {joint.type} but has no <limit>; expected <limit lower=... "
                                         "upper=... effort=... velocity=.../> (or type continuous)")
            lower, upper = float(joint.limit.lower or 0.0), float(joint.limit.upper or 0.0)
            if lower > upper:
                raise URDFPhysicsError(f"{where} has lower limit {lower:g} above upper limit {upper:g}; expected "
                                       "lower <= upper")
    return joints


def _check_tree(robot: Any, links: dict[str, Any], origin: str) -> str:
    """One root link, every other link the child of exactly one joint, all reachable: a tree, not a loop."""
    parent_joint: dict[str, str] = {}
    for joint in robot.joints:
        if joint.child in parent_joint:
            raise URDFStructureError(
                f"URDF {origin}: link {joint.child!r} is the child of joints {parent_joint[joint.child]!r} and "
                f"{joint.name!r}: a kinematic loop; expected a tree (each link the child of one joint; close loops "
                "are not supported)")
        parent_joint[joint.child] = joint.name
    roots = [name for name in links if name not in parent_joint]
    if not roots:
        raise URDFStructureError(f"URDF {origin}: every link is the child of a joint: a kinematic loop; expected "
                                 "one root link that no joint moves")
    if len(roots) > 1:
        raise URDFStructureError(f"URDF {origin}: links {_names(roots)} are not connected to each other (several "
                                 "roots); expected one root link, every other link attached by a joint")
    children: dict[str, list[str]] = {}
    for joint in robot.joints:
        children.setdefault(joint.parent, []).append(joint.child)
    reached, stack = {roots[0]}, [roots[0]]
    while stack:
        for child in children.get(stack.pop(), ()):
            if child not in reached:
                reached.add(child)
                stack.append(child)
    loop = [name for name in links if name not in reached]
    if loop:
        raise URDFStructureError(f"URDF {origin}: links {_names(loop)} form a kinematic loop detached from root "
                                 f"{roots[0]!r}; expected a tree")
    return str(roots[0])


def _check_mimics(robot: Any, joints: dict[str, Any], origin: str) -> None:
    for joint in robot.joints:
        if joint.mimic is None or joint.type == "fixed":  # a fixed joint's <mimic> is void (urdfdom ignores it)
            continue
        where = f"URDF {origin}: joint {joint.name!r} mimics {joint.mimic.joint!r}"
        if joint.type not in _MOVING_1DOF:
            raise URDFStructureError(f"{where} but is {joint.type}; expected a revolute, continuous or prismatic "
                                     "joint to mimic another")
        leader = joints.get(joint.mimic.joint)
        if leader is None or leader is joint:
            raise URDFStructureError(f"{where}, which is {'itself' if leader is joint else 'not defined'}; "
                                     f"expected another joint of {_names(joints)}")
        if leader.type not in _MOVING_1DOF:
            raise URDFStructureError(f"{where}, a {leader.type} joint; expected a revolute, continuous or "
                                     "prismatic joint to follow")
        if leader.mimic is not None and leader.type != "fixed":
            raise URDFStructureError(f"{where}, which itself mimics {leader.mimic.joint!r}; expected the mimicked "
                                     "joint to be independent (chains of mimic joints are not modelled)")
        if (joint.type == "continuous") != (leader.type == "continuous"):
            raise URDFStructureError(f"{where}: a {joint.type} joint cannot follow a {leader.type} one (their "
                                     "configurations differ: a continuous joint is stored as cos, sin); expected "
                                     "both continuous or neither")


# --------------------------------------------------------------------------------------- the built model
def check_dynamics(model: pin.Model, origin: str) -> None:
    """Refuse a model with nothing to control, or whose mass matrix is not finite and positive definite.

    M is checked at the neutral configuration and at one seeded random configuration within the limits.
    """
    if model.nv == 0:
        raise URDFStructureError(f"URDF {origin}: the robot has no degree of freedom to control (nv = 0): every "
                                 "joint is fixed (or locked); expected at least one revolute, continuous or "
                                 "prismatic joint")
    data = model.createData()
    lower, upper = position_limits(model)
    lower, upper = np.where(np.isfinite(lower), lower, -np.pi), np.where(np.isfinite(upper), upper, np.pi)
    sample = np.random.default_rng(0).uniform(np.minimum(lower, upper), np.maximum(lower, upper))
    if model.nq != model.nv:
        sample = pin.integrate(model, pin.neutral(model), np.random.default_rng(0).uniform(-np.pi, np.pi, model.nv))
    for q in (pin.neutral(model), sample):
        mass = symmetric_mass_matrix(model, data, q)
        if not np.all(np.isfinite(mass)):
            bad = _joint_names_of(model, np.flatnonzero(~np.isfinite(mass).all(axis=0)))
            raise URDFPhysicsError(f"URDF {origin}: the mass matrix is not finite at q={np.round(q, 4).tolist()} "
                                   f"(joints {bad}): masses, inertias or lengths too large; expected values whose "
                                   "products stay within double precision")
        try:
            np.linalg.cholesky(mass)
        except np.linalg.LinAlgError:
            raise URDFPhysicsError(_singular_message(model, mass, q, origin)) from None


def _singular_message(model: pin.Model, mass: np.ndarray, q: np.ndarray, origin: str) -> str:
    subtree = np.zeros(model.njoints)
    for i in range(model.njoints - 1, 0, -1):
        subtree[i] += model.inertias[i].mass
        subtree[model.parents[i]] += subtree[i]
    light = [str(model.names[i]) for i in range(1, model.njoints)
             if model.joints[i].nv > 0 and subtree[i] <= 0.0
             and np.all(model.armature[model.joints[i].idx_v:model.joints[i].idx_v + model.joints[i].nv] <= 0.0)]
    hint = " or an [armature] entry (rotor inertia) in the side file"
    if light:
        return (f"URDF {origin}: joint(s) {light} move a subtree with zero mass and no rotor inertia (singular mass "
                f"matrix); expected mass on the links they move{hint}, or lock them with lock_joints")
    smallest = float(np.linalg.eigvalsh(mass).min())
    return (f"URDF {origin}: the mass matrix is not positive definite at q={np.round(q, 4).tolist()} (smallest "
            f"eigenvalue {smallest:.3g}): some joint moves no inertia about its axis (e.g. a point mass on the axis); "
            f"expected inertia about every joint axis{hint}")


def _joint_names_of(model: pin.Model, velocity_indices: Iterable[int]) -> list[str]:
    wanted = set(int(i) for i in velocity_indices)
    return [str(model.names[j]) for j in range(1, model.njoints)
            if model.joints[j].nv > 0 and model.joints[j].idx_v in wanted]


def _names(items: Iterable[str]) -> str:
    names = sorted(items)
    shown = ", ".join(repr(n) for n in names[:12])
    return shown + (f" (and {len(names) - 12} more)" if len(names) > 12 else "")


def _g(values: np.ndarray) -> str:
    return "[" + ", ".join(f"{v:.4g}" for v in values) + "]"
