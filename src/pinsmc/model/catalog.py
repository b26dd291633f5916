"""The robots pinsmc can load by name, grouped by what they need before a run (``pinsmc list robots``).

Fixed-base robots are sorted by their kinematic tree, built from the URDF (no meshes are read):

* ``arm``: one serial chain from the base; usable as it is.
* ``arm_with_gripper``: a serial chain of at least two joints ending in a few side joints (a gripper's
  fingers); usable as it is, or with the side joints locked (``--lock`` / ``robot.lock_joints``).
* ``branched``: the tree splits early (two arms, hands, mobile bases with wheels): lock the joints
  you do not control.

Floating-base robots are rejected unless their base is welded (``fix_base``); they are listed as
quadrupeds, humanoids and bipeds, and other floating bases, by example-robot-data name.
"""

from __future__ import annotations

from dataclasses import dataclass

GROUPS = {
    "arm": "fixed-base arms, usable as they are",
    "arm_with_gripper": "fixed-base arms ending in a gripper: usable as they are, or lock the gripper joints",
    "branched": "fixed base, branched (two arms, hands, mobile bases): lock the joints you do not control",
    "quadruped": "quadrupeds (floating base: fix_base welds it to the world)",
    "humanoid": "humanoids and bipeds (floating base: fix_base welds it to the world)",
    "floating": "other floating bases: aerial, underwater, mobile (fix_base welds it to the world)",
}
_QUADRUPEDS = {"a1", "anymal", "anymal_c", "anymal_kinova", "b1", "b1_z1", "go1", "go2", "hyq", "laikago",
               "quadruped", "solo8", "solo12"}
_HUMANOIDS = {"alexander", "bolt", "cassie", "g1", "g1_with_hands", "human", "icub", "icub_reduced", "romeo",
              "simple_humanoid", "simple_humanoid_classical", "talos", "talos_box", "talos_full", "talos_full_box",
              "talos_legs"}
_GRIPPER_JOINTS = 4
"""At most this many side joints after a serial chain make a gripper (Panda: two fingers)."""


@dataclass(frozen=True)
class CatalogEntry:
    """A robot by name: its group (a key of :data:`GROUPS`), where it comes from, its DOF and the side joints."""

    name: str
    group: str
    origin: str
    dof: int | None = None
    side_joints: tuple[str, ...] = ()


def robot_catalog() -> list[CatalogEntry]:
    """Every shipped arm and example-robot-data robot, grouped (fixed-base ones are built to be sorted)."""
    from example_robot_data.robots_loader import ROBOTS

    from pinsmc.model.loading import shipped_robot_names

    entries = [_fixed_base(name, "shipped") for name in shipped_robot_names()]
    for name, loader in sorted(ROBOTS.items()):
        if not loader.urdf_filename:
            continue
        if loader.free_flyer:
            group = "quadruped" if name in _QUADRUPEDS else "humanoid" if name in _HUMANOIDS else "floating"
            entries.append(CatalogEntry(name, group, "example-robot-data"))
        else:
            entries.append(_fixed_base(name, "example-robot-data"))
    return entries


def _fixed_base(name: str, origin: str) -> CatalogEntry:
    from pinsmc.errors import PinsmcError
    from pinsmc.model.loading import load_robot

    try:
        model = load_robot(name, side_file=False).pin_model
    except PinsmcError:  # a URDF with a floating root joint
        return CatalogEntry(name, "floating", origin)
    children: dict[int, list[int]] = {}
    for joint in range(1, model.njoints):
        children.setdefault(int(model.parents[joint]), []).append(joint)
    chain, node = [], 0
    while len(children.get(node, [])) == 1:
        node = children[node][0]
        chain.append(node)
    side = tuple(str(model.names[j]) for j in range(1, model.njoints) if j not in chain)
    if not side:
        group = "arm"
    elif len(chain) >= 2 and len(side) <= _GRIPPER_JOINTS:
        group = "arm_with_gripper"
    else:
        group = "branched"
    return CatalogEntry(name, group, origin, int(model.nv), side)
