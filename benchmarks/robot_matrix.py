"""Print the robot matrix (docs/design.md): every designed law on every matrix arm, its max |e| and saturation.

    python benchmarks/robot_matrix.py [--workers N] [--json FILE] [--offset]

The cases and their plant are those of ``tests/robot_matrix.py`` (the test of the same name asserts the
bounds); this prints the figures, one line per case, and optionally writes them as JSON. ``--offset``: every
case starts ``robot_matrix.OFFSET`` off the reference (1 kHz), with the largest ``|tau| / effort limit`` and
the number of direction switches.
"""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

TESTS = Path(__file__).resolve().parents[1] / "tests"


def _case(args: tuple[str, str, float, bool]) -> tuple[str, dict[str, object]]:
    sys.path.insert(0, str(TESTS))
    warnings.simplefilter("ignore")
    import numpy as np

    import robot_matrix

    robot_name, controller, period, offset = args
    robot = robot_matrix.load_matrix_robot(robot_name)
    outcome = robot_matrix.run_case(robot_name, controller, period, robot=robot,
                                    initial_offset=robot_matrix.OFFSET if offset else None)
    result = outcome.result
    direction = result.signals.get("direction")
    return (f"{robot_name}/{controller}/{period:g}",
            {"status": outcome.status, "max_error": float(max(outcome.max_error)),
             "saturated": float(max(outcome.saturated)),
             "peak_effort_share": float(np.max(np.abs(result.tau_cmd) / robot.effort_limit)),
             "switches": 0 if direction is None else int(np.count_nonzero(np.diff(direction, axis=0)))})


def main(argv: list[str] | None = None) -> dict[str, dict[str, object]]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--json", type=Path, default=None)
    parser.add_argument("--offset", action="store_true", help="start every case robot_matrix.OFFSET off the reference")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(TESTS))
    import robot_matrix

    if args.offset:
        cases = [(r, c, 1e-3, True) for r in robot_matrix.MATRIX_ROBOTS for c in robot_matrix.OFFSET_CONTROLLERS]
    else:
        cases = [(r, c, 1e-3, False) for r in robot_matrix.MATRIX_ROBOTS for c in robot_matrix.MATRIX_CONTROLLERS]
        cases += [(r, c, p, False) for r in ("ur5", "panda") for p in (2e-3, 5e-4)
                  for c in robot_matrix.MATRIX_CONTROLLERS]
    print(f"{'robot':<16}{'law':<16}{'period [s]':>11}{'max |e| 6-10 s [rad]':>22}{'saturated':>11}"
          f"{'max |tau|/limit':>16}{'switches':>9}  status")
    figures = {}
    with ProcessPoolExecutor(args.workers) as pool:
        for key, values in pool.map(_case, cases):
            figures[key] = values
            robot_name, law, period = key.split("/")
            print(f"{robot_name:<16}{law:<16}{period:>11}{values['max_error']:>22.3e}"
                  f"{100 * values['saturated']:>10.2f}%{values['peak_effort_share']:>16.3f}{values['switches']:>9}"
                  f"  {values['status']}", flush=True)
    if args.json is not None:
        args.json.write_text(json.dumps(figures, indent=1))
    return figures


if __name__ == "__main__":
    main()
