"""Gains designed for the sensor: the bandwidth and the velocity estimator for a budget of torque noise.

A law designed for perfect sensing takes the highest bandwidth the period allows (``Gamma T = 0.2`` for the
first-order laws). With an encoder, its quantisation error ``n`` (uniform, standard deviation
``resolution / sqrt(12)`` per sample) passes through the velocity estimate (a backward difference turns it into
``(n_k - n_{k-1}) / T``, of standard deviation ``resolution / (sqrt(6) T)``) and the law's velocity gain into
the commanded acceleration, and through ``M0(q)`` into the torque. The design here predicts that torque's RMS
above :data:`CUTOFF` per joint from the law's own linear loop and picks, per law:

- a **bandwidth scale** ``s`` (the law designed as for the period ``T / s``, run every ``T``: every gain that
  scales with ``1 / T`` scales by ``s``; ``Gamma T = 0.2 s`` for the first-order laws), the largest of
  :data:`SCALES` that meets the budget, and
- a **velocity estimator**: the backward difference or a first-order filter of it with a time constant from
  :data:`TIME_CONSTANTS` (the shortest that meets the budget),

while the loop with the chain's whole delay (measurement and computation), the filter and the actuator lag is
stable from ``kappa = 1 / MARGIN`` to ``MARGIN`` (the plant's acceleration per commanded one).

The loop per joint (the law's linearisation, :meth:`sampled_loop`, decoded into its feedback row) is exact
under the zero-order hold: the double integrator ``e'' = kappa u`` over one period, the law's integrator by
forward Euler, the estimator's states, ``d`` delay states holding past commands and (with a bandwidth) the
actuator lag. With ``H(z)`` the transfer from the position noise to the commanded acceleration, the noise of
variance ``sigma^2`` gives above the cutoff ``var = sigma^2 / pi int_{theta_c}^{pi} |H(e^{j theta})|^2 d theta``
(``theta_c = 2 pi f_c T``), and joint ``j``'s torque ``max_q sqrt(sum_i M0_ji(q)^2 var_i)`` over the
workspace's configurations. docs/sensing.md, "Gains designed for the sensor", has the rule and its limits.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
import scipy.linalg

from pinsmc.controllers.design import WORKSPACE_OPTIONS, Design, DesignedLaw, rounded, uncertainty_bound
from pinsmc.errors import InvalidParameterError, check_number, check_positive, echo
from pinsmc.model import RobotModel
from pinsmc.model.workspace import workspace

if TYPE_CHECKING:
    from pinsmc.controllers.base import Controller

CUTOFF = 10.0
"""[Hz]: the torque's part above this frequency is the noise the budget bounds (the metrics' chattering cutoff)."""
BUDGET = 0.05
"""The default budget: the torque's RMS above :data:`CUTOFF` at most this share of each joint's effort [C]."""
MARGIN = 2.0
"""The loop with the delay must be stable for ``kappa`` in ``[1 / MARGIN, MARGIN]`` [C]."""
SCALES = tuple(float(f"{s:.3g}") for s in np.geomspace(1.0, 0.05, 14))
"""The bandwidth scales tried, largest first (``1``: the perfect-sensing design) [C]."""
TIME_CONSTANTS = (2, 3, 5, 7, 10, 15, 20, 30, 50)
"""The first-order filter's time constants tried, in control periods [C]."""
GRID = 2048
"""Frequency samples between the cutoff and the Nyquist frequency for the noise integral."""


