"""The designed sliding law that the unknown-direction controllers apply through their direction estimate.

In acceleration space, mapped through the nominal model (docs/unknown_direction.md, "The designed law")::

    e = q (-) q_d,   s = e' + lam e                                        [rad/s]
    a = q_d'' - lam e' - k s - integral_gain xi - eta sat(s / boundary_layer)   [rad/s^2]
    xi' = s,   |integral_gain xi| <= integral_limit                        (integral action, bounded) [C]
    u = M0(q) a + h0(q, q') = rnea(q, q', a)                               [N m]
    tau = diag(direction) u

``direction`` is the controller's estimate of ``sign(B_ii)`` (+1 or -1); how it is found is the
subclass's job. With ``direction = sign(B)`` the closed loop is, per joint,
``s' = -k s - integral_gain xi - eta sat(s / boundary_layer) + delta`` with ``delta`` the matched
uncertainty in acceleration units. The gains come from :mod:`pinsmc.tuning` (``pinsmc.tuning.unknown_direction``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from pinsmc.controllers.base import ControlInput, TwoForms, clamp, sat
from pinsmc.errors import InvalidParameterError, check_vector

LAW_PARAMETERS = ("lam", "k", "integral_gain", "eta", "boundary_layer", "integral_limit")


def check_signs(name: str, value: object, size: int) -> np.ndarray:
    """A per-joint sign vector: +1 or -1, scalar broadcast to ``(size,)``."""
    signs = check_vector(name, value, size)
    if not np.all(np.abs(signs) == 1.0):
        raise InvalidParameterError(f"{name}: expected +1 or -1 per joint, received {signs.tolist()}")
    return signs


class DesignedDirectionLaw(TwoForms):
    """The designed acceleration-space sliding law of the module docstring; not registered.

    Parameters (:meth:`configure_law`): ``lam`` [1/s], ``k`` [1/s], ``integral_gain`` [1/s^2], ``eta``
    [rad/s^2], ``boundary_layer`` [rad/s], ``integral_limit`` [rad/s^2], each positive (``eta`` and
    ``integral_gain`` non-negative), scalar or per joint.
    """

    def configure_law(self, params: dict[str, Any]) -> None:
        """Validate and store the law's gains."""
        n = self.nv
        self.lam = check_vector("lam", params["lam"], n, positive=True)
        self.k = check_vector("k", params["k"], n, positive=True)
        self.integral_gain = check_vector("integral_gain", params["integral_gain"], n, nonnegative=True)
        self.eta = check_vector("eta", params["eta"], n, nonnegative=True)
        self.boundary_layer = check_vector("boundary_layer", params["boundary_layer"], n, positive=True)
        self.integral_limit = check_vector("integral_limit", params["integral_limit"], n, positive=True)
        self._inv_layer = 1.0 / self.boundary_layer
        safe = np.where(self.integral_gain > 0.0, self.integral_gain, 1.0)
        self._xi_max = np.where(self.integral_gain > 0.0, self.integral_limit / safe, np.inf)

    def surface(self, x: ControlInput) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``e``, ``e'`` and ``s = e' + lam e``, shape ``(nv,)`` each."""
        e, de = self.tracking_error(x)
        return e, de, de + self.lam * e

    def command(self, x: ControlInput, de: np.ndarray, s: np.ndarray, xi: np.ndarray) -> np.ndarray:
        """``u = rnea(q, q', a)`` [N m] with the designed acceleration ``a`` (before the direction)."""
        a = x.a_ref - self.lam * de - self.k * s - self.integral_gain * xi - self.eta * sat(s * self._inv_layer)
        return pin.rnea(self._model, self._data, x.q, x.v, a)

    def clamp_integral(self, xi: np.ndarray) -> np.ndarray:
        """``xi`` inside ``|integral_gain xi| <= integral_limit``."""
        return clamp(xi, -self._xi_max, self._xi_max)
