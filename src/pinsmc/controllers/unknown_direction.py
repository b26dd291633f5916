"""The designed sliding law that the unknown-direction controllers apply through their direction estimate.

In acceleration space, mapped through the nominal model (docs/unknown_direction.md, "The designed law")::

    e = q (-) q_d,   s = e' + lam e                                  [rad/s]
    a = q_d'' - lam e' - k_s s - k_i xi - K sat(s / boundary_layer)  [rad/s^2]
    xi' = s, |k_i xi| <= integral_limit                              (integral action, bounded) [C]
    u = M0(q) a + h0(q, q') = rnea(q, q', a)                         [N m]
    tau = diag(direction) u

``direction`` is the controller's estimate of ``sign(B_ii)`` (+1 or -1); how it is found is the
subclass's job. With ``direction = sign(B)`` and ``B = diag(|b_i|)`` close to the identity the closed
loop is ``s' = -k_s s - k_i xi - K sat(s / boundary_layer) + delta`` per joint, ``delta`` the matched
uncertainty in acceleration units.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from pinsmc.controllers.base import ControlInput, Controller
from pinsmc.errors import InvalidParameterError, check_number, check_vector
from pinsmc.model import RobotModel


def check_signs(name: str, value: object, size: int) -> np.ndarray:
    """A per-joint sign vector: +1 or -1, scalar broadcast to ``(size,)``."""
    signs = check_vector(name, value, size)
    if not np.all(np.abs(signs) == 1.0):
        raise InvalidParameterError(f"{name}: expected +1 or -1 per joint, received {signs.tolist()}")
    return signs


class DesignedDirectionLaw(Controller):
    """The designed acceleration-space sliding law of the module docstring; not registered.

    Every gain left at None comes from :func:`design` for ``robot`` and ``dt``.

    Args:
        robot: the nominal model.
        dt: the control period [s] the gains are designed for.
        lam: surface bandwidth [1/s], positive.
        k_s: linear reaching gain [1/s], positive.
        k_i: integral gain [1/s^2], non-negative.
        switching_gain: ``K`` [rad/s^2], non-negative.
        boundary_layer: of ``sat(s / boundary_layer)`` [rad/s], positive.
        integral_limit: bound on ``|k_i xi|`` [rad/s^2], positive.
    """

    def __init__(self, robot: RobotModel, *, dt: float, lam: object, k_s: object, k_i: object,
                 switching_gain: object, boundary_layer: object, integral_limit: object) -> None:
        super().__init__(robot)
        n = self.nv
        self.dt = check_number("dt", dt, positive=True)
        designed = design(robot, self.dt)
        self._designed = designed
        lam, k_s, k_i, switching_gain, boundary_layer, integral_limit = (
            designed[key] if value is None else value for key, value in (
                ("lam", lam), ("k_s", k_s), ("k_i", k_i), ("switching_gain", switching_gain),
                ("boundary_layer", boundary_layer), ("integral_limit", integral_limit)))
        self.lam = check_vector("lam", lam, n, positive=True)
        self.k_s = check_vector("k_s", k_s, n, positive=True)
        self.k_i = check_vector("k_i", k_i, n, nonnegative=True)
        self.switching_gain = check_vector("switching_gain", switching_gain, n, nonnegative=True)
        self.boundary_layer = check_vector("boundary_layer", boundary_layer, n, positive=True)
        self.integral_limit = check_vector("integral_limit", integral_limit, n, positive=True)
        with np.errstate(divide="ignore"):
            self._xi_max = np.where(self.k_i > 0.0, self.integral_limit / np.maximum(self.k_i, 1e-300), np.inf)

    def surface(self, x: ControlInput) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``e``, ``e'`` and ``s = e' + lam e``, shape ``(nv,)`` each."""
        e, de = self.tracking_error(x)
        return e, de, de + self.lam * e

    def command(self, x: ControlInput, de: np.ndarray, s: np.ndarray, xi: np.ndarray) -> np.ndarray:
        """``u = rnea(q, q', a)`` [N m] with the designed acceleration ``a`` (before the direction)."""
        a = x.a_ref - self.lam * de - self.k_s * s - self.k_i * xi \
            - self.switching_gain * np.clip(s / self.boundary_layer, -1.0, 1.0)
        return pin.rnea(self._model, self._data, x.q, x.v, a)

    def integral_rate(self, s: np.ndarray, xi: np.ndarray) -> np.ndarray:
        """``xi' = s``, stopped where ``|xi|`` is at its bound and ``s`` pushes outwards."""
        return np.where((np.abs(xi) >= self._xi_max) & (s * xi > 0.0), 0.0, s)

    def clamp_integral(self, xi: np.ndarray) -> np.ndarray:
        """``xi`` inside ``|k_i xi| <= integral_limit`` (sampled mode)."""
        return np.clip(xi, -self._xi_max, self._xi_max)


BANDWIDTH_PER_RATE = 0.05
"""The closed loop's rate ``omega`` is ``0.05 / dt`` (20 samples per time constant), at most 50 /s [C]."""
MAX_BANDWIDTH = 50.0
WORKSPACE_SAMPLES = 64


def design(robot: RobotModel, dt: float, tolerance: float = 0.01) -> dict[str, Any]:
    """Gains of the designed law for ``robot`` sampled every ``dt`` [s] (docs/unknown_direction.md) [C].

    ``omega = min(0.05 / dt, 50)`` [1/s]; ``k_s = 2 omega``, ``k_i = omega^2`` (a double pole of the
    ``(s, xi)`` loop at ``-omega``), ``lam = omega / 2``; ``switching_gain = omega / 5`` [rad/s^2] with a
    boundary layer ``4 switching_gain dt`` (at least 0.02 rad/s) so the switching term cannot limit-cycle at the
    sample rate; ``integral_limit`` = the largest acceleration the effort limits can give each joint over the
    workspace, ``max_q (|M0^-1(q)| tau_max)_i``.

    ``offset`` (the monitoring function's ``c_0``) is ``lam tolerance`` [rad/s]: ``tolerance`` [rad] is the
    tracking error treated as normal.
    """
    dt = check_number("dt", dt, positive=True)
    omega = min(BANDWIDTH_PER_RATE / dt, MAX_BANDWIDTH)
    switching = omega / 5.0
    reachable = _reachable_acceleration(robot)
    return {"lam": omega / 2.0, "k_s": 2.0 * omega, "k_i": omega * omega, "switching_gain": switching,
            "boundary_layer": max(4.0 * switching * dt, 0.02), "integral_limit": reachable,
            "rate": omega, "offset": np.full(robot.nv, 0.5 * omega * tolerance)}


def _reachable_acceleration(robot: RobotModel) -> np.ndarray:
    """``max_q (|M0^-1(q)| tau_max)_i`` over seeded configurations inside the joint limits [rad/s^2]."""
    rng = np.random.default_rng(0)
    effort = np.where(np.isfinite(robot.effort_limit), robot.effort_limit, 0.0)
    model, data = robot.pin_model, robot.pin_model.createData()
    reachable = np.zeros(robot.nv)
    for _ in range(WORKSPACE_SAMPLES):
        inverse = np.abs(pin.computeMinverse(model, data, robot.random_configuration(rng)))
        inverse = np.triu(inverse) + np.triu(inverse, 1).T
        reachable = np.maximum(reachable, inverse @ effort)
    return np.where(reachable > 0.0, reachable, 1.0)