@dataclass(frozen=True)
class SensorSpec:
    """What the design needs of the measurement and actuation chains (per-joint arrays or scalars).

    Attributes:
        resolution: the encoder's count [rad] per joint (0: no quantiser).
        position_std: white position noise [rad] per joint.
        velocity_std: white noise on a measured velocity [rad/s] per joint (read only with ``velocity="true"``).
        delay: the loop's whole delay [samples]: the measurement's plus the computation's.
        bandwidth: the first-order actuator bandwidth [Hz] per joint, or None for none.
        velocity: the chain's velocity estimator: ``"true"`` (a velocity sensor: kept as a candidate) or any
            other name (the design chooses between the backward difference and a first-order filter).
    """

    resolution: Any = 0.0
    position_std: Any = 0.0
    velocity_std: Any = 0.0
    delay: int = 0
    bandwidth: Any = None
    velocity: str = "backward_difference"

    def __post_init__(self) -> None:
        if isinstance(self.delay, bool) or not isinstance(self.delay, int | np.integer) or self.delay < 0:
            raise InvalidParameterError(f"SensorSpec.delay: expected a whole number of samples >= 0, received "
                                        f"{echo(self.delay)}")
        for name in ("resolution", "position_std", "velocity_std"):
            value = np.asarray(getattr(self, name), dtype=float)
            if not np.all(np.isfinite(value) & (value >= 0)):
                raise InvalidParameterError(f"SensorSpec.{name}: expected finite values >= 0, received "
                                            f"{echo(getattr(self, name))}")
        if self.bandwidth is not None:
            value = np.asarray(self.bandwidth, dtype=float)
            if not np.all(np.isfinite(value) & (value > 0)):
                raise InvalidParameterError(f"SensorSpec.bandwidth: expected finite positive bandwidths [Hz], "
                                            f"received {echo(self.bandwidth)}")

    def per_joint(self, name: str, nv: int) -> np.ndarray:
        """Attribute ``name`` as an array of shape ``(nv,)``."""
        value = np.asarray(getattr(self, name), dtype=float)
        if value.ndim == 0:
            return np.full(nv, float(value))
        if value.shape != (nv,):
            raise InvalidParameterError(f"SensorSpec.{name}: expected a scalar or {nv} values, received "
                                        f"{echo(getattr(self, name))}")
        return value

    def position_variance(self, nv: int) -> np.ndarray:
        """The position noise's variance per sample [rad^2]: ``resolution^2 / 12 + position_std^2``."""
        return self.per_joint("resolution", nv) ** 2 / 12.0 + self.per_joint("position_std", nv) ** 2


class Describes(Protocol):
    """A measurement chain that states itself for the design (``pinsmc.sensing.MeasurementChain.sensor_spec``)."""

    def sensor_spec(self, robot: RobotModel, period: float, actuation: Any = None) -> SensorSpec:
        """The chain (and ``actuation``) as the design sees them."""


@dataclass(frozen=True)
class Estimator:
    """A velocity estimator the design chooses: its registry name and options (``time_constant`` [s])."""

    name: str
    time_constant: float = 0.0

    @property
    def options(self) -> dict[str, float]:
        """The options of ``pinsmc.sensing.velocity_estimator(name, **options)``."""
        return {"time_constant": self.time_constant} if self.name == "first_order" else {}

    def label(self) -> str:
        return f"first_order (time_constant = {self.time_constant:g} s)" if self.name == "first_order" else self.name


