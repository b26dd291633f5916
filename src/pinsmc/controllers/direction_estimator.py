"""The model-based estimate of each actuator's direction that direction_asmc and han_direction_asmc share (ours).

At each instant ``k`` (a sample, or the end of an integration step; period ``T``), with ``u_bar_k`` the mean
command over the previous period (the command ``u_{k-1}`` itself when it is held, sampled mode)::

    y_k = rnea(q_k, q'_k, (q'_k - q'_{k-1}) / T)        (M a + C q' + G on the nominal model)
    v_k = (q'_k + q'_{k-1}) / 2,   d(.)_k = (.)_k - (.)_{k-1}      (increments: a constant part cancels)
    phi_k,i = (du_bar_k,i, dv_k,i, d sign(v_k,i))     (u clipped to the URDF effort limits)
    w_i = Huber's weight of the residual dy_k,i - theta_i . phi_k,i (1 within OUTLIER deviations)
    R_i <- forgetting R_i + w_i phi phi^T,   r_i <- forgetting r_i + w_i phi dy_k,i   (least squares, per joint)
    gain_hat_i = first entry of R_i^-1 r_i              (the estimate of b_i: friction and bias regressed out)
    direction_i flips once gain_hat_i direction_i < -threshold has held for ``hold`` seconds (the
    evidence is kept in the dead zone |gain_hat_i| <= threshold and cleared beyond it: hysteresis; it
    is counted only while gain_hat_i is well determined, variance inflation below INFLATION)

The regression sees the command actually sent, so it does not depend on ``direction``. In increments the
gravity mismatch and any slowly varying disturbance cancel, and friction (viscous and Coulomb, which jumps
at a velocity reversal) are regressors, so none of them biases ``gain_hat``; a loss of effectiveness or
saturation lowers ``|gain_hat|`` but not its sign; a uniform mass error scales it; the step a fault makes
in ``dy`` (with no increment of any regressor) is an outlier that the weight bounds.

A hybrid law (docs/unknown_direction.md, "The hybrid formulation"): ``U' = clip(tau)``, the command's
integral since the last instant, flows; the estimator's update and a flip are the jump map, with
``u_bar_k = U / T`` and ``U`` restarting at 0. Every choice marked [C]: docs/unknown_direction.md.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from pinsmc.controllers.base import ControlInput, clamp
from pinsmc.controllers.reaching import PARTS as REACHING
from pinsmc.controllers.state import STATE_LIMIT, StateLayout
from pinsmc.controllers.surfaces import check_signs
from pinsmc.errors import InvalidParameterError, check_number
from pinsmc.model import RobotModel

REGRESSORS = 3
"""Per joint, in increments from one sample to the next: the command, the velocity and its sign
(``dy = gain du + f_v dv + f_c d sign(v)``)."""
RIDGE = 1e-9
"""Regularisation of the normal equations (relative to their trace) [C]."""
INFLATION = 100.0
"""Evidence counts only while the estimate of ``gain`` is well determined: its variance inflation
``R_uu (R^-1)_uu`` (1 when the command is uncorrelated with the friction regressors) is below this [C]."""
OUTLIER = 3.0
"""A sample whose residual exceeds this many residual standard deviations counts with the weight
``OUTLIER sigma / |residual|`` (Huber's): a step in the plant itself (a fault: a jump of ``dy`` with no
increment of any regressor) cannot swing the estimate [C]."""
CLIPPED_WEIGHT = 0.1
"""A sample whose increment spans a command at an effort limit (this period or the one before) weighs this much:
a clipped command is weak evidence about the direction, but not none, so a direction found wrong while the arm
saturates still flips [C]."""
_IDENTITY = np.eye(REGRESSORS)


def least_squares(normal: np.ndarray, moment: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per joint, ``theta`` of ``normal theta = moment`` (ridge-regularised) and its variance inflation.

    ``theta`` has shape ``(nv, REGRESSORS)``, the gain first; the inflation is ``R_uu (R^-1)_uu`` (``inf``
    without data), shape ``(nv,)``.
    """
    scale = np.trace(normal, axis1=1, axis2=2)[:, None, None] * RIDGE + 1e-12
    inverse = np.linalg.inv(normal + scale * _IDENTITY)
    theta = (inverse @ moment[..., None])[..., 0]
    inflation = np.where(normal[:, 0, 0] > 0.0, normal[:, 0, 0] * inverse[:, 0, 0], np.inf)
    return theta, inflation


