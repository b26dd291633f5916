"""Wall time and runs of ``pinsmc margins ur5`` for six laws on four axes, against a 10 min target.

The command as a user types it (the defaults of docs/margins.md: 4 s runs at 1 ms, window 1-4 s, each axis's
own resolution, 3 checks), on local worker processes (every core), into a fresh folder; start-up, the design
of the laws and the writing of the files are counted. Prints the wall time, the CPU time of all its processes,
the runs the searches took, the load average (on a shared machine the same work takes longer) and the table the
command printed. The printed target, on a 2-core machine: at most 600 s.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

LAWS = ("computed_torque", "smc", "asmc", "ntsmc", "antsmc", "monitoring_smc")
AXES = ("mass", "effectiveness", "delay", "encoder")
"""Both mass axes (heavier and lighter), the loss of effectiveness of every actuator, the computation delay
[samples] and the encoder's resolution [bits] (the backward difference reads the velocity)."""
TARGET = 600.0
"""[s]: the most the command may take on a 2-core machine."""


def main() -> None:
    """Run the command once and print what it took."""
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "margins"
        command = [sys.executable, "-m", "pinsmc.cli", "margins", "ur5", *[f"--controller={law}" for law in LAWS],
                   *[f"--axis={axis}" for axis in AXES], "--out", str(out), "--no-figures"]
        load, start = os.getloadavg()[0], time.perf_counter()
        done = subprocess.run(command, capture_output=True, text=True)
        elapsed = time.perf_counter() - start
        usage = resource.getrusage(resource.RUSAGE_CHILDREN)  # the command and its workers, once they ended
        cpu = usage.ru_utime + usage.ru_stime
        if done.returncode not in (0, 1):
            raise SystemExit(f"pinsmc margins failed ({done.returncode}): {done.stderr}")
        margins = json.loads((out / "margins.json").read_text())["margins"]
        runs = len(list((out / "runs").glob("*.json")))
    print(f"pinsmc margins ur5: {len(LAWS)} laws x {len(margins) // len(LAWS)} axes ({', '.join(AXES)}): "
          f"{elapsed:.0f} s wall ({cpu:.0f} s CPU in all its processes), {runs} runs "
          f"({sum(m['runs'] for m in margins)} judged by the searches, the "
          f"nominal runs shared); target <= {TARGET:.0f} s: {'met' if elapsed <= TARGET else 'NOT met'} (load "
          f"average {load:.2f} at the start, {os.getloadavg()[0]:.2f} at the end; {os.cpu_count()} cores)")
    print(done.stdout.rstrip())


if __name__ == "__main__":
    main()
