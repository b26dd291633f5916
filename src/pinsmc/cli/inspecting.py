"""``pinsmc list`` and ``pinsmc inspect``: what is available, and what a robot is made of."""

from __future__ import annotations

import argparse

from pinsmc.cli.output import say


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Register ``list`` and ``inspect``."""
    listing = sub.add_parser("list", help="list shipped scenarios, controllers, robots, effects and references",
                             description="List what pinsmc knows by name: the scenarios shipped in the package, "
                             "the registered controllers with their parameters, the robots (shipped arms and "
                             "example-robot-data), the plant effects and the reference trajectories.")
    listing.add_argument("what", nargs="?", default="all",
                         choices=["all", "scenarios", "controllers", "robots", "effects", "references"],
                         help="which list (default: all)")
    listing.set_defaults(handler=list_command)
    inspect = sub.add_parser("inspect", help="DOF, joints, limits, masses and sanity warnings of a robot",
                             description="Load ROBOT (a URDF path or a robot name) and print its degrees of "
                             "freedom, joint limits [rad, rad/s, N m], the mass each joint carries [kg], rotor "
                             "inertia [kg m^2], total mass, gravity, and warnings such as zero or implausible "
                             "inertia.")
    inspect.add_argument("robot", help="URDF path, shipped arm (two_link, three_link) or example-robot-data name")
    inspect.add_argument("--lock", nargs="*", default=[], metavar="JOINT",
                         help="joints to lock at the reference posture (e.g. the Panda's fingers)")
    inspect.add_argument("--package-dir", action="append", default=[], metavar="DIR",
                         help="folder searched for package:// meshes (repeatable)")
    inspect.add_argument("--allow-unphysical-inertia", action="store_true",
                         help="accept link inertias that break the triangle inequality (shown as warnings)")
    inspect.set_defaults(handler=inspect_command)


def list_command(args: argparse.Namespace) -> int:
    """Print the requested lists."""
    from pinsmc.controllers import available, parameter_names
    from pinsmc.model import example_robot_data_names, shipped_robot_names
    from pinsmc.plant import EFFECTS
    from pinsmc.references import REFERENCES
    from pinsmc.scenarios import shipped_scenarios

    sections = {
        "scenarios": shipped_scenarios,
        "controllers": lambda: [f"{n}: {', '.join(parameter_names(n))}" for n in available()],
        "robots": lambda: [f"{n} (shipped)" for n in shipped_robot_names()] + example_robot_data_names(),
        "effects": lambda: sorted(EFFECTS),
        "references": lambda: sorted(REFERENCES),
    }
    for name, items in sections.items():
        if args.what in ("all", name):
            say(f"{name}:")
            for item in items():
                say(f"  {item}")
    return 0


def inspect_command(args: argparse.Namespace) -> int:
    """Print the summary of one robot."""
    from pinsmc.model import load_robot
    from pinsmc.model.inspection import format_summary, summarize

    robot = load_robot(args.robot, lock_joints=args.lock, package_dirs=args.package_dir,
                       allow_unphysical_inertia=args.allow_unphysical_inertia)
    say(format_summary(summarize(robot)))
    return 0
