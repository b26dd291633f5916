"""Paper 001's scenarios (Han, Tran & Tran 2021: SMC, ASMC and Nussbaum-ASMC on a 3-DOF arm) as plain data.

Mathematics and tags from ``/work/shared/seeds/EQUATIONS.md`` ("Paper 001"): [V] verbatim, [R] reconstructed,
[C] our choice. The arm is the shipped ``three_link`` URDF (uniform 2 kg, 1 m rods [C]); the controllers know
M, C, G exactly (their nominal model is the same URDF, loaded separately); the plant adds the friction
``F = Fv q' + Fc sign(q')`` of ``three_link.toml`` (``Fv = (1, 0.5, 0.5)``, ``Fc = (2, 1, 1)`` [C]) and the
actuator wiring ``B``. Section 4 [V]: sampled at 1 ms, simulation 1 with ``B = I`` (SMC vs ASMC vs the
proposed controller), simulation 2 with one, two or three actuators reversed (the proposed controller).
Use::

    case = paper001_case("asmc", wiring="healthy")
    result = case.run()

Beyond the paper (our extension, every value [C]): :func:`ur5_case`, the same controllers on the UR5 with
joints 1 and 3 (shoulder pan and elbow) miswired, to check the designs on a 6-DOF arm with a light wrist.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from pinsmc.controllers import direction_estimating as _direction  # noqa: F401  (registers "direction_asmc")
from pinsmc.controllers import nussbaum as _nussbaum  # noqa: F401  (registers "nussbaum_asmc")
from pinsmc.controllers import sliding_mode as _sliding  # noqa: F401  (registers "smc", "asmc")
from pinsmc.controllers.base import Controller
from pinsmc.controllers.registry import make
from pinsmc.errors import InvalidParameterError, UnknownNameError
from pinsmc.model import RobotModel, load_robot
from pinsmc.papers.paper000 import Scenario
from pinsmc.plant import Disturbance, Friction, Plant, Wiring
from pinsmc.references.papers import paper001_reference
from pinsmc.references.sines import MultiSine
from pinsmc.signals import Sine

ROBOT = "three_link"
SAMPLING_PERIOD = 1e-3
"""The controller's sampling time [s] (Section 4.1 [V])."""
DURATION = 10.0
"""Horizon [s] ([C]: the paper's figures are lost; 10-20 s in EQUATIONS.md)."""

_ASMC_TABLE2: dict[str, Any] = {"lam": 10.0, "k": 3.0, "eps1": 1e-3, "kappa1": (2.5e-2, 2.5e-2, 1e-2),
                                "kappa2": 5e-4}
CONTROLLERS: dict[str, tuple[str, dict[str, Any]]] = {
    "smc": ("smc", {"lam": 10.0, "k": 3.0, "eta": (30.0, 15.0, 15.0)}),
    "asmc": ("asmc", dict(_ASMC_TABLE2)),
    "nussbaum_asmc": ("nussbaum_asmc", {**_ASMC_TABLE2, "mode": "paper"}),
    "nussbaum_robust": ("nussbaum_asmc", {**_ASMC_TABLE2, "mode": "robust", "band_period": SAMPLING_PERIOD}),
    "direction_asmc": ("direction_asmc", {**_ASMC_TABLE2, "band_period": SAMPLING_PERIOD}),
}
"""Label -> (registry name, parameters). Table 2 [V]: SMC ``lambda = 10 I``, ``k = 3 I``, ``eta = 15 diag(2, 1, 1)``;
ASMC and the proposed controller ``lambda = 10 I``, ``k = 3 I``, ``eps1 = 0.001``, ``kappa1 = 1e-2 diag(2.5, 2.5,
1)``, ``kappa2 = 5e-4 I``. The two robust variants (our designs, deviations from the paper) inherit the
proposed controller's gains and add the sampling-aware band (``band_period = T``, ``band_factor = 1``) [C]:
with the fixed band the Table 2 gains run away after about 10 s at 1 kHz (the direction-estimating
controller without it diverges at about 35 s, see tests/test_paper001.py)."""

