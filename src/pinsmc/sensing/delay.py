"""Measurement delay: the controller reads the state of whole samples ago."""

from __future__ import annotations

import math

from pinsmc.errors import InvalidParameterError, SettingsError, echo
from pinsmc.sensing.window import Windowed

_WHOLE = 1e-9


class MeasurementDelay(Windowed):
    """While active, the reading at sample ``k`` is the one made at sample ``max(k - d, 0)``.

    ``d = samples + time / period``; the delay line is fed at every sample, active or not, and starts full of
    the first reading.

    Args:
        samples: delay [samples], a whole number >= 0.
        time: delay [s], a whole number of control periods (checked when the run starts).
    """

    def __init__(self, samples: int = 0, time: float = 0.0, start: float = 0.0, end: float = math.inf) -> None:
        super().__init__(start, end)
        if isinstance(samples, bool) or not isinstance(samples, int) or samples < 0:
            raise InvalidParameterError(f"MeasurementDelay.samples: expected a whole number of samples >= 0, "
                                        f"received {echo(samples)}")
        if isinstance(time, bool) or not isinstance(time, int | float) or not (math.isfinite(time) and time >= 0):
            raise InvalidParameterError(f"MeasurementDelay.time: expected a finite time >= 0 [s], received "
                                        f"{echo(time)}")
        self.samples, self.time = samples, float(time)

    def delay(self, period: float) -> int:
        """The whole delay [samples] at control period ``period`` [s]; SettingsError when it is fractional."""
        periods = self.time / period
        if abs(periods - round(periods)) > _WHOLE * max(1.0, periods):
            raise SettingsError(f"MeasurementDelay.time = {self.time:g} s is {periods:.6g} control periods of "
                                f"{period:g} s; the sampled loop reads whole samples only: give a multiple of the "
                                "period (or samples)", key="sensing.delay.time")
        return self.samples + round(periods)

    def describe(self) -> dict[str, object]:
        """A JSON-friendly description."""
        return {"type": "MeasurementDelay", "samples": self.samples, "time": self.time, **self.window()}
