"""How long fixed-step RK4 and DOP853 agree on paper 000's ANTSMC in continuous mode (docs/simulation.md).

Not part of ``make bench``: over the paper's 20 s the solvers take 15-40 minutes each (the switching law forces
DOP853 down to steps of 1e-8 s). Runs each solver in its own process, logs every millisecond, and prints the
first time the gap in ``q`` passes each tolerance and the largest gap in each window::

    .venv/bin/python benchmarks/solver_agreement.py --duration 20 --rk4 1e-5 5e-6
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import numpy as np

from pinsmc.studies.paper000 import paper000_case

TOLERANCES = (1e-8, 1e-6, 1e-3)
"""[rad]: gaps whose first crossing is reported."""


def solve(duration: float, step: float | None) -> dict[str, Any]:
    """ANTSMC, continuous: DOP853 (rtol 1e-8, atol 1e-10) when ``step`` is None, else RK4 at ``step`` [s]."""
    case = paper000_case("antsmc", mode="continuous")
    start = time.perf_counter()
    if step is None:
        result = case.run(dt=1e-3, duration=duration, integrator="DOP853", rtol=1e-8, atol=1e-10)
    else:
        result = case.run(dt=step, duration=duration, log_every=round(1e-3 / step))
    return {"t": result.t, "q": result.q, "status": result.status, "wall": time.perf_counter() - start,
            "rejected": result.metadata.get("rejected_steps"), "rhs": result.metadata.get("rhs_evaluations")}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="[s] simulated (default: the paper's 20)")
    parser.add_argument("--rk4", type=float, nargs="+", default=[1e-5], help="RK4 steps [s] (default 1e-5)")
    args = parser.parse_args()
    for step in args.rk4:
        if not 0.0 < step <= 1e-3 or abs(1e-3 / step - round(1e-3 / step)) > 1e-9:
            parser.error(f"--rk4: expected steps that divide the 1 ms log grid, received {step:g} s")
    with ProcessPoolExecutor(max_workers=1 + len(args.rk4)) as pool:
        futures = {"DOP853": pool.submit(solve, args.duration, None),
                   **{f"RK4 {h:g} s": pool.submit(solve, args.duration, h) for h in args.rk4}}
        runs = {name: future.result() for name, future in futures.items()}
    reference = runs.pop("DOP853")
    print(f"DOP853 rtol 1e-8: {reference['status']}, {reference['wall']:.0f} s wall, "
          f"{reference['rhs']} right-hand sides, {reference['rejected']} rejected steps")
    for name, run in runs.items():
        n = min(run["t"].size, reference["t"].size)
        assert np.allclose(run["t"][:n], reference["t"][:n], atol=1e-9), "the log grids differ"
        gap = np.abs(run["q"][:n] - reference["q"][:n]).max(axis=1)
        t = reference["t"][:n]
        crossings = ", ".join(f"{tol:g} rad at {t[np.argmax(gap > tol)]:.3f} s" if np.any(gap > tol)
                              else f"{tol:g} rad never" for tol in TOLERANCES)
        edges = np.unique(np.r_[np.arange(0.0, args.duration, 2.0), args.duration])
        windows = ", ".join(f"{a:g}-{b:g} s: {gap[(t >= a) & (t <= b)].max():.2e}"
                            for a, b in zip(edges[:-1], edges[1:], strict=True) if np.any((t >= a) & (t <= b)))
        print(f"{name}: {run['status']}, {run['wall']:.0f} s wall; gap to DOP853 first above {crossings}")
        print(f"  largest gap [rad] per window: {windows}")


if __name__ == "__main__":
    main()
