"""The activation window ``[start, end)`` [s] of a measurement element, as the plant's effects have."""

from __future__ import annotations

import math

from pinsmc.errors import InvalidParameterError


class Windowed:
    """An element of the measurement chain that acts for ``start <= t < end`` [s]."""

    def __init__(self, start: float = 0.0, end: float = math.inf) -> None:
        name = type(self).__name__
        if isinstance(start, bool) or not isinstance(start, int | float) or not (math.isfinite(start) and start >= 0):
            raise InvalidParameterError(f"{name}.start: expected a finite time >= 0 [s], received {start!r}")
        if isinstance(end, bool) or not isinstance(end, int | float) or not end > start:
            raise InvalidParameterError(f"{name}.end: expected a time after start={start} [s], received {end!r}")
        self.start, self.end = float(start), float(end)

    def active(self, t: float) -> bool:
        """Whether the element acts at time ``t`` [s]."""
        return self.start <= t < self.end

    def window(self) -> dict[str, float]:
        """The window, for a description."""
        return {"start": self.start, "end": self.end}
