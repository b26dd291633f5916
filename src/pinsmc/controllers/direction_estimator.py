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

import math
from array import array
from collections.abc import Iterator, Sequence

import numpy as np
import pinocchio as pin

from pinsmc.controllers.base import ControlInput, clamp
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


def solve_joint(normal: Sequence[float], moment: Sequence[float]) -> tuple[float, float, float, float]:
    """One joint's ``theta`` of ``normal theta = moment`` (ridge-regularised) and its variance inflation.

    ``normal`` is the 3x3 matrix ``R`` row by row (9 values), ``moment`` the vector ``r`` (3 values); the
    solve is closed-form (the adjugate over the determinant). Returns ``(gain, f_v, f_c, inflation)``, the
    inflation ``R_uu (R^-1)_uu`` (``inf`` without data).
    """
    a00, a01, a02, a10, a11, a12, a20, a21, a22 = normal
    m0, m1, m2 = moment
    scale = (a00 + a11 + a22) * RIDGE + 1e-12
    r00, r11, r22 = a00 + scale, a11 + scale, a22 + scale
    c00, c01, c02 = r11 * r22 - a12 * a21, a12 * a20 - a10 * r22, a10 * a21 - r11 * a20  # cofactors, row 0
    determinant = r00 * c00 + a01 * c01 + a02 * c02
    inverse = 1.0 / determinant if determinant else math.inf
    c10, c11, c12 = a02 * a21 - a01 * r22, r00 * r22 - a02 * a20, a01 * a20 - r00 * a21
    c20, c21, c22 = a01 * a12 - a02 * r11, a02 * a10 - r00 * a12, r00 * r11 - a01 * a10
    gain = (c00 * m0 + c10 * m1 + c20 * m2) * inverse
    viscous = (c01 * m0 + c11 * m1 + c21 * m2) * inverse
    coulomb = (c02 * m0 + c12 * m1 + c22 * m2) * inverse
    inflation = a00 * c00 * inverse if a00 > 0.0 else math.inf
    return gain, viscous, coulomb, inflation


