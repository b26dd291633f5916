"""Gains of the designed (acceleration-space) sliding-mode laws from the robot, the period and the uncertainty.

Every number below is explained in docs/design.md; each constant is one of our choices [C].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pinsmc.errors import InvalidParameterError, UnknownNameError, check_number, check_positive
from pinsmc.model import RobotModel
from pinsmc.tuning.constants import CEILING
from pinsmc.tuning.unknown_direction import design_direction, design_monitoring
from pinsmc.tuning.workspace import Workspace, workspace

DEFAULT_UNCERTAINTY = 0.5
"""Default uncertainty: half of the model torque (the gravity load over the workspace) [C]."""
LAYER_GAIN_PERIOD = 0.2
"""``Gamma T``: the total linear gain of a first-order boundary layer times the period [C] (stable below 2)."""
SURFACE_RATIO = 5.0
"""``Gamma / lambda``: the surface is ten times slower than the boundary layer [C]."""
TERMINAL_LAYER_PERIOD = 0.15
"""``omega T``: the natural frequency of the second-order terminal layer times the period [C]."""
EFFORT_SHARE = 0.1
"""Besides the gravity load, every joint carries an uncertainty of this share of its effort limit (friction,
actuator effects: a few per cent of the rated torque), scaled by ``uncertainty`` [C]."""
ACCELERATION_FLOOR = 1.0
"""[rad/s^2]: the same for a joint without an effort limit, directly as an acceleration [C]."""
AUTHORITY_SHARE = 1.0
"""The switching gain is at most this share of what the joint's actuator can accelerate it [C]."""
ADAPTATION = 2.0
"""[1/s]: an estimate grows at most by this many designed values per second [C]."""
LEAKAGE = 0.2
"""[1/s]: the pull of an adaptive estimate back towards its designed value [C]."""
DAMPING_PERIOD = 0.5
"""``K_v T``: the largest slope of the terminal laws' velocity term times the period [C]."""
INTEGRAL_RATIO = 10.0
"""``omega / k0``: the conditional integrator of the terminal laws is ten times slower than their layer [C]."""
TERMINAL_EXPONENTS = (5, 3)
"""``(p_num, q_den)`` of the terminal manifold (every public reproduction uses 5/3)."""

DESIGNABLE = ("smc", "asmc", "ntsmc", "antsmc", "monitoring_smc", "direction_asmc")
OPTIONS = ("samples", "seed")


@dataclass(frozen=True)
class Design:
    """Designed gains: ``controllers.make(controller, robot, **params)`` builds the controller.

    Attributes:
        controller: the registry name.
        dt: the control period [s] the gains are designed for.
        params: parameter name -> value (lists for per-joint values), JSON- and TOML-friendly.
        reasons: parameter name -> a short note on how it was chosen.
        uncertainty: the stated (or default) uncertainty fraction.
        robot: the robot's name.
    """

    controller: str
    dt: float
    params: dict[str, Any]
    reasons: dict[str, str]
    uncertainty: float
    robot: str = ""
    workspace: Workspace | None = field(default=None, repr=False, compare=False)

    def controller_table(self, label: str | None = None) -> dict[str, Any]:
        """The ``[[controllers]]`` table of a scenario: type, label and every parameter."""
        return {"label": label or self.controller, "type": self.controller, **self.params}

    def to_toml(self, label: str | None = None) -> str:
        """The design as one ``[[controllers]]`` table, each parameter commented with its reason."""
        lines = [f"# designed by pinsmc.tuning for robot {self.robot!r}, dt = {self.dt} s, "
                 f"uncertainty = {self.uncertainty}", "[[controllers]]",
                 f'label = "{label or self.controller}"', f'type = "{self.controller}"']
        for key, value in self.params.items():
            lines.append(f"{key} = {_toml_value(value)}  # {self.reasons.get(key, '')}")
        return "\n".join(lines) + "\n"


def _toml_value(value: Any) -> str:
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return repr(float(value)) if isinstance(value, float) else repr(value)


def _rounded(values: np.ndarray) -> list[float]:
    return [float(f"{v:.4g}") for v in np.asarray(values, float)]


