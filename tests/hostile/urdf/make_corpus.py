"""Regenerate the hostile URDF corpus and its manifest from the shipped arms (run from the repository root).

Each case is a small edit of robots/two_link.urdf or robots/three_link.urdf (or a hand-written file) with the
error class pinsmc must raise and a fragment of its message; "ok" cases are odd but valid and must load.
"""

from __future__ import annotations

from pathlib import Path

HERE = Path(__file__).parent
ROBOTS = HERE.parents[2] / "robots"
TWO = (ROBOTS / "two_link.urdf").read_text()
THREE = (ROBOTS / "three_link.urdf").read_text()
SHOULDER_LIMIT = '<limit lower="-6.2832" upper="6.2832" effort="50" velocity="20"/>'
J3_LIMIT = '<limit lower="-6.2832" upper="6.2832" effort="150" velocity="10"/>'
J2_LIMIT = '<limit lower="-6.2832" upper="6.2832" effort="300" velocity="10"/>'
ROD = 'ixx="0.0001" ixy="0" ixz="0" iyy="0.16666666666666666" iyz="0" izz="0.16666666666666666"'
ONE = """<robot name="one"><link name="base"/>
<joint name="j1" type="{type}"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
<limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
<link name="l1"><inertial><origin xyz="{com}"/><mass value="1"/>
<inertia ixx="{i}" iyy="{i}" izz="{i}" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>
"""


def edit(text: str, *pairs: tuple[str, str], count: int = 1) -> str:
    """``text`` with each (old, new) replaced ``count`` times; fails loudly when ``old`` is absent."""
    for old, new in pairs:
        assert old in text, old
        text = text.replace(old, new, count)
    return text


