"""Case: one controller of a shipped scenario, ready to simulate, with the variations the studies need."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pinsmc.controllers.base import Controller
from pinsmc.plant import Effect, Plant
from pinsmc.references.base import Reference
from pinsmc.scenarios import Scenario, load_scenario
from pinsmc.simulation import RunSettings, SimulationResult, simulate


@dataclass(frozen=True)
class Case:
    """Everything :func:`pinsmc.simulate` needs for one controller of a scenario."""

    name: str
    plant: Plant
    controller: Controller
    reference: Reference
    settings: RunSettings
    initial: Mapping[str, np.ndarray] = field(default_factory=dict)
    """``q0`` and ``v0`` of :func:`pinsmc.simulate`, when the scenario gives them."""

    @property
    def dt(self) -> float:
        """Plant integration step [s]."""
        return self.settings.dt

    @property
    def duration(self) -> float:
        """Simulated time [s]."""
        return self.settings.duration

    def run(self, **overrides: Any) -> SimulationResult:
        """Simulate (``overrides`` replace keyword arguments of :func:`pinsmc.simulate`: settings, q0, v0)."""
        result = simulate(self.plant, self.controller, self.reference, self.settings,
                          **{**self.initial, **overrides})
        result.metadata["case"] = self.name
        return result


def wiring_of(scenario: Scenario) -> tuple[float, ...]:
    """The ``signs`` of the scenario's wiring effect (all +1 when it has none)."""
    for effect in scenario.data.get("effects", []):
        if effect["type"] == "wiring":
            return tuple(float(b) for b in effect["signs"])
    return (1.0,) * scenario.robot().nv


def with_wiring(scenario: Scenario, signs: Sequence[float]) -> Scenario:
    """The scenario with its wiring effect's signs replaced."""
    effects = [dict(e, signs=list(signs)) if e["type"] == "wiring" else dict(e)
               for e in scenario.data.get("effects", [])]
    return scenario.replace(effects=effects)


def make_case(scenario: str | Scenario, label: str, *, extra_effects: Sequence[Effect] = (),
              mode: str | None = None, dt: float | None = None, duration: float | None = None,
              **controller_overrides: Any) -> Case:
    """Controller ``label`` of ``scenario`` with optional extra plant effects and simulation changes.

    Args:
        scenario: a scenario or the name of a shipped one.
        label: the controller label.
        extra_effects: effects added to the scenario's plant.
        mode: ``"sampled"`` or ``"continuous"`` (default: the scenario's).
        dt: plant step [s] (default: the scenario's); the control period stays the scenario's ``period``
            (``dt`` itself when the scenario gives none).
        duration: simulated time [s] (default: the scenario's).
        controller_overrides: parameters replacing the scenario's for this controller.
    """
    scenario = load_scenario(scenario) if isinstance(scenario, str) else scenario
    robot = scenario.robot()
    reference = scenario.reference()
    plant = scenario.plant(robot)
    if extra_effects:
        plant = Plant(plant.robot, [*plant.effects, *extra_effects], plant.actuation)
    initial = scenario.simulate_kwargs(reference, robot)
    settings: RunSettings = initial.pop("settings")
    settings = settings.replace(**{name: value for name, value in (("mode", mode), ("dt", dt), ("duration", duration))
                                   if value is not None})
    controller = scenario.controller(label, robot, **controller_overrides)
    return Case(f"{scenario.name}/{label}", plant, controller, reference, settings, initial)
