"""``pinsmc tune``: designed gains of a sliding-mode law for a robot and a control period, with the reasons."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from pinsmc.cli.output import say

TEST_FREQUENCY = 2 * math.pi * 0.25
"""[rad/s]: the 0.25 Hz test sinusoid of the scenario ``--out`` writes."""


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Register ``tune``."""
    tune = sub.add_parser("tune", help="design the gains of a sliding-mode law for a robot and a control period",
                          description="Design the gains of CONTROLLER's robot-independent form for ROBOT sampled "
                          "every DT seconds (docs/design.md): print each parameter with the reason for its value. "
                          "With --out, write a runnable scenario: the robot with saturation at its effort limits, "
                          "a 0.25 Hz sinusoid around its least gravity-loaded posture, the period, and the "
                          "designed [[controllers]] table. Another scenario reuses it with extends = \"FILE\" and "
                          "replaces what it needs (effects, reference, ...).")
    tune.add_argument("robot", help="URDF path, shipped arm or example-robot-data name")
    from pinsmc.tuning.design import DESIGNABLE

    tune.add_argument("--controller", required=True, metavar="LAW",
                      help=f"the law to design: {', '.join(DESIGNABLE)}")
    tune.add_argument("--dt", type=float, required=True, help="control period [s]")
    tune.add_argument("--uncertainty", type=float, default=None,
                      help="matched uncertainty as a fraction of the model torque (default: 0.5)")
    tune.add_argument("--lock", nargs="*", default=[], metavar="JOINT",
                      help="joints to lock at the reference posture (e.g. the Panda's fingers)")
    tune.add_argument("--out", dest="out_file", type=Path, default=None, metavar="FILE.toml",
                      help="write a runnable scenario")
    tune.set_defaults(handler=tune_command)


def tune_command(args: argparse.Namespace) -> int:
    """Design, print, and optionally write the scenario."""
    from pinsmc.model import load_robot
    from pinsmc.tuning import design

    robot = load_robot(args.robot, lock_joints=args.lock)
    result = design(args.controller, robot, args.dt, uncertainty=args.uncertainty)
    say(f"{args.controller} on {robot.name} at dt = {args.dt:g} s (uncertainty {result.uncertainty:g}):")
    width = max(len(key) for key in result.params)
    for key, value in result.params.items():
        say(f"  {key:<{width}} = {value}")
        say(f"  {'':<{width}}   {result.reasons.get(key, '')}")
    if args.out_file is not None:
        path = write_scenario(args, robot, result)
        say(f"wrote {path}")
    return 0


def scenario_text(source: str, lock: list[str], robot, result) -> str:
    """A runnable scenario around the design (validated before it is returned)."""
    import tomli_w

    from pinsmc.scenarios import parse_scenario
    from pinsmc.tuning import quiet_posture, sinusoid_amplitudes

    candidate = Path(source).expanduser()
    robot_table: dict = {"source": str(candidate.resolve()) if candidate.is_file() else source}
    if lock:
        robot_table["lock_joints"] = list(lock)
    tables = {
        "name": f"tuned_{robot.name}_{result.controller}",
        "description": f"{result.controller} designed by pinsmc tune for {robot.name} at dt = {result.dt:g} s",
        "robot": robot_table,
        "effects": [{"type": "saturation"}],
        "reference": {"type": "sinusoid", "amplitude": [float(a) for a in sinusoid_amplitudes(robot)],
                      "frequency": TEST_FREQUENCY, "offset": [float(x) for x in quiet_posture(robot)]},
        "simulation": {"duration": 10.0, "dt": result.dt, "dt_control": result.dt},
        "metrics": {"window": [2.0, 10.0]},
    }
    text = tomli_w.dumps(tables) + "\n" + result.to_toml()
    parse_scenario(text)  # a scenario pinsmc run accepts
    return text


def write_scenario(args: argparse.Namespace, robot, result) -> Path:
    """Write :func:`scenario_text` to ``args.out_file`` atomically."""
    from pinsmc.io import atomic_write

    data = scenario_text(args.robot, args.lock, robot, result).encode()
    return atomic_write(args.out_file, lambda stream: stream.write(data))
