"""Cost of one closed-loop step (computed torque + RK4 plant), against the bare Pinocchio calls it needs.

Measured side by side in one run, interleaved, median of repeats. The bare loop makes exactly the
Pinocchio calls of a step (one RNEA for the controller, four ABA for the RK4 stages) on the same arrays,
with no Python around them beyond the loop itself.
"""

from __future__ import annotations

import statistics
import time

import numpy as np
import pinocchio as pin

import pinsmc
from pinsmc.references import Sinusoid

ROBOTS = {
    "two_link": {},
    "three_link": {},
    "ur5": {},
    "panda": {"lock_joints": ["panda_finger_joint1", "panda_finger_joint2"]},
}
TARGETS = {"two_link": 6.0, "panda": 4.0}
STEPS = 2000
REPEATS = 9


def _pinsmc_case(name: str):
    robot = pinsmc.load_robot(name, **ROBOTS[name])
    plant = pinsmc.Plant(robot.perturbed(mass_scale=1.2), [pinsmc.Saturation()])
    ctrl = pinsmc.controllers.make("computed_torque", robot, kp=100.0, kd=20.0)
    start = robot.reference_configurations.get("default", robot.neutral())
    ref = Sinusoid(amplitude=0.2, frequency=1.0, offset=robot.coordinates_from_configuration(start))
    return robot, plant, ctrl, ref


def time_pinsmc(plant, ctrl, ref, dt=1e-3) -> float:
    """Seconds per closed-loop step of pinsmc.simulate (sampled, dt_control = dt, RK4)."""
    start = time.perf_counter()
    pinsmc.simulate(plant, ctrl, ref, duration=STEPS * dt, dt=dt)
    return (time.perf_counter() - start) / (STEPS + 1)


def time_bare(robot, plant) -> float:
    """Seconds per step of the bare Pinocchio calls: rnea (controller) + 4 aba (RK4 stages)."""
    nominal, true = robot.pin_model, plant.robot.pin_model
    d_nominal, d_true = nominal.createData(), true.createData()
    q = pin.neutral(nominal)
    v, a, tau = np.zeros(nominal.nv), np.zeros(nominal.nv), np.ones(nominal.nv)
    rnea, aba = pin.rnea, pin.aba
    start = time.perf_counter()
    for _ in range(STEPS):
        rnea(nominal, d_nominal, q, v, a)
        aba(true, d_true, q, v, tau)
        aba(true, d_true, q, v, tau)
        aba(true, d_true, q, v, tau)
        aba(true, d_true, q, v, tau)
    return (time.perf_counter() - start) / STEPS


def time_numpy_port(dt=1e-3) -> float:
    """Seconds per step of the straightforward numpy closed-form two-link loop (same work: CT + RK4)."""
    import numpy_two_link as port

    ref = Sinusoid(amplitude=0.2, frequency=1.0, size=2)
    grid = ref.sample_grid(np.arange(STEPS) * dt)
    q, v = np.zeros(2), np.zeros(2)
    kp, kd = np.full(2, 100.0), np.full(2, 20.0)
    start = time.perf_counter()
    for k in range(STEPS):
        q, v, _ = port.step(q, v, grid.position[k], grid.velocity[k], grid.acceleration[k], kp, kd, dt, 1.2)
        np.clip(_, -50, 50)
    return (time.perf_counter() - start) / STEPS


def main() -> dict[str, dict[str, float]]:
    """Print and return per robot: our step [us], the bare calls [us], their ratio; and the numpy port."""
    print(f"closed-loop step (computed torque + RK4 plant), median of {REPEATS} x {STEPS} steps")
    print(f"{'robot':<12}{'pinsmc [us]':>13}{'bare pin [us]':>15}{'ratio':>8}{'target':>8}")
    results = {}
    for name in ROBOTS:
        robot, plant, ctrl, ref = _pinsmc_case(name)
        ours, bare = [], []
        for _ in range(REPEATS):  # interleaved, so both see the same machine load
            ours.append(time_pinsmc(plant, ctrl, ref))
            bare.append(time_bare(robot, plant))
        o, b = statistics.median(ours) * 1e6, statistics.median(bare) * 1e6
        results[name] = {"pinsmc_us": o, "bare_us": b, "ratio": o / b}
        target = f"<= {TARGETS[name]:g}" if name in TARGETS else ""
        print(f"{name:<12}{o:>13.1f}{b:>15.1f}{o / b:>8.2f}{target:>8}")
    robot, plant, ctrl, ref = _pinsmc_case("two_link")
    ours, port = [], []
    for _ in range(REPEATS):
        ours.append(time_pinsmc(plant, ctrl, ref))
        port.append(time_numpy_port())
    o, p = statistics.median(ours) * 1e6, statistics.median(port) * 1e6
    results["two_link_vs_numpy_port"] = {"pinsmc_us": o, "numpy_port_us": p, "speedup": p / o}
    print(f"two_link vs numpy closed-form port: pinsmc {o:.1f} us, numpy port {p:.1f} us, "
          f"pinsmc is {p / o:.2f}x faster (target > 1)")
    return results


if __name__ == "__main__":
    main()
