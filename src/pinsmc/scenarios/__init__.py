"""Scenario files: TOML descriptions of a whole study, validated strictly, shipped ones listed by name.

Contract: :func:`load_scenario` either returns a :class:`Scenario` whose builders produce the robot, the
plant, the reference, the controllers and the simulation settings, or raises :class:`ScenarioError` naming
the key, the file and the line.
"""

from pinsmc.scenarios.scenario import (
    Scenario,
    load_scenario,
    parse_scenario,
    shipped_scenarios,
    validate_scenario_data,
)
from pinsmc.scenarios.schema import ScenarioError

__all__ = ["Scenario", "ScenarioError", "load_scenario", "parse_scenario", "shipped_scenarios",
           "validate_scenario_data"]
