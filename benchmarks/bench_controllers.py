"""Cost of every registered controller's closed-loop step, against computed torque on the same robot.

Each controller is built by ``pinsmc.controllers.make(name, robot)`` with its defaults (designed from
the robot and the control period where the controller supports it), on the plant of ``bench_step``
(masses x 1.2, saturation), sampled at 1 ms with RK4, 2 s of a 0.2 rad sinusoid. Runs are interleaved
with the computed-torque run, medians of repeats; a run that did not complete, or that spent more
than 5 % of it saturated, is marked (its cost is not the cost of tracking). Target:
every sliding-mode step <= 1.3x computed torque's.
"""

from __future__ import annotations

import inspect
import statistics

import numpy as np

import pinsmc
from bench_step import DT, case, time_pinsmc

ROBOTS = ("ur5", "panda")
SKIP = {"computed_torque", "open_loop"}
REPEATS = 7
STEPS = 2000
TARGET = 1.3


def build(name: str, robot):
    """``make(name, robot)`` with the control period when the controller takes one."""
    cls = pinsmc.controllers.registry.REGISTRY[name]
    accepts_dt = "dt" in inspect.signature(pinsmc.controllers.make).parameters or \
        "dt" in inspect.signature(cls.__init__).parameters
    return pinsmc.controllers.make(name, robot, dt=DT) if accepts_dt else pinsmc.controllers.make(name, robot)


def outcome(plant, ctrl, ref) -> str:
    """'ok', 'diverged at T s' or 'saturated X %' for one run."""
    result = pinsmc.simulate(plant, ctrl, ref, duration=STEPS * DT, dt=DT)
    if result.status != "completed":
        return f"{result.status} at {result.t[-1]:.3f} s"
    saturated = float(np.max(pinsmc.metrics.time_in_saturation(result))) / result.t[-1]
    return "ok" if saturated <= 0.05 else f"saturated {100 * saturated:.0f} %"


def main() -> dict[str, dict[str, float]]:
    """Print and return per robot and controller: the step [us] and its ratio to computed torque's."""
    names = [n for n in pinsmc.controllers.available() if n not in SKIP]
    print(f"controller step vs computed torque (1 ms, RK4), median of {REPEATS} x {STEPS} steps; "
          f"target <= {TARGET:g}x")
    print(f"{'robot':<8}{'controller':<18}{'step [us]':>10}{'CT [us]':>9}{'ratio':>7}  run")
    results: dict[str, dict[str, float]] = {}
    for robot_name in ROBOTS:
        robot, plant, ct, ref = case(robot_name)
        for name in names:
            try:
                ctrl = build(name, robot)
            except pinsmc.PinsmcError as error:
                print(f"{robot_name:<8}{name:<18}  not built: {error}")
                continue
            ours, base = [], []
            for _ in range(REPEATS):
                ours.append(time_pinsmc(plant, ctrl, ref, STEPS))
                base.append(time_pinsmc(plant, ct, ref, STEPS))
            o, c = statistics.median(ours) * 1e6, statistics.median(base) * 1e6
            results[f"{robot_name}/{name}"] = {"step_us": o, "ct_us": c, "ratio": o / c}
            print(f"{robot_name:<8}{name:<18}{o:>10.1f}{c:>9.1f}{o / c:>7.2f}  {outcome(plant, ctrl, ref)}")
    return results


if __name__ == "__main__":
    main()
