"""``pinsmc run`` and ``pinsmc compare``: simulate scenarios, write their files, print metrics."""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

from pinsmc.cli.output import metrics_table, progress_bars, say


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Register ``run`` and ``compare``."""
    run = sub.add_parser("run", help="simulate every controller of a scenario and write results",
                         description="Simulate every controller of SCENARIO (a scenario file, or the name of a "
                         "shipped one: see 'pinsmc list scenarios') against its true plant, and write per "
                         "controller result.npz (logged arrays), metrics.json (tracking error [rad], torque "
                         "total variation [N m], time in saturation [s], ...) and PNG figures; print a metrics "
                         "table. Exit status 1 if a simulation diverged.")
    run.add_argument("scenario", help="scenario file or shipped scenario name")
    run.add_argument("--out", type=Path, default=Path("out"), help="output folder (default: out)")
    run.add_argument("--controllers", nargs="*", metavar="LABEL", help="only these controller labels")
    run.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    run.add_argument("--html", action="store_true", help="also write a self-contained meshcat playback "
                     "(playback.html) per controller; the robot's meshes are checked before any run")
    run.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", dest="assignments",
                     help="change a key of the scenario, as a dotted path and a TOML value (repeatable), e.g. "
                     "--set simulation.duration=2 --set controllers.antsmc.gamma=[10,10,10]")
    run.add_argument("--fps", type=float, default=30.0, help="frame rate of the HTML playback [1/s] (default: 30)")
    run.set_defaults(handler=run_command)
    compare = sub.add_parser("compare", help="several scenarios (or controllers) side by side",
                             description="Run each SCENARIO (or only the given controller labels) and print one "
                             "metrics table with a row per (scenario, controller); write the results and a "
                             "comparison figure of the tracking errors under --out, each scenario in the folder of "
                             "its name (two scenarios of the same name are refused before any run).")
    compare.add_argument("scenarios", nargs="+", metavar="SCENARIO", help="scenario files or shipped names")
    compare.add_argument("--controllers", nargs="*", metavar="LABEL", help="only these controller labels")
    compare.add_argument("--out", type=Path, default=Path("out/compare"), help="output folder (default: out/compare)")
    compare.set_defaults(handler=compare_command)


def simulate_scenario(source: str, labels: list[str] | None, show_progress: bool,
                      assignments: Sequence[str] = (), playback: bool = False):
    """Load a scenario (with ``--set`` changes) and simulate its controllers with a progress bar each.

    With ``playback`` the robot's meshes are checked first (``--html``). Returns (scenario, results).
    """
    from pinsmc.cli.overrides import scenario_with
    from pinsmc.scenarios import load_scenario

    scenario = scenario_with(load_scenario(source), assignments)
    if playback:
        scenario.check_meshes()
    return scenario, scenario.run(labels, progress=progress_bars(scenario.name) if show_progress else None)


def run_command(args: argparse.Namespace) -> int:
    """Simulate, write, print; 1 if any run diverged."""
    from pinsmc.artifacts import write_scenario_results
    from pinsmc.errors import check_positive

    if args.html:
        check_positive("--fps", args.fps)  # before the runs, not after them
    scenario, results = simulate_scenario(args.scenario, args.controllers, not args.quiet, args.assignments,
                                          playback=args.html)
    table = write_scenario_results(scenario, results, args.out, figures=not args.no_figures,
                                   html_fps=args.fps if args.html else None)
    metrics_table(table, {label: m["joint_names"] for label, m in table.items()})
    report_findings(results)
    say(f"wrote {args.out / scenario.name}")
    return 0 if all(r.success for r in results.values()) else 1


def report_findings(results: dict) -> None:
    """Print each run's findings (wind-up, saturation, chattering) on stderr."""
    import sys

    for label, result in results.items():
        for finding in result.metadata.get("findings", []):
            print(f"pinsmc: {label}: {finding}", file=sys.stderr)


def compare_command(args: argparse.Namespace) -> int:
    """Run several scenarios and print one table."""
    from pinsmc.artifacts import write_scenario_results
    from pinsmc.errors import InvalidParameterError
    from pinsmc.plotting import plot_comparison, save_figure
    from pinsmc.scenarios import load_scenario

    named: dict[str, str] = {}
    for source in args.scenarios:  # every file is checked before the first run
        name = load_scenario(source).name
        if name in named:  # their results would share out/<name>/: the second would overwrite the first
            raise InvalidParameterError(
                f"scenarios {named[name]!r} and {source!r} are both named {name!r}, and each scenario's "
                f"results go to {str(args.out / name)!r}; give one of them another 'name' in its file")
        named[name] = source
    rows, everything = {}, {}
    for source in args.scenarios:
        scenario, results = simulate_scenario(source, args.controllers, not args.quiet)
        table = write_scenario_results(scenario, results, args.out, figures=False)
        for label, m in table.items():
            rows[f"{scenario.name}/{label}"] = m
            everything[f"{scenario.name}/{label}"] = results[label]
        report_findings({f"{scenario.name}/{label}": result for label, result in results.items()})
    same_size = len({r.v.shape[1] for r in everything.values()}) == 1
    if same_size:
        save_figure(plot_comparison(everything, "error", title="tracking error"), args.out / "comparison_error.png")
    metrics_table(rows, {label: m["joint_names"] for label, m in rows.items()})
    say(f"wrote {args.out}")
    return 0 if all(r.success for r in everything.values()) else 1
