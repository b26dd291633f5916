"""Cost of one closed-loop step (computed torque + RK4 plant at 1 ms): pinsmc, MuJoCo, bare Pinocchio.

Measured side by side in one run, interleaved, median of repeats:

* **pinsmc**: ``pinsmc.simulate`` (sampled, period = dt, RK4, saturation at the URDF limits) on each plant path:
  **compiled** (the controller in Python, the plant's held sample in C++: ``pinsmc.simulation.compiled``) and
  **python** (``PINSMC_PLANT_STEP=python``, the reference); column ``exact`` says whether their final q agree to
  the last bit;
* **plant alone**: the compiled step's calls of that run by themselves (the floor under the compiled path);
* **MuJoCo + Python CT** (optional peer, the ``bench`` extra): the same URDF compiled by MuJoCo, a
  Python computed-torque law on ``mj_fullM`` and ``qfrc_bias``, RK4 at 1 ms (see ``mujoco_peer.py``);
  skipped with a note when ``mujoco`` is not installed;
* **bare Pinocchio**: exactly the Pinocchio calls a step needs (one RNEA for the controller, four ABA for
  the RK4 stages) on the same arrays, with no Python around them beyond the loop itself;
* **hand loop**: the least Python around those calls that computes the same run (``hand_loop.py``: the
  law, saturation, divergence test, log rows and RK4 inline), the floor of any Python loop on Pinocchio.
  Its final q equals pinsmc's to the last bit (column ``same``).

Before timing, the MuJoCo and pinsmc loops run 2 s on the unperturbed model and their final
configurations are compared, so the two time the same dynamics.
"""

from __future__ import annotations

import contextlib
import os
import statistics
import time
from collections.abc import Iterator

import numpy as np
import pinocchio as pin

import hand_loop
import mujoco_peer
import numpy_two_link
import pinsmc
from pinsmc.references import Sinusoid
from pinsmc.simulation import compiled

ROBOTS = {
    "two_link": {},
    "three_link": {},
    "ur5": {},
    "panda": {"lock_joints": ["panda_finger_joint1", "panda_finger_joint2"]},
}
TARGETS = {"two_link": ("python/bare", 3.5), "ur5": ("compiled/MuJoCo", 0.8), "panda": ("compiled/MuJoCo", 0.8)}
"""The ratio the column ``target`` holds each robot to: the Python path / bare <= 3.5 on two_link; the compiled
path / MuJoCo <= 0.8 on the arms."""
STEPS = 2000
REPEATS = 9
DT = 1e-3
KP, KD = 100.0, 20.0


def case(name: str, mass_scale: float = 1.2):
    """The nominal robot, the plant (masses x mass_scale, saturation), the CT controller, the reference."""
    robot = pinsmc.load_robot(name, **ROBOTS[name])
    true = robot.perturbed(mass_scale=mass_scale) if mass_scale != 1.0 else robot
    plant = pinsmc.Plant(true, [pinsmc.Saturation()])
    ctrl = pinsmc.controllers.make("computed_torque", robot, kp=KP, kd=KD)
    start = robot.reference_configurations.get("default", robot.neutral())
    ref = Sinusoid(amplitude=0.2, frequency=1.0, offset=robot.coordinates_from_configuration(start))
    return robot, plant, ctrl, ref


@contextlib.contextmanager
def plant_path(path: str | None) -> Iterator[None]:
    """Runs inside take the plant path ``path`` ("python" or "compiled"; None: as the environment says)."""
    before = os.environ.get(compiled.ENVIRONMENT)
    if path is not None:
        os.environ[compiled.ENVIRONMENT] = path
    try:
        yield
    finally:
        if before is None:
            os.environ.pop(compiled.ENVIRONMENT, None)
        else:
            os.environ[compiled.ENVIRONMENT] = before


def simulate(plant, ctrl, ref, steps: int = STEPS, path: str | None = None):
    """pinsmc.simulate (sampled, period = dt, RK4) for ``steps`` steps on the plant path ``path``."""
    with plant_path(path):
        return pinsmc.simulate(plant, ctrl, ref, duration=steps * DT, dt=DT)


