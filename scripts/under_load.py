"""Run ``make test`` several times in a row, each on a fresh clone, while other processes keep every core busy.

Usage: ``python scripts/under_load.py [--runs 3] [--burners N] [--keep]`` from a checkout. Each run clones the
checkout's HEAD into a new temporary folder (so it sets itself up from nothing, as CI does) and runs ``make test``
there; meanwhile ``N`` processes (default: one per core) spin in a CPU-bound loop for the whole series. Prints
each run's exit status and wall time on stderr and exits 0 only when every run passed. Each run's output goes to
``run-K.log`` in the series' folder (printed at the start, and kept); a passing run's clone is deleted unless
``--keep``.
"""

from __future__ import annotations

import argparse
import multiprocessing
import multiprocessing.synchronize
import os
import shutil
import subprocess
import sys
import tempfile
import time


def spin(stop: multiprocessing.synchronize.Event) -> None:
    """Keep one core busy until ``stop`` is set."""
    x = 0
    while not stop.is_set():
        for _ in range(100_000):
            x = (x * 31 + 7) % 1_000_003


def main(argv: list[str]) -> int:
    """Run the series; return 0 when every run passed, 1 otherwise."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--burners", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--keep", action="store_true", help="keep the clones and logs even when every run passed")
    args = parser.parse_args(argv)
    source = subprocess.run(["git", "rev-parse", "--show-toplevel"], check=True, capture_output=True,
                            text=True).stdout.strip()
    head = subprocess.run(["git", "-C", source, "rev-parse", "HEAD"], check=True, capture_output=True,
                          text=True).stdout.strip()
    folder = tempfile.mkdtemp(prefix="pinsmc-under-load-")
    print(f"under load: {args.runs} runs of make test at {head[:12]}, {args.burners} CPU-bound processes; "
          f"logs in {folder}", file=sys.stderr)
    stop = multiprocessing.Event()
    burners = [multiprocessing.Process(target=spin, args=(stop,), daemon=True) for _ in range(args.burners)]
    for burner in burners:
        burner.start()
    failed = 0
    try:
        for k in range(1, args.runs + 1):
            clone = os.path.join(folder, f"clone-{k}")
            subprocess.run(["git", "clone", "--quiet", source, clone], check=True)
            subprocess.run(["git", "-C", clone, "checkout", "--quiet", head], check=True)
            start = time.monotonic()
            with open(os.path.join(folder, f"run-{k}.log"), "w") as log:
                code = subprocess.call(["make", "test"], cwd=clone, stdout=log, stderr=subprocess.STDOUT)
            wall = time.monotonic() - start
            failed += code != 0
            print(f"run {k}: exit {code}, {wall:.0f} s wall (load average {os.getloadavg()[0]:.1f})",
                  file=sys.stderr)
            if code == 0 and not args.keep:
                shutil.rmtree(clone, ignore_errors=True)
    finally:
        stop.set()
        for burner in burners:
            burner.join()
    print(f"under load: {args.runs - failed} of {args.runs} runs passed", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