def design(controller: str, robot: RobotModel, dt: float, *, uncertainty: float | None = None,
           **options: Any) -> Design:
    """Design the gains of ``controller``'s designed form for ``robot`` sampled every ``dt`` [s].

    Args:
        controller: ``"smc"``, ``"asmc"``, ``"ntsmc"`` or ``"antsmc"``.
        robot: the nominal model the controller will use.
        dt: control period [s].
        uncertainty: the matched uncertainty as a fraction of the model torque (default
            :data:`DEFAULT_UNCERTAINTY`); mapped to an acceleration bound per joint through the workspace's
            ``|M^-1|`` ranges.
        options: ``samples`` and ``seed`` of :func:`pinsmc.tuning.workspace`.
    """
    if controller not in DESIGNABLE:
        raise UnknownNameError("designable controller", controller, DESIGNABLE)
    unknown = sorted(set(options) - set(OPTIONS))
    if unknown:
        raise InvalidParameterError(f"design: unknown option(s) {unknown}; accepted: {list(OPTIONS)}")
    period = check_positive("dt", dt)
    u = DEFAULT_UNCERTAINTY if uncertainty is None else check_number("uncertainty", uncertainty)
    space = workspace(robot, **options)
    eta, eta_reason = _switching_gain(space, u)
    params, reasons = _LAWS[controller](space, period, eta)
    return Design(controller, period, params, {"eta": eta_reason, **reasons}, u, robot.name, space)


def _switching_gain(space: Workspace, u: float) -> tuple[np.ndarray, str]:
    """The uncertainty bound in acceleration [rad/s^2] per joint, capped by the actuator's authority."""
    authority = space.acceleration_authority
    finite = np.isfinite(authority)
    base = np.where(finite, EFFORT_SHARE * np.where(finite, authority, 0.0), ACCELERATION_FLOOR)
    demand = u * (space.gravity_acceleration_max + base)
    eta = np.where(finite, np.minimum(demand, AUTHORITY_SHARE * np.where(finite, authority, 0.0)), demand)
    return eta, (f"[rad/s^2] = {u:g} x (max_q |M^-1(q)| |G(q)| + {EFFORT_SHARE:g} effort / max M_ii) over "
                 f"{space.samples} configurations, capped at {AUTHORITY_SHARE:g} x effort / max M_ii")


def _first_order(period: float, eta: np.ndarray) -> tuple[dict[str, Any], dict[str, str]]:
    gamma = LAYER_GAIN_PERIOD / period
    lam = gamma / SURFACE_RATIO
    k = gamma / 2.0
    layer = 2.0 * eta / gamma  # eta / layer = gamma / 2: the layer's slope adds to k to make gamma
    params = {"lam": float(f"{lam:.4g}"), "k": float(f"{k:.4g}"), "eta": _rounded(eta),
              "boundary_layer": _rounded(layer), "integral": True}
    reasons = {"lam": f"surface bandwidth [1/s] = Gamma / {SURFACE_RATIO:g}, Gamma = {LAYER_GAIN_PERIOD:g} / dt",
               "k": "linear gain [1/s] = Gamma / 2 (k dt well below 1)",
               "boundary_layer": "[rad/s] = 2 eta / Gamma: k + eta / boundary_layer = Gamma, so "
                                 f"(k + eta / phi) dt = {LAYER_GAIN_PERIOD:g}",
               "integral": "surface e' + 2 lam e + lam^2 int(e): no steady error under constant matched "
                           "uncertainty"}
    return params, reasons


def _smc(space: Workspace, period: float, eta: np.ndarray) -> tuple[dict[str, Any], dict[str, str]]:
    return _first_order(period, eta)


def _asmc(space: Workspace, period: float, eta: np.ndarray) -> tuple[dict[str, Any], dict[str, str]]:
    params, reasons = _first_order(period, eta)
    params["eta_hat0"] = params.pop("eta")
    eta_max = np.maximum(np.minimum(CEILING * eta, space.acceleration_authority), eta)
    params.update(eta_max=_rounded(eta_max), adaptation=ADAPTATION, leakage=LEAKAGE)
    reasons.update(eta_hat0=reasons.get("eta", "") + "; the estimate starts at the designed bound",
                   eta_max=f"[rad/s^2] = min({CEILING:g} eta, effort / max M_ii): the layer's slope stays below "
                           f"{(0.5 + CEILING / 2) * LAYER_GAIN_PERIOD:g} / dt",
                   adaptation=f"[1/s]: growth of at most {ADAPTATION:g} designed gains per second outside the layer",
                   leakage=f"[1/s]: return towards eta_hat0 at rate {LEAKAGE:g} (sigma-modification)")
    return params, reasons


