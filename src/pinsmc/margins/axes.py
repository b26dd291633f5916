"""Axes of degradation: one-parameter families of changes to a scenario, each with its unit and its end.

An :class:`Axis` maps a value to a change of the scenario's data. Its ``nominal`` value leaves the base scenario
as it is (every axis shares that run); the search moves from ``nominal`` towards ``end`` (the
physical end of the axis, or the bound of the search where the axis has none). Every axis is relative to the
base scenario: ``mass_heavier = 2`` doubles the masses the base's plant has, whatever they are.

The built-in axes (:data:`AXES`; docs/margins.md gives each one's definition):

==================  ==============================  =========  ==========================================
name                value                           nominal    end
==================  ==============================  =========  ==========================================
mass_heavier        true-to-base mass factor [1]    1          :data:`HEAVIEST` (10)
mass_lighter        true-to-base mass factor [1]    1          :data:`LIGHTEST` (0.05)
payload             point mass at the tool [kg]     0          the arm's total mass
friction            x the unit friction [1]         0          :data:`MOST_FRICTION` (20)
effectiveness       remaining effectiveness [1]     1          0 (every joint; ``effectiveness:JOINT``: one)
bias                share of the effort limit [1]   0          1
control_period      control period [s]              the base   :data:`SLOWEST` (50) base periods
delay               computation delay [samples]     the base   the base + :data:`MOST_DELAY` (64)
encoder             encoder resolution [bits]       the base   :data:`COARSEST_BITS` (1)
disturbance         share of the effort limit [1]   0          1 (a sine of :data:`DISTURBANCE_HZ`)
==================  ==============================  =========  ==========================================

``mass`` names both mass axes. New axes: :func:`register_axis` with a factory ``(scenario, robot, qualifier)
-> Axis``; an axis that writes one scenario key is ``Axis(..., apply=assigner("simulation.key"))``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, MutableMapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from pinsmc.errors import InvalidParameterError, UnknownNameError, echo
from pinsmc.sweep.targets import assign

if TYPE_CHECKING:
    from pinsmc.model import RobotModel
    from pinsmc.scenarios import Scenario

HEAVIEST = 10.0
"""End of ``mass_heavier``: ten times the base's masses (a bound of the search, not a physical end)."""
LIGHTEST = 0.05
"""End of ``mass_lighter``: a twentieth of the base's masses (masses stay positive)."""
MOST_FRICTION = 20.0
"""End of ``friction``: twenty times the unit friction (a bound of the search)."""
SLOWEST = 50
"""End of ``control_period``: fifty times the base's period (a bound of the search)."""
MOST_DELAY = 64
"""End of ``delay``: the base's computation delay plus 64 samples (a bound of the search)."""
EXACT_BITS = 32
"""Nominal of ``encoder`` on a base that reads the exact position: 32 bits (``2 pi / 2**32 = 1.5e-9 rad``)."""
COARSEST_BITS = 1
"""End of ``encoder``: one bit, two counts per turn (the physical end)."""
ENCODER_VELOCITY = "backward_difference"
"""The velocity estimator of the ``encoder`` axis's runs when the base's ``[sensing]`` states none."""
DISTURBANCE_HZ = 1.0
"""[Hz]: frequency of the ``disturbance`` axis's sine torque."""
FRICTION_SHARES = (0.05, 0.10)
"""Unit friction of an arm without friction coefficients: viscous at the peak reference speed and Coulomb, as these
shares of each joint's largest nominal torque along the reference (as ``pinsmc tune --out`` writes)."""
BRACKET_STEPS = 16
"""The first bracketing step is this fraction of the axis's span (``|end - nominal| / 16``)."""

Apply = Callable[[MutableMapping[str, Any], float], None]
"""``apply(data, value)``: change the scenario ``data`` (a private copy) in place for ``value``."""