def time_pinsmc(plant, ctrl, ref, steps: int = STEPS, path: str | None = None) -> float:
    """Seconds per closed-loop step of pinsmc.simulate (sampled, period = dt, RK4) on the plant path ``path``."""
    with plant_path(path):
        start = time.perf_counter()
        pinsmc.simulate(plant, ctrl, ref, duration=steps * DT, dt=DT)
        return (time.perf_counter() - start) / (steps + 1)


class PlantAlone:
    """The compiled step's calls of one run, replayed from its log: the cost of the plant without the controller."""

    def __init__(self, plant, ctrl, ref) -> None:
        result = simulate(plant, ctrl, ref, path="compiled")
        self.step = compiled.CompiledStep(plant, "rk4", DT, 1)
        self.rows = list(zip(result.t.tolist(), result.q, result.v, result.tau_cmd, strict=True))[:-1]

    def time(self) -> float:
        sample = self.step.sample
        start = time.perf_counter()
        for t, q, v, tau in self.rows:
            sample(t, t + DT, q, v, tau)
        return (time.perf_counter() - start) / len(self.rows)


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


class HandLoop:
    """The hand-written floor (``hand_loop.run``) on the plant's masses, with the reference sampled once."""

    def __init__(self, robot, plant, ref) -> None:
        grid = ref.sample_grid(np.arange(STEPS + 1) * DT)
        self.args = (robot.pin_model, plant.robot.pin_model, grid.position, grid.velocity, grid.acceleration,
                     KP, KD, plant.saturation_limit, DT)

    def final_q(self) -> np.ndarray:
        return hand_loop.run(*self.args)

    def time(self) -> float:
        start = time.perf_counter()
        self.final_q()
        return (time.perf_counter() - start) / (STEPS + 1)


class MujocoLoop:
    """The MuJoCo peer on the plant's masses, with the reference sampled once."""

    def __init__(self, robot, ref, mass_scale: float = 1.2) -> None:
        self.peer = mujoco_peer.MujocoComputedTorque(robot, DT, mass_scale=mass_scale)
        grid = ref.sample_grid(np.arange(STEPS + 1) * DT)
        self.grid = grid.position[:-1], grid.velocity[:-1], grid.acceleration[:-1]
        self.q0 = grid.position[0]

    def final_q(self) -> np.ndarray:
        return self.peer.run(self.q0, *self.grid, KP, KD)

    def time(self) -> float:
        start = time.perf_counter()
        self.final_q()
        return (time.perf_counter() - start) / STEPS


def time_numpy_port(ref, mass_scale: float = 1.2, steps: int = STEPS) -> tuple[float, np.ndarray]:
    """Seconds per step of the straightforward numpy port of the two-link loop, and its final q [rad]."""
    grid = ref.sample_grid(np.arange(steps + 1) * DT)
    q, v = grid.position[0].copy(), grid.velocity[0].copy()
    start = time.perf_counter()
    for k in range(steps):
        q, v, _ = numpy_two_link.step(q, v, grid.position[k], grid.velocity[k], grid.acceleration[k], KP, KD, DT,
                                      mass_scale)
    return (time.perf_counter() - start) / steps, q


def port_comparison() -> dict[str, float]:
    """Print and return pinsmc's two-link step (Python path) against the numpy port's, timed interleaved."""
    robot, plant, ctrl, ref = case("two_link")
    ours, port = [], []
    for _ in range(REPEATS):
        ours.append(time_pinsmc(plant, ctrl, ref, path="python"))
        port.append(time_numpy_port(ref)[0])
    o, p = statistics.median(ours) * 1e6, statistics.median(port) * 1e6
    _, plant1, ctrl1, ref1 = case("two_link", mass_scale=1.0)
    final = simulate(plant1, ctrl1, ref1, path="python").q[-1]
    gap = float(np.abs(time_numpy_port(ref1, mass_scale=1.0)[1] - final).max())
    print(f"two_link against a straightforward numpy port (closed-form M, C, G; np.linalg.solve): pinsmc (Python "
          f"path) {o:.1f} us, port {p:.1f} us, port / pinsmc {p / o:.2f}; same q to {gap:.1e} rad")
    return {"pinsmc_us": o, "port_us": p, "speed_up": p / o, "same_q": gap}


