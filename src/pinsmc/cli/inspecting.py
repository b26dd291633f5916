"""``pinsmc list`` and ``pinsmc inspect``: what is available, and what a robot is made of."""

from __future__ import annotations

import argparse
from collections.abc import Mapping
from typing import Any

from pinsmc.cli.output import say, table


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Register ``list`` and ``inspect``."""
    listing = sub.add_parser("list", help="list shipped scenarios, controllers, robots, effects and references",
                             description="List what pinsmc knows by name: the scenarios shipped in the package, "
                             "the registered controllers with their parameters (default, unit), the robots "
                             "(shipped arms and example-robot-data, grouped: fixed-base arms usable as they are, "
                             "arms with a gripper, branched robots, quadrupeds, humanoids, other floating bases), "
                             "the plant effects and the reference trajectories, each with the keys of its scenario "
                             "table (key = default when optional). Printed on stdout (pipe it to grep).")
    listing.add_argument("what", nargs="?", default="all",
                         choices=["all", "scenarios", "controllers", "robots", "effects", "references"],
                         help="which list (default: all)")
    listing.set_defaults(handler=list_command)
    inspect = sub.add_parser("inspect", help="DOF, joints, limits, masses and sanity warnings of a robot",
                             description="Load ROBOT (a URDF path or a robot name) and print its degrees of "
                             "freedom, each joint's type (revolute, prismatic, continuous: an unbounded angle) and "
                             "limits [rad or m, rad/s, N m], the mass each joint carries [kg], rotor inertia "
                             "[kg m^2], total mass, gravity, and warnings such as zero or implausible inertia.")
    inspect.add_argument("robot", help="URDF path, shipped arm (two_link, three_link) or example-robot-data name")
    inspect.add_argument("--lock", nargs="*", default=[], metavar="JOINT",
                         help="joints to lock at the reference posture (e.g. the Panda's fingers)")
    inspect.add_argument("--package-dir", action="append", default=[], metavar="DIR",
                         help="folder searched for package:// meshes (repeatable)")
    inspect.add_argument("--allow-unphysical-inertia", action="store_true",
                         help="accept link inertias that break the triangle inequality (shown as warnings)")
    inspect.set_defaults(handler=inspect_command)


def list_command(args: argparse.Namespace) -> int:
    """Print the requested lists on stdout, one item a line under a ``name:`` heading."""
    from pinsmc.plant import EFFECTS
    from pinsmc.references import REFERENCES
    from pinsmc.scenarios import shipped_scenarios

    sections = {
        "scenarios": lambda: _items(shipped_scenarios()),
        "controllers": _controllers,
        "robots": _robots,
        "effects": lambda: _with_keys(EFFECTS),
        "references": lambda: _with_keys(REFERENCES),
    }
    first = True
    for name, show in sections.items():
        if args.what in ("all", name):
            if not first:
                say()
            say(f"{name}:")
            show()
            first = False
    return 0


def _items(names: list[str]) -> None:
    for name in names:
        say(f"  {name}")


def _with_keys(registry: Mapping[str, Any]) -> None:
    """Each name with the keys its scenario table takes (from the signature): ``name: key, key = default``."""
    import inspect

    for name in sorted(registry):
        factory = registry[name]
        target = factory.__init__ if isinstance(factory, type) else factory  # type: ignore[misc]
        keys = [p.name if p.default is p.empty else f"{p.name} = {_default(p.default)}"
                for p in inspect.signature(target).parameters.values()
                if p.name not in ("self", "robot") and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]
        say(f"  {name}: {', '.join(keys)}")


def _default(value: object) -> str:
    return repr(value) if isinstance(value, str) else "none" if value is None else str(value)


def _controllers() -> None:
    """Each controller with its parameters: default and unit (from its signature and docstring)."""
    from pinsmc.controllers import available
    from pinsmc.controllers.documentation import parameter_docs

    for name in available():
        say(f"  {name}")
        rows = [[f"    {d.name}", d.default, f"[{d.unit}]" if d.unit else ""] for d in parameter_docs(name)]
        if rows:
            table(["    parameter", "default", "unit"], rows)


def _robots() -> None:
    """The robots by group: which fixed-base arms run as they are, which need joints locked or a welded base."""
    from pinsmc.model.catalog import GROUPS, robot_catalog

    entries = robot_catalog()
    for group, title in GROUPS.items():
        members = [e for e in entries if e.group == group]
        if not members:
            continue
        say(f"  {title}:")
        for e in members:
            details = [e.origin] + ([f"{e.dof} DOF"] if e.dof is not None else [])
            if e.side_joints and group == "arm_with_gripper":
                details.append("lock: " + " ".join(e.side_joints))
            say(f"    {e.name} ({', '.join(details)})")


def inspect_command(args: argparse.Namespace) -> int:
    """Print the summary of one robot: a line on the whole, a table of joints, the warnings."""
    from pinsmc.model import load_robot
    from pinsmc.model.inspection import summarize

    robot = load_robot(args.robot, lock_joints=args.lock, package_dirs=args.package_dir,
                       allow_unphysical_inertia=args.allow_unphysical_inertia)
    summary = summarize(robot)
    base = f" (the moving links; the fixed base, {summary.fixed_mass:.4g} kg welded to the world, is left out)" \
        if summary.fixed_mass > 0 else ""
    say(f"robot {summary.name}: {summary.nv} DOF (nq = {summary.nq}), total mass {summary.total_mass:.4g} kg{base}, "
        f"gravity {list(summary.gravity)} m/s^2")
    rows = []
    for j in summary.joints:
        limits = ["continuous", "continuous"] if j.kind == "continuous" else [f"{j.lower:.4g}", f"{j.upper:.4g}"]
        rows.append([j.name, j.kind, *limits, f"{j.velocity_limit:.4g}", f"{j.effort_limit:.4g}",
                     f"{j.body_mass:.4g}", f"{j.armature:.3g}", f"{max(j.principal_inertia):.4g}"])
    table(["joint", "type", "lower [rad|m]", "upper [rad|m]", "velocity [rad/s]", "effort [N m]", "mass [kg]",
           "rotor [kg m^2]", "max inertia [kg m^2]"], rows, right=[False, False, *([True] * 7)])
    for relation in summary.mimics:
        say(f"mimic joint (not a DOF): {relation}")
    for warning in summary.warnings:
        say(f"warning: {warning}")
    if not summary.warnings:
        say("no warnings")
    return 0
