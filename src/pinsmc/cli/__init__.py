"""The ``pinsmc`` command line: thin functions over the library (``main(argv) -> exit code``).

Results (tables, lists, the paths written) go to stdout; progress bars, notes and errors to stderr.
Exit codes: 0 success, 1 a diverged or failed simulation, 2 bad input (the message, no traceback).
"""

from __future__ import annotations

import argparse
import logging
import os
import sys
import warnings
from collections.abc import Sequence

from pinsmc.errors import GainWarning, PinsmcError

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    from pinsmc.cli import inspecting, plotting, reporting, running, sweeping, tuning

    parser = argparse.ArgumentParser(
        prog="pinsmc", description="Robust control of URDF robot arms: controllers on a nominal model against "
        "a perturbed, faulty plant (friction, actuator faults, miswired actuators, saturation).")
    parser.add_argument("-q", "--quiet", action="store_true",
                        help="no progress bars or notes on stderr (results still print on stdout)")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for module in (inspecting, running, plotting, reporting, sweeping, tuning):
        module.add_commands(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse exits 2 on bad usage, 0 on --help
        return int(exc.code or 0)
    logging.basicConfig(level=logging.WARNING if args.quiet else logging.INFO, format="%(message)s")
    from pinsmc.cli.output import set_quiet

    set_quiet(args.quiet)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("always", GainWarning)
            warnings.showwarning = _print_warning(args.command, warnings.showwarning)
            return int(args.handler(args))
    except PinsmcError as exc:
        print(f"pinsmc {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except FileNotFoundError as exc:
        print(f"pinsmc {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT


def _print_warning(command: str, default):  # type: ignore[no-untyped-def]
    """Print our GainWarnings as one line on stderr; other warnings as Python would."""
    def show(message, category, filename, lineno, file=None, line=None):  # type: ignore[no-untyped-def]
        if issubclass(category, GainWarning):
            print(f"pinsmc {command}: warning: {message}", file=sys.stderr)
        else:
            default(message, category, filename, lineno, file, line)

    return show


def run() -> None:
    """Console-script entry point."""
    try:
        code = main()
        sys.stdout.flush()
    except BrokenPipeError:  # the reader left (``pinsmc list | head``): stop quietly, as cat does
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        code = EXIT_FAILED
    sys.exit(code)
