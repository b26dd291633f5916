"""A margin setup: a base scenario, the laws (its controller labels), the axes, the specification and the search.

Built from a scenario (:func:`make_setup`, its ``[margins]`` table giving the defaults) or from a robot
and law names (:func:`robot_scenario`: the designed laws on the arm's test sinusoid, saturated at the effort
limits). The ``[margins]`` table of a scenario file::

    [margins]
    controllers = ["smc", "antsmc"]      # default: every controller of the scenario
    axes = ["mass", "effectiveness"]     # default: DEFAULT_AXES
    tolerance = 0.05                     # [rad] max |e| over the metrics window
    saturated_share = 0.1                # [1] of the window, per joint
    high_frequency_rms = 2.0             # [N m] (or one per joint); default 5 % of each effort limit
    checks = 3                           # runs below the margin that must pass
    resolution = { mass_heavier = 0.1 }  # per axis, in its unit
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from pinsmc.errors import InvalidParameterError, echo
from pinsmc.margins.axes import Axis, expand, make_axis
from pinsmc.margins.search import CHECKS
from pinsmc.margins.specification import Specification
from pinsmc.model import RobotModel
from pinsmc.scenarios import Scenario, ScenarioError, validate_scenario_data
from pinsmc.scenarios.schema import Locator, read_text

DEFAULT_AXES = ("mass", "effectiveness")
"""The axes searched when none are named: both mass axes and the loss of effectiveness of every joint."""
DEFAULT_LAWS = ("computed_torque", "smc", "asmc", "ntsmc", "antsmc", "monitoring_smc")
"""The laws of ``pinsmc margins ROBOT`` when none are named."""
DURATION = 4.0
"""[s]: the default run of a robot's setup: one cycle of the 0.25 Hz test sinusoid."""
SETTLE = 1.0
"""[s]: the metrics window starts here (after the reaching phase) and ends with the run."""
PERIOD = 1e-3
"""[s]: the default control period (also the plant's step) of a robot's setup."""
TEST_FREQUENCY_HZ = 0.25
"""[Hz]: the test sinusoid's frequency (the same as ``pinsmc tune --out``)."""
FORMAT = 1
"""Version of a setup's identity."""


@dataclass(frozen=True)
class MarginSetup:
    """What to search: every law on every axis of the base scenario.

    Attributes:
        scenario: the base scenario (every axis's nominal run).
        laws: controller labels of ``scenario``.
        axes: the axes, bound to the scenario (:func:`pinsmc.margins.axes.make_axis`).
        specification: what a run must meet.
        resolutions: the bracket's width per axis name, in the axis's unit (default: the axis's own).
        checks: runs below the margin that must pass too.
    """

    scenario: Scenario
    laws: tuple[str, ...]
    axes: tuple[Axis, ...]
    specification: Specification = field(default_factory=Specification)
    resolutions: Mapping[str, float] = field(default_factory=dict)
    checks: int = CHECKS

    def __post_init__(self) -> None:
        if not self.laws:
            raise InvalidParameterError("controllers: name at least one law")
        unknown = [label for label in self.laws if label not in self.scenario.labels]
        if unknown:
            raise InvalidParameterError(f"controllers: {echo(unknown)} are not controllers of scenario "
                                        f"{self.scenario.name!r}; its labels: {', '.join(self.scenario.labels)}")
        if len(set(self.laws)) != len(self.laws):
            raise InvalidParameterError(f"controllers: repeated labels in {echo(list(self.laws))}")
        if not self.axes:
            raise InvalidParameterError("axes: name at least one axis")
        names = [axis.name for axis in self.axes]
        if len(set(names)) != len(names):
            raise InvalidParameterError(f"axes: repeated axes in {echo(names)}")
        for name, value in self.resolutions.items():
            if name not in names:
                raise InvalidParameterError(f"resolution: {name!r} is not an axis of the setup ({', '.join(names)})")
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise InvalidParameterError(f"resolution.{name}: expected a positive number in the axis's unit, "
                                            f"received {echo(value)}")
        if not (isinstance(self.checks, int) and not isinstance(self.checks, bool) and 0 <= self.checks <= 20):
            raise InvalidParameterError(f"checks: expected a whole number in 0..20, received {echo(self.checks)}")

    @property
    def name(self) -> str:
        return self.scenario.name

    def resolution(self, axis: Axis) -> float:
        """The bracket's width searched on ``axis``, in its unit."""
        return float(self.resolutions.get(axis.name, axis.resolution))

    def run_data(self, axis: Axis, value: float) -> dict[str, Any]:
        """The scenario data of the run of ``axis`` at ``value`` (the base's at the nominal value)."""
        return axis.data(dict(self.scenario.data), value)

    @cached_property
    def joints(self) -> tuple[list[str], np.ndarray]:
        """The base robot's joint names and effort limits [N m]."""
        robot = self.scenario.robot()
        return list(robot.dof_names), robot.effort_limit

    def describe(self) -> dict[str, Any]:
        """JSON-friendly description (the manifest of its output folder)."""
        return {"format": FORMAT, "scenario": self.scenario.name, "laws": list(self.laws),
                "axes": [{"name": a.name, "unit": a.unit, "nominal": a.nominal, "end": a.end,
                          "resolution": self.resolution(a), "description": a.description} for a in self.axes],
                "specification": self.specification.as_dict(), "checks": self.checks}

    @cached_property
    def hash(self) -> str:
        """Identity of the setup: its description and its base scenario's data."""
        text = json.dumps({"setup": self.describe(), "data": self.scenario.data}, sort_keys=True,
                          separators=(",", ":"), default=str)
        return hashlib.sha256(text.encode()).hexdigest()


