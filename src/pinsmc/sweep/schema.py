"""The strict schema of sweep files: allowed keys, their kinds, and the keys of each distribution.

Unknown keys, wrong kinds and missing required keys raise :class:`SweepError` naming the key, the file and
(where it can be found) the line, like scenario files (:mod:`pinsmc.scenarios.schema`, whose kinds and
line locator this module reuses).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from pinsmc.scenarios import schema as scenario_schema
from pinsmc.scenarios.schema import (
    ANY,
    INTEGER,
    NUMBER,
    NUMBERS,
    STRING,
    STRINGS,
    TABLE,
    Field,
    Locator,
    ScenarioError,
)

TOP = {
    "name": Field((STRING,)), "description": Field((STRING,)), "scenario": Field((STRING,), True),
    "samples": Field((INTEGER,), True), "seed": Field((INTEGER,), True), "tolerance": Field((NUMBER,), True),
    "controllers": Field((STRINGS,)), "fixed": Field((TABLE,)), "parameters": Field(("array of tables",)),
}
PARAMETER = {
    "target": Field((STRING, STRINGS), True), "name": Field((STRING,)), "distribution": Field((STRING,), True),
    "low": Field((NUMBER, NUMBERS)), "high": Field((NUMBER, NUMBERS)), "mean": Field((NUMBER, NUMBERS)),
    "std": Field((NUMBER, NUMBERS)), "clip": Field((NUMBERS,)), "values": Field((ANY,)),
    "weights": Field((NUMBERS,)), "num": Field((INTEGER,)),
}
COMMON = ("target", "name", "distribution")
DISTRIBUTIONS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    # distribution: (required keys, optional keys)
    "uniform": (("low", "high"), ()),
    "normal": (("mean", "std"), ("clip",)),
    "integer": (("low", "high"), ()),
    "choice": (("values",), ("weights",)),
    "grid": ((), ("values", "low", "high", "num")),
}
"""Distributions of a ``[[parameters]]`` entry: their required and optional keys."""


class SweepError(ScenarioError):
    """A sweep file is invalid (or a sweep cannot resume); ``file``, ``key`` and ``line`` say where."""

    def __init__(self, message: str, *, file: Path | str | None = None, key: str | None = None,
                 line: int | None = None) -> None:
        super().__init__(message, file=file or "sweep", key=key, line=line)


def check_table(table: Mapping[str, Any], spec: Mapping[str, Field], *, path: str, file: Path | None,
                locator: Locator, table_name: str, index: int = 0, allowed: set[str] | None = None) -> None:
    """Raise SweepError on an unknown key (or one outside ``allowed``), a wrong kind or a missing key."""
    scenario_schema.check_table(table, spec, path=path, file=file, locator=locator, table_name=table_name,
                                index=index, allowed=allowed, error=SweepError)
