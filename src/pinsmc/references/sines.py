"""Sinusoidal references: one sinusoid per joint, or a sum of sinusoids (multi-sine)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from pinsmc.errors import InvalidParameterError, ShapeError
from pinsmc.references.base import Reference, ReferenceSample


class MultiSine(Reference):
    """``q_d,i(t) = offset_i + sum_k amplitude[k, i] sin(frequency[k, i] t + phase[k, i])``.

    Args:
        amplitudes: shape ``(K, n)`` [rad], one row per component.
        frequencies: shape ``(K, n)`` or ``(K,)`` [rad/s].
        phases: shape ``(K, n)`` or ``(K,)`` [rad], default 0.
        offset: shape ``(n,)`` or scalar [rad], default 0.
    """

    def __init__(self, amplitudes: object, frequencies: object, phases: object = 0.0,
                 offset: object = 0.0) -> None:
        amplitude = np.atleast_2d(np.asarray(amplitudes, dtype=float))
        components, size = amplitude.shape
        self.size = size
        self.amplitudes = amplitude
        self.frequencies = _rows("frequencies", frequencies, components, size)
        self.phases = _rows("phases", phases, components, size)
        offset_array = np.asarray(offset, dtype=float)
        self.offset = np.full(size, float(offset_array)) if offset_array.ndim == 0 else offset_array
        if self.offset.shape != (size,):
            raise ShapeError(f"offset: expected shape ({size},) or a scalar, received {self.offset.shape}")
        for name in ("amplitudes", "frequencies", "phases", "offset"):
            if not np.all(np.isfinite(getattr(self, name))):
                raise InvalidParameterError(f"{name}: expected finite values")

    def sample(self, t: float) -> ReferenceSample:
        # sample_grid's arithmetic on one time, without the grid's axis (an error-controlled solver's every stage)
        angle = self.frequencies * float(t) + self.phases
        sin, cos = np.sin(angle), np.cos(angle)
        w = self.frequencies
        return ReferenceSample(self.offset + (self.amplitudes * sin).sum(axis=0),
                               (self.amplitudes * w * cos).sum(axis=0), -(self.amplitudes * w * w * sin).sum(axis=0))

    def sample_grid(self, times: np.ndarray) -> ReferenceSample:
        t = np.asarray(times, dtype=float)[:, None, None]
        angle = self.frequencies * t + self.phases
        sin, cos = np.sin(angle), np.cos(angle)
        w = self.frequencies
        return ReferenceSample(
            self.offset + (self.amplitudes * sin).sum(axis=1),
            (self.amplitudes * w * cos).sum(axis=1),
            -(self.amplitudes * w * w * sin).sum(axis=1),
        )


class Sinusoid(MultiSine):
    """``q_d,i(t) = offset_i + amplitude_i sin(frequency_i t + phase_i)``.

    Args:
        amplitude: [rad], scalar or per joint; ``size`` sets the joint count when all are scalars.
        frequency: the angular frequency [rad/s] (default 1 rad/s); phase: [rad]; offset: [rad].
        frequency_hz: the frequency in cycles per second [Hz] instead (``frequency = 2 pi frequency_hz``).
    """

    def __init__(self, amplitude: ArrayLike, frequency: ArrayLike | None = None, phase: ArrayLike = 0.0,
                 offset: ArrayLike = 0.0, size: int | None = None, frequency_hz: ArrayLike | None = None) -> None:
        if frequency is not None and frequency_hz is not None:
            raise InvalidParameterError("Sinusoid: give frequency [rad/s] or frequency_hz [Hz], not both")
        if frequency_hz is not None:
            frequency = 2.0 * np.pi * np.asarray(frequency_hz, dtype=float)
        frequency = 1.0 if frequency is None else frequency
        sizes = {np.size(x) for x in (amplitude, frequency, phase, offset) if np.ndim(x) > 0}
        if size is not None:
            sizes.add(size)
        if len(sizes) > 1:
            raise ShapeError(f"Sinusoid: per-joint arguments disagree on the joint count: {sorted(sizes)}")
        if not sizes:
            raise InvalidParameterError("Sinusoid: give size=<number of joints> when every argument is a scalar")
        n = sizes.pop()
        super().__init__(np.broadcast_to(amplitude, (n,))[None, :], np.broadcast_to(frequency, (n,))[None, :],
                         np.broadcast_to(phase, (n,))[None, :], offset=np.broadcast_to(offset, (n,)))


def _rows(name: str, value: object, components: int, size: int) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    if array.ndim == 0:
        return np.full((components, size), float(array))
    if array.shape == (components,):
        return np.repeat(array[:, None], size, axis=1)
    if array.shape == (components, size):
        return array.copy()
    raise ShapeError(f"{name}: expected a scalar, shape ({components},) or ({components}, {size}), "
                     f"received {array.shape}")