@dataclass(frozen=True)
class SensorDesign(Design):
    """A :class:`Design` for a stated sensor: the gains, the velocity estimator to run and the prediction.

    Attributes (besides :class:`Design`'s):
        velocity: the velocity estimator's name (``pinsmc.sensing.ESTIMATORS``).
        velocity_options: its options (``time_constant`` [s] for ``first_order``).
        bandwidth_scale: ``s``: the gains are the perfect-sensing design's for the period ``period / s``.
        predicted_share: the predicted torque RMS above :data:`CUTOFF` per joint over its effort limit [-]
            (NaN for a joint without a limit).
        predicted_rms: the same in [N m].
        budget: the budget the design meets, a share of each joint's effort [-].
        sensor: the stated sensor.
    """

    velocity: str = "backward_difference"
    velocity_options: dict[str, float] = field(default_factory=dict)
    bandwidth_scale: float = 1.0
    predicted_share: list[float] = field(default_factory=list)
    predicted_rms: list[float] = field(default_factory=list)
    budget: float = BUDGET
    sensor: SensorSpec = field(default_factory=SensorSpec)

    def sensing_table(self) -> dict[str, Any]:
        """The velocity estimator as the keys of a scenario's ``[sensing]`` table."""
        return {"velocity": self.velocity, **self.velocity_options}

    def to_toml(self, label: str | None = None) -> str:
        """:meth:`Design.to_toml`, headed by the sensor, the chosen estimator and the bandwidth scale."""
        estimator = ", ".join(f"{key} = {value!r}" for key, value in self.sensing_table().items())
        share = max((v for v in self.predicted_share if v == v), default=0.0)
        head = [f"# for the sensor {self.sensor}", f"# [sensing] velocity estimator: {estimator}",
                f"# bandwidth_scale = {self.bandwidth_scale:g}: {self.reasons.get('bandwidth_scale', '')}",
                f"# predicted torque RMS above {CUTOFF:g} Hz: at most {100 * share:.3g} % of a joint's effort "
                f"(budget {100 * self.budget:g} %)"]
        return "\n".join(head) + "\n" + super().to_toml(label)


def feedback_row(matrix: np.ndarray, period: float) -> tuple[np.ndarray, np.ndarray | None]:
    """The law's feedback on ``(e, e', z)`` and its integrator's row, read back from its loop matrix at kappa = 1.

    Inverts :func:`pinsmc.controllers.sampled_loop.loop_matrix`: the second row of ``F`` is
    ``(0, 1, 0) + T feedback``; the third ``(T integral, 1)``. Refuses a matrix of another form.
    """
    from pinsmc.controllers.sampled_loop import loop_matrix

    size = matrix.shape[0]
    if size not in (2, 3):
        raise InvalidParameterError(f"sampled loop: expected a 2x2 or 3x3 loop matrix, received shape {matrix.shape}")
    feedback = (matrix[1] - np.eye(size)[1]) / period
    integral = None if size == 2 else matrix[2, :2] / period
    if not np.allclose(loop_matrix(feedback, integral, period, 1.0), matrix, rtol=1e-9, atol=1e-12):
        raise InvalidParameterError("sampled loop: the law's loop matrix is not a held double integrator under "
                                    "linear feedback; the sensor design cannot read it")
    return feedback, integral


@dataclass(frozen=True)
class Loop:
    """One joint's closed loop with the chain, one sample: ``x+ = Phi x + G n``, ``a = C x + D n``.

    ``n`` is the position noise (and ``m`` the velocity noise, as the second input column, for a velocity
    sensor); ``a`` the commanded acceleration [rad/s^2].
    """

    phi: np.ndarray
    inputs: np.ndarray
    output: np.ndarray
    feedthrough: np.ndarray

    def spectral_radius(self) -> float:
        return float(np.max(np.abs(np.linalg.eigvals(self.phi))))

    def high_frequency_variance(self, variance: np.ndarray, period: float, cutoff: float = CUTOFF) -> float:
        """``sum_inputs sigma^2 / pi int_{theta_c}^{pi} |H|^2 d theta`` [rad^2/s^4] (0 above Nyquist)."""
        theta_c = 2.0 * math.pi * cutoff * period
        if theta_c >= math.pi:
            return 0.0
        theta = np.linspace(theta_c, math.pi, GRID)
        z = np.exp(1j * theta)
        size = self.phi.shape[0]
        resolvent = z[:, None, None] * np.eye(size) - self.phi
        h = self.output @ np.linalg.solve(resolvent, np.broadcast_to(self.inputs, (theta.size, *self.inputs.shape)))
        h = h[:, 0, :] + self.feedthrough[0]
        power = np.abs(h) ** 2 @ variance
        return float(np.trapezoid(power, theta) / math.pi)


