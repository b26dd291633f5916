"""Print the robot matrix (docs/design.md): every designed law on every matrix arm, its max |e| and saturation.

    python benchmarks/robot_matrix.py [--workers N] [--json FILE]

The cases and their plant are those of ``tests/robot_matrix.py`` (the test of the same name asserts the
bounds); this prints the figures, one line per case, and optionally writes them as JSON.
"""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

TESTS = Path(__file__).resolve().parents[1] / "tests"


def _case(args: tuple[str, str, float]) -> tuple[str, dict[str, object]]:
    sys.path.insert(0, str(TESTS))
    warnings.simplefilter("ignore")
    import robot_matrix

    robot_name, controller, period = args
    outcome = robot_matrix.run_case(robot_name, controller, period)
    return (f"{robot_name}/{controller}/{period:g}",
            {"status": outcome.status, "max_error": float(max(outcome.max_error)),
             "saturated": float(max(outcome.saturated))})


def main(argv: list[str] | None = None) -> dict[str, dict[str, object]]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args(argv)
    sys.path.insert(0, str(TESTS))
    import robot_matrix

    cases = [(r, c, 1e-3) for r in robot_matrix.MATRIX_ROBOTS for c in robot_matrix.MATRIX_CONTROLLERS]
    cases += [(r, c, p) for r in ("ur5", "panda") for p in (2e-3, 5e-4) for c in robot_matrix.MATRIX_CONTROLLERS]
    print(f"{'robot':<16}{'law':<16}{'period [s]':>11}{'max |e| 6-10 s [rad]':>22}{'saturated':>11}  status")
    figures = {}
    with ProcessPoolExecutor(args.workers) as pool:
        for key, values in pool.map(_case, cases):
            figures[key] = values
            robot_name, law, period = key.split("/")
            print(f"{robot_name:<16}{law:<16}{period:>11}{values['max_error']:>22.3e}"
                  f"{100 * values['saturated']:>10.2f}%  {values['status']}", flush=True)
    if args.json is not None:
        args.json.write_text(json.dumps(figures, indent=1))
    return figures


if __name__ == "__main__":
    main()
