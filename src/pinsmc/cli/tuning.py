"""``pinsmc tune``: designed gains of a sliding-mode law for a robot and a control period, with the reasons."""

from __future__ import annotations

import argparse
from pathlib import Path

from pinsmc.cli.output import say
from pinsmc.controllers import DEFAULT_PERIOD, designable

TEST_FREQUENCY_HZ = 0.25
"""[Hz]: the frequency of the test sinusoid of the scenario ``--out`` writes."""
TEST_DURATION = 10.0
"""[s]: its duration; the metrics window starts at :data:`SETTLE` [s]."""
SETTLE = 2.0
MASS_SCALE = 1.2
"""The true links' masses and inertias over the URDF's (the controllers keep the URDF)."""
VISCOUS_SHARE, COULOMB_SHARE = 0.05, 0.10
"""Friction of the true plant, per joint: viscous at the peak reference speed, and Coulomb, as these shares of
the joint's largest nominal torque along the reference (the robot matrix's plant, docs/design.md)."""


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Register ``tune``."""
    tune = sub.add_parser("tune", help="design the gains of a sliding-mode law for a robot and a control period",
                          description="Design the gains of CONTROLLER's robot-independent form for ROBOT sampled "
                          "every PERIOD seconds (docs/design.md): print each parameter with the reason for its "
                          "value. With --out, write a runnable robustness study of the design: a true plant with 20 %% "
                          "heavier links, viscous and Coulomb friction (5 %% and 10 %% of each joint's peak nominal "
                          "torque) and saturation at the effort limits, against controllers on the URDF model; a "
                          "0.25 Hz sinusoid per joint (frequency_hz = 0.25), each joint a different phase, around "
                          "the robot's least gravity-loaded posture; the period; and the designed [[controllers]] "
                          "table, each value with its reason. Another scenario reuses it with extends = \"FILE\" and "
                          "replaces what it needs (effects, reference, ...).")
    tune.add_argument("robot", help="URDF path, shipped arm or example-robot-data name")
    tune.add_argument("--controller", required=True, metavar="LAW",
                      help=f"the law to design: {', '.join(designable())}")
    tune.add_argument("--period", type=float, default=DEFAULT_PERIOD,
                      help=f"control period [s] (default {DEFAULT_PERIOD:g})")
    tune.add_argument("--uncertainty", type=float, default=None,
                      help="matched uncertainty as a fraction of the model torque (default: 0.5)")
    tune.add_argument("--lock", nargs="*", default=[], metavar="JOINT",
                      help="joints to lock at the reference posture (e.g. the Panda's fingers)")
    tune.add_argument("--out", dest="out_file", type=Path, default=None, metavar="FILE.toml",
                      help="write a runnable scenario")
    tune.set_defaults(handler=tune_command)


def tune_command(args: argparse.Namespace) -> int:
    """Design, print, and optionally write the scenario."""
    from pinsmc.controllers import design
    from pinsmc.model import load_robot

    robot = load_robot(args.robot, lock_joints=args.lock)
    result = design(args.controller, robot, args.period, uncertainty=args.uncertainty)
    say(f"{args.controller} on {robot.name} at period = {args.period:g} s (uncertainty {result.uncertainty:g}):")
    width = max(len(key) for key in result.params)
    for key, value in result.params.items():
        say(f"  {key:<{width}} = {value}")
        say(f"  {'':<{width}}   {result.reasons.get(key, '')}")
    if args.out_file is not None:
        path = write_scenario(args, robot, result)
        say(f"wrote {path}")
    return 0


def scenario_text(source: str, lock: list[str], robot, result, path: Path | None = None) -> str:
    """A runnable robustness study of the design, commented (validated before it is returned).

    ``path``: where the file goes; a URDF file ``source`` is written relative to it when it can be.
    """
    import numpy as np

    from pinsmc.model.posture import quiet_posture, sinusoid_amplitudes
    from pinsmc.references import Sinusoid
    from pinsmc.scenarios import parse_scenario

    amplitude = [float(a) for a in sinusoid_amplitudes(robot)]
    offset = [round(float(x), 4) for x in quiet_posture(robot)]
    phase = [round(2 * np.pi * k / robot.nv, 4) for k in range(robot.nv)]  # [rad]: the joints' curves apart
    reference = Sinusoid(amplitude, frequency_hz=TEST_FREQUENCY_HZ, phase=phase, offset=offset)
    grid = reference.sample_grid(np.arange(0.0, TEST_DURATION, 0.01))
    torque = np.array([np.abs(robot.inverse_dynamics(robot.configuration_from_coordinates(p), v, a))
                       for p, v, a in zip(grid.position, grid.velocity, grid.acceleration, strict=True)]).max(axis=0)
    speed = np.abs(grid.velocity).max(axis=0)
    description = (f"{result.controller} designed by pinsmc tune for {robot.name} at period = {result.period:g} s, "
                   f"against {MASS_SCALE:g} x the masses, friction and saturation")
    robot_lines = [f"source = {_toml(_source(source, path))}"] + \
        ([f"lock_joints = {_toml(list(lock))}"] if lock else []) + \
        [f"true = {{ mass_scale = {MASS_SCALE!r} }}   # the plant's links {MASS_SCALE:g} times heavier than the "
         "controllers' model (the URDF)"]
    lines = [
        f"# A robustness study of the {result.controller} design for {robot.name} at period = {result.period:g} s, "
        "written by",
        "# pinsmc tune: the controllers have the URDF's model; the plant's links are "
        f"{round(100 * (MASS_SCALE - 1))} % heavier, its joints have",
        f"# viscous and Coulomb friction ({100 * VISCOUS_SHARE:g} % and {100 * COULOMB_SHARE:g} % of each joint's "
        "largest nominal torque along the reference),",
        "# and its actuators saturate at the URDF's effort limits. Change any of it here, or in a file that says",
        '# extends = "THIS FILE".',
        f"name = {_toml(f'tuned_{robot.name}_{result.controller}')}",
        f"description = {_toml(description)}",
        "", "[robot]", *robot_lines, "",
        "[[effects]]", 'type = "saturation"   # at the URDF effort limits', "",
        "[[effects]]", 'type = "friction"',
        f"viscous = {_toml(_rounded(VISCOUS_SHARE * torque / np.maximum(speed, 1e-9)))}"
        f"   # [N m s/rad]: {100 * VISCOUS_SHARE:g} % of the peak nominal torque at the peak reference speed",
        f"coulomb = {_toml(_rounded(COULOMB_SHARE * torque))}   # [N m]: {100 * COULOMB_SHARE:g} % of the peak "
        "nominal torque",
        "", "[reference]", 'type = "sinusoid"   # q_d = offset + amplitude sin(2 pi frequency_hz t + phase)',
        f"amplitude = {_toml(amplitude)}   # [rad]: min(0.3 rad, a sixth of the range)",
        f"frequency_hz = {TEST_FREQUENCY_HZ!r}   # [Hz]",
        f"phase = {_toml(phase)}   # [rad]: each joint its own, so the curves do not hide one another",
        f"offset = {_toml(offset)}   # [rad]: the least gravity-loaded posture with room for the sinusoid",
        "", "[simulation]", f"duration = {TEST_DURATION!r}   # [s]",
        f"dt = {result.period!r}   # [s]: the plant's step",
        f"period = {result.period!r}   # [s]: the control period the gains are designed for",
        "", "[metrics]", f"window = [{SETTLE!r}, {TEST_DURATION!r}]   # [s]: after the reaching phase",
        "", result.to_toml()]
    text = "\n".join(lines)
    parse_scenario(text, path)  # a scenario pinsmc run accepts
    return text


def _source(source: str, path: Path | None) -> str:
    """A URDF file as a path relative to the scenario's folder when there is one, else absolute; a name as is."""
    import os

    candidate = Path(source).expanduser()
    if not candidate.is_file():
        return source
    if path is not None:
        try:
            return Path(os.path.relpath(candidate.resolve(), path.resolve().parent)).as_posix()
        except ValueError:  # another drive
            pass
    return str(candidate.resolve())


def _rounded(values) -> list[float]:
    return [float(f"{v:.4g}") for v in values]


def _toml(value) -> str:
    """A TOML value on one line (strings, numbers, lists)."""
    import json

    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    return repr(float(value)) if isinstance(value, float) else repr(value)


def write_scenario(args: argparse.Namespace, robot, result) -> Path:
    """Write :func:`scenario_text` to ``args.out_file`` atomically."""
    from pinsmc.io import atomic_write

    data = scenario_text(args.robot, args.lock, robot, result, args.out_file).encode()
    return atomic_write(args.out_file, lambda stream: stream.write(data))
