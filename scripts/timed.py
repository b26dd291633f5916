"""Run a command and print its wall time on stderr (the Makefile's ``test``, ``check`` and ``run``).

Usage: ``python scripts/timed.py NAME -- COMMAND [ARGS...]``. Prints ``NAME: 42.3 s wall (load average
1.9 at the start, 2.4 at the end; 2 cores)`` on stderr when the command ends, however it ends, and exits
with the command's exit status (130 when interrupted). The load average says how busy the machine was:
on a shared machine the same work takes longer.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time


def _load() -> str:
    try:
        return f"{os.getloadavg()[0]:.2f}"
    except OSError:  # not available on this system
        return "unknown"


def main(argv: list[str]) -> int:
    """Run ``argv[2:]`` (after ``NAME --``), print the wall time on stderr, return the command's exit status."""
    if len(argv) < 3 or argv[1] != "--":
        print("usage: timed.py NAME -- COMMAND [ARGS...]", file=sys.stderr)
        return 2
    name, command = argv[0], argv[2:]
    load, start = _load(), time.monotonic()
    try:
        code = subprocess.call(command)
    except KeyboardInterrupt:  # the child got the same Ctrl-C and has ended
        code = 130
    except OSError as error:
        print(f"{name}: cannot run {command[0]!r}: {error}", file=sys.stderr)
        return 2
    wall = time.monotonic() - start
    print(f"{name}: {wall:.1f} s wall (load average {load} at the start, {_load()} at the end; "
          f"{os.cpu_count()} cores)", file=sys.stderr)
    return code if code >= 0 else 128 - code  # killed by signal N: 128 + N, as a shell says


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