WIRING_CASES: dict[str, tuple[float, ...]] = {
    "healthy": (1.0, 1.0, 1.0),
    "joint1": (-1.0, 1.0, 1.0),
    "joints12": (-1.0, -1.0, 1.0),
    "all": (-1.0, -1.0, -1.0),
}
"""``B = diag(...)`` of Section 4 [V]: ``I`` (simulation 1), then one, two and three actuators reversed."""
MISWIRED_CASES = ("joint1", "joints12", "all")

DISTURBANCE = Sine(amplitude=(1.0, 0.5, 0.5), frequency=2.0)
"""The optional stress case ``d = [1.0, 0.5, 0.5] sin 2t`` [N m] [C] (not in the paper). The paper writes
``+ d`` on the left-hand side of the dynamics, so the plant applies ``-d``."""

# ------------------------------------------------------------------------------------ UR5 extension [C]
UR5_ROBOT = "ur5"
UR5_POSTURE = (0.0, -1.2, 1.5, -1.8, -1.57, 0.0)
"""Centre of the UR5 reference [rad]: elbow bent, wrist away from its singularities."""
UR5_AMPLITUDE, UR5_FREQUENCY = 0.3, 1.0
"""``q_d,i = posture_i + 0.3 sin(t + phase_i)`` [rad, rad/s], phases 0, 0.5, ..., 2.5 rad."""
UR5_PHASES = (0.0, 0.5, 1.0, 1.5, 2.0, 2.5)
UR5_FRICTION = {"viscous": (1.0, 1.0, 0.5, 0.2, 0.2, 0.1), "coulomb": (2.0, 2.0, 1.0, 0.3, 0.3, 0.1)}
"""Our choice [N m s/rad, N m]: the UR5 URDF ships no friction; scaled down towards the light wrist."""
UR5_MISWIRED = (-1.0, 1.0, -1.0, 1.0, 1.0, 1.0)
"""Joints 1 and 3 (shoulder pan, elbow; velocity indices 0 and 2) reversed."""
UR5_CONTROLLERS: dict[str, tuple[str, dict[str, Any]]] = {
    "smc": ("smc", {"lam": 10.0, "k": 3.0, "eta": (5.0, 5.0, 3.0, 1.0, 1.0, 0.5)}),
    "asmc": ("asmc", {**_ASMC_TABLE2, "kappa1": 1e-2, "band_period": SAMPLING_PERIOD}),
    "nussbaum_asmc": ("nussbaum_asmc", {**_ASMC_TABLE2, "kappa1": 1e-2, "mode": "paper"}),
    "nussbaum_robust": ("nussbaum_asmc", {**_ASMC_TABLE2, "kappa1": 1e-2, "mode": "robust",
                                          "band_period": SAMPLING_PERIOD}),
    "direction_asmc": ("direction_asmc", {**_ASMC_TABLE2, "kappa1": 1e-2, "band_period": SAMPLING_PERIOD}),
}
"""Our gains for the UR5 [C]: Table 2's with a scalar ``kappa1 = 1e-2`` and, except in the literal paper
mode, the sampling-aware band ``band_period = T``. The UR5 wrist is light (``M_66 ~ 0.017 kg m^2``): with
the fixed ``eps1 = 1e-3`` band the sampled chattering of ``s_6`` never enters it and the ASMC gain of joint 6
runs away (to 57 N m in 10 s, above the 28 N m effort limit)."""


def robot() -> RobotModel:
    """The paper's 3-DOF arm (plant and nominal model alike: the controller knows M, C, G)."""
    return load_robot(ROBOT)


def make_controller(label: str, nominal: RobotModel | None = None, *,
                    table: Mapping[str, tuple[str, Mapping[str, Any]]] = CONTROLLERS,
                    **overrides: Any) -> Controller:
    """Controller ``label`` (a key of :data:`CONTROLLERS`) on ``nominal`` (default: the 3-DOF arm)."""
    if label not in table:
        raise UnknownNameError("paper 001 controller", label, table)
    name, params = table[label]
    return make(name, nominal or robot(), **{**params, **overrides})