def _terminal(period: float, eta: np.ndarray) -> tuple[dict[str, Any], dict[str, str]]:
    p_num, q_den = TERMINAL_EXPONENTS
    r = p_num / q_den
    omega = TERMINAL_LAYER_PERIOD / period
    stiffness = omega ** 2 / 2.0  # half the layer's stiffness is linear: it keeps pulling outside the layer
    layer = eta / (omega ** 2 - stiffness)
    beta = 2.0 * r * omega * (omega * layer) ** (r - 1.0)
    velocity_layer = (beta / r * period / DAMPING_PERIOD) ** (1.0 / (r - 1.0))  # (beta / r) v^(1-r) = K_v
    params = {"p_num": p_num, "q_den": q_den, "beta": _rounded(beta), "eta": _rounded(eta),
              "boundary_layer": _rounded(layer), "k": float(f"{stiffness:.4g}"),
              "integral_rate": float(f"{omega / INTEGRAL_RATIO:.4g}"),
              "velocity_layer": _rounded(velocity_layer)}
    reasons = {"p_num": "terminal exponent numerator (r = p_num / q_den = 5/3)",
               "q_den": "terminal exponent denominator",
               "beta": "critical damping of the layer at its own scale: beta = 2 r omega (omega phi)^(r-1)",
               "boundary_layer": f"[rad] = 2 eta / omega^2, omega = {TERMINAL_LAYER_PERIOD:g} / dt: with k, the "
                                 f"layer's natural frequency times dt is {TERMINAL_LAYER_PERIOD:g}",
               "k": "[1/s^2] = omega^2 / 2: the linear half of the layer's stiffness, unbounded outside the layer",
               "integral_rate": f"[1/s] = omega / {INTEGRAL_RATIO:g}: conditional integrator, no steady error "
                                "under constant matched uncertainty",
               "velocity_layer": f"[rad/s]: below it the velocity term is linear with slope {DAMPING_PERIOD:g} / dt "
                                 "(its sampled-data bound)"}
    return params, reasons


def _ntsmc(space: Workspace, period: float, eta: np.ndarray) -> tuple[dict[str, Any], dict[str, str]]:
    return _terminal(period, eta)


def _antsmc(space: Workspace, period: float, eta: np.ndarray) -> tuple[dict[str, Any], dict[str, str]]:
    params, reasons = _terminal(period, eta)
    b_hat0 = (1.0, 0.1, 0.1)
    params.update(b_hat0=list(b_hat0), b_max=[CEILING * b for b in b_hat0], gamma=[ADAPTATION] * 3,
                  leakage=LEAKAGE, rho_ceiling=CEILING)
    reasons.update(b_hat0="rho_hat_i = eta_i (b0 + b1 ||q'|| + b2 ||q'||^2): start at the designed bound",
                   b_max=f"{CEILING:g} x b_hat0: the estimates stay bounded",
                   gamma=f"[1/s]: growth of at most {ADAPTATION:g} initial values per second outside the layer",
                   leakage=f"[1/s]: return towards b_hat0 at rate {LEAKAGE:g} (sigma-modification)",
                   rho_ceiling=f"rho_hat_i <= {CEILING:g} eta_i: the layer's natural frequency stays below "
                               f"{2 * TERMINAL_LAYER_PERIOD:g} / dt")
    return params, reasons


_LAWS = {"smc": _smc, "asmc": _asmc, "ntsmc": _ntsmc, "antsmc": _antsmc,
         "monitoring_smc": design_monitoring, "direction_asmc": design_direction}


def layer_frequency(eta: float, boundary_layer: float) -> float:
    """Natural frequency [1/s] of a terminal law's boundary layer: ``sqrt(eta / phi)``."""
    return math.sqrt(eta / boundary_layer)
