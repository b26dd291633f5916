"""Paper 001's cases: SMC, ASMC and Nussbaum-ASMC on a 3-DOF arm (Han, Tran & Tran 2021).

They are built from the shipped scenarios ``paper001`` (B = I), ``paper001_joint1``, ``paper001_joints12``,
``paper001_all`` (one, two, three actuators reversed) and our UR5 extension ``paper001_ur5``
(``src/pinsmc/studies/data``), which hold every number with its tag (docs/paper001.md).

The controllers know M, C, G exactly (their nominal model is the same URDF, loaded separately); the plant
adds the friction of ``three_link.side.toml`` and the wiring ``B``. Use::

    result = paper001_case("direction_asmc", wiring="all").run()
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from functools import cache
from typing import Any

from pinsmc.controllers.base import Controller
from pinsmc.errors import InvalidParameterError, UnknownNameError
from pinsmc.model import RobotModel
from pinsmc.plant import Disturbance
from pinsmc.scenarios import Scenario, load_scenario
from pinsmc.signals import Sine
from pinsmc.studies.case import Case, make_case, wiring_of, with_wiring

SCENARIOS = {"healthy": "paper001", "joint1": "paper001_joint1", "joints12": "paper001_joints12",
             "all": "paper001_all"}
"""Wiring case -> shipped scenario (Section 4 [V])."""
MISWIRED_CASES = ("joint1", "joints12", "all")
UR5_SCENARIO = "paper001_ur5"
DISTURBANCE = Sine(amplitude=(1.0, 0.5, 0.5), frequency=2.0)
"""The optional stress case ``d = [1.0, 0.5, 0.5] sin 2t`` [N m] [C]. The paper writes ``+ d`` on the
left-hand side of the dynamics, so the plant applies ``-d``."""


def _controller_table(name: str) -> dict[str, tuple[str, dict[str, Any]]]:
    table = {}
    for spec in load_scenario(name).data["controllers"]:
        params = {k: v for k, v in spec.items() if k not in ("label", "type")}
        table[spec.get("label", spec["type"])] = (spec["type"], params)
    return table


_LAZY: dict[str, Callable[[], Any]] = {
    "WIRING_CASES": lambda: {case: wiring_of(load_scenario(name)) for case, name in SCENARIOS.items()},
    "SAMPLING_PERIOD": lambda: float(load_scenario("paper001").data["simulation"]["period"]),
    "UR5_MISWIRED": lambda: wiring_of(load_scenario(UR5_SCENARIO)),
    "CONTROLLERS": lambda: _controller_table("paper001"),
    "UR5_CONTROLLERS": lambda: _controller_table(UR5_SCENARIO),
}
"""Values read from the scenario files on first use (importing this module reads no file):

* ``WIRING_CASES``: wiring case -> ``B = diag(...)``: ``I`` (simulation 1), then one, two, three actuators reversed.
* ``SAMPLING_PERIOD``: the controller's sampling time [s] (Section 4.1 [V]).
* ``UR5_MISWIRED``: the UR5 extension's wiring, joints 1 and 3 (shoulder pan, elbow) reversed [C].
* ``CONTROLLERS``: label -> (registry name, parameters): Table 2 [V], the banded ASMC and our
  unknown-direction laws [C].
* ``UR5_CONTROLLERS``: our gains for the UR5 [C] (``paper001_ur5.toml``).
"""


def __getattr__(name: str) -> Any:
    if name not in _LAZY:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return _lazy_value(name)


@cache
def _lazy_value(name: str) -> Any:
    return _LAZY[name]()


def robot() -> RobotModel:
    """The paper's 3-DOF arm (plant and nominal model alike: the controller knows M, C, G)."""
    return load_scenario("paper001").robot()


def make_controller(label: str, nominal: RobotModel | None = None, *,
                    table: Mapping[str, tuple[str, Mapping[str, Any]]] | None = None,
                    **overrides: Any) -> Controller:
    """Controller ``label`` (a key of :data:`CONTROLLERS`) on ``nominal`` (default: the 3-DOF arm)."""
    from pinsmc.controllers import make

    table = table if table is not None else __getattr__("CONTROLLERS")
    if label not in table:
        raise UnknownNameError("paper 001 controller", label, table)
    name, params = table[label]
    return make(name, nominal or robot(), **{**params, **overrides})


def _scenario(wiring: str | Sequence[float]) -> Scenario:
    if isinstance(wiring, str):
        if wiring not in SCENARIOS:
            raise UnknownNameError("paper 001 wiring case", wiring, SCENARIOS)
        return load_scenario(SCENARIOS[wiring])
    signs = [float(b) for b in wiring]
    if len(signs) != 3:
        raise InvalidParameterError(f"wiring: expected 3 gains, received {len(signs)}")
    return with_wiring(load_scenario("paper001"), signs)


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


def ur5_case(controller: str = "direction_asmc", wiring: Sequence[float] | None = None, *,
             duration: float | None = None, **overrides: Any) -> Case:
    """Our extension [C]: the UR5 of ``paper001_ur5`` with the given wiring (default: its own), 1 kHz."""
    scenario = load_scenario(UR5_SCENARIO)
    if wiring is not None and tuple(wiring) != wiring_of(scenario):
        scenario = with_wiring(scenario, wiring)
    return make_case(scenario, controller, duration=duration, **overrides)