def huber_weight(residual: np.ndarray, square_sum: np.ndarray, count: float,
                 determined: np.ndarray) -> np.ndarray:
    """Per joint, the weight of a sample: 1 within ``OUTLIER`` deviations, ``OUTLIER sigma / |r|`` beyond.

    ``sigma^2 = square_sum / count`` is the forgetting-weighted mean square residual (``count``: the
    forgetting-weighted number of samples, the same for every joint). Until the estimate is determined and
    ``sigma`` is known, every sample weighs 1.
    """
    weight = np.ones(residual.shape)
    if count > 0.0:
        bound = OUTLIER * np.sqrt(square_sum / count)
        magnitude = np.abs(residual)
        gated = determined & (bound > 0.0) & (magnitude > bound)
        if gated.any():
            weight[gated] = bound[gated] / magnitude[gated]
    return weight


def flip_evidence(gain_hat: np.ndarray, direction: np.ndarray, held: np.ndarray, threshold: float,
                  hold: float, dt: float, determined: np.ndarray | bool = True) -> tuple[np.ndarray, np.ndarray]:
    """The direction and the evidence time [s] one sample of ``dt`` later (windowed, with hysteresis) [C].

    The evidence against ``direction_i`` accumulates while ``gain_hat_i direction_i < -threshold``, is kept
    while ``-threshold <= gain_hat_i direction_i <= threshold`` and is cleared once the estimate agrees by
    more than ``threshold``; ``direction_i`` flips when the evidence has held ``hold`` seconds. Samples where
    the estimate is not ``determined`` neither add nor clear evidence.
    """
    agreement = gain_hat * direction
    held = np.where(determined & (agreement < -threshold), held + dt, held)
    held[determined & (agreement > threshold)] = 0.0
    flip = held >= hold - 0.5 * dt
    if flip.any():
        held[flip] = 0.0
        direction = np.where(flip, -direction, direction)
    return direction, held


def estimator_layout(law_state: str, n: int, forgetting: float) -> StateLayout:
    """The state of a law with internal state ``law_state`` (n,) and the estimator's parts, for ``n`` joints.

    The least-squares sums are judged in their own unit: a forgetting-weighted sum of products of two
    quantities each within :data:`~pinsmc.controllers.state.STATE_LIMIT` stays within ``STATE_LIMIT^2 /
    (1 - forgetting)``, their limit (a heavy arm's torque increments of 1e4 N m give sums of 1e8 and more).
    """
    layout = StateLayout(**{law_state: n}, held_direction=n, evidence=n, normal=(n, REGRESSORS, REGRESSORS),
                         moment=(n, REGRESSORS), v_prev=n, command_integral=n, mean_command_prev=n, y_prev=n,
                         mean_v_prev=n, residual_squares=n, residual_count=1, theta=(n, REGRESSORS), determined=n,
                         clipped_time=1, clipped_before=1)
    sums = STATE_LIMIT * STATE_LIMIT / (1.0 - forgetting)
    return layout.with_limits(normal=sums, moment=sums, residual_squares=sums)


ESTIMATOR_INTERNALS = ("normal", "moment", "command_integral", "mean_command_prev", "y_prev", "mean_v_prev",
                       "residual_squares", "residual_count", "theta", "determined", "clipped_time", "clipped_before")
"""The estimator's parts that only its own update reads (not logged)."""


