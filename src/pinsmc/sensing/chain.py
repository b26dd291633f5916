"""The measurement chain between the plant and the controller: what the controller reads of the true state.

At every control sample ``k`` (time ``t_k``, period ``T``), from the true ``q_k`` [rad] and ``v_k`` [rad/s]:

1. noise (:class:`MeasurementNoise`): ``p = q + position_std n``, ``w = v + velocity_std m`` (drawn always,
   added while active);
2. quantisation (:class:`Quantiser`): ``p <- Q(p)`` while active;
3. delay (:class:`MeasurementDelay`): ``(p, w) <- (p, w)`` of ``d`` samples ago while active (fed always);
4. velocity estimation (:class:`VelocityEstimator`, fed ``(p, w)`` always): ``v_hat`` while active, else ``w``.

The controller reads ``q_measured = p`` and ``v_measured = v_hat``. The default chain (every element None)
reads the true state, and :func:`pinsmc.simulate` then runs exactly as without one.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from pinsmc.controllers.sensor_design import SensorSpec
from pinsmc.errors import InvalidParameterError, SettingsError, UnknownNameError
from pinsmc.model import RobotModel
from pinsmc.plant.actuation import Actuation
from pinsmc.plant.delay_line import DelayLine
from pinsmc.sensing.delay import MeasurementDelay
from pinsmc.sensing.levant import LevantDifferentiator
from pinsmc.sensing.noise import MeasurementNoise
from pinsmc.sensing.quantiser import Quantiser
from pinsmc.sensing.velocity import BackwardDifference, Estimate, FirstOrderFilter, TrueVelocity, VelocityEstimator

ESTIMATORS: dict[str, type[VelocityEstimator]] = {
    cls.name: cls for cls in (TrueVelocity, BackwardDifference, FirstOrderFilter, LevantDifferentiator)}
"""The velocity estimators by name, for scenario files and the CLI."""


@dataclass(frozen=True)
class MeasurementChain:
    """What the controller reads: noise, quantisation, delay and velocity estimation, in that order.

    Attributes:
        quantiser, noise, delay, velocity: the elements (None: absent; ``velocity`` None is the measured
            velocity, :class:`TrueVelocity`).
        seed: the seed of the run's noise generator (``numpy.random.default_rng(seed)``): the same seed gives the
            same noise, bit for bit, in every process.
    """

    quantiser: Quantiser | None = None
    noise: MeasurementNoise | None = None
    delay: MeasurementDelay | None = None
    velocity: VelocityEstimator | None = None
    seed: int = 0

    def __post_init__(self) -> None:
        for name, kind in (("quantiser", Quantiser), ("noise", MeasurementNoise), ("delay", MeasurementDelay),
                           ("velocity", VelocityEstimator)):
            value = getattr(self, name)
            if value is not None and not isinstance(value, kind):
                raise InvalidParameterError(f"MeasurementChain.{name}: expected a {kind.__name__} or None, "
                                            f"received {type(value).__name__}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int | np.integer) or self.seed < 0:
            raise InvalidParameterError(f"MeasurementChain.seed: expected a whole number >= 0, received {self.seed!r}")

    @property
    def is_perfect(self) -> bool:
        """True when the controller reads the true state (no element, or a plain :class:`TrueVelocity`)."""
        return (self.quantiser is None and self.noise is None and self.delay is None
                and (self.velocity is None or type(self.velocity) is TrueVelocity))

    def elements(self) -> dict[str, object]:
        """The elements present, by name, in the order they act."""
        return {name: value for name in ("noise", "quantiser", "delay", "velocity")
                if (value := getattr(self, name)) is not None}

    def bind(self, robot: RobotModel) -> MeasurementChain:
        """A copy with every element's per-joint parameters resolved for ``robot``.

        A robot with continuous joints (a ``(cos, sin)`` pair in ``q``) is refused: the chain reads angles.
        """
        if robot.has_continuous_joints and not self.is_perfect:
            raise SettingsError(f"robot {robot.name!r} has continuous joints (cos, sin in q): the measurement chain "
                                "quantises, delays and differentiates joint angles of revolute and prismatic joints "
                                "only", key="sensing")
        return MeasurementChain(quantiser=None if self.quantiser is None else self.quantiser.bind(robot),
                                noise=None if self.noise is None else self.noise.bind(robot), delay=self.delay,
                                velocity=None if self.velocity is None else self.velocity.bind(robot), seed=self.seed)

    def check_continuous(self) -> None:
        """SettingsError naming the first element continuous mode cannot honour (it honours only the quantiser)."""
        reasons = {"noise": "white noise has no meaning inside the integrator's stages (it is drawn per sample)",
                   "delay": "a delay of whole samples needs samples",
                   "velocity": "the estimators are discrete-time filters of the sampled position"}
        for name, value in self.elements().items():
            if name == "velocity" and type(value) is TrueVelocity:
                continue
            if name in reasons:
                raise SettingsError(f"continuous mode cannot honour the measurement chain's {name} "
                                    f"({type(value).__name__}): {reasons[name]}; use mode='sampled'",
                                    key=f"sensing.{name}")

    def sensor(self, q: np.ndarray, v: np.ndarray, period: float) -> Sensor:
        """One run of the (bound) chain from the true state ``q``, ``v`` at t = 0, every ``period`` [s]."""
        return Sensor(self, q, v, period)

    def sensor_spec(self, robot: RobotModel, period: float, actuation: Actuation | None = None) -> SensorSpec:
        """The chain (and the actuation chain's delay and bandwidth) as the sensor-aware design states it.

        Resolution, noise and delay per joint for ``robot`` at the control period ``period`` [s]; the loop's
        delay is the measurement's plus the computation's (:mod:`pinsmc.controllers.sensor_design`).
        """
        bound = self.bind(robot)
        nv = robot.nv
        resolution = np.zeros(nv) if bound.quantiser is None else np.asarray(bound.quantiser.resolution, float)
        noise = bound.noise
        position_std = np.zeros(nv) if noise is None else np.asarray(noise.position_std, float)
        velocity_std = np.zeros(nv) if noise is None else np.asarray(noise.velocity_std, float)
        delay = 0 if bound.delay is None else bound.delay.delay(period)
        bandwidth = None
        if actuation is not None:
            acting = actuation.bind(robot)
            delay += acting.delay(period)
            bandwidth = acting.bandwidth
        velocity = "true" if bound.velocity is None else bound.velocity.name
        return SensorSpec(resolution=resolution, position_std=position_std, velocity_std=velocity_std, delay=delay,
                          bandwidth=bandwidth, velocity=velocity)

    def with_velocity(self, name: str, **options: object) -> MeasurementChain:
        """A copy whose velocity estimator is ``name`` with ``options`` (a sensor design's choice)."""
        return dataclasses.replace(self, velocity=velocity_estimator(name, **options))

    def describe(self) -> dict[str, object]:
        """A JSON-friendly description (the run's metadata ``sensing``)."""
        return {**{name: value.describe() for name, value in self.elements().items()},  # type: ignore[attr-defined]
                "seed": int(self.seed)}


class Sensor:
    """One run of a measurement chain: its named state, advanced by :meth:`measure` once per sample, in order.

    State: ``rng`` (the noise generator), ``readings`` (the delay's :class:`DelayLine` of ``(p, w)`` pairs) and
    ``estimate`` (the velocity estimator's run, started at the first sample).
    """

    def __init__(self, chain: MeasurementChain, q: np.ndarray, v: np.ndarray, period: float) -> None:
        self.chain, self.period, self.nv = chain, period, v.size
        self.rng = np.random.default_rng(chain.seed)
        self.readings = DelayLine(chain.delay.delay(period) if chain.delay is not None else 0)
        self.estimate: Estimate | None = None

    def measure(self, t: float, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(q_measured, v_measured)`` at sample time ``t`` [s] from the true ``q`` [rad], ``v`` [rad/s]."""
        chain = self.chain
        p, w = q, v
        noise = chain.noise
        if noise is not None:
            n, m = noise.draw(self.rng, self.nv)
            if noise.active(t):
                p, w = p + n, w + m
        quantiser = chain.quantiser
        if quantiser is not None and quantiser.active(t):
            p = quantiser.apply(p)
        delay = chain.delay
        if delay is not None:
            stacked = self.readings.push(np.concatenate((p, w)))
            if delay.active(t):
                p, w = stacked[:p.size], stacked[p.size:]
        velocity = chain.velocity
        if velocity is None:
            return p, w
        if self.estimate is None:
            self.estimate = velocity.run(p, w, self.period)
        v_hat = self.estimate(p, w)
        return p, (v_hat if velocity.active(t) else w)


def velocity_estimator(name: str, **options: object) -> VelocityEstimator:
    """The estimator called ``name`` (:data:`ESTIMATORS`) with ``options``."""
    if name not in ESTIMATORS:
        raise UnknownNameError("velocity estimator", name, list(ESTIMATORS))
    try:
        return ESTIMATORS[name](**options)  # type: ignore[arg-type]
    except TypeError as exc:
        raise InvalidParameterError(f"velocity estimator {name!r}: {exc}") from exc


def encoder(bits: int = 16, velocity: str = "backward_difference", **options: object) -> MeasurementChain:
    """An encoder of ``bits`` bits per turn (``2**bits`` counts) on every joint, velocity by ``velocity``.

    ``encoder(16)`` is a 16-bit encoder with the backward difference; ``options`` go to the estimator
    (``encoder(12, "first_order", time_constant=0.01)``).
    """
    if isinstance(bits, bool) or not isinstance(bits, int) or not 1 <= bits <= 48:
        raise InvalidParameterError(f"encoder bits: expected a whole number in [1, 48], received {bits!r}")
    return MeasurementChain(quantiser=Quantiser(counts_per_revolution=float(2 ** bits)),
                            velocity=velocity_estimator(velocity, **options))


def measurement_chain(resolution: object = None, counts_per_revolution: object = None, position_std: object = 0.0,
                      velocity_std: object = 0.0, delay_samples: int = 0, delay_time: float = 0.0,
                      velocity: str = "true", time_constant: object = None, acceleration_bound: object = None,
                      seed: int = 0, start: float = 0.0, end: float = math.inf) -> MeasurementChain:
    """A chain from flat settings (a scenario's ``[sensing]`` table; every element shares ``start``, ``end`` [s]).

    Args:
        resolution, counts_per_revolution: the quantiser's (:class:`Quantiser`; neither: no quantiser).
        position_std, velocity_std: the noise's (:class:`MeasurementNoise`; both 0: no noise) [rad], [rad/s].
        delay_samples, delay_time: the delay's [samples], [s] (:class:`MeasurementDelay`; both 0: none).
        velocity: the estimator's name (:data:`ESTIMATORS`); ``time_constant`` [s] is the ``first_order``
            filter's, ``acceleration_bound`` [rad/s^2] Levant's.
        seed: the noise generator's seed.
    """
    window = {"start": start, "end": end}
    quantiser = None
    if resolution is not None or counts_per_revolution is not None:
        quantiser = Quantiser(resolution, counts_per_revolution, **window)
    noisy = np.any(np.asarray(_values(position_std)) != 0) or np.any(np.asarray(_values(velocity_std)) != 0)
    noise = MeasurementNoise(position_std, velocity_std, **window) if noisy else None
    delay = MeasurementDelay(delay_samples, delay_time, **window) if delay_samples or delay_time else None
    options: dict[str, object] = {}
    for key, value, owner in (("time_constant", time_constant, "first_order"),
                              ("acceleration_bound", acceleration_bound, "levant")):
        if value is not None:
            if velocity != owner:
                raise InvalidParameterError(f"sensing.{key}: belongs to the velocity estimator {owner!r}, received "
                                            f"with velocity={velocity!r}")
            options[key] = value
    estimator = velocity_estimator(velocity, **options, **window)
    return MeasurementChain(quantiser, noise, delay, estimator, seed)


def _values(value: object) -> object:
    return list(value.values()) if isinstance(value, Mapping) else value