@dataclass(frozen=True)
class Axis:
    """A one-parameter family of changes to a scenario.

    Attributes:
        name: how tables and files name it (``effectiveness:elbow_joint``).
        unit: the unit of its values (``"1"``, ``"kg"``, ``"s"``, ``"samples"``, ``"bits"``).
        nominal: the value that leaves the base scenario unchanged.
        end: the farthest value searched: the axis's physical end, or the bound of the search.
        resolution: default width of the final bracket, in the axis's unit (a setup may set another).
        apply: writes a value into a scenario's data (:data:`Apply`); never called with ``nominal``.
        integer: values are whole numbers (a delay in samples, bits of an encoder).
        description: one line for tables and docs.
    """

    name: str
    unit: str
    nominal: float
    end: float
    resolution: float
    apply: Apply
    integer: bool = False
    description: str = ""

    def __post_init__(self) -> None:
        for key in ("nominal", "end", "resolution"):
            value = getattr(self, key)
            if not (isinstance(value, int | float) and math.isfinite(value)):
                raise InvalidParameterError(f"axis {self.name!r}: {key} must be a finite number, received "
                                            f"{echo(value)}")
        if self.end == self.nominal:
            raise InvalidParameterError(f"axis {self.name!r}: end = nominal = {self.nominal:g}; the axis has no span")
        if not self.resolution > 0:
            raise InvalidParameterError(f"axis {self.name!r}: resolution must be positive, received "
                                        f"{self.resolution!r}")

    @property
    def span(self) -> float:
        """``|end - nominal|``: the distance the search may go."""
        return abs(self.end - self.nominal)

    def at(self, distance: float) -> float:
        """The value ``distance`` from ``nominal`` towards ``end`` (rounded for an integer axis)."""
        value = self.nominal + math.copysign(min(distance, self.span), self.end - self.nominal)
        return float(round(value)) if self.integer else float(value)

    def distance(self, value: float) -> float:
        """How far ``value`` lies from ``nominal`` towards ``end``."""
        return abs(value - self.nominal)

    def with_resolution(self, resolution: float) -> Axis:
        """The same axis with another resolution."""
        return Axis(self.name, self.unit, self.nominal, self.end, resolution, self.apply, self.integer,
                    self.description)

    def data(self, base: MutableMapping[str, Any], value: float) -> dict[str, Any]:
        """A copy of the scenario ``base`` data at ``value`` (``base`` itself is not changed)."""
        import copy

        data = copy.deepcopy(dict(base))
        if value != self.nominal:
            self.apply(data, value)
        return data


AxisFactory = Callable[["Scenario", "RobotModel", "str | None"], Axis]
"""``factory(scenario, robot, qualifier) -> Axis``; ``qualifier`` is what follows ``:`` in the name (or None)."""
AXES: dict[str, AxisFactory] = {}
"""The axes by name (:func:`register_axis`)."""
GROUPS: dict[str, tuple[str, ...]] = {"mass": ("mass_heavier", "mass_lighter")}
"""Names that stand for several axes."""


def register_axis(name: str, factory: AxisFactory) -> AxisFactory:
    """Make ``factory`` reachable as axis ``name`` (``pinsmc margins --axis NAME``, ``[margins] axes``)."""
    if not name or ":" in name or name in GROUPS:
        raise InvalidParameterError(f"axis name {echo(name)}: expected a plain name, not ':' or a group "
                                    f"({', '.join(GROUPS)})")
    AXES[name] = factory
    return factory


def known_axes() -> list[str]:
    """Every axis and group name."""
    return sorted({*AXES, *GROUPS})


def expand(names: list[str] | tuple[str, ...]) -> list[str]:
    """The axis names, groups replaced by their members, repeats dropped (first kept)."""
    out: list[str] = []
    for name in names:
        for member in GROUPS.get(name, (name,)):
            if member not in out:
                out.append(member)
    return out


def make_axis(name: str, scenario: Scenario, robot: RobotModel) -> Axis:
    """The axis ``name`` (``kind`` or ``kind:qualifier``) bound to ``scenario``'s base and ``robot``."""
    if not isinstance(name, str):
        raise InvalidParameterError(f"axis: expected a name, received {echo(name)}")
    kind, colon, qualifier = name.partition(":")
    if kind not in AXES:
        raise UnknownNameError("axis", kind, known_axes())
    return AXES[kind](scenario, robot, qualifier if colon else None)


def assigner(target: str) -> Apply:
    """An :data:`Apply` that writes the value to one scenario key (a target path, :mod:`pinsmc.sweep.targets`)."""
    def apply(data: MutableMapping[str, Any], value: float) -> None:
        assign(data, target, value)

    return apply


def _no_qualifier(kind: str, qualifier: str | None) -> None:
    if qualifier is not None:
        raise InvalidParameterError(f"axis {kind!r} takes no ':{qualifier}'")


def _add_effect(data: MutableMapping[str, Any], effect: dict[str, Any]) -> None:
    data.setdefault("effects", []).append(effect)


def _list(values: np.ndarray) -> list[float]:
    return [float(v) for v in values]


# ----------------------------------------------------------------------------------------------- built-ins
def _mass(kind: str, end: float, resolution: float, what: str) -> AxisFactory:
    def factory(scenario: Scenario, robot: RobotModel, qualifier: str | None) -> Axis:
        _no_qualifier(kind, qualifier)
        base = scenario.data["robot"].get("true", {}).get("mass_scale", 1.0)

        def apply(data: MutableMapping[str, Any], value: float) -> None:
            true = data["robot"].setdefault("true", {})
            true["mass_scale"] = {k: value * v for k, v in base.items()} if isinstance(base, dict) else value * base

        return Axis(kind, "1", 1.0, end, resolution, apply, description=f"the plant's masses and inertias {what} "
                    "than the base's, as a factor")

    return factory