def make_setup(scenario: Scenario, laws: Sequence[str] | None = None, axes: Sequence[str] | None = None, *,
               specification: Specification | None = None, resolutions: Mapping[str, float] | None = None,
               checks: int | None = None) -> MarginSetup:
    """A setup of ``scenario``: the arguments given win over its ``[margins]`` table, which wins over the defaults."""
    table = scenario.data.get("margins", {})
    where = _Where(scenario)
    laws = list(laws or table.get("controllers") or scenario.labels)
    names = expand(list(axes or table.get("axes") or DEFAULT_AXES))
    robot = scenario.robot()
    bound = []
    for name in names:
        try:
            bound.append(make_axis(name, scenario, robot))
        except InvalidParameterError as exc:
            if axes is None and "axes" in table:
                raise where.error("axes", str(exc)) from exc
            raise
    if specification is None:
        try:
            specification = Specification(**{k: table[k] for k in ("tolerance", "saturated_share",
                                                                   "high_frequency_rms") if k in table})
        except InvalidParameterError as exc:
            key = str(exc).split(":")[0]
            raise where.error(key, str(exc)) from exc
    chosen = {**table.get("resolution", {}), **(resolutions or {})}
    try:
        return MarginSetup(scenario, tuple(laws), tuple(bound), specification, chosen,
                           table.get("checks", CHECKS) if checks is None else checks)
    except InvalidParameterError as exc:
        key = str(exc).split(":")[0].split(".")[0]
        if key in table or key == "resolution" and "resolution" in table:
            raise where.error(key, str(exc)) from exc
        raise


class _Where:
    """Errors in a scenario's ``[margins]`` table, naming the file, the key and its line."""

    def __init__(self, scenario: Scenario) -> None:
        self.scenario = scenario

    def error(self, key: str, message: str) -> ScenarioError:
        path = self.scenario.path
        line = Locator(read_text(path)).line("margins", key) if path is not None and path.is_file() else None
        return ScenarioError(f"[margins] {message}", file=path, key=f"margins.{key}", line=line)


def robot_scenario(source: str, laws: Sequence[str] = DEFAULT_LAWS, *, period: float = PERIOD,
                   duration: float = DURATION, lock: Sequence[str] = ()) -> Scenario:
    """The base scenario of a robot's setup (``pinsmc margins ROBOT``).

    Each law on the URDF model, the plant the URDF saturated at its effort limits, the 0.25 Hz test sinusoid
    around the least gravity-loaded posture (as ``pinsmc tune --out`` writes),
    the plant stepped at the control ``period`` [s], the metrics window from :data:`SETTLE` to ``duration`` [s].

    A designed law's gains are designed here for the robot and the period (``pinsmc tune``); another law keeps
    its defaults.
    """
    from pinsmc import controllers
    from pinsmc.model import load_robot
    from pinsmc.model.posture import quiet_posture, sinusoid_amplitudes

    robot: RobotModel = load_robot(source, lock_joints=list(lock))
    if Path(source).expanduser().is_file():  # a URDF file: absolute, so that a worker anywhere finds it
        source = str(Path(source).expanduser().resolve())
    if not (isinstance(duration, int | float) and duration > SETTLE):
        raise InvalidParameterError(f"duration: expected more than the {SETTLE:g} s the window leaves out [s], "
                                    f"received {echo(duration)}")
    designed = set(controllers.designable())
    entries = []
    for law in laws:
        controllers.registry.parameter_names(law)  # an unknown law fails here, listing the known ones
        params = controllers.design(law, robot, period).params if law in designed else {}
        entries.append({"label": law, "type": law, **params})
    phase = [round(2 * math.pi * k / robot.nv, 4) for k in range(robot.nv)]
    data: dict[str, Any] = {
        "name": f"margins_{robot.name}",
        "description": f"margins of {', '.join(laws)} on {robot.name} at period = {period:g} s",
        "robot": {"source": source, **({"lock_joints": list(lock)} if lock else {})},
        "effects": [{"type": "saturation"}],
        "reference": {"type": "sinusoid", "amplitude": [float(a) for a in sinusoid_amplitudes(robot)],
                      "frequency_hz": TEST_FREQUENCY_HZ, "phase": phase,
                      "offset": [round(float(x), 4) for x in quiet_posture(robot)]},
        "controllers": entries,
        "simulation": {"duration": float(duration), "dt": float(period), "period": float(period)},
        "metrics": {"window": [SETTLE, float(duration)]},
    }
    return validate_scenario_data(data, data["name"])