def cases() -> list[tuple]:
    """(file name, content, expected error class or "ok", message fragment[, the robot's dof_names])."""
    mass1 = '<mass value="0.5"/>'
    return [
        # --- numbers urdfdom reads leniently
        ("nan_mass", edit(TWO, (mass1, '<mass value="nan"/>')), "URDFParseError",
         "link 'link1' <mass> value='nan', expected a finite number"),
        ("text_mass", edit(TWO, (mass1, '<mass value="heavy"/>')), "URDFParseError", "value='heavy'"),
        ("inf_mass", edit(TWO, (mass1, '<mass value="inf"/>')), "URDFParseError", "value='inf', expected a finite"),
        ("negative_mass", edit(TWO, (mass1, '<mass value="-0.5"/>')), "URDFPhysicsError",
         "link 'link1' has mass -0.5 kg, expected a non-negative mass"),
        ("empty_mass", edit(TWO, (mass1, '<mass value=""/>')), "URDFParseError", "value='', expected a finite"),
        ("mass_without_value", edit(TWO, (mass1, '<mass/>')), "URDFStructureError",
         "<mass> has no 'value' attribute"),
        ("inertial_without_mass", edit(TWO, (mass1, '')), "URDFStructureError",
         "link 'link1' has <inertial> without <mass>"),
        ("nan_inertia", edit(THREE, ('iyy="0.16666666666666666"', 'iyy="nan"')), "URDFParseError",
         "link 'link1' <inertia> iyy='nan'"),
        ("text_inertia", edit(THREE, ('izz="0.16666666666666666"', 'izz="1/6"')), "URDFParseError", "izz='1/6'"),
        ("nan_origin", edit(TWO, ('<origin xyz="1.0 0 0" rpy="0 0 0"/>', '<origin xyz="1.0 0 0" rpy="0 nan 0"/>')),
         "URDFParseError", "joint 'elbow' <origin> rpy='0 nan 0', expected 3 finite numbers"),
        ("overflow_origin", edit(TWO, ('<origin xyz="1.0 0 0" rpy="0 0 0"/>', '<origin xyz="1e400 0 0"/>')),
         "URDFParseError", "xyz='1e400 0 0'"),
        ("two_number_origin", edit(TWO, ('<origin xyz="0.8 0 0"/><mass', '<origin xyz="0.8 0"/><mass')),
         "URDFParseError", "link 'link2' <inertial> <origin> xyz='0.8 0', expected 3 finite numbers"),
        ("comma_axis", edit(TWO, ('<axis xyz="0 -1 0"/>', '<axis xyz="0,-1,0"/>')), "URDFParseError",
         "joint 'shoulder' <axis> xyz='0,-1,0'"),
        ("nan_axis", edit(TWO, ('<axis xyz="0 -1 0"/>', '<axis xyz="0 nan 0"/>')), "URDFParseError", "nan"),
        ("text_limit", edit(TWO, (SHOULDER_LIMIT, SHOULDER_LIMIT.replace('upper="6.2832"', 'upper="pi"'))),
         "URDFParseError", "joint 'shoulder' <limit> upper='pi', expected a finite number"),
        ("nan_effort", edit(TWO, (SHOULDER_LIMIT, SHOULDER_LIMIT.replace('effort="50"', 'effort="NaN"'))),
         "URDFParseError", "effort='NaN'"),
        ("text_mimic_multiplier", edit(THREE, (J3_LIMIT, J3_LIMIT + '<mimic joint="joint2" multiplier="two"/>')),
         "URDFParseError", "joint 'joint3' <mimic> multiplier='two'"),
        # --- physics
        ("zero_mass_subtree", edit(THREE, ('<mass value="2.0"/>\n      <inertia ' + ROD + '/></inertial>\n    '
                                           '<visual><origin xyz="0.5 0 0" rpy="0 1.5707963 0"/><geometry><cylinder '
                                           'radius="0.03"',
                                           '<mass value="0"/>\n      <inertia ixx="0" ixy="0" ixz="0" iyy="0" '
                                           'iyz="0" izz="0"/></inertial>\n    <visual><origin xyz="0.5 0 0" '
                                           'rpy="0 1.5707963 0"/><geometry><cylinder radius="0.03"')),
         "URDFPhysicsError", "joint(s) ['joint3'] move a subtree with zero mass and no rotor inertia"),
        ("all_massless", edit(TWO, (mass1, '<mass value="0"/>'), ('<mass value="1.5"/>', '<mass value="0"/>')),
         "URDFPhysicsError", "joint(s) ['shoulder', 'elbow'] move a subtree with zero mass"),
        ("point_mass_on_axis", ONE.format(type="revolute", com="0 0 0.3", i="0"), "URDFPhysicsError",
         "the mass matrix is not positive definite"),
        ("negative_inertia", edit(THREE, ('ixx="0.0001"', 'ixx="-0.1"')), "URDFPhysicsError",
         "link 'link1' has an inertia tensor with principal moments [-0.1, 0.1667, 0.1667]"),
        ("indefinite_products", edit(THREE, ('ixy="0"', 'ixy="0.5"')), "URDFPhysicsError",
         "expected a positive semi-definite tensor"),
        ("triangle_inequality", edit(THREE, (ROD, ROD.replace('izz="0.16666666666666666"', 'izz="1.0"'))),
         "URDFPhysicsError", "violate the triangle inequality (1 > 0.0001 + 0.1667)"),
        ("planar_izz_only", ONE.format(type="revolute", com="0.5 0 0", i="0").replace('izz="0"', 'izz="0.1"'),
         "URDFPhysicsError", "link 'l1' has principal moments [0, 0, 0.1] kg m^2 that violate the triangle"),
        ("zero_axis", edit(TWO, ('<axis xyz="0 -1 0"/>', '<axis xyz="0 0 0"/>')), "URDFPhysicsError",
         "joint 'shoulder' has axis [0.0, 0.0, 0.0] of length 0; expected a non-zero axis"),
        ("inverted_limits", edit(TWO, (SHOULDER_LIMIT, SHOULDER_LIMIT.replace('lower="-6.2832" upper="6.2832"',
                                                                               'lower="1" upper="-1"'))),
         "URDFPhysicsError", "joint 'shoulder' has lower limit 1 above upper limit -1; expected lower <= upper"),
        ("negative_effort", edit(TWO, (SHOULDER_LIMIT, SHOULDER_LIMIT.replace('effort="50"', 'effort="-50"'))),
         "URDFPhysicsError", "joint 'shoulder' <limit> effort='-50', expected a non-negative effort limit"),
        ("negative_velocity", edit(TWO, (SHOULDER_LIMIT, SHOULDER_LIMIT.replace('velocity="20"', 'velocity="-1"'))),
         "URDFPhysicsError", "velocity='-1', expected a non-negative velocity limit"),
        ("negative_damping", edit(TWO, (SHOULDER_LIMIT, SHOULDER_LIMIT + '<dynamics damping="-1"/>')),
         "URDFPhysicsError", "joint 'shoulder' <dynamics> damping='-1', expected a non-negative damping"),
        ("huge_values", edit(TWO, ('<origin xyz="1.0 0 0"/><mass', '<origin xyz="1e200 0 0"/><mass')),
         "URDFPhysicsError", "the mass matrix is not finite"),
        ("huge_mass", edit(TWO, (mass1, '<mass value="1e308"/>')), "URDFPhysicsError",
         "link 'link1' has mass 1e308 kg, outside the plausible range [0, 100000] kg of a robot link"),
        ("huge_inertia", edit(TWO, ('<mass value="1.5"/>\n      <inertia ixx="0"', '<mass value="1.5"/>\n      '
                                                                                  '<inertia ixx="1e308"')),
         "URDFPhysicsError", "link 'link2' <inertia> ixx=1e308 kg m^2, outside the plausible range"),
        # --- structure
        ("missing_limit", edit(TWO, (SHOULDER_LIMIT, '')), "URDFStructureError",
         "joint 'shoulder' is revolute but has no <limit>"),
        ("unknown_joint_type", edit(TWO, ('type="revolute"', 'type="hinge"')), "URDFStructureError",
         "joint 'shoulder' has type 'hinge'; expected one of revolute, continuous, prismatic, fixed"),
        ("missing_parent_link", edit(TWO, ('<parent link="link1"/>', '<parent link="ghost"/>')),
         "URDFStructureError", "joint 'elbow' names parent link 'ghost', which is not defined"),
        ("missing_child_link", edit(TWO, ('<child link="tool"/>', '<child link="gripper"/>')),
         "URDFStructureError", "joint 'tool_joint' names child link 'gripper', which is not defined"),
        ("no_parent_element", edit(TWO, ('<parent link="link1"/>', '')), "URDFStructureError",
         "joint 'elbow' has no <parent link"),
        ("joint_on_itself", edit(TWO, ('<child link="link2"/>', '<child link="link1"/>')), "URDFStructureError",
         "joint 'elbow' has link 'link1' as both parent and child"),
        ("two_parents_loop", edit(THREE, ('</robot>', '<joint name="closing" type="revolute"><parent link="base"/>'
                                          '<child link="link3"/><axis xyz="0 1 0"/>' + J3_LIMIT + '</joint></robot>')),
         "URDFStructureError", "link 'link3' is the child of joints 'joint3' and 'closing': a kinematic loop"),
        ("rootless_loop", """<robot name="ring">
<link name="a"><inertial><mass value="1"/>
<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
<link name="b"><inertial><mass value="1"/>
<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="ab" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
<joint name="ba" type="continuous"><parent link="b"/><child link="a"/><axis xyz="0 0 1"/></joint></robot>
""", "URDFStructureError", "every link is the child of a joint: a kinematic loop"),
        ("detached_link", edit(TWO, ('</robot>', '<link name="spare"/></robot>')), "URDFStructureError",
         "links 'base', 'spare' are not connected to each other"),
        ("duplicate_link", edit(TWO, ('</robot>', '<link name="link1"/></robot>')), "URDFStructureError",
         "link name 'link1' is used twice"),
        ("duplicate_joint", edit(THREE, ('name="joint3"', 'name="joint2"')), "URDFStructureError",
         "joint name 'joint2' is used twice"),
        ("nothing_to_control", edit(TWO, ('type="revolute"', 'type="fixed"'), count=2), "URDFStructureError",
         "the robot has no degree of freedom to control (nv = 0)"),
        ("floating_root", edit(TWO, ('<link name="base">', '<link name="world"/><joint name="float" '
                                     'type="floating"><parent link="world"/><child link="base"/></joint>'
                                     '<link name="base">')),
         "FloatingBaseError", "root joint(s) ['float'] are floating"),
        ("no_links", '<robot name="empty"/>\n', "URDFStructureError", "no <link>; expected at least one link"),
        ("box_without_size", edit(TWO, ('<box size="0.12 0.12 0.12"/>', '<box/>')), "URDFStructureError",
         "link 'base' <visual> <box> has no 'size' attribute; expected 3 numbers"),
        ("negative_radius", edit(TWO, ('<sphere radius="0.06"/>', '<sphere radius="-0.06"/>')), "URDFPhysicsError",
         "link 'link1' <visual> <sphere> radius='-0.06', expected non-negative sizes [m]"),
        ("visual_without_geometry", edit(TWO, ('<geometry><box size="0.12 0.12 0.12"/></geometry>', '')),
         "URDFStructureError", "link 'base' <visual> has no <geometry>"),
        ("inertial_without_inertia", edit(TWO, ('<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>', '')),
         "URDFStructureError", "link 'link1' has <inertial> without <inertia>"),
        ("inertia_without_ixx", edit(TWO, ('<inertia ixx="0" ', '<inertia ')), "URDFStructureError",
         "link 'link1' <inertia> has no 'ixx' attribute"),
        ("bad_color", edit(TWO, ('rgba="0.6 0.6 0.65 1"', 'rgba="grey"')), "URDFParseError",
         "material 'steel' <color> rgba='grey', expected 4 finite numbers"),
        ("limit_without_effort", edit(TWO, (SHOULDER_LIMIT, '<limit lower="-1" upper="1" velocity="2"/>')),
         "URDFParseError", "Pinocchio could not build a model: joint [shoulder]: limit has no effort"),
        ("mesh_scale_one_number", edit(TWO, ('<box size="0.12 0.12 0.12"/>', '<mesh filename="base.stl" scale="2"/>')),
         "URDFParseError", "link 'base' <visual> <mesh> scale='2', expected 3 finite numbers"),
        # --- mimic joints that cannot be modelled
        ("mimic_unknown_joint", edit(THREE, (J3_LIMIT, J3_LIMIT + '<mimic joint="ghost"/>')), "URDFStructureError",
         "joint 'joint3' mimics 'ghost', which is not defined"),
        ("mimic_itself", edit(THREE, (J3_LIMIT, J3_LIMIT + '<mimic joint="joint3"/>')), "URDFStructureError",
         "joint 'joint3' mimics 'joint3', which is itself"),
        ("mimic_chain", edit(THREE, (J3_LIMIT, J3_LIMIT + '<mimic joint="joint2"/>'),
                             (J2_LIMIT, J2_LIMIT + '<mimic joint="joint1"/>')),
         "URDFStructureError", "joint 'joint3' mimics 'joint2', which itself mimics 'joint1'"),
        ("mimic_before_its_joint", edit(THREE, (J2_LIMIT, J2_LIMIT + '<mimic joint="joint3"/>')),
         "URDFStructureError", "mimic joint(s) 'joint2' (mimics 'joint3') come before the joint they mimic"),
        ("mimic_continuous_of_revolute", edit(THREE, ('name="joint3" type="revolute"', 'name="joint3" '
                                                      'type="continuous"'), (J3_LIMIT, '<mimic joint="joint2"/>')),
         "URDFStructureError", "a continuous joint cannot follow a revolute one"),
        # --- text and XML
        ("malformed_xml", TWO.replace("</robot>", ""), "URDFParseError", "malformed XML (no element found"),
        ("truncated", TWO[: len(TWO) // 2], "URDFParseError", "malformed XML"),
        ("empty_file", "", "URDFParseError", "malformed XML"),
        ("not_a_robot", "<sdf version='1.6'><model name='x'/></sdf>\n", "URDFParseError",
         "root element is <sdf>, expected <robot>"),
        ("random_bytes", bytes(range(128, 256)) * 4, "URDFParseError", "byte 0x80 at offset 0 (line 1) is not UTF-8"),
        ("latin1_comment", TWO.replace("Feng, Yu", "Feng, Yü").encode("latin-1"), "URDFParseError",
         "is not UTF-8; expected a UTF-8 text file"),
        ("nul_byte", TWO.replace('<link name="tool"/>', '<link name="to\x00ol"/>'), "URDFParseError",
         "contains a NUL character"),
        ("external_entity", '<?xml version="1.0"?>\n<!DOCTYPE robot [<!ENTITY secret SYSTEM "file:///etc/hostname">]>\n'
         '<robot name="&secret;"><link name="a"/></robot>\n', "URDFParseError", "reference to external entity"),
        ("entity_expansion_bomb", '<?xml version="1.0"?>\n<!DOCTYPE robot [<!ENTITY a "aaaaaaaaaa">'
         + "".join(f'<!ENTITY {chr(98 + i)} "' + f"&{chr(97 + i)};" * 10 + '">' for i in range(8))
         + ']>\n<robot name="&i;"><link name="x"/></robot>\n', "URDFParseError",
         "limit on input amplification factor"),
        # --- odd but valid: these load, with a valid model
        ("ok_mimic", edit(THREE, (J3_LIMIT, J3_LIMIT + '<mimic joint="joint2" multiplier="2" offset="0.1"/>')),
         "ok", "joint3 = 2 * joint2 + 0.1"),
        ("ok_continuous", edit(TWO, ('type="revolute"', 'type="continuous"'), count=2), "ok", ""),
        ("ok_prismatic", edit(TWO, ('name="elbow" type="revolute"', 'name="elbow" type="prismatic"')), "ok", ""),
        ("ok_unnormalized_axis", edit(TWO, ('<axis xyz="0 -1 0"/>', '<axis xyz="0 -5 0"/>')), "ok", ""),
        ("ok_zero_range_limit", edit(TWO, (SHOULDER_LIMIT, SHOULDER_LIMIT.replace('lower="-6.2832" upper="6.2832"',
                                                                                  'lower="0.5" upper="0.5"'))),
         "ok", ""),
        ("ok_mass_on_fixed_child", edit(TWO, ('<mass value="1.5"/>', '<mass value="0"/>'),
                                        ('<link name="tool"/>', '<link name="tool"><inertial><mass value="1.5"/>'
                                         '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>'
                                         '</inertial></link>')), "ok", ""),
        ("ok_fixed_joint_mimic", edit(TWO, ('<origin xyz="0.8 0 0"/>\n  </joint>',
                                            '<origin xyz="0.8 0 0"/><mimic joint="elbow"/>\n  </joint>')), "ok", ""),
        ("ok_utf8_names_and_bom", "\ufeff" + TWO.replace('"shoulder"', '"épaule"'), "ok", ""),
        # --- joints of several degrees of freedom in the middle of the chain: one label per coordinate
        ("ok_floating_mid_chain", edit(THREE, ('<joint name="joint2" type="revolute">',
                                               '<joint name="joint2" type="floating">')), "ok", "",
         ["joint1", "joint2:x", "joint2:y", "joint2:z", "joint2:rx", "joint2:ry", "joint2:rz", "joint3"]),
        ("ok_planar_mid_chain", edit(THREE, ('<joint name="joint2" type="revolute">',
                                             '<joint name="joint2" type="planar">')), "ok", "",
         ["joint1", "joint2:x", "joint2:y", "joint2:theta", "joint3"]),
        # --- xacro: a file still to expand is refused by name (urdfdom would skip its macros silently)
        ("xacro_macro_call", edit(TWO, ('<robot name="two_link">',
                                        '<robot name="two_link" xmlns:xacro="http://www.ros.org/wiki/xacro">'),
                                  ('<link name="tool"/>', '<link name="tool"/>\n  <xacro:gripper parent="tool"/>')),
         "URDFParseError", "unexpanded xacro (the element <xacro:gripper>): this is a xacro file, not a URDF"),
        ("xacro_without_namespace", edit(TWO, ('<link name="tool"/>',
                                               '<link name="tool"/>\n  <xacro:include filename="gripper.xacro"/>')),
         "URDFParseError", "unexpanded xacro (the element <xacro:include> at line"),
        ("xacro_expression", edit(TWO, (mass1, '<mass value="${link_mass}"/>')), "URDFParseError",
         "unexpanded xacro (<mass value=...> holds '${link_mass}')"),
        ("ok_xacro_namespace_only", edit(TWO, ('<robot name="two_link">',
                                               '<robot name="two_link" xmlns:xacro="http://www.ros.org/wiki/xacro">')),
         "ok", ""),
        ("arm.urdf.xacro", edit(TWO, ('<robot name="two_link">',
                                      '<robot name="two_link" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
                                      '  <xacro:property name="link_mass" value="0.5"/>'),
                                (mass1, '<mass value="${link_mass}"/>')), "URDFParseError",
         "arm.urdf.xacro' is a xacro file (macros that generate a URDF), not a URDF; expand it first"),
    ]


def toml_string(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def main() -> None:
    lines = ["# The hostile URDF corpus: file, the error class pinsmc raises (\"ok\": it loads) and a message",
             "# fragment. Regenerate with: python tests/hostile/urdf/make_corpus.py", ""]
    for name, content, error, fragment, *dof_names in cases():
        data = content if isinstance(content, bytes) else content.encode("utf-8")
        file = name if "." in name else f"{name}.urdf"
        (HERE / file).write_bytes(data)
        lines += ["[[case]]", f"file = {toml_string(file)}", f"error = {toml_string(error)}",
                  f"fragment = {toml_string(fragment)}"]
        if dof_names:
            lines.append(f"dof_names = [{', '.join(toml_string(n) for n in dof_names[0])}]")
        lines.append("")
    (HERE / "cases.toml").write_text("\n".join(lines))


if __name__ == "__main__":
    main()