class DirectionEstimator:
    """The estimator of the module docstring as a part of a law (a mixin of a Controller subclass)."""

    robot: RobotModel
    nv: int
    layout: StateLayout
    _model: pin.Model
    _data: pin.Data

    def configure_estimator(self, law_state: str, forgetting: object, threshold: object, hold: object,
                            direction0: object) -> None:
        """Validate the estimator's parameters and lay out the state with the law's own part ``law_state``."""
        self.forgetting = check_number("forgetting", forgetting)
        if not 0.0 < self.forgetting < 1.0:
            raise InvalidParameterError(f"forgetting: expected a factor in (0, 1), received {forgetting!r}")
        self.threshold = check_number("threshold", threshold, positive=True)
        self.hold = check_number("hold", hold, positive=True)
        self.direction0 = check_signs("direction0", direction0, self.nv)
        self._effort = np.where(np.isfinite(self.robot.effort_limit), self.robot.effort_limit, np.inf)
        self.layout = estimator_layout(law_state, self.nv, self.forgetting)
        self._parts = self.layout.parts
        self._no_flip = np.zeros(self.nv, dtype=bool)
        self._no_flip.flags.writeable = False

    def logged_states(self) -> tuple[str, ...]:
        """The law's own state, the held direction and its evidence, the last velocity (not the sums)."""
        return tuple(name for name in self.layout.sizes if name not in ESTIMATOR_INTERNALS and name not in REACHING)

    def gain_estimate(self, z: np.ndarray) -> np.ndarray:
        """``gain_hat``: the least-squares estimate of each ``b_i`` from the state (as of the last instant)."""
        return z[self._parts.theta].reshape(self.nv, REGRESSORS)[:, 0]

    def command_rate(self, tau: np.ndarray) -> np.ndarray:
        """``U'``: the command clipped to the effort limits [N m], integrated between instants."""
        return clamp(tau, -self._effort, self._effort)

    def estimate(self, x: ControlInput, z: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """The state right after the instant ``x`` (the estimator's jump) and which directions flipped.

        The flags are read-only; the state is a fresh vector.
        """
        n, parts = self.nv, self._parts
        v_prev, mean_command_prev = z[parts.v_prev], z[parts.mean_command_prev]
        jumped = z.copy()
        y = pin.rnea(self._model, self._data, x.q, x.v, (x.v - v_prev) / dt)
        u_bar = np.divide(z[parts.command_integral], dt, out=jumped[parts.mean_command_prev])  # mean clipped u
        mean_v = np.add(x.v, v_prev, out=jumped[parts.mean_v_prev])
        mean_v *= 0.5
        flipped = self._no_flip
        if mean_command_prev.any():  # two previous periods with a command: the increments exist
            phi = np.empty((n, REGRESSORS))
            np.subtract(u_bar, mean_command_prev, out=phi[:, 0])
            np.subtract(mean_v, z[parts.mean_v_prev], out=phi[:, 1])
            np.subtract(np.sign(mean_v), np.sign(z[parts.mean_v_prev]), out=phi[:, 2])
            dy = y - z[parts.y_prev]
            theta = z[parts.theta].reshape(n, REGRESSORS)  # of the last instant
            residual = dy - np.einsum("ij,ij->i", theta, phi)
            count = float(z[parts.residual_count][0])
            squares = z[parts.residual_squares]
            weight = huber_weight(residual, squares, count, z[parts.determined] > 0.0)
            if z[parts.clipped_time][0] > 0.0 or z[parts.clipped_before][0] > 0.0:  # the increment spans a clip
                weight *= CLIPPED_WEIGHT
            rho = self.forgetting
            normal = np.multiply(rho, z[parts.normal].reshape(n, REGRESSORS, REGRESSORS),
                                 out=jumped[parts.normal].reshape(n, REGRESSORS, REGRESSORS))
            normal += (weight[:, None] * phi)[:, :, None] * phi[:, None, :]
            moment = np.multiply(rho, z[parts.moment].reshape(n, REGRESSORS),
                                 out=jumped[parts.moment].reshape(n, REGRESSORS))
            moment += (weight * dy)[:, None] * phi
            estimate, inflation = least_squares(normal, moment)
            determined = inflation < INFLATION
            direction = z[parts.held_direction]
            new_direction, held = flip_evidence(estimate[:, 0], direction, z[parts.evidence], self.threshold,
                                                self.hold, dt, determined)
            flipped = new_direction != direction
            jumped[parts.residual_squares] = rho * squares + weight * residual * residual
            jumped[parts.residual_count] = rho * count + 1.0
            jumped[parts.theta], jumped[parts.determined] = estimate.ravel(), determined
            jumped[parts.held_direction], jumped[parts.evidence] = new_direction, held
        jumped[parts.v_prev] = x.v
        jumped[parts.command_integral] = 0.0
        jumped[parts.clipped_before], jumped[parts.clipped_time] = z[parts.clipped_time], 0.0
        jumped[parts.y_prev] = y
        return jumped, flipped

    def estimator_initial(self, law_state: str, value: object) -> np.ndarray:
        """The state at t = 0: the law's part at ``value``, the direction at ``direction0``, empty sums."""
        return self.layout.pack({law_state: value, "held_direction": self.direction0})