def agreement(name: str) -> float:
    """Max |q_mujoco - q_pinsmc| [rad] after 2 s on the unperturbed model (same dynamics check)."""
    robot, plant, ctrl, ref = case(name, mass_scale=1.0)
    result = simulate(plant, ctrl, ref, path="python")
    return float(np.abs(MujocoLoop(robot, ref, mass_scale=1.0).final_q() - result.q[-1]).max())


def main() -> dict[str, dict[str, float]]:
    """Print and return per robot: each path's step, MuJoCo's, the bare calls', the hand loop's [us] and ratios."""
    peer = mujoco_peer.available()
    built = compiled.missing() is None
    print(f"closed-loop step (computed torque + RK4 plant at 1 ms), median of {REPEATS} x {STEPS} steps")
    if not peer:
        print("MuJoCo peer skipped: the 'mujoco' package is not installed (pip install 'pinsmc[bench]')")
    if not built:
        print(f"compiled path skipped: {compiled.missing()}")
    print(f"{'robot':<11}{'compiled':>9}{'python':>8}{'MuJoCo':>8}{'hand':>7}{'bare':>7}{'plant':>7}"
          f"{'comp/MuJoCo':>12}{'py/MuJoCo':>10}{'py/hand':>8}{'hand/bare':>10}{'target':>28}{'same q':>9}"
          f"{'same':>5}{'exact':>6}  [us per step]")
    results = {}
    for name in ROBOTS:
        robot, plant, ctrl, ref = case(name)
        mj = MujocoLoop(robot, ref) if peer else None
        hand = HandLoop(robot, plant, ref)
        alone = PlantAlone(plant, ctrl, ref) if built else None
        times: dict[str, list[float]] = {key: [] for key in ("compiled", "python", "bare", "hand", "mujoco", "plant")}
        for _ in range(REPEATS):  # interleaved, so all see the same machine load
            if built:
                times["compiled"].append(time_pinsmc(plant, ctrl, ref, path="compiled"))
            times["python"].append(time_pinsmc(plant, ctrl, ref, path="python"))
            times["bare"].append(time_bare(robot, plant))
            times["hand"].append(hand.time())
            if mj is not None:
                times["mujoco"].append(mj.time())
            if alone is not None:
                times["plant"].append(alone.time())
        us = {key: statistics.median(value) * 1e6 if value else float("nan") for key, value in times.items()}
        c, py, m, f, b = us["compiled"], us["python"], us["mujoco"], us["hand"], us["bare"]
        results[name] = {"compiled_us": c, "python_us": py, "mujoco_us": m, "bare_us": b, "hand_us": f,
                         "plant_us": us["plant"], "compiled_vs_mujoco": c / m, "python_vs_mujoco": py / m,
                         "python_vs_hand": py / f, "hand_vs_bare": f / b, "python_vs_bare": py / b}
        kind, bound = TARGETS.get(name, ("", 0.0))
        measured = {"python/bare": py / b, "compiled/MuJoCo": c / m}.get(kind, float("nan"))
        target = f"{kind} {measured:.2f} <= {bound:g}" if kind else ""
        same = f"{agreement(name):.1e}" if peer else "-"
        python_q = simulate(plant, ctrl, ref, path="python").q[-1]
        exact_hand = "yes" if np.array_equal(hand.final_q(), python_q) else "NO"
        exact = ("yes" if np.array_equal(simulate(plant, ctrl, ref, path="compiled").q[-1], python_q) else "NO") \
            if built else "-"
        print(f"{name:<11}{c:>9.1f}{py:>8.1f}{m:>8.1f}{f:>7.1f}{b:>7.1f}{us['plant']:>7.1f}{c / m:>12.2f}"
              f"{py / m:>10.2f}{py / f:>8.2f}{f / b:>10.2f}{target:>28}{same:>9}{exact_hand:>5}{exact:>6}")
    port_comparison()
    return results


if __name__ == "__main__":
    main()