def _payload(scenario: Scenario, robot: RobotModel, qualifier: str | None) -> Axis:
    _no_qualifier("payload", qualifier)
    if "payload" in scenario.data["robot"].get("true", {}):
        raise InvalidParameterError("axis 'payload': the base scenario's robot.true already has a payload; remove it "
                                    "(the axis adds its own at the tool)")
    frame = tool_frame(robot)

    def apply(data: MutableMapping[str, Any], value: float) -> None:
        data["robot"].setdefault("true", {})["payload"] = {"mass": value, "frame": frame}

    return Axis("payload", "kg", 0.0, round(robot.total_mass, 3), 0.01 * max(robot.total_mass, 1e-3), apply,
                description=f"a point mass at frame {frame!r} (the plant only) [kg]")


def tool_frame(robot: RobotModel) -> str:
    """The frame a payload goes on: the last frame of the model (the tool of a serial arm)."""
    return str(robot.pin_model.frames[len(robot.pin_model.frames) - 1].name)


def _friction(scenario: Scenario, robot: RobotModel, qualifier: str | None) -> Axis:
    _no_qualifier("friction", qualifier)
    viscous, coulomb = robot.friction.viscous, robot.friction.coulomb
    if not (np.any(viscous > 0) or np.any(coulomb > 0)):
        viscous, coulomb = unit_friction(scenario, robot)

    def apply(data: MutableMapping[str, Any], value: float) -> None:
        _add_effect(data, {"type": "friction", "viscous": _list(value * viscous), "coulomb": _list(value * coulomb)})

    return Axis("friction", "1", 0.0, MOST_FRICTION, 0.05, apply,
                description="joint friction added to the plant, as a multiple of the unit friction")


def unit_friction(scenario: Scenario, robot: RobotModel) -> tuple[np.ndarray, np.ndarray]:
    """Viscous [N m s/rad] and Coulomb [N m] coefficients of :data:`FRICTION_SHARES` along the base's reference."""
    reference = scenario.reference()
    duration = float(scenario.data["simulation"]["duration"])
    grid = reference.sample_grid(np.linspace(0.0, duration, 200))
    torque = np.array([np.abs(robot.inverse_dynamics(robot.configuration_from_coordinates(p), v, a))
                       for p, v, a in zip(grid.position, grid.velocity, grid.acceleration, strict=True)]).max(axis=0)
    speed = np.abs(grid.velocity).max(axis=0)
    viscous_share, coulomb_share = FRICTION_SHARES
    return viscous_share * torque / np.maximum(speed, 1e-9), coulomb_share * torque


def _effectiveness(scenario: Scenario, robot: RobotModel, qualifier: str | None) -> Axis:
    if qualifier is None:
        def apply(data: MutableMapping[str, Any], value: float) -> None:
            _add_effect(data, {"type": "loss_of_effectiveness", "effectiveness": value})

        return Axis("effectiveness", "1", 1.0, 0.0, 0.01, apply,
                    description="remaining effectiveness of every actuator (0.7: a 30 % loss)")
    robot.joint_index(qualifier)  # an unknown joint fails here, listing the joints

    def apply_one(data: MutableMapping[str, Any], value: float) -> None:
        _add_effect(data, {"type": "loss_of_effectiveness", "effectiveness": {qualifier: value}})

    return Axis(f"effectiveness:{qualifier}", "1", 1.0, 0.0, 0.01, apply_one,
                description=f"remaining effectiveness of the actuator of {qualifier}")


def _limits(robot: RobotModel, kind: str) -> np.ndarray:
    limit = robot.effort_limit
    if not np.all(np.isfinite(limit)):
        missing = [n for n, x in zip(robot.dof_names, limit, strict=True) if not np.isfinite(x)]
        raise InvalidParameterError(f"axis {kind!r} is a share of each joint's effort limit; the robot gives none "
                                    f"for {', '.join(missing)} (URDF <limit effort>)")
    return limit


def _bias(scenario: Scenario, robot: RobotModel, qualifier: str | None) -> Axis:
    _no_qualifier("bias", qualifier)
    limit = _limits(robot, "bias")

    def apply(data: MutableMapping[str, Any], value: float) -> None:
        _add_effect(data, {"type": "bias", "bias": _list(value * limit)})

    return Axis("bias", "1", 0.0, 1.0, 0.005, apply,
                description="a constant actuator bias, as a share of each joint's effort limit")


