"""The reaching reference of the designed laws: the initial error closed along a profile the actuators allow [C].

Every choice marked [C] is explained in docs/design.md, "Effort limits and the reaching phase".

A designed law's gains are set for the error inside its boundary layer; started far from the reference it
would ask its high gains for the whole initial error at once, saturate and overshoot. Instead, at the first
instant ``t0`` the law takes its error ``(e0, e0')`` over as a reaching offset ``r(t)`` that returns to 0 along
a quintic (minimum-jerk) profile with ``r(t0) = e0``, ``r'(t0) = e0'``, ``r''(t0) = 0`` and ``r = r' = r'' = 0``
at ``t0 + D``::

    r(t) = e0 (1 - 10 u^3 + 15 u^4 - 6 u^5) + e0' D (u - 6 u^3 + 8 u^4 - 3 u^5),   u = (t - t0) / D

and tracks ``q_d (+) r`` with the feed-forward ``q_d' + r'`` and ``q_d'' + r''``: its own error starts at 0.
One duration ``D`` for every joint, the shortest for which each joint's ``|r_i''|`` stays within
``REACHING_SHARE`` of its acceleration authority, so the joints arrive together and the demanded motion keeps
one direction through the coupling. A run that starts on the reference has ``r = 0``: the law is unchanged.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from pinsmc.controllers.base import ControlInput
from pinsmc.controllers.state import StateLayout

REACHING_SHARE = 0.25
"""The profile's acceleration is at most this share of each joint's acceleration authority (effort / max M_ii):
the rest is left to gravity, the reference and the feedback [C]."""
FREE_ACCELERATION = 10.0
"""[rad/s^2 or m/s^2]: the profile's largest acceleration on a joint without an effort limit [C]."""
POSITION_PEAK = 10.0 / math.sqrt(3.0)
"""``max |d^2/du^2 (1 - 10 u^3 + 15 u^4 - 6 u^5)|`` on ``[0, 1]``: the peak acceleration is this ``|e0| / D^2``."""
VELOCITY_PEAK = 3.95
"""``max |d^2/du^2 (u - 6 u^3 + 8 u^4 - 3 u^5)|`` on ``[0, 1]`` (3.94 at u = 0.24), rounded up: ``|e0'| / D``."""
PARTS = ("reaching", "reaching_clock")
"""The state parts of the reaching reference: ``(e0, e0')`` (2, nv) and ``(started, t0, D)`` (3)."""


def with_reaching(layout: StateLayout, nv: int) -> StateLayout:
    """``layout`` followed by the reaching parts (its own parts keep their slices and limits)."""
    extended = StateLayout(**layout.shapes, reaching=(2, nv), reaching_clock=3)  # type: ignore[arg-type]
    return extended.with_limits(**{name: limit for name, limit in layout.limits.items()})


def reaching_accelerations(effort_limit: np.ndarray, mass_diag_max: np.ndarray) -> np.ndarray:
    """The profile's largest acceleration per joint [rad/s^2]: :data:`REACHING_SHARE` of the authority."""
    limited = np.isfinite(effort_limit)
    authority = np.where(limited, effort_limit, 0.0) / mass_diag_max
    return np.where(limited, REACHING_SHARE * authority, FREE_ACCELERATION)


def reaching_duration(e0: np.ndarray, de0: np.ndarray, acceleration: np.ndarray) -> float:
    """The shortest ``D`` [s] with ``POSITION_PEAK |e0_i| / D^2 + VELOCITY_PEAK |e0'_i| / D <= acceleration_i``."""
    b, c = VELOCITY_PEAK * np.abs(de0), POSITION_PEAK * np.abs(e0)
    durations = (b + np.sqrt(b * b + 4.0 * acceleration * c)) / (2.0 * acceleration)
    return float(durations.max()) if durations.size else 0.0


def profile(elapsed: float, duration: float, e0: np.ndarray, de0: np.ndarray
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``r``, ``r'`` and ``r''`` of the module docstring at ``elapsed = t - t0`` [s] (``0 <= elapsed < D``)."""
    u = elapsed / duration
    u2, u3 = u * u, u * u * u
    position = (1.0 - 10.0 * u3 + 15.0 * u3 * u - 6.0 * u3 * u2,
                (-30.0 * u2 + 60.0 * u3 - 30.0 * u3 * u) / duration,
                (-60.0 * u + 180.0 * u2 - 120.0 * u3) / (duration * duration))
    velocity = (duration * (u - 6.0 * u3 + 8.0 * u3 * u - 3.0 * u3 * u2),
                1.0 - 18.0 * u2 + 32.0 * u3 - 15.0 * u3 * u,
                (-36.0 * u + 96.0 * u2 - 60.0 * u3) / duration)
    r, dr, ddr = (e0 * p + de0 * v for p, v in zip(position, velocity, strict=True))
    return r, dr, ddr


def shifted_input(model: pin.Model, x: ControlInput, r: np.ndarray, dr: np.ndarray, ddr: np.ndarray,
                  euclidean: bool) -> ControlInput:
    """``x`` with the reference ``q_d (+) r``, ``q_d' + r'``, ``q_d'' + r''`` (the law's error becomes ``e - r``)."""
    q_ref = x.q_ref + r if euclidean else pin.integrate(model, x.q_ref, r)
    return ControlInput(x.t, x.q, x.v, q_ref, x.v_ref + dr, x.a_ref + ddr)
