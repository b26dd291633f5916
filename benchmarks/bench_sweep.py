"""Sweep throughput [samples/s] on 1 and 2 local worker processes, measured in the same run, and their ratio.

Each sample is a 2 s version of paper000_faults (dt = 0.5 ms, faults from 1 s) with two controllers
(ntsmc2, antsmc), about half a second of work. The worker pools are started and warmed up first (process
start-up and imports are printed separately, not counted); the two configurations alternate, best of
``REPEATS``, so both see the same machine load. The printed target, on a 2-core machine: ratio >= 1.8.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

from pinsmc.sweep import parse_sweep, run_sweep
from pinsmc.sweep.executors import LocalExecutor

SAMPLES = 24
REPEATS = 2
TARGET = 1.8
SWEEP = f"""
name = "bench_sweep"
scenario = "paper000_faults"
samples = {SAMPLES}
seed = 11
controllers = ["ntsmc2", "antsmc"]
tolerance = 0.05
[fixed]
"simulation.duration" = 2.0
"metrics.window" = [0.5, 2.0]
"effects.loss_of_effectiveness.start" = 1.0
"effects.bias.start" = 1.0
[[parameters]]
target = "robot.true.mass_scale"
distribution = "uniform"
low = 0.9
high = 1.2
[[parameters]]
target = "effects.loss_of_effectiveness.effectiveness"
distribution = "uniform"
low = [0.5, 0.5]
high = [1.0, 1.0]
"""


def _load() -> str:
    try:
        return "load average {:.2f} {:.2f} {:.2f}".format(*os.getloadavg())
    except OSError:
        return "load average n/a"


def main() -> dict[str, float]:
    """Print and return the throughput of 1 and 2 workers [samples/s] and their ratio."""
    sweep = parse_sweep(SWEEP)
    print(f"sweep throughput: {SAMPLES} samples x {len(sweep.controllers)} controllers (2 s of paper000_faults "
          f"each), local worker processes, best of {REPEATS}; {_load()}")
    executors = {n: LocalExecutor(n) for n in (1, 2)}
    best = {1: 0.0, 2: 0.0}
    rows = {}
    try:
        for n, executor in executors.items():
            start = time.perf_counter()
            executor.__enter__()
            pids = executor.warm_up()
            print(f"  {n} worker(s): pool start-up and imports {time.perf_counter() - start:.2f} s "
                  f"(processes {pids}; not counted below)")
        with tempfile.TemporaryDirectory() as scratch:
            for repeat in range(REPEATS):
                for n, executor in executors.items():
                    out = Path(scratch) / f"{n}_{repeat}"
                    start = time.perf_counter()
                    outcome = run_sweep(sweep, out, executor=executor, progress=False, figures=False)
                    elapsed = time.perf_counter() - start
                    assert outcome.ran == SAMPLES
                    best[n] = max(best[n], SAMPLES / elapsed)
                    rows[n] = outcome.rows
                    print(f"  {n} worker(s), run {repeat + 1}: {elapsed:6.2f} s, {SAMPLES / elapsed:6.2f} samples/s")
    finally:
        for executor in executors.values():
            executor.close()
    ratio = best[2] / best[1]
    verdict = "OK" if ratio >= TARGET else f"BELOW TARGET (is the machine busy? {_load()})"
    print(f"  1 worker: {best[1]:.2f} samples/s; 2 workers: {best[2]:.2f} samples/s; "
          f"ratio {ratio:.2f} (target >= {TARGET}): {verdict}")
    print(f"  rows identical for 1 and 2 workers: {rows[1].equals(rows[2])}")
    return {"samples_per_s_1": best[1], "samples_per_s_2": best[2], "ratio": ratio}


if __name__ == "__main__":
    main()
