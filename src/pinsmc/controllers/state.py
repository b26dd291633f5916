"""A controller's internal state by name: one flat vector for the integrators, named views for the law.

The simulator integrates and logs one flat vector ``z``; a law reads and writes it only through the views
of its :class:`StateLayout` (``layout.view(z).integral``), never by slot number. A view shares memory
with the vector it was taken from, so writing into a view of a fresh vector (``layout.zeros()``) builds a
state derivative without concatenating parts.

Each part has a limit in its own unit (default :data:`STATE_LIMIT`): the simulator counts a run diverged once
the state, each entry divided by its part's limit, has a norm of 1 or more, or is not finite. A law declares
the limits that its quantities need (:meth:`StateLayout.with_limits`): an adaptive gain the physical limit
past which it has run away, a least-squares sum the scale of its own unit.
"""

from __future__ import annotations

from collections import namedtuple
from collections.abc import Mapping
from typing import Any

import numpy as np

from pinsmc.errors import InvalidParameterError

Shape = int | tuple[int, ...]

STATE_LIMIT = 1e8
"""The default limit of a state part, in the part's unit: a magnitude no integral or estimate of a working law
comes near."""


class StateLayout:
    """Named parts of a flat state vector, each of a fixed shape, in order.

    ``StateLayout(integral=3, normal=(3, 3, 3))`` describes a vector of 30 entries: ``integral`` (3,) and
    ``normal`` (3, 3, 3). :meth:`view` returns a named tuple of views (writable, sharing memory).
    Every part's limit is :data:`STATE_LIMIT` until :meth:`with_limits` declares its own.
    """

    def __init__(self, **parts: Shape) -> None:
        self.shapes: dict[str, tuple[int, ...]] = {}
        for name, shape in parts.items():
            dims = (shape,) if isinstance(shape, int) else tuple(shape)
            if any((not isinstance(d, int)) or d < 0 for d in dims):
                raise InvalidParameterError(f"state part {name!r}: expected a shape of whole numbers >= 0, "
                                            f"received {shape!r}")
            self.shapes[name] = dims
        self.sizes: dict[str, int] = {name: int(np.prod(dims)) for name, dims in self.shapes.items()}
        bounds = np.cumsum([0, *self.sizes.values()]).tolist()
        self._slices = tuple(slice(a, b) for a, b in zip(bounds[:-1], bounds[1:], strict=True))
        self._flat = tuple(len(dims) == 1 for dims in self.shapes.values())
        self.size = int(bounds[-1])
        self._views = namedtuple("StateView", list(self.shapes))  # type: ignore[misc]
        self.parts: Any = self._views(*self._slices)  # type: ignore[arg-type]
        """The flat slice of each part, by name: ``z[layout.parts.integral]``."""
        self.limits: dict[str, np.ndarray] = {name: np.full(size, STATE_LIMIT) for name, size in self.sizes.items()}
        """Each part's limit per entry (flat), in the part's unit: see :meth:`with_limits`."""

    def with_limits(self, **limits: float | np.ndarray) -> StateLayout:
        """The same parts with the limits given; the other parts keep theirs.

        Each limit is a positive number in the part's unit, one for the part or one per entry; ``inf``: the
        part need only be finite.
        """
        unknown = sorted(set(limits) - set(self.shapes))
        if unknown:
            raise InvalidParameterError(f"state limits: unknown part(s) {unknown}; the layout has {list(self.shapes)}")
        layout = StateLayout(**self.shapes)  # type: ignore[arg-type]
        layout.limits = {name: array.copy() for name, array in self.limits.items()}
        for name, limit in limits.items():
            value = np.asarray(limit, dtype=float)
            if value.size not in (1, self.sizes[name]) or not np.all(value > 0.0):
                raise InvalidParameterError(f"state limit of {name!r}: expected a positive number or "
                                            f"{self.sizes[name]} of them, received {limit!r}")
            layout.limits[name] = np.broadcast_to(value.ravel(), (self.sizes[name],)).copy()
        return layout

    def inverse_limits(self) -> np.ndarray | None:
        """``1 / limit`` per entry of the flat vector (0 where infinite); None when all are :data:`STATE_LIMIT`."""
        if not self.size:
            return None
        limits = np.concatenate(list(self.limits.values()))
        if np.all(limits == STATE_LIMIT):
            return None
        return 1.0 / limits

    def largest_part(self, z: np.ndarray) -> str:
        """The part of ``z`` furthest out in units of its limit (a part that is not finite first), for messages."""
        def size(item: tuple[str, slice]) -> float:
            name, part = item
            scaled = z[part] / self.limits[name]
            return float(np.sqrt(scaled.dot(scaled))) if np.all(np.isfinite(z[part])) else np.inf
        return max(zip(self.shapes, self._slices, strict=True), key=size)[0]

    def view(self, z: np.ndarray) -> Any:
        """The named parts of ``z`` as views (writing into one writes into ``z``)."""
        return self._views(*[z[part] if flat else z[part].reshape(shape) for part, flat, shape
                             in zip(self._slices, self._flat, self.shapes.values(), strict=True)])

    def zeros(self) -> np.ndarray:
        """A fresh zero vector of :attr:`size` entries."""
        return np.zeros(self.size)

    def pack(self, values: Mapping[str, object]) -> np.ndarray:
        """A fresh vector with each named part set from ``values`` (missing parts are zero)."""
        unknown = sorted(set(values) - set(self.shapes))
        if unknown:
            raise InvalidParameterError(f"state: unknown part(s) {unknown}; the layout has {list(self.shapes)}")
        z = self.zeros()
        parts = self.view(z)
        for name, value in values.items():
            getattr(parts, name)[...] = value
        return z

    def split(self, z: np.ndarray) -> dict[str, np.ndarray]:
        """The named parts of ``z`` as flat copies, for logging."""
        return {name: z[part].copy() for name, part in zip(self.shapes, self._slices, strict=True)}

    def __repr__(self) -> str:
        return f"StateLayout({', '.join(f'{n}={s}' for n, s in self.shapes.items())})"


EMPTY = StateLayout()
"""The layout of a controller without internal state."""
