"""A sliding law applied through an online, model-based estimate of each actuator's direction (ours).

The estimator, its evidence window and hysteresis, and every choice marked [C] below: docs/unknown_direction.md.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from pinsmc.controllers.base import NO_SIGNALS, ControlInput, Controller, ControlOutput, clamp
from pinsmc.controllers.registry import register
from pinsmc.controllers.sliding_mode import AdaptiveSlidingModeBase
from pinsmc.controllers.unknown_direction import LAW_PARAMETERS, DesignedDirectionLaw, check_signs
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
ESTIMATOR = ("forgetting", "threshold", "hold", "direction0")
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
    bound = OUTLIER * np.sqrt(square_sum / count) if count > 0.0 else np.zeros_like(square_sum)
    gated = determined & (bound > 0.0) & (np.abs(residual) > bound)
    return np.where(gated, bound / np.where(gated, np.abs(residual), 1.0), 1.0)


def flip_evidence(gain_hat: np.ndarray, direction: np.ndarray, held: np.ndarray, threshold: float,
                  hold: float, dt: float, determined: np.ndarray | bool = True) -> tuple[np.ndarray, np.ndarray]:
    """The direction and the evidence time [s] one sample of ``dt`` later (windowed, with hysteresis) [C].

    The evidence against ``direction_i`` accumulates while ``gain_hat_i direction_i < -threshold``, is kept
    while ``-threshold <= gain_hat_i direction_i <= threshold`` and is cleared once the estimate agrees by
    more than ``threshold``; ``direction_i`` flips when the evidence has held ``hold`` seconds. Samples where
    the estimate is not ``determined`` neither add nor clear evidence.
    """
    agreement = gain_hat * direction
    grown = np.where(agreement < -threshold, held + dt, np.where(agreement > threshold, 0.0, held))
    held = np.where(determined, grown, held)
    flip = held >= hold - 0.5 * dt
    return np.where(flip, -direction, direction), np.where(flip, 0.0, held)


@register
class DirectionEstimatingASMC(AdaptiveSlidingModeBase, DesignedDirectionLaw):
    """A sliding law times an estimated direction per joint; the estimate is model-based (a hybrid law).

    Not a Nussbaum design and not the paper's: it solves paper 001's problem (an unknown sign of ``b_i`` in
    ``M q'' + C q' + G + F(q') + d = B u``) from the model identity. At each instant ``k`` (a sample, or
    the end of an integration step; period ``T``), with ``u_bar_k`` the mean command over the previous period
    (the command ``u_{k-1}`` itself when it is held, sampled mode)::

        y_k = rnea(q_k, q'_k, (q'_k - q'_{k-1}) / T)        (M a + C q' + G on the nominal model)
        v_k = (q'_k + q'_{k-1}) / 2,   d(.)_k = (.)_k - (.)_{k-1}      (increments: a constant part cancels)
        phi_k,i = (du_bar_k,i, dv_k,i, d sign(v_k,i))     (u clipped to the URDF effort limits)
        w_i = Huber's weight of the residual dy_k,i - theta_i . phi_k,i (1 within OUTLIER deviations)
        R_i <- forgetting R_i + w_i phi phi^T,   r_i <- forgetting r_i + w_i phi dy_k,i   (least squares, per joint)
        gain_hat_i = first entry of R_i^-1 r_i              (the estimate of b_i: friction and bias regressed out)
        direction_i flips once gain_hat_i direction_i < -threshold has held for ``hold`` seconds (the
        evidence is kept in the dead zone |gain_hat_i| <= threshold and cleared beyond it: hysteresis; it
        is counted only while gain_hat_i is well determined, variance inflation below INFLATION)
        u_k = diag(direction) u0_k

    The regression sees the command actually sent, so it does not depend on ``direction``. In increments
    the gravity mismatch and any slowly varying disturbance cancel, and friction (viscous and Coulomb, which
    jumps at a velocity reversal) are regressors, so none of them biases ``gain_hat``; a loss of
    effectiveness or saturation lowers ``|gain_hat|`` but not its sign; a uniform mass error scales it; the
    step a fault makes in ``dy`` (with no increment of any regressor) is an outlier that the weight bounds.
    The sliding law's own switching excites the estimate.

    A hybrid law (docs/unknown_direction.md, "The hybrid formulation"): the law's integral (or ``eta_hat``)
    and ``U' = clip(tau)``, the command's integral since the last instant, flow; the estimator's update and
    a flip are the jump map (:meth:`jump`), with ``u_bar_k = U / T`` and ``U`` restarting at 0, applied at
    every sample (sampled mode) or at the end of every integration step (continuous mode); a flip acts at
    the instant that decides it. Measured in continuous mode (RK4 at 1 ms, the 3-link arm of the robot matrix,
    8 wirings, friction x1, x1.5 and x2): ``direction`` = B from 0.013 s on (docs/unknown_direction.md).

    ``u0``: ``form="paper"`` uses paper 001's ASMC with ``B = I`` (eqs. 6, 10, 12, 13; Table 2's gains; the
    parameters of :class:`~pinsmc.controllers.sliding_mode.AdaptiveSlidingModeBase`), so once the direction
    is right the closed loop is the ASMC and the Lyapunov argument of eqs. 14-21 applies; ``form="designed"``
    (default) uses the designed acceleration-space law of :mod:`pinsmc.controllers.unknown_direction`, gains
    from :func:`pinsmc.tuning.design`.

    Logged: ``s`` [rad/s], ``direction`` (+1/-1) and ``gain_hat``.

    Args:
        form: ``"designed"`` or ``"paper"``.
        forgetting: per sample, in (0, 1) (paper form default 0.998: a 0.5 s memory at 1 kHz) [C].
        threshold: positive, the dead zone on ``gain_hat`` (paper form default 0.1; designed 0.3) [C].
        hold: [s], positive, how long the evidence must hold (paper form default 0.01 s) [C].
        direction0: the initial guess per joint, +1 or -1 (default +1, like ``N(0) = 1``).
        the rest: the law of the chosen form.
    """

    name = "direction_asmc"
    PAPER_DEFAULTS = {"lam": 10.0, "k": 3.0, "eps1": 1e-3, "kappa1": 1e-2, "kappa2": 5e-4, "eta_hat0": 0.0,
                      "band_rule": "decrease", "mu": 0.0, "band_period": 0.0, "band_factor": 1.0,
                      "boundary_layer": 0.0, "forgetting": 0.998, "threshold": 0.1, "hold": 0.01,
                      "direction0": 1.0}
    DESIGNED = (*LAW_PARAMETERS, *ESTIMATOR)

    def __init__(self, robot: RobotModel, *, form: str = "designed", lam: object = None, k: object = None,
                 eps1: object = None, kappa1: object = None, kappa2: object = None, eta_hat0: object = None,
                 band_rule: object = None, mu: object = None, band_period: object = None,
                 band_factor: object = None, boundary_layer: object = None, integral_gain: object = None,
                 eta: object = None, integral_limit: object = None, forgetting: object = None,
                 threshold: object = None, hold: object = None, direction0: object = None) -> None:
        Controller.__init__(self, robot)
        given = {"lam": lam, "k": k, "eps1": eps1, "kappa1": kappa1, "kappa2": kappa2, "eta_hat0": eta_hat0,
                 "band_rule": band_rule, "mu": mu, "band_period": band_period, "band_factor": band_factor,
                 "boundary_layer": boundary_layer, "integral_gain": integral_gain, "eta": eta,
                 "integral_limit": integral_limit, "forgetting": forgetting, "threshold": threshold,
                 "hold": hold, "direction0": direction0}
        self.setup_form(form, {key: value for key, value in given.items() if value is not None})

    def configure(self, params: dict[str, Any]) -> None:
        if self.form == "paper":
            AdaptiveSlidingModeBase.__init__(
                self, self.robot, lam=params["lam"], k=params["k"], eps1=params["eps1"], kappa1=params["kappa1"],
                kappa2=params["kappa2"], eta_hat0=params["eta_hat0"], band_rule=params["band_rule"],
                mu=params["mu"], band_period=params["band_period"], band_factor=params["band_factor"],
                smoothing=params["boundary_layer"])
        else:
            self.configure_law(params)
        self.forgetting = check_number("forgetting", params["forgetting"])
        if not 0.0 < self.forgetting < 1.0:
            raise InvalidParameterError(f"forgetting: expected a factor in (0, 1), received {params['forgetting']!r}")
        self.threshold = check_number("threshold", params.get("threshold", 0.1), positive=True)
        self.hold = check_number("hold", params["hold"], positive=True)
        self.direction0 = check_signs("direction0", params.get("direction0", 1.0), self.nv)
        n = self.nv
        self._effort = np.where(np.isfinite(self.robot.effort_limit), self.robot.effort_limit, np.inf)
        sizes = [n, n, n, n * REGRESSORS * REGRESSORS, n * REGRESSORS, n, n, n, n, n, n, 1, n * REGRESSORS, n]
        bounds = np.cumsum([0, *sizes])
        self._parts = [slice(int(a), int(b)) for a, b in zip(bounds[:-1], bounds[1:], strict=True)]

    def state_layout(self) -> dict[str, int]:
        self.require_configured()
        n = self.nv
        first = "eta_hat" if self.form == "paper" else "xi"
        return {first: n, "held_direction": n, "evidence": n, "normal": n * REGRESSORS * REGRESSORS,
                "moment": n * REGRESSORS, "v_prev": n, "command_integral": n, "mean_command_prev": n, "y_prev": n,
                "mean_v_prev": n, "residual_squares": n, "residual_count": 1, "theta": n * REGRESSORS,
                "determined": n}

    def logged_states(self) -> tuple[str, ...]:
        """The logged states: the law's integral (or gain), the held direction, its evidence, the last velocity.

        Not logged: the least-squares sums and held commands that only the estimator reads.
        """
        internal = {"normal", "moment", "command_integral", "mean_command_prev", "y_prev", "mean_v_prev",
                    "residual_squares", "residual_count", "theta", "determined"}
        return tuple(name for name in self.state_layout() if name not in internal)

    def initial_state(self) -> np.ndarray:
        self.require_configured()
        z = np.zeros(self._parts[-1].stop)
        if self.form == "paper":
            z[self._parts[0]] = self.eta_hat0
        z[self._parts[1]] = self.direction0
        return z  # the first two samples, without previous values, add nothing to the sums

    def gain_estimate(self, z: np.ndarray) -> np.ndarray:
        """``gain_hat``: the least-squares estimate of each ``b_i`` from the state (as of the last instant)."""
        return z[self._parts[12]].reshape(self.nv, REGRESSORS)[:, 0]

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        self.require_configured()
        first, direction = z[self._parts[0]], z[self._parts[1]]
        _, de, s = self.surface(x)
        if self.form == "paper":
            u0 = self.model_torque(x, de, s) - first * self.switch(s)
            rate = self.gain_rate(x.q, s, first)
        else:
            u0 = self.command(x, de, s, first)
            rate = np.where((np.abs(first) >= self._xi_max) & (s * first > 0.0), 0.0, s)
        signals = NO_SIGNALS
        if log:
            signals = {"s": s, "direction": direction, "gain_hat": self.gain_estimate(z)}
        tau = direction * u0
        derivative = np.zeros(z.size)
        derivative[self._parts[0]] = rate
        derivative[self._parts[6]] = clamp(tau, -self._effort, self._effort)
        return ControlOutput(tau, derivative, signals)

    def jump(self, x: ControlInput, z: np.ndarray, dt: float) -> np.ndarray:
        n = self.nv
        (first, direction, held, normal, moment, v_prev, command_integral, u_bar_prev, y_prev, mean_v_prev,
         squares, count, theta, determined) = (z[part] for part in self._parts)
        normal, moment = normal.reshape(n, REGRESSORS, REGRESSORS), moment.reshape(n, REGRESSORS)
        y = pin.rnea(self._model, self._data, x.q, x.v, (x.v - v_prev) / dt)
        u_bar = command_integral / dt  # the mean (clipped) command since the previous instant
        mean_v = 0.5 * (x.v + v_prev)
        if u_bar_prev.any():  # two previous periods with a command: the increments exist
            phi = np.empty((n, REGRESSORS))
            phi[:, 0], phi[:, 1] = u_bar - u_bar_prev, mean_v - mean_v_prev
            phi[:, 2] = np.sign(mean_v) - np.sign(mean_v_prev)
            dy = y - y_prev
            residual = dy - np.einsum("ij,ij->i", theta.reshape(n, REGRESSORS), phi)  # theta of the last instant
            weight = huber_weight(residual, squares, float(count[0]), determined > 0.0)
            rho = self.forgetting
            normal = rho * normal + weight[:, None, None] * phi[:, :, None] * phi[:, None, :]
            moment = rho * moment + (weight * dy)[:, None] * phi
            squares = rho * squares + weight * residual * residual
            count = rho * count + 1.0
            estimate, inflation = least_squares(normal, moment)
            theta, determined = estimate.ravel(), (inflation < INFLATION).astype(float)
            flipped, held = flip_evidence(estimate[:, 0], direction, held, self.threshold, self.hold, dt,
                                          determined > 0.0)
            if self.form == "designed":
                first = np.where(flipped != direction, 0.0, first)  # the integral restarts with the direction
            direction = flipped
        return np.concatenate([first, direction, held, normal.ravel(), moment.ravel(), x.v, np.zeros(n), u_bar, y,
                               mean_v, squares, count, theta, determined])

    def project_state(self, z_next: np.ndarray, z: np.ndarray) -> np.ndarray:
        part = self._parts[0]
        if self.form == "paper":
            z_next[part] = self.floor_gain(z[part], z_next[part])
        else:
            z_next[part] = self.clamp_integral(z_next[part])
        return z_next