def joint_loop(feedback: np.ndarray, integral: np.ndarray | None, period: float, kappa: float,
               estimator: Estimator, delay: int, bandwidth: float | None) -> Loop:
    """The loop of :class:`Loop` for one joint.

    States: the plant ``(e, e')`` (and the actuator's lag ``y`` with a bandwidth [Hz]), the law's integrator
    (if any), the previous measured position (the difference's memory; not with a velocity sensor), the filter's
    output (``first_order``) and ``delay`` past commands. Inputs: the position noise ``n`` and the velocity
    noise ``m``.
    """
    lag = bandwidth is not None
    names = ["e", "de"] + (["y"] if lag else []) + (["z"] if integral is not None else [])
    sensor = estimator.name == "true"
    if not sensor:
        names.append("previous")
    if estimator.name == "first_order":
        names.append("filtered")
    names += [f"u{i}" for i in range(delay)]
    index = {name: i for i, name in enumerate(names)}
    size = len(names)
    # the measured position and the velocity estimate as rows over (x, n, m)
    position = np.zeros(size + 2)
    position[index["e"]], position[size] = 1.0, 1.0
    if sensor:
        velocity = np.zeros(size + 2)
        velocity[index["de"]], velocity[size + 1] = 1.0, 1.0
    else:
        difference = position.copy()
        difference[index["previous"]] -= 1.0
        difference /= period
        if estimator.name == "first_order":
            gain = 1.0 - math.exp(-period / estimator.time_constant)
            velocity = gain * difference
            velocity[index["filtered"]] += 1.0 - gain
        else:
            velocity = difference
    command = feedback[0] * position + feedback[1] * velocity
    if integral is not None:
        command[index["z"]] += feedback[2]
    step = np.zeros((size, size + 2))
    applied = command if delay == 0 else np.eye(size + 2)[index[f"u{delay - 1}"]]
    plant_states = [index["e"], index["de"]] + ([index["y"]] if lag else [])
    if lag:
        omega = 2.0 * math.pi * float(bandwidth)  # type: ignore[arg-type]
        continuous = np.array([[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, kappa, 0.0], [0.0, 0.0, -omega, omega],
                               [0.0, 0.0, 0.0, 0.0]])
        discrete = scipy.linalg.expm(continuous * period)
        a_matrix, b_vector = discrete[:3, :3], discrete[:3, 3]
    else:
        from pinsmc.controllers.sampled_loop import hold_matrices

        a_matrix, b_vector = hold_matrices(period)
        b_vector = kappa * b_vector
    for row, i in enumerate(plant_states):
        for col, k in enumerate(plant_states):
            step[i, k] += a_matrix[row, col]
        step[i] += b_vector[row] * applied
    if integral is not None:
        step[index["z"], index["z"]] = 1.0
        step[index["z"]] += period * (integral[0] * position + integral[1] * velocity)
    if not sensor:
        step[index["previous"]] = position
    if estimator.name == "first_order":
        step[index["filtered"]] = velocity
    if delay:
        step[index["u0"]] = command
        for i in range(1, delay):
            step[index[f"u{i}"], index[f"u{i - 1}"]] = 1.0
    return Loop(step[:, :size], step[:, size:], command[None, :size], command[None, size:])


def _as_spec(sensing: SensorSpec | Describes, robot: RobotModel, period: float, actuation: Any) -> SensorSpec:
    if isinstance(sensing, SensorSpec):
        if actuation is not None:
            raise InvalidParameterError("design: actuation: give the delay and the bandwidth in the SensorSpec "
                                        "(actuation is read from a measurement chain only)")
        return sensing
    describe = getattr(sensing, "sensor_spec", None)
    if describe is None:
        raise InvalidParameterError(f"design: sensing: expected a SensorSpec or a measurement chain, received "
                                    f"{type(sensing).__name__}")
    spec = describe(robot, period, actuation)
    if not isinstance(spec, SensorSpec):
        raise InvalidParameterError(f"design: sensing: {type(sensing).__name__}.sensor_spec returned "
                                    f"{type(spec).__name__}, expected a SensorSpec")
    return spec


