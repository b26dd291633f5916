"""Wiring matrices: unknown-direction controllers against every (or a seeded sample of) actuator wiring.

Two uses: the robot matrix of the unknown-direction controllers (any arm, the plant of the robot matrix
of docs/design.md plus a wiring ``B = diag(signs)``), and the wiring-matrix table of the paper-001 report
(the 3-link arm of the paper with its friction, every one of its 8 wirings).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from pinsmc import metrics
from pinsmc.controllers import make
from pinsmc.model import RobotModel, load_robot
from pinsmc.plant import Friction, LossOfEffectiveness, Plant, Saturation, Wiring
from pinsmc.references import Sinusoid
from pinsmc.simulation import SimulationResult, simulate

FREQUENCY = 0.25
"""Reference frequency [Hz]."""
AMPLITUDE = 0.3
"""Largest reference amplitude [rad] (and at most a sixth of the joint's range)."""
TORQUE_SHARE = 0.4
"""The posture's nominal torques along the reference stay within this share of the effort limits."""
VISCOUS_SHARE, COULOMB_SHARE = 0.05, 0.10
"""Friction at the reference's peak velocity, as shares of each joint's largest nominal torque."""
MASS_SCALE = 1.2
POSTURE_ATTEMPTS = 50
FAULT_TIME, FAULT_JOINT, FAULT_EFFECTIVENESS = 5.0, 1, 0.7
"""A 30 % loss of effectiveness on joint 2 (index 1) from 5 s."""
ROBOTS: dict[str, dict[str, Any]] = {
    "three_link": {},
    "ur5": {},
    "panda": {"lock_joints": ["panda_finger_joint1", "panda_finger_joint2"]},
}


def all_wirings(nv: int) -> list[tuple[float, ...]]:
    """Every ``B = diag(+-1)`` of an ``nv``-joint arm, ``B = I`` first."""
    return [tuple(1.0 - 2.0 * b for b in bits) for bits in itertools.product((0, 1), repeat=nv)]


def random_wirings(nv: int, count: int, seed: int) -> list[tuple[float, ...]]:
    """``count`` seeded random wirings of an ``nv``-joint arm (each sign +-1 with probability 1/2)."""
    rng = np.random.default_rng(seed)
    return [tuple(float(b) for b in rng.choice((-1.0, 1.0), size=nv)) for _ in range(count)]


@dataclass(frozen=True)
class MatrixArm:
    """A robot of the matrix with its reference and its plant's friction, derived from the nominal model."""

    robot: RobotModel
    reference: Sinusoid
    viscous: np.ndarray
    coulomb: np.ndarray

    @classmethod
    def build(cls, name: str) -> MatrixArm:
        """The arm ``name`` (a key of :data:`ROBOTS`), its posture, reference and friction."""
        robot = load_robot(name, **ROBOTS[name])
        lower, upper = robot.position_limits
        finite = np.isfinite(lower) & np.isfinite(upper) & (upper - lower < 2.0 * math.pi)
        middle = np.where(finite, 0.5 * (lower + upper), 0.0)
        span = np.where(np.isfinite(upper - lower), upper - lower, np.inf)
        amplitude = np.minimum(AMPLITUDE, span / 6.0)
        omega = 2.0 * math.pi * FREQUENCY
        rng = np.random.default_rng(0)
        share = np.inf
        for attempt in range(POSTURE_ATTEMPTS):  # the middle of the ranges, then seeded postures near it
            spread = np.where(finite, 0.25 * (upper - lower), 1.0) * (attempt > 0)
            posture = middle + spread * rng.uniform(-1.0, 1.0, robot.nv)
            reference = Sinusoid(amplitude, omega, offset=posture)
            peak = _peak_torque(robot, reference)
            share = float((peak / robot.effort_limit).max())
            if share <= TORQUE_SHARE:
                break
        else:
            raise ValueError(f"{name}: no posture keeps the nominal torques within {TORQUE_SHARE} of the effort "
                             f"limits (best {share:.2f})")
        return cls(robot, reference, VISCOUS_SHARE * peak / (amplitude * omega), COULOMB_SHARE * peak)

    def plant(self, signs: Sequence[float], friction_scale: float = 1.0) -> Plant:
        """Masses x1.2, friction (times ``friction_scale``), saturation at the URDF limits, the fault, ``B``."""
        effectiveness = np.ones(self.robot.nv)
        effectiveness[FAULT_JOINT] = FAULT_EFFECTIVENESS
        return Plant(self.robot.perturbed(mass_scale=MASS_SCALE), [
            Friction(friction_scale * self.viscous, friction_scale * self.coulomb),
            Saturation(),
            LossOfEffectiveness(effectiveness, start=FAULT_TIME),
            Wiring(list(signs)),
        ])

    def run(self, controller: str, signs: Sequence[float], *, friction_scale: float = 1.0,
            mode: str = "sampled", dt: float = 1e-3, duration: float = 10.0,
            params: Mapping[str, Any] | None = None) -> SimulationResult:
        """One case: ``controller`` (designed defaults unless ``params``) on the wired plant."""
        ctrl = make(controller, self.robot, **(params or {}))
        log_every = 1 if mode == "sampled" else max(1, round(1e-3 / dt))
        return simulate(self.plant(signs, friction_scale), ctrl, self.reference, duration=duration, dt=dt,
                        mode=mode, log_every=log_every)  # type: ignore[arg-type]


def _peak_torque(robot: RobotModel, reference: Sinusoid) -> np.ndarray:
    """Each joint's largest nominal torque along one period of the reference [N m]."""
    times = np.linspace(0.0, 1.0 / FREQUENCY, 200)
    grid = reference.sample_grid(times)
    torque = [robot.inverse_dynamics(robot.configuration_from_coordinates(q), v, a)
              for q, v, a in zip(grid.position, grid.velocity, grid.acceleration, strict=True)]
    return np.abs(np.array(torque)).max(axis=0)


@dataclass(frozen=True)
class CaseOutcome:
    """What a wiring case measured: completion, errors and whether ``direction`` matched ``B``."""

    signs: tuple[float, ...]
    completed: bool
    diverged_at: float | None
    max_error: float
    rms_error: float
    direction_right_after: float | None
    """The time [s] from which ``direction`` equals ``B`` on every joint (None: not at the end)."""

    @property
    def direction_right(self) -> bool:
        return self.direction_right_after is not None


def outcome(result: SimulationResult, signs: Sequence[float], window: tuple[float, float] = (6.0, 10.0)
            ) -> CaseOutcome:
    """Summarise one run: max and RMS |e| over ``window`` (worst joint), and when ``direction`` settled."""
    truth = np.asarray(signs, dtype=float)
    diverged = not result.success
    max_e = math.inf if diverged else float(metrics.max_error(result, *window).max())
    rms_e = math.inf if diverged else float(metrics.rms_error(result, *window).max())
    settled: float | None = None
    direction = result.signals.get("direction")
    if direction is not None and len(direction) and not diverged:
        wrong = np.any(direction != truth, axis=1)
        if not wrong[-1]:
            last = np.flatnonzero(wrong)
            settled = float(result.t[last[-1] + 1]) if last.size else float(result.t[0])
    return CaseOutcome(tuple(float(b) for b in truth), not diverged,
                       result.diverged_at if diverged else None, max_e, rms_e, settled)
