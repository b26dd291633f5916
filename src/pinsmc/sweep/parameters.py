"""Varied parameters: a distribution (or a grid) and the target paths its value is written to.

Reproducibility: the value of parameter ``name`` in sample ``i`` comes from a generator seeded by
``numpy.random.SeedSequence(seed, spawn_key=(i, crc32(name)))`` (the ``i``-th child of ``SeedSequence(seed)``,
split once more per parameter): it depends on the seed, the sample index and the parameter only, never on
the worker, the executor or the order of the parameters in the file.

Grids: the grid parameters form a full factorial design of ``G`` points; sample ``i`` sits at grid point
``i % G`` (the first grid parameter varies slowest) in repetition ``i // G``, so ``samples`` random draws are
made at every point (``samples * G`` samples in all) and raising ``samples`` appends new repetitions while
every existing sample keeps its values.
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pinsmc.errors import InvalidParameterError, echo

MAX_GRID_POINTS = 1_000_000
"""Most points of one grid parameter."""


@dataclass(frozen=True)
class Parameter:
    """One varied quantity.

    Attributes:
        name: column name in the rows (default: the first target).
        targets: the scenario paths the value is written to (see :mod:`pinsmc.sweep.targets`).
        distribution: ``"uniform"`` (``low``, ``high``), ``"normal"`` (``mean``, ``std``, optional ``clip``),
            ``"integer"`` (``low`` to ``high`` inclusive), ``"choice"`` (``values``, optional ``weights``) or
            ``"grid"`` (``values``, or ``low``, ``high``, ``num`` evenly spaced).
        options: the distribution's keys.
    """

    name: str
    targets: tuple[str, ...]
    distribution: str
    options: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        check = getattr(self, f"_check_{self.distribution}", None)
        if check is None:
            raise InvalidParameterError(f"distribution: unknown {self.distribution!r}; known: "
                                        "choice, grid, integer, normal, uniform")
        check()

    # -------------------------------------------------------------------------------- values
    @property
    def is_grid(self) -> bool:
        return self.distribution == "grid"

    @property
    def grid_values(self) -> list[Any]:
        """The points of a grid parameter (values, or ``num`` points from ``low`` to ``high``)."""
        if "values" in self.options:
            return list(self.options["values"])
        return [float(x) for x in np.linspace(self.options["low"], self.options["high"], self.options["num"])]

    def draw(self, rng: np.random.Generator) -> Any:
        """A random value (JSON-friendly: float, int, list or the chosen TOML value)."""
        o = self.options
        if self.distribution == "uniform":
            return _plain(rng.uniform(o["low"], o["high"], size=_shape(o["low"], o["high"])))
        if self.distribution == "normal":
            value = rng.normal(o["mean"], o["std"], size=_shape(o["mean"], o["std"]))
            if "clip" in o:
                value = np.clip(value, o["clip"][0], o["clip"][1])
            return _plain(value)
        if self.distribution == "integer":
            return int(rng.integers(o["low"], o["high"], endpoint=True))
        if self.distribution == "choice":
            weights = o.get("weights")
            p = None if weights is None else np.asarray(weights, float) / math.fsum(weights)
            return o["values"][int(rng.choice(len(o["values"]), p=p))]
        raise InvalidParameterError(f"parameter {self.name!r}: a grid parameter is not drawn")

    def probe(self) -> Any:
        """A representative value (midpoint, mean, first choice) used to check the sweep before running."""
        o = self.options
        if self.distribution == "uniform":
            return _plain((np.asarray(o["low"], float) + np.asarray(o["high"], float)) / 2)
        if self.distribution == "normal":
            mean = np.asarray(o["mean"], float) + 0 * np.asarray(o["std"], float)
            return _plain(np.clip(mean, *o["clip"]) if "clip" in o else mean)
        if self.distribution == "integer":
            return int(o["low"])
        return (self.grid_values if self.is_grid else list(o["values"]))[0]

    def extremes(self) -> list[tuple[str, Any]]:
        """The ends of a numeric range, each with the key that sets it: the lowest and highest value a draw takes.

        ``uniform``: ``low`` and the largest number below ``high`` (``high`` itself is never drawn); ``integer``
        and a ``grid`` of ``low, high, num``: ``low`` and ``high``; ``normal``: its ``clip`` bounds (none
        without). Choices and grids of listed values have no range: empty.
        """
        o = self.options
        if self.distribution == "uniform":
            low, high = np.asarray(o["low"], float), np.asarray(o["high"], float)
            return [("low", _plain(low)), ("high", _plain(np.where(high > low, np.nextafter(high, low), low)))]
        if self.distribution == "integer" or (self.is_grid and "values" not in o):
            return [("low", o["low"]), ("high", o["high"])]
        if self.distribution == "normal" and "clip" in o:
            shape = np.broadcast_shapes(np.shape(o["mean"]), np.shape(o["std"]))
            return [("clip", _plain(np.full(shape, float(bound)))) for bound in o["clip"]]
        return []

    def columns(self, value: Any) -> dict[str, Any]:
        """The row columns of ``value``: one per component for a vector-valued uniform or normal draw."""
        if self.distribution in ("uniform", "normal") and isinstance(value, list):
            return {f"{self.name}[{i}]": v for i, v in enumerate(value)}
        return {self.name: value}

    # -------------------------------------------------------------------------------- checks
    def _check_uniform(self) -> None:
        low, high = self._numbers("low"), self._numbers("high")
        if np.any(low > high):
            raise InvalidParameterError(f"parameter {self.name!r}: low {echo(self.options['low'])} exceeds high "
                                        f"{echo(self.options['high'])}")

    def _check_normal(self) -> None:
        self._numbers("mean")
        if np.any(self._numbers("std") < 0):
            raise InvalidParameterError(f"parameter {self.name!r}: std must be >= 0, received "
                                        f"{echo(self.options['std'])}")
        clip = self.options.get("clip")
        if clip is not None and (len(clip) != 2 or clip[0] > clip[1]):
            raise InvalidParameterError(f"parameter {self.name!r}: clip must be [low, high], received {echo(clip)}")

    def _check_integer(self) -> None:
        low, high = self.options["low"], self.options["high"]
        if not all(isinstance(v, int) and not isinstance(v, bool) for v in (low, high)) or low > high:
            raise InvalidParameterError(f"parameter {self.name!r}: integer needs whole numbers low <= high, "
                                        f"received {echo(low)}, {echo(high)}")

    def _check_choice(self) -> None:
        values = self.options["values"]
        if not isinstance(values, list) or not values:
            raise InvalidParameterError(f"parameter {self.name!r}: values must be a non-empty list, "
                                        f"received {echo(values)}")
        weights = self.options.get("weights")
        if weights is not None and (len(weights) != len(values) or not all(math.isfinite(w) for w in weights)
                                    or min(weights) < 0 or math.fsum(weights) <= 0):
            raise InvalidParameterError(f"parameter {self.name!r}: weights must be {len(values)} finite non-negative "
                                        f"numbers with a positive sum, received {echo(weights)}")

    def _check_grid(self) -> None:
        o = self.options
        if "values" in o:
            extra = sorted({"low", "high", "num"} & set(o))
            if extra or not isinstance(o["values"], list) or not o["values"]:
                raise InvalidParameterError(f"parameter {self.name!r}: a grid takes either a non-empty list "
                                            f"'values' or 'low', 'high', 'num' (received values and {extra})")
        elif not {"low", "high", "num"} <= set(o) or not all(isinstance(o[k], int | float) for k in ("low", "high")):
            raise InvalidParameterError(f"parameter {self.name!r}: a grid needs 'values', or numbers 'low', "
                                        "'high' and a count 'num'")
        elif not all(math.isfinite(o[k]) for k in ("low", "high")):
            raise InvalidParameterError(f"parameter {self.name!r}: low and high must be finite, received "
                                        f"{o['low']}, {o['high']}")
        elif not 1 <= o["num"] <= MAX_GRID_POINTS:
            raise InvalidParameterError(f"parameter {self.name!r}: num must be in [1, {MAX_GRID_POINTS}], "
                                        f"received {o['num']}")

    def _numbers(self, key: str) -> np.ndarray:
        value = np.asarray(self.options[key], dtype=float)
        if not np.all(np.isfinite(value)):
            raise InvalidParameterError(f"parameter {self.name!r}: {key} must be finite, received {echo(value)}")
        return value


def _shape(a: Any, b: Any) -> tuple[int, ...]:
    try:
        return np.broadcast_shapes(np.shape(a), np.shape(b))
    except ValueError as exc:
        raise InvalidParameterError(f"lengths {np.shape(a)} and {np.shape(b)} do not match") from exc


def _plain(value: np.ndarray | float) -> float | list[float]:
    array = np.asarray(value, dtype=float)
    return float(array) if array.ndim == 0 else [float(x) for x in array]


def grid_size(parameters: Sequence[Parameter]) -> int:
    """Number of points of the full factorial design of the grid parameters (1 without any)."""
    return math.prod(len(p.grid_values) for p in parameters if p.is_grid)


def draw_sample(parameters: Sequence[Parameter], seed: int, index: int) -> dict[str, Any]:
    """Every parameter's value in sample ``index`` (see the module docstring)."""
    grids = [p for p in parameters if p.is_grid]
    point = index % grid_size(parameters)
    digits: dict[str, Any] = {}
    for p in reversed(grids):  # mixed radix, the first grid parameter varying slowest
        points = p.grid_values
        point, digit = divmod(point, len(points))
        digits[p.name] = points[digit]
    values: dict[str, Any] = {}
    for p in parameters:
        if p.is_grid:
            values[p.name] = digits[p.name]
        else:
            sequence = np.random.SeedSequence(seed, spawn_key=(index, zlib.crc32(p.name.encode())))
            values[p.name] = p.draw(np.random.default_rng(sequence))
    return values
