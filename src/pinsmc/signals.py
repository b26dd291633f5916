"""Time signals shared by references, disturbances and faults: constants and sums of sinusoids."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from pinsmc.errors import InvalidParameterError, ShapeError, echo


@dataclass(frozen=True)
class Sine:
    """``offset + amplitude * sin(frequency * t + phase)`` element-wise.

    Attributes:
        offset: constant part, scalar or per joint [signal unit].
        amplitude: sinusoid amplitude, scalar or per joint [signal unit].
        frequency: angular frequency, scalar or per joint [rad/s].
        phase: phase at t = 0, scalar or per joint [rad] (``pi/2`` gives a cosine).
    """

    offset: object = 0.0
    amplitude: object = 0.0
    frequency: object = 1.0
    phase: object = 0.0

    def broadcast(self, size: int, name: str) -> Sine:
        """The same signal with every field an array of shape ``(size,)``."""
        fields = {}
        for field_name in ("offset", "amplitude", "frequency", "phase"):
            array = np.asarray(getattr(self, field_name), dtype=float)
            array = np.full(size, float(array)) if array.ndim == 0 else array
            if array.shape != (size,):
                raise ShapeError(f"{name}.{field_name}: expected a scalar or shape ({size},), "
                                 f"received shape {array.shape}")
            if not np.all(np.isfinite(array)):
                raise InvalidParameterError(f"{name}.{field_name}: expected finite values, "
                                            f"received {echo(array)}")
            fields[field_name] = array
        return Sine(**fields)

    def __call__(self, t: float) -> np.ndarray:
        return self.offset + self.amplitude * np.sin(self.frequency * t + self.phase)  # type: ignore


def as_signal(value: object, size: int, name: str) -> Callable[[float], np.ndarray]:
    """Turn a constant, a :class:`Sine` or a callable ``t -> array`` into a checked signal of ``(size,)``."""
    if isinstance(value, Sine):
        return value.broadcast(size, name)
    if callable(value):
        sample = np.asarray(value(0.0), dtype=float)
        if sample.shape != (size,):
            raise ShapeError(f"{name}: the function must return shape ({size},), returned {sample.shape}")
        return value  # type: ignore[return-value]
    return Sine(offset=value).broadcast(size, name)