def inertia_samples(robot: RobotModel, samples: int = 64, seed: int = 0) -> np.ndarray:
    """``M0(q)`` at the workspace's configurations (those of :func:`pinsmc.model.workspace.workspace`), (N, nv, nv)."""
    rng = np.random.default_rng(seed)
    configurations = [robot.neutral()] + [robot.random_configuration(rng) for _ in range(max(samples, 1) - 1)]
    return np.array([robot.mass_matrix(q) for q in configurations])


def acceleration_noise(controller: Controller, spec: SensorSpec, estimator: Estimator,
                       cutoff: float = CUTOFF) -> tuple[np.ndarray, float]:
    """The commanded acceleration's RMS above ``cutoff`` per joint [rad/s^2], and the loop's worst radius.

    The radius is the largest spectral radius over the joints and ``kappa`` in ``{1 / MARGIN, 1, MARGIN}``.
    """
    period, nv = controller.period, controller.nv
    position = spec.position_variance(nv)
    velocity = spec.per_joint("velocity_std", nv) ** 2
    bandwidth = None if spec.bandwidth is None else spec.per_joint("bandwidth", nv)
    rms, radius = np.zeros(nv), 0.0
    for j in range(nv):
        feedback, integral = feedback_row(controller.sampled_loop(1.0, period, j), period)  # type: ignore[attr-defined]
        lag = None if bandwidth is None else float(bandwidth[j])
        for kappa in (1.0 / MARGIN, MARGIN, 1.0):
            loop = joint_loop(feedback, integral, period, kappa, estimator, spec.delay, lag)
            radius = max(radius, loop.spectral_radius())
        if radius < 1.0:
            rms[j] = math.sqrt(loop.high_frequency_variance(np.array([position[j], velocity[j]]), period, cutoff))
        else:
            rms[j] = math.inf
    return rms, radius


def torque_noise(acceleration_rms: np.ndarray, inertia: np.ndarray) -> np.ndarray:
    """Joint ``j``'s torque RMS [N m]: ``max over the configurations of sqrt(sum_i M0_ji^2 rms_i^2)``."""
    return np.sqrt(np.max((inertia ** 2) @ (acceleration_rms ** 2), axis=0))


def candidates(spec: SensorSpec, period: float) -> list[Estimator]:
    """The velocity estimators tried, in order: a velocity sensor (if any), the difference, then filters."""
    first = [Estimator("true")] if spec.velocity == "true" else []
    return first + [Estimator("backward_difference")] + [Estimator("first_order", float(f"{k * period:.6g}"))
                                                         for k in TIME_CONSTANTS]