def least_squares(normal: np.ndarray, moment: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per joint, ``theta`` of ``normal theta = moment`` (ridge-regularised) and its variance inflation.

    ``theta`` has shape ``(nv, REGRESSORS)``, the gain first; the inflation is ``R_uu (R^-1)_uu`` (``inf``
    without data), shape ``(nv,)``. Joint by joint :func:`solve_joint`.
    """
    n = normal.shape[0]
    rows = [solve_joint(a, m) for a, m in zip(normal.reshape(n, REGRESSORS * REGRESSORS).tolist(),
                                               moment.reshape(n, REGRESSORS).tolist(), strict=True)]
    solved = np.array(rows).reshape(n, REGRESSORS + 1)
    return solved[:, :REGRESSORS], solved[:, REGRESSORS]


def huber_joint(residual: float, square_sum: float, count: float, determined: bool) -> float:
    """One joint's weight of a sample: 1 within ``OUTLIER`` deviations, ``OUTLIER sigma / |r|`` beyond.

    ``sigma^2 = square_sum / count`` is the forgetting-weighted mean square residual (``count``: the
    forgetting-weighted number of samples). Until the estimate is determined and ``sigma`` is known, every
    sample weighs 1.
    """
    if count > 0.0 and determined:
        bound = OUTLIER * math.sqrt(square_sum / count)
        magnitude = abs(residual)
        if bound > 0.0 and magnitude > bound:
            return bound / magnitude
    return 1.0


def huber_weight(residual: np.ndarray, square_sum: np.ndarray, count: float,
                 determined: np.ndarray) -> np.ndarray:
    """Per joint, :func:`huber_joint`: the weight of a sample (``count`` the same for every joint)."""
    return np.array([huber_joint(r, q, count, d) for r, q, d in
                     zip(residual.tolist(), square_sum.tolist(), np.asarray(determined).tolist(), strict=True)])


def evidence_joint(gain_hat: float, direction: float, held: float, threshold: float, hold: float, dt: float,
                   determined: bool = True) -> tuple[float, float]:
    """One joint's direction and evidence time [s] one sample of ``dt`` later (windowed, with hysteresis) [C].

    The evidence against ``direction`` accumulates while ``gain_hat direction < -threshold``, is kept while
    ``-threshold <= gain_hat direction <= threshold`` and is cleared once the estimate agrees by more than
    ``threshold``; ``direction`` flips when the evidence has held ``hold`` seconds. A sample where the
    estimate is not ``determined`` neither adds nor clears evidence.
    """
    if determined:
        agreement = gain_hat * direction
        if agreement < -threshold:
            held = held + dt
        elif agreement > threshold:
            held = 0.0
    if held >= hold - 0.5 * dt:
        return -direction, 0.0
    return direction, held


def flip_evidence(gain_hat: np.ndarray, direction: np.ndarray, held: np.ndarray, threshold: float,
                  hold: float, dt: float, determined: np.ndarray | bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Per joint, :func:`evidence_joint`: the directions and the evidence times [s] one sample later."""
    known = np.broadcast_to(determined, gain_hat.shape).tolist()
    rows = [evidence_joint(g, d, h, threshold, hold, dt, k) for g, d, h, k in
            zip(gain_hat.tolist(), direction.tolist(), held.tolist(), known, strict=True)]
    new = np.array(rows).reshape(gain_hat.size, 2)
    return new[:, 0], new[:, 1]


def _rows(values: list[float], width: int) -> Iterator[tuple[float, ...]]:
    """``values`` in consecutive groups of ``width`` (one joint's row of a part)."""
    return zip(*[iter(values)] * width, strict=True)


def _sign(value: float) -> float:
    """``np.sign`` of one float (NaN stays NaN)."""
    return 1.0 if value > 0.0 else -1.0 if value < 0.0 else 0.0 if value == 0.0 else value



def estimator_layout(law_state: str, n: int, forgetting: float) -> StateLayout:
    """The state of a law with internal state ``law_state`` (n,) and the estimator's parts, for ``n`` joints.

    The least-squares sums are judged in their own unit: a forgetting-weighted sum of products of two
    quantities each within :data:`~pinsmc.controllers.state.STATE_LIMIT` stays within ``STATE_LIMIT^2 /
    (1 - forgetting)``, their limit (a heavy arm's torque increments of 1e4 N m give sums of 1e8 and more).
    """
    layout = StateLayout(**{law_state: n}, held_direction=n, evidence=n, normal=(n, REGRESSORS, REGRESSORS),
                         moment=(n, REGRESSORS), v_prev=n, command_integral=n, mean_command_prev=n, y_prev=n,
                         mean_v_prev=n, residual_squares=n, residual_count=1, theta=(n, REGRESSORS), determined=n)
    sums = STATE_LIMIT * STATE_LIMIT / (1.0 - forgetting)
    return layout.with_limits(normal=sums, moment=sums, residual_squares=sums)


ESTIMATOR_INTERNALS = ("normal", "moment", "command_integral", "mean_command_prev", "y_prev", "mean_v_prev",
                       "residual_squares", "residual_count", "theta", "determined")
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
        parts = self._parts  # two runs of adjacent parts that the update rewrites
        self._sums = slice(parts.held_direction.start, parts.moment.stop)
        self._fits = slice(parts.residual_squares.start, parts.determined.stop)
        self._no_command = [0.0] * self.nv

    def logged_states(self) -> tuple[str, ...]:
        """The law's own state, the held direction and its evidence, the last velocity (not the sums)."""
        return tuple(name for name in self.layout.sizes if name not in ESTIMATOR_INTERNALS)

    def gain_estimate(self, z: np.ndarray) -> np.ndarray:
        """``gain_hat``: the least-squares estimate of each ``b_i`` from the state (as of the last instant)."""
        return z[self._parts.theta].reshape(self.nv, REGRESSORS)[:, 0]

    def command_rate(self, tau: np.ndarray) -> np.ndarray:
        """``U'``: the command clipped to the effort limits [N m], integrated between instants."""
        return clamp(tau, -self._effort, self._effort)

    def estimate(self, x: ControlInput, z: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """The state right after the instant ``x`` (the estimator's jump) and which directions flipped.

        The flags are read-only; the state is a fresh vector. The state is read and rebuilt as one list of
        floats and the sums are updated joint by joint (:meth:`_update_sums`): for a few joints that costs
        less than array operations.
        """
        parts = self._parts
        state = z.tolist()
        v_prev = z[parts.v_prev]
        y = pin.rnea(self._model, self._data, x.q, x.v, (x.v - v_prev) / dt).tolist()
        v = x.v.tolist()
        u_bar = [integral / dt for integral in state[parts.command_integral]]  # the mean clipped command
        mean_v = [(a + b) * 0.5 for a, b in zip(v, state[parts.v_prev], strict=True)]
        flipped = self._no_flip
        if any(state[parts.mean_command_prev]):  # two previous periods with a command: the increments exist
            sums, fits, flipped = self._update_sums(state, u_bar, mean_v, y, dt)
        else:
            sums, fits = state[self._sums], state[self._fits]
        # the layout's order (estimator_layout): the law's part, the sums, the last instant's values, the fits;
        # a writable array over a buffer of doubles: half the cost of np.array(list)
        jumped = np.frombuffer(array("d", state[parts[0]] + sums + v + self._no_command + u_bar + y + mean_v + fits))
        return jumped, flipped

    def _update_sums(self, state: list[float], u_bar: list[float], mean_v: list[float], y: list[float],
                     dt: float) -> tuple[list[float], list[float], np.ndarray]:
        """The weighted least-squares and evidence update of every joint, from the state before the instant.

        Returns the new parts ``held_direction`` to ``moment`` and ``residual_squares`` to ``determined`` (flat
        lists in the layout's order) and which directions flipped.
        """
        parts, rho, threshold, hold = self._parts, self.forgetting, self.threshold, self.hold
        count = state[parts.residual_count.start]
        directions: list[float] = []
        evidence: list[float] = []
        normals: list[float] = []
        moments: list[float] = []
        squares: list[float] = []
        thetas: list[float] = []
        determined: list[float] = []
        flips: list[bool] = []
        for (u, v, y_i, u_last, v_last, y_last, (t0, t1, t2), square_sum, known, direction, held,
             (n00, n01, n02, n10, n11, n12, n20, n21, n22), (m0, m1, m2)) in zip(
                u_bar, mean_v, y, state[parts.mean_command_prev], state[parts.mean_v_prev], state[parts.y_prev],
                _rows(state[parts.theta], REGRESSORS), state[parts.residual_squares], state[parts.determined],
                state[parts.held_direction], state[parts.evidence],
                _rows(state[parts.normal], REGRESSORS * REGRESSORS), _rows(state[parts.moment], REGRESSORS),
                strict=True):
            du, dv, ds, dy = u - u_last, v - v_last, _sign(v) - _sign(v_last), y_i - y_last
            residual = dy - (t0 * du + t1 * dv + t2 * ds)
            weight = huber_joint(residual, square_sum, count, known > 0.0)
            wu, wv, ws, wy = weight * du, weight * dv, weight * ds, weight * dy
            normal = (rho * n00 + wu * du, rho * n01 + wu * dv, rho * n02 + wu * ds,
                      rho * n10 + wv * du, rho * n11 + wv * dv, rho * n12 + wv * ds,
                      rho * n20 + ws * du, rho * n21 + ws * dv, rho * n22 + ws * ds)
            moment = (rho * m0 + wy * du, rho * m1 + wy * dv, rho * m2 + wy * ds)
            gain, viscous, coulomb, inflation = solve_joint(normal, moment)
            now_known = inflation < INFLATION
            new_direction, new_held = evidence_joint(gain, direction, held, threshold, hold, dt, now_known)
            directions.append(new_direction)
            evidence.append(new_held)
            normals += normal
            moments += moment
            squares.append(rho * square_sum + weight * residual * residual)
            thetas += (gain, viscous, coulomb)
            determined.append(1.0 if now_known else 0.0)
            flips.append(new_direction != direction)
        return (directions + evidence + normals + moments, squares + [rho * count + 1.0] + thetas + determined,
                np.array(flips))

    def estimator_initial(self, law_state: str, value: object) -> np.ndarray:
        """The state at t = 0: the law's part at ``value``, the direction at ``direction0``, empty sums."""
        return self.layout.pack({law_state: value, "held_direction": self.direction0})