def make_plant(wiring: str | Sequence[float] = "healthy", true_robot: RobotModel | None = None, *,
               disturbance: bool = False) -> Plant:
    """``Plant(robot, [Friction(), Wiring(B)])`` with the friction defaults of the robot's side file.

    Args:
        wiring: a key of :data:`WIRING_CASES` or the diagonal of ``B``.
        true_robot: default: the 3-DOF arm.
        disturbance: add :data:`DISTURBANCE` (applied as ``-d``, the paper's sign).
    """
    arm = true_robot or robot()
    effects: list[Any] = [Friction(), Wiring(_direction_of(wiring, arm.nv))]
    if disturbance:
        amplitude = tuple(-a for a in DISTURBANCE.amplitude)  # type: ignore[attr-defined]
        effects.append(Disturbance(Sine(amplitude=amplitude, frequency=DISTURBANCE.frequency)))
    return Plant(arm, effects)


def paper001_case(controller: str = "asmc", wiring: str | Sequence[float] = "healthy", *,
                  mode: str = "sampled", dt: float | None = None, duration: float = DURATION,
                  disturbance: bool = False, **overrides: Any) -> Scenario:
    """Section 4: controller ``label`` tracking ``q_d = 0.5 sin t`` on every joint, from ``q_d(0)``, ``q_d'(0)``.

    Args:
        controller: a key of :data:`CONTROLLERS`.
        wiring: a key of :data:`WIRING_CASES` or the diagonal of ``B``.
        mode: ``"sampled"`` (zero-order hold at 1 ms, RK4 plant at the same step) or ``"continuous"``
            (controller inside every RK4 stage; then give a small ``dt``, e.g. 1e-5 to 2e-5 s).
        dt: plant step [s]; default: the sampling period.
        duration: horizon [s].
        disturbance: add the stress case :data:`DISTURBANCE` [C].
        overrides: controller parameters replacing the table's.
    """
    reference = paper001_reference()
    start = reference.sample(0.0)
    step = SAMPLING_PERIOD if dt is None else dt
    label = wiring if isinstance(wiring, str) else "B=" + ",".join(f"{b:g}" for b in wiring)
    name = f"paper001/{controller}/{label}/{mode}" + ("/disturbance" if disturbance else "")
    return Scenario(name, make_plant(wiring, disturbance=disturbance), make_controller(controller, **overrides),
                    reference, start.position, start.velocity, duration=duration, dt=step,
                    dt_control=SAMPLING_PERIOD if mode == "sampled" else step, mode=mode,
                    notes={"wiring": list(_direction_of(wiring))})


def ur5_reference() -> MultiSine:
    """``q_d,i = UR5_POSTURE_i + 0.3 sin(t + UR5_PHASES_i)`` [rad] [C]."""
    size = len(UR5_POSTURE)
    return MultiSine(np.full((1, size), UR5_AMPLITUDE), np.full((1, size), UR5_FREQUENCY),
                     np.asarray(UR5_PHASES)[None, :], offset=UR5_POSTURE)


def ur5_case(controller: str = "direction_asmc", wiring: Sequence[float] = UR5_MISWIRED, *,
             duration: float = DURATION, **overrides: Any) -> Scenario:
    """Our extension [C]: the UR5, friction :data:`UR5_FRICTION`, gains :data:`UR5_CONTROLLERS`, 1 kHz."""
    arm = load_robot(UR5_ROBOT)
    plant = Plant(arm, [Friction(**UR5_FRICTION), Wiring(_direction_of(wiring, arm.nv))])
    reference = ur5_reference()
    start = reference.sample(0.0)
    label = "B=" + ",".join(f"{b:g}" for b in wiring)
    ctrl = make_controller(controller, load_robot(UR5_ROBOT), table=UR5_CONTROLLERS, **overrides)
    return Scenario(f"paper001-ur5/{controller}/{label}", plant, ctrl, reference, start.position,
                    start.velocity, duration=duration, dt=SAMPLING_PERIOD, dt_control=SAMPLING_PERIOD,
                    notes={"wiring": list(wiring)})


def _direction_of(wiring: str | Sequence[float], size: int = 3) -> tuple[float, ...]:
    if isinstance(wiring, str):
        if wiring not in WIRING_CASES:
            raise UnknownNameError("paper 001 wiring case", wiring, WIRING_CASES)
        return WIRING_CASES[wiring]
    direction = tuple(float(b) for b in wiring)
    if len(direction) != size:
        raise InvalidParameterError(f"wiring: expected {size} gains, received {len(direction)}")
    return direction