def design_for_sensor(cls: type[DesignedLaw], robot: RobotModel, period: float, sensing: SensorSpec | Describes, *,
                      actuation: Any = None, budget: float = BUDGET, uncertainty: float | None = None,
                      **options: Any) -> SensorDesign:
    """The gains of the designed law ``cls`` and the velocity estimator for ``sensing`` within a ``budget``.

    Args:
        cls: a designed law (``pinsmc.controllers.design(name, ..., sensing=...)`` passes it by name).
        robot: the nominal model.
        period: the control period [s].
        sensing: a :class:`SensorSpec` or a measurement chain (``pinsmc.sensing.MeasurementChain``).
        actuation: with a measurement chain, the actuation chain (its delay and bandwidth count).
        budget: the torque's RMS above :data:`CUTOFF` per joint, a share of its effort limit [-].
        uncertainty, options: as :func:`pinsmc.controllers.design`.

    The chosen design is the first of :data:`SCALES` x :func:`candidates` (bandwidth first) whose loop with
    the delay is stable over ``kappa`` in ``[1 / MARGIN, MARGIN]`` and whose predicted torque noise is within
    the budget on every joint with an effort limit; InvalidParameterError when none is.
    """
    period = check_positive("period", period)
    budget = check_number("budget", budget, positive=True)
    spec = _as_spec(sensing, robot, period, actuation)
    base = cls.design(robot, period, uncertainty=uncertainty, **options)
    space = base.workspace if base.workspace is not None else workspace(
        robot, **{key: options[key] for key in WORKSPACE_OPTIONS if key in options})
    bound, bound_reason = uncertainty_bound(space, base.uncertainty)
    inertia = inertia_samples(robot, space.samples, space.seed)
    effort = np.asarray(robot.effort_limit, dtype=float)
    limited = np.isfinite(effort)
    allowed = np.where(limited, budget * np.where(limited, effort, 0.0), np.inf)
    tried: list[str] = []
    for scale in SCALES:
        params, reasons = cls.design_gains(space, period / scale, bound, bound_reason)
        controller = cls(robot, period=period, uncertainty=base.uncertainty, **params)  # type: ignore[call-arg]
        best: tuple[float, Estimator, np.ndarray] | None = None
        for estimator in candidates(spec, period):
            acceleration, radius = acceleration_noise(controller, spec, estimator)
            if radius >= 1.0:
                continue
            torque = torque_noise(acceleration, inertia)
            worst = float(np.max(np.where(limited, torque / np.where(limited, effort, 1.0), 0.0)))
            if best is None or worst < best[0]:
                best = (worst, estimator, torque)
            if np.all(torque <= allowed):
                accuracy = rounded(cls._accuracy(robot, period, base.uncertainty, params,
                                                 np.asarray(base.disturbance, float)))
                return _record(cls.name, robot, period, base, params, reasons, scale, estimator, torque, effort,
                               budget, spec, radius, tried, accuracy)
        tried.append(f"scale {scale:g}: " + ("no estimator keeps the loop stable" if best is None else
                                             f"at best {100 * best[0]:.3g} % ({best[1].label()})"))
    raise InvalidParameterError(f"design: {cls.name} on {robot.name!r} at period = {period:g} s: no bandwidth scale in "
                                f"[{SCALES[-1]:g}, 1] meets the torque-noise budget {100 * budget:g} % of effort "
                                f"with the sensor {spec}; {tried[-1]}")


def _record(name: str, robot: RobotModel, period: float, base: Design, params: Mapping[str, Any],
            reasons: Mapping[str, str], scale: float, estimator: Estimator, torque: np.ndarray, effort: np.ndarray,
            budget: float, spec: SensorSpec, radius: float, tried: list[str], accuracy: list[float]
            ) -> SensorDesign:
    share = np.where(np.isfinite(effort), torque / np.where(np.isfinite(effort), effort, 1.0), np.nan)
    worst = int(np.nanargmax(share)) if np.any(np.isfinite(share)) else 0
    why = (f"the largest scale of {list(SCALES)} whose predicted torque RMS above {CUTOFF:g} Hz is within "
           f"{100 * budget:g} % of every joint's effort (worst: joint {robot.joint_names[worst]!r}, "
           f"{100 * share[worst]:.3g} %) with the loop stable for kappa in [{1 / MARGIN:g}, {MARGIN:g}] "
           f"(spectral radius {radius:.4f}) through a delay of {spec.delay} sample(s)")
    if tried:
        why += "; larger scales failed: " + "; ".join(tried)
    notes = {key: (f"{text} (at period / bandwidth_scale = {period / scale:.6g} s)"
                   if params[key] != base.params.get(key) else text) for key, text in reasons.items()}
    notes["bandwidth_scale"] = f"{scale:g}: {why}"
    notes["velocity"] = (f"{estimator.label()}: the first estimator (velocity sensor, backward difference, then "
                         f"first-order filters of {list(TIME_CONSTANTS)} periods) within the budget at this scale; "
                         "Levant's differentiator is not chosen: its accuracy constants have no closed form, so "
                         "its noise cannot be predicted")
    return SensorDesign(name, period, dict(params), notes, base.uncertainty, robot.name, base.workspace,
                        accuracy=accuracy, disturbance=list(base.disturbance), velocity=estimator.name,
                        velocity_options=estimator.options, bandwidth_scale=scale,
                        predicted_share=rounded(share), predicted_rms=rounded(torque), budget=budget, sensor=spec)
