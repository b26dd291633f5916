"""``pinsmc margins``: how much each law survives on each axis of degradation, found by bisection, resumable."""

from __future__ import annotations

import argparse
import logging
from pathlib import Path

from pinsmc.cli.output import say, table
from pinsmc.io import confined

EXIT_FAILED, EXIT_INTERRUPTED = 1, 130  # = pinsmc.cli.EXIT_FAILED, EXIT_INTERRUPTED


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Register ``margins``."""
    from pinsmc.margins import DEFAULT_AXES, DEFAULT_LAWS, known_axes
    from pinsmc.margins.setup import DURATION, PERIOD
    from pinsmc.margins.specification import SATURATED_SHARE, TOLERANCE
    from pinsmc.sweep.executors import EXECUTORS

    margins = sub.add_parser(
        "margins", help="robustness margins: the largest severity on each axis at which each law meets the spec",
        description="For each law and each axis of degradation, the largest severity at which the specification "
        "still holds (completed; max |e| over the metrics window <= --tolerance [rad]; saturated share <= "
        "--saturated-share; torque RMS above 10 Hz <= --high-frequency-rms [N m]), found by bracketing and "
        "bisection to the axis's resolution, then checked at a few severities below (docs/margins.md). SOURCE is "
        "a robot (URDF path, shipped arm or example-robot-data name: its designed laws on the test sinusoid, "
        "saturated at the effort limits) or a scenario file or shipped scenario (its [margins] table gives the "
        "defaults). Prints a law x axis table with each margin's bracket (last pass, first fail); writes "
        "DIR/margins.json, DIR/margins.parquet, DIR/figures/margins.png and one file per run under DIR/runs/ "
        "(rerunning the same command resumes: a finished run is never run again). Exit status 1 when a law "
        "fails the specification at the nominal of an axis.")
    margins.add_argument("source", metavar="SOURCE", help="robot, or scenario file / shipped scenario name")
    margins.add_argument("--controller", action="append", default=None, metavar="LAW", dest="laws",
                         help="a law (robot: a registered law, designed for the robot; scenario: a controller "
                         f"label); repeatable (default: {', '.join(DEFAULT_LAWS)} for a robot, the [margins] "
                         "controllers or every controller for a scenario)")
    margins.add_argument("--axis", action="append", default=None, metavar="AXIS", dest="axes",
                         help=f"an axis of degradation, repeatable: {', '.join(known_axes())}; effectiveness:JOINT "
                         f"for one actuator (default: {', '.join(DEFAULT_AXES)})")
    margins.add_argument("--tolerance", type=float, default=None,
                         help=f"largest max |e| over the metrics window [rad] (default {TOLERANCE:g})")
    margins.add_argument("--saturated-share", type=float, default=None,
                         help=f"largest share of the window a joint spends saturated (default {SATURATED_SHARE:g})")
    margins.add_argument("--high-frequency-rms", type=float, default=None, metavar="NM",
                         help="largest torque RMS above 10 Hz per joint [N m] (default: 5 %% of its effort limit)")
    margins.add_argument("--resolution", action="append", default=[], metavar="AXIS=VALUE",
                         help="the bracket's width on an axis, in its unit (repeatable; default: the axis's own)")
    margins.add_argument("--checks", type=int, default=None,
                         help="severities below each margin that must pass too (default 3)")
    margins.add_argument("--period", type=float, default=PERIOD,
                         help=f"robot: the control period and plant step [s] (default {PERIOD:g})")
    margins.add_argument("--duration", type=float, default=DURATION,
                         help=f"robot: each run's duration [s]; the window starts at 1 s (default {DURATION:g})")
    margins.add_argument("--lock", nargs="*", default=[], metavar="JOINT", help="robot: joints to lock")
    margins.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", dest="assignments",
                         help="scenario: change a key of the base scenario (as pinsmc run --set)")
    margins.add_argument("--out", type=Path, default=None, help="output folder (default: out/margins/<name>)")
    margins.add_argument("--executor", choices=list(EXECUTORS), default=None,
                         help="local: worker processes (default); dask-local: a Dask LocalCluster; serial: here")
    margins.add_argument("--scheduler", metavar="tcp://HOST:PORT", default=None,
                         help="run on an existing Dask distributed cluster")
    margins.add_argument("--workers", type=int, default=None, metavar="N",
                         help="worker processes for local / dask-local (default: every core)")
    margins.add_argument("--no-figures", action="store_true", help="skip the figure")
    margins.set_defaults(handler=margins_command)


def setup_from_args(args: argparse.Namespace):  # type: ignore[no-untyped-def]
    """The setup the arguments describe (every argument checked before anything runs)."""
    from pinsmc.cli.overrides import parse_assignment, scenario_with
    from pinsmc.errors import InvalidParameterError
    from pinsmc.margins import DEFAULT_LAWS, Specification, make_setup, robot_scenario
    from pinsmc.scenarios import load_scenario
    from pinsmc.scenarios.scenario import SHIPPED
    from pinsmc.scenarios.schema import shipped_names

    source = args.source
    is_scenario = source.endswith(".toml") or source in shipped_names(SHIPPED)
    resolutions = {}
    for text in args.resolution:
        key, value = parse_assignment(text)
        resolutions[key] = value
    if is_scenario:
        scenario = scenario_with(load_scenario(source), args.assignments)
        laws = args.laws
    else:
        if args.assignments:
            raise InvalidParameterError("--set changes a scenario; SOURCE is a robot (its setup is built from "
                                        "--controller, --period, --duration)")
        laws = args.laws or list(DEFAULT_LAWS)
        scenario = robot_scenario(source, laws, period=args.period, duration=args.duration, lock=args.lock)
    table_ = scenario.data.get("margins", {})
    spec = None
    if any(v is not None for v in (args.tolerance, args.saturated_share, args.high_frequency_rms)):
        given = {"tolerance": args.tolerance, "saturated_share": args.saturated_share,
                 "high_frequency_rms": args.high_frequency_rms}
        spec = Specification(**{k: v if v is not None else table_[k] for k, v in given.items()
                                if v is not None or k in table_})
    return make_setup(scenario, laws, args.axes, specification=spec, resolutions=resolutions, checks=args.checks)


def margins_command(args: argparse.Namespace) -> int:
    """Search (or resume), print the table; 1 when a law fails at an axis's nominal, 130 when interrupted."""
    from pinsmc.margins import FAILS_AT_NOMINAL, run_margins, text_rows

    setup = setup_from_args(args)
    out = args.out or confined(Path("out") / "margins", setup.name, "scenario name")
    if not args.quiet:
        logging.getLogger("pinsmc.margins").setLevel(logging.INFO)
    try:
        outcome = run_margins(setup, out, executor=args.executor, workers=args.workers, scheduler=args.scheduler,
                              progress=not args.quiet, figures=not args.no_figures)
    except KeyboardInterrupt:
        from pinsmc.margins.store import MarginStore

        logging.getLogger("pinsmc.cli").warning(
            "interrupted: %d runs saved under %s; rerun the same command to resume", MarginStore(out).run_count(),
            out / "runs")
        return EXIT_INTERRUPTED
    headers, rows = text_rows(outcome.margins)
    table(headers, rows, right=[False, False, True, True, True, True, False], keys=2,
          wrap=[False] * 6 + [True])
    say(f"ran {outcome.ran} of the {outcome.runs} runs the searches needed; wrote "
        + ", ".join(str(path) for path in outcome.files))
    return EXIT_FAILED if any(m.verdict == FAILS_AT_NOMINAL for m in outcome.margins) else 0
