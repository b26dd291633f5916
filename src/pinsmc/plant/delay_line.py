"""A delay line of whole samples: ``y_k = x_{max(k - d, 0)}``, filled with its first input."""

from __future__ import annotations

from collections import deque

import numpy as np


class DelayLine:
    """The input of ``samples`` calls ago: ``y_k = x_{max(k - samples, 0)}``.

    Before the first ``samples`` calls it returns the first input: the line starts full of it.

    State: ``pending``, the last ``samples`` inputs, oldest first. Each :meth:`push` appends ``x_k`` and
    returns the oldest entry it removes (``x_k`` itself when ``samples == 0``). It keeps copies, so a caller may
    reuse its array.
    """

    def __init__(self, samples: int) -> None:
        self.samples = samples
        self.pending: deque[np.ndarray] = deque()

    def push(self, x: np.ndarray) -> np.ndarray:
        """``x_{k - samples}`` after appending ``x_k = x``."""
        if self.samples == 0:
            return x
        pending = self.pending
        x = x.copy()
        if not pending:
            pending.extend([x] * self.samples)
        pending.append(x)
        return pending.popleft()
