"""Paper 001's cases: SMC, ASMC and Nussbaum-ASMC on a 3-DOF arm (Han, Tran & Tran 2021).

They are built from the shipped scenarios ``paper001`` (B = I), ``paper001_joint1``, ``paper001_joints12``,
``paper001_all`` (one, two, three actuators reversed) and our UR5 extension ``paper001_ur5``
(``src/pinsmc/scenarios/data``), which hold every number with its tag from ``../shared/seeds/EQUATIONS.md``.

The controllers know M, C, G exactly (their nominal model is the same URDF, loaded separately); the plant
adds the friction of ``three_link.toml`` and the wiring ``B``. Use::

    result = paper001_case("direction_asmc", wiring="all").run()
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from pinsmc.controllers.base import Controller
from pinsmc.errors import InvalidParameterError, UnknownNameError
from pinsmc.model import RobotModel
from pinsmc.papers.case import Case, make_case, wiring_of, with_wiring
from pinsmc.plant import Disturbance
from pinsmc.scenarios import Scenario, load_scenario
from pinsmc.signals import Sine

SCENARIOS = {"healthy": "paper001", "joint1": "paper001_joint1", "joints12": "paper001_joints12",
             "all": "paper001_all"}
"""Wiring case -> shipped scenario (Section 4 [V])."""
MISWIRED_CASES = ("joint1", "joints12", "all")
WIRING_CASES: dict[str, tuple[float, ...]] = {case: wiring_of(load_scenario(name)) for case, name in SCENARIOS.items()}
"""``B = diag(...)``: ``I`` (simulation 1), then one, two and three actuators reversed."""
SAMPLING_PERIOD = float(load_scenario("paper001").data["simulation"]["dt_control"])
"""The controller's sampling time [s] (Section 4.1 [V])."""
UR5_SCENARIO = "paper001_ur5"
UR5_MISWIRED = wiring_of(load_scenario(UR5_SCENARIO))
"""Joints 1 and 3 (shoulder pan, elbow) reversed [C]."""
DISTURBANCE = Sine(amplitude=(1.0, 0.5, 0.5), frequency=2.0)
"""The optional stress case ``d = [1.0, 0.5, 0.5] sin 2t`` [N m] [C]. The paper writes ``+ d`` on the
left-hand side of the dynamics, so the plant applies ``-d``."""


def _controller_table(name: str) -> dict[str, tuple[str, dict[str, Any]]]:
    table = {}
    for spec in load_scenario(name).data["controllers"]:
        params = {k: v for k, v in spec.items() if k not in ("label", "type")}
        table[spec.get("label", spec["type"])] = (spec["type"], params)
    return table


CONTROLLERS = _controller_table("paper001")
"""Label -> (registry name, parameters): Table 2 [V], the banded ASMC and our unknown-direction laws [C]."""
UR5_CONTROLLERS = _controller_table(UR5_SCENARIO)
"""Our gains for the UR5 [C] (see ``paper001_ur5.toml``)."""


def robot() -> RobotModel:
    """The paper's 3-DOF arm (plant and nominal model alike: the controller knows M, C, G)."""
    return load_scenario("paper001").robot()


def make_controller(label: str, nominal: RobotModel | None = None, *,
                    table: Mapping[str, tuple[str, Mapping[str, Any]]] = CONTROLLERS,
                    **overrides: Any) -> Controller:
    """Controller ``label`` (a key of :data:`CONTROLLERS`) on ``nominal`` (default: the 3-DOF arm)."""
    from pinsmc.controllers import make

    if label not in table:
        raise UnknownNameError("paper 001 controller", label, table)
    name, params = table[label]
    return make(name, nominal or robot(), **{**params, **overrides})


def _scenario(wiring: str | Sequence[float]) -> Scenario:
    if isinstance(wiring, str):
        if wiring not in SCENARIOS:
            raise UnknownNameError("paper 001 wiring case", wiring, SCENARIOS)
        return load_scenario(SCENARIOS[wiring])
    direction = [float(b) for b in wiring]
    if len(direction) != 3:
        raise InvalidParameterError(f"wiring: expected 3 gains, received {len(direction)}")
    return with_wiring(load_scenario("paper001"), direction)


def _disturbance() -> Disturbance:
    return Disturbance(Sine(amplitude=tuple(-a for a in DISTURBANCE.amplitude),  # type: ignore[attr-defined]
                            frequency=DISTURBANCE.frequency))


def paper001_case(controller: str = "asmc", wiring: str | Sequence[float] = "healthy", *,
                  mode: str = "sampled", dt: float | None = None, duration: float | None = None,
                  disturbance: bool = False, **overrides: Any) -> Case:
    """Section 4: controller ``label`` tracking ``q_d = 0.5 sin t`` on every joint, from ``q_d(0)``, ``q_d'(0)``.

    Args:
        controller: a controller label of ``paper001``.
        wiring: a key of :data:`WIRING_CASES` or the diagonal of ``B``.
        mode: ``"sampled"`` (zero-order hold at 1 ms, RK4 plant at the same step) or ``"continuous"``
            (controller inside every RK4 stage; then give a small ``dt``, e.g. 1e-5 to 2e-5 s).
        dt: plant step [s]; default: the sampling period.
        duration: horizon [s] (default 10 s).
        disturbance: add the stress case :data:`DISTURBANCE` [C].
        overrides: controller parameters replacing the scenario's.
    """
    extra = [_disturbance()] if disturbance else []
    return make_case(_scenario(wiring), controller, extra_effects=extra, mode=mode, dt=dt, duration=duration,
                     **overrides)


def ur5_case(controller: str = "direction_asmc", wiring: Sequence[float] = UR5_MISWIRED, *,
             duration: float | None = None, **overrides: Any) -> Case:
    """Our extension [C]: the UR5 of ``paper001_ur5`` with the given wiring, 1 kHz."""
    scenario = load_scenario(UR5_SCENARIO)
    if tuple(wiring) != UR5_MISWIRED:
        scenario = with_wiring(scenario, wiring)
    return make_case(scenario, controller, duration=duration, **overrides)
