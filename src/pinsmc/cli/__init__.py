"""The ``pinsmc`` command line: thin functions over the library (``main(argv) -> exit code``).

Results (tables, lists, the paths written) go to stdout; progress bars, notes, warnings and errors to stderr.
Exit codes: 0 success, 1 a diverged or failed simulation, 2 bad input (a one-line message, no traceback),
130 interrupted (Ctrl-C, anywhere), 141 the reader of stdout left (``pinsmc list | head -1``: nothing more is
printed, as cat and git stop). An ``--out`` that cannot be a folder (it or a parent is a file) is refused
before anything runs or is written. A closed stdin, stdout or stderr reads or writes ``/dev/null`` instead;
text the terminal's encoding cannot show (a non-ASCII joint name under an ASCII locale) is printed escaped.
"""

from __future__ import annotations

import argparse
import codecs
import io
import logging
import os
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path

from pinsmc.cli import interrupts
from pinsmc.errors import GainWarning, PinsmcError

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130
EXIT_READER_GONE = 128 + 13
"""The reader of stdout left (``| head -1``): 128 + SIGPIPE, what a shell reports for cat and git."""
MAX_MESSAGE = 4000
"""Longest error line printed [characters]; the values in a message are already cut (:func:`pinsmc.errors.echo`)."""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    from pinsmc.cli import inspecting, margining, plotting, reporting, running, sweeping, tuning

    parser = argparse.ArgumentParser(
        prog="pinsmc", description="Robust control of URDF robot arms: controllers on a nominal model against "
        "a perturbed, faulty plant (friction, actuator faults, miswired actuators, saturation).")
    from pinsmc import __version__

    parser.add_argument("--version", action="version", version=f"pinsmc {__version__}",
                        help="print the version of pinsmc and exit")
    parser.add_argument("-q", "--quiet", action="store_true",
                        help="no progress bars or notes on stderr (results still print on stdout)")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for module in (inspecting, running, plotting, reporting, sweeping, margining, tuning):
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
        if isinstance(exc, BrokenPipeError) and reader_gone():  # not a pipe of pinsmc's own (a worker's)
            return EXIT_READER_GONE
        print(f"pinsmc {args.command}: error: {one_line(exc)}", file=sys.stderr)
        return EXIT_BAD_INPUT


def _close_progress_bars() -> None:
    """On a terminal, erase the progress bar an interruption left on the line, so that the message starts it."""
    if sys.stderr is not None and sys.stderr.isatty():
        sys.stderr.write("\r\x1b[K")


def one_line(exc: BaseException) -> str:
    """The exception's message on one line (line breaks and blank runs become one space), cut at MAX_MESSAGE."""
    text = str(exc.args[0]) if isinstance(exc, KeyError) and exc.args else str(exc)
    line = " ".join(text.split()) or type(exc).__name__
    return line if len(line) <= MAX_MESSAGE else f"{line[:MAX_MESSAGE]}... ({len(line)} characters)"


def usable_streams() -> None:
    r"""Make the standard streams safe to use: a closed one becomes ``/dev/null``, output never fails to encode.

    A file descriptor 0, 1 or 2 that is not open gets ``/dev/null``, so that no file pinsmc opens later takes
    its number (and receives what is printed). stdout and stderr print what their encoding lacks as an escape
    (``\xe9``) instead of raising ``UnicodeEncodeError``, and the bytes of a file name that is not UTF-8 as they
    are (:func:`_escape`).
    """
    for fd, name in ((0, "stdin"), (1, "stdout"), (2, "stderr")):
        try:
            os.fstat(fd)
        except OSError:
            null = os.open(os.devnull, os.O_RDWR)
            if null != fd:
                os.dup2(null, fd)
                os.close(null)
            setattr(sys, name, open(fd, "r" if fd == 0 else "w", buffering=1, encoding="utf-8",  # noqa: SIM115
                                    closefd=False))
    codecs.register_error(_ESCAPE, _escape)
    for stream in (sys.stdout, sys.stderr):
        if isinstance(stream, io.TextIOWrapper):
            stream.reconfigure(errors=_ESCAPE)


_ESCAPE = "pinsmc.escape"


def _escape(error: UnicodeError) -> tuple[str | bytes, int]:
    """Encoding error handler: a file name's undecodable byte (a lone surrogate) as that byte, else an escape."""
    if not isinstance(error, UnicodeEncodeError):
        raise error
    char = error.object[error.start]
    if 0xDC80 <= ord(char) <= 0xDCFF:  # how Python decodes a byte that is not UTF-8 (surrogateescape)
        return bytes([ord(char) - 0xDC00]), error.start + 1
    return char.encode("ascii", "backslashreplace").decode("ascii"), error.start + 1


def reader_gone() -> bool:
    """Whether the reader of stdout (or stderr) has left its pipe; each such stream then points at ``/dev/null``.

    Python's final flush then writes nowhere instead of printing "Exception ignored ... BrokenPipeError".
    """
    import select

    gone = False
    for stream in (sys.stdout, sys.stderr):
        try:
            fd = stream.fileno()
            poller = select.poll()
            poller.register(fd, 0)
            closed = any(events & (select.POLLERR | select.POLLHUP) for _, events in poller.poll(0))
        except (AttributeError, OSError, ValueError):  # no poll (Windows), or not a file: nothing to tell
            continue
        if closed:
            null = os.open(os.devnull, os.O_WRONLY)
            os.dup2(null, fd)
            os.close(null)
            gone = True
    return gone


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
    usable_streams()
    try:
        code = main()
        sys.stdout.flush()
    except KeyboardInterrupt:  # between main's handlers (e.g. while importing): still no traceback
        code = EXIT_INTERRUPTED
    except BrokenPipeError:  # the reader left (``pinsmc list | head``): stop quietly, as cat does
        if not reader_gone():
            raise
        code = EXIT_READER_GONE
    sys.exit(code)
