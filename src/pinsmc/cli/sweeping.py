"""``pinsmc sweep``: a Monte Carlo robustness sweep, on local processes or a Dask cluster, resumable."""

from __future__ import annotations

import argparse
import logging
from pathlib import Path

from pinsmc.cli.output import say, table
from pinsmc.io import confined

EXIT_INTERRUPTED = 130  # = pinsmc.cli.EXIT_INTERRUPTED


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Register ``sweep``."""
    sweep = sub.add_parser(
        "sweep", help="Monte Carlo robustness sweep of a scenario (local processes or a Dask cluster)",
        description="Run the samples of SWEEP (a sweep file, or the name of a shipped one such as sweep_paper000): "
        "each a perturbed, faulty copy of the base scenario, simulated with every chosen controller. Each finished "
        "sample is saved at once under DIR/samples/; then DIR/rows.parquet (one row per sample and controller: "
        "the sampled parameters, status, max |e| and RMS error [rad], torque total variation [N m], time in "
        "saturation [s]), DIR/summary.json (success rate and quantiles per controller) and DIR/figures/*.png. "
        "Rerunning the same command after an interruption runs only the missing samples; a folder written by a "
        "different sweep description is refused. The same seed gives the same rows on any executor.")
    sweep.add_argument("sweep", help="sweep file or shipped sweep name")
    sweep.add_argument("--out", type=Path, default=None, help="output folder (default: out/sweeps/<name>)")
    from pinsmc.sweep.executors import EXECUTORS

    sweep.add_argument("--executor", choices=list(EXECUTORS), default=None,
                       help="local: worker processes (default); dask-local: a Dask LocalCluster on 127.0.0.1; "
                       "serial: this process")
    sweep.add_argument("--scheduler", metavar="tcp://HOST:PORT", default=None,
                       help="run on an existing Dask distributed cluster (its workers need pinsmc installed); the "
                       "address is checked and reached before anything is written, within a 10 s connect timeout")
    sweep.add_argument("--workers", type=int, default=None, metavar="N",
                       help="worker processes for local / dask-local (default: every core)")
    sweep.add_argument("--samples", type=int, default=None, metavar="N",
                       help="override the file's sample count (more samples extend a finished sweep)")
    sweep.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", dest="assignments",
                       help="change a key (dotted path, TOML value; repeatable): a sweep key (samples=16, "
                       "seed=3) changes the sweep, any other (simulation.duration=4) the base scenario of every "
                       "sample, as the sweep's [fixed] table does")
    sweep.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    sweep.set_defaults(handler=sweep_command)


def sweep_command(args: argparse.Namespace) -> int:
    """Run (or resume) the sweep, print the success rates; 130 when interrupted (the samples done are kept)."""
    from pinsmc.cli.overrides import sweep_with
    from pinsmc.sweep import rates_rows, run_sweep

    sweep = sweep_with(args.sweep, args.assignments)
    if args.samples is not None:
        sweep = sweep.with_samples(args.samples)
    out = args.out or confined(Path("out") / "sweeps", sweep.name, "sweep name")
    if not args.quiet:
        logging.getLogger("pinsmc.sweep").setLevel(logging.INFO)
    try:
        outcome = run_sweep(sweep, out, executor=args.executor, workers=args.workers, scheduler=args.scheduler,
                            progress=not args.quiet, figures=not args.no_figures)
    except KeyboardInterrupt:
        from pinsmc.sweep import SweepStore

        done = sum(1 for _ in SweepStore(out).samples_dir.glob("[0-9]*.json"))
        logging.getLogger("pinsmc.cli").warning(
            "interrupted: %d of %d samples saved under %s; rerun the same command to resume", done, sweep.total,
            out / "samples")
        return EXIT_INTERRUPTED
    headers, rows, legend = rates_rows(outcome.summary)
    table(headers, rows, right=[False, *([True] * (len(headers) - 1))])
    say(legend)
    say(f"ran {outcome.ran} of {sweep.total} samples; wrote {out / 'rows.parquet'}, {out / 'summary.json'}"
        + (f" and {len(outcome.figures)} figures" if outcome.figures else ""))
    return 0
