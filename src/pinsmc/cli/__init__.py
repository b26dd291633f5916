"""The ``pinsmc`` command line: thin functions over the library (``main(argv) -> exit code``).

Results (tables, lists, the paths written) go to stdout; progress bars, notes, warnings and errors to stderr.
Exit codes: 0 success, 1 a diverged or failed simulation, 2 bad input (a one-line message, no traceback),
130 interrupted (Ctrl-C, anywhere). An ``--out`` that cannot be a folder (it or a parent is a file) is
refused before anything runs or is written.
"""

from __future__ import annotations

import argparse
import logging
import os
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path

from pinsmc.cli import interrupts
from pinsmc.errors import GainWarning, PinsmcError

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    from pinsmc.cli import inspecting, plotting, reporting, running, sweeping, tuning

    parser = argparse.ArgumentParser(
        prog="pinsmc", description="Robust control of URDF robot arms: controllers on a nominal model against "
        "a perturbed, faulty plant (friction, actuator faults, miswired actuators, saturation).")
    from pinsmc import __version__

    parser.add_argument("--version", action="version", version=f"pinsmc {__version__}",
                        help="print the version of pinsmc and exit")
    parser.add_argument("-q", "--quiet", action="store_true",
                        help="no progress bars or notes on stderr (results still print on stdout)")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for module in (inspecting, running, plotting, reporting, sweeping, tuning):
        module.add_commands(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:  # argparse exits 2 on bad usage, 0 on --help
        return int(exc.code or 0)
    except KeyboardInterrupt:
        print("pinsmc: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    logging.basicConfig(level=logging.WARNING if args.quiet else logging.INFO, format="%(message)s")
    from pinsmc.cli.output import set_quiet

    set_quiet(args.quiet)
    try:
        with interrupts.recorded(), warnings.catch_warnings():
            warnings.simplefilter("always", GainWarning)
            warnings.showwarning = _print_warning(args.command, warnings.showwarning)
            if getattr(args, "out", None) is not None:
                check_output_folder(args.out)
            code = int(args.handler(args))
            interrupts.raise_if_interrupted()  # a Ctrl-C some library swallowed still ends with 130
            return code
    except KeyboardInterrupt:
        _close_progress_bars()
        print(f"pinsmc {args.command}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except (PinsmcError, OSError) as exc:  # bad input, or a file the user named that cannot be read or written
        print(f"pinsmc {args.command}: error: {one_line(exc)}", file=sys.stderr)
        return EXIT_BAD_INPUT


def _close_progress_bars() -> None:
    """On a terminal, erase the progress bar an interruption left on the line, so that the message starts it."""
    if sys.stderr.isatty():
        sys.stderr.write("\r\x1b[K")


def one_line(exc: BaseException) -> str:
    """The exception's message on one line (line breaks and runs of blanks become one space)."""
    text = str(exc.args[0]) if isinstance(exc, KeyError) and exc.args else str(exc)
    return " ".join(text.split()) or type(exc).__name__


def check_output_folder(out: Path) -> None:
    """Refuse an output folder that is, or lies under, an existing file, or whose existing parent is read-only."""
    from pinsmc.errors import InvalidParameterError

    for folder in (out, *out.parents):
        if folder.exists():
            if not folder.is_dir():
                where = "is a file" if folder == out else f"lies under the file {str(folder)!r}"
                raise InvalidParameterError(f"--out: {str(out)!r} {where}, not a folder; choose another --out")
            if not os.access(folder, os.W_OK | os.X_OK):
                raise InvalidParameterError(f"--out: cannot write in {str(folder)!r} (permission denied)")
            return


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
    except KeyboardInterrupt:  # between main's handlers (e.g. while importing): still no traceback
        code = EXIT_INTERRUPTED
    except BrokenPipeError:  # the reader left (``pinsmc list | head``): stop quietly, as cat does
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        code = EXIT_FAILED
    sys.exit(code)