def _disturbance(scenario: Scenario, robot: RobotModel, qualifier: str | None) -> Axis:
    _no_qualifier("disturbance", qualifier)
    limit = _limits(robot, "disturbance")

    def apply(data: MutableMapping[str, Any], value: float) -> None:
        _add_effect(data, {"type": "disturbance",
                           "torque": {"amplitude": _list(value * limit), "frequency": 2 * math.pi * DISTURBANCE_HZ}})

    return Axis("disturbance", "1", 0.0, 1.0, 0.005, apply,
                description=f"a {DISTURBANCE_HZ:g} Hz sine torque on the joints, its amplitude a share of each "
                "joint's effort limit")


def _control_period(scenario: Scenario, robot: RobotModel, qualifier: str | None) -> Axis:
    _no_qualifier("control_period", qualifier)
    settings = scenario.settings()
    if settings.mode != "sampled":
        raise InvalidParameterError("axis 'control_period' needs a sampled run (simulation.mode = 'sampled'); the "
                                    "base scenario's is continuous")
    period = settings.control_period
    steps = max(1, round(period / settings.dt))  # plant steps per period, kept

    def apply(data: MutableMapping[str, Any], value: float) -> None:
        simulation = data["simulation"]
        periods = math.ceil(settings.duration / value - 1e-9)  # whole periods, at least the base's duration
        simulation.update(period=value, dt=value / steps, duration=periods * value)

    return Axis("control_period", "s", period, SLOWEST * period, 0.05 * period, apply,
                description="the control period (the laws' gains stay those of the base)")


def _sampled(kind: str, scenario: Scenario, why: str) -> None:
    if scenario.settings().mode != "sampled":
        raise InvalidParameterError(f"axis {kind!r} needs a sampled run (simulation.mode = 'sampled': {why}); the "
                                    "base scenario's is continuous")


def _delay(scenario: Scenario, robot: RobotModel, qualifier: str | None) -> Axis:
    _no_qualifier("delay", qualifier)
    _sampled("delay", scenario, "the command is delayed by whole control samples")
    period = scenario.settings().control_period
    actuation = scenario.actuation()
    base = 0 if actuation is None else actuation.delay(period)  # delay_samples + delay_time / period
    in_time = base - (0 if actuation is None else actuation.delay_samples)

    def apply(data: MutableMapping[str, Any], value: float) -> None:
        data.setdefault("actuation", {})["delay_samples"] = int(value) - in_time  # the total is ``value``

    return Axis("delay", "samples", float(base), float(base + MOST_DELAY), 1.0, apply, integer=True,
                description="the computation delay between the controller's sample and its torque at the joints, "
                "in control periods (actuation.delay_samples)")


def _encoder(scenario: Scenario, robot: RobotModel, qualifier: str | None) -> Axis:
    _no_qualifier("encoder", qualifier)
    sensing = scenario.data.get("sensing", {})
    velocity = sensing.get("velocity", ENCODER_VELOCITY)
    if velocity != "true":
        _sampled("encoder", scenario, f"the velocity estimator {velocity!r} differentiates the sampled reading")
    nominal = _encoder_bits(sensing)

    def apply(data: MutableMapping[str, Any], value: float) -> None:
        table = data.setdefault("sensing", {})
        table["counts_per_revolution"] = float(2 ** int(value))
        table["velocity"] = velocity

    return Axis("encoder", "bits", float(nominal), float(COARSEST_BITS), 1.0, apply, integer=True,
                description=f"an encoder of 2**bits counts per turn on every joint, the velocity by {velocity!r} "
                "(sensing.counts_per_revolution)")


def _encoder_bits(sensing: Mapping[str, Any]) -> int:
    """The base's encoder [bits]: :data:`EXACT_BITS` without a quantiser, else log2 of its counts per turn."""
    if "resolution" in sensing:
        raise InvalidParameterError(f"axis 'encoder': the base scenario's sensing.resolution = "
                                    f"{echo(sensing['resolution'])} is not a number of bits; state the encoder as "
                                    "sensing.counts_per_revolution = 2**bits (one number for every joint), or none")
    counts = sensing.get("counts_per_revolution")
    if counts is None:
        return EXACT_BITS
    bits = math.log2(counts) if isinstance(counts, int | float) and counts > 0 else math.nan
    if not (bits.is_integer() and COARSEST_BITS < bits):
        raise InvalidParameterError(f"axis 'encoder': the base scenario's sensing.counts_per_revolution = "
                                    f"{echo(counts)}; expected one number 2**bits with bits > {COARSEST_BITS} (the "
                                    "axis's nominal, in bits)")
    return int(bits)


for _name, _factory in (("mass_heavier", _mass("mass_heavier", HEAVIEST, 0.05, "heavier")),
                        ("mass_lighter", _mass("mass_lighter", LIGHTEST, 0.01, "lighter")),
                        ("payload", _payload), ("friction", _friction), ("effectiveness", _effectiveness),
                        ("bias", _bias), ("control_period", _control_period), ("delay", _delay), ("encoder", _encoder),
                        ("disturbance", _disturbance)):
    register_axis(_name, _factory)
