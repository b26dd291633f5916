"""The ``pinsmc`` command line: thin functions over the library (``main(argv) -> exit code``).

Exit codes: 0 success, 1 a diverged or failed simulation, 2 bad input.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from collections.abc import Sequence
from pathlib import Path

from pinsmc.errors import PinsmcError

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    parser = argparse.ArgumentParser(prog="pinsmc", description="Robust control of URDF robot arms: "
                                     "nominal-model controllers against perturbed, faulty plants.")
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser("demo", help="computed torque on a perturbed two-link arm; writes result and plot",
                          description="Simulate computed-torque tracking of a multi-sine on Feng's two-link "
                          "arm whose true masses are 20 %% above the controller's model, with torque "
                          "saturation; write result.npz, metrics.json and tracking.png.")
    demo.add_argument("--out", type=Path, default=Path("out"), help="output folder (default: out)")
    demo.add_argument("--duration", type=float, default=10.0, help="simulated time [s] (default: 10)")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    try:
        if args.command == "demo":
            from pinsmc.cli.demo import run_demo

            return run_demo(args.out, args.duration)
    except PinsmcError as exc:
        print(f"pinsmc: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    parser.error(f"unknown command {args.command!r}")
    return EXIT_BAD_INPUT


def run() -> None:
    """Console-script entry point."""
    sys.exit(main())


def write_json(path: Path, payload: object) -> None:
    """Write ``payload`` as indented JSON, atomically."""
    from pinsmc.io import atomic_write

    atomic_write(path, lambda s: s.write(json.dumps(payload, indent=2).encode()), binary=True)
