"""The strict schema of scenario files: allowed keys, their types, and where in the file they are.

A scenario file is TOML. Every table lists the keys it allows; an unknown key, a wrong type or a missing
required key raises :class:`ScenarioError` naming the key, the file and (where it can be found) the line.
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from pinsmc.errors import PinsmcError, UnknownNameError

NUMBER = "number"
INTEGER = "integer"
STRING = "string"
BOOLEAN = "boolean"
NUMBERS = "list of numbers"
STRINGS = "list of strings"
TABLE = "table"
ANY = "any"


@dataclass(frozen=True)
class Field:
    """One key of a table: its accepted kinds and whether it is required."""

    kinds: tuple[str, ...]
    required: bool = False


TOP = {
    "name": Field((STRING,)), "description": Field((STRING,)), "extends": Field((STRING,)),
    "robot": Field((TABLE,), True),
    "effects": Field(("array of tables",)), "reference": Field((TABLE,), True),
    "controllers": Field(("array of tables",), True), "simulation": Field((TABLE,), True),
    "initial": Field((TABLE,)), "metrics": Field((TABLE,)),
}
ROBOT = {
    "source": Field((STRING,), True), "lock_joints": Field((STRINGS, TABLE)), "package_dirs": Field((STRINGS,)),
    "fix_base": Field((BOOLEAN,)), "side_file": Field((STRING, BOOLEAN)), "nominal": Field((TABLE,)),
    "true": Field((TABLE,)),
}
PERTURBATION = {
    "mass_scale": Field((NUMBER, TABLE)), "inertia_scale": Field((NUMBER, TABLE)),
    "com_offset": Field((NUMBERS, TABLE)), "mass_spread": Field((NUMBER,)), "inertia_spread": Field((NUMBER,)),
    "com_spread": Field((NUMBER,)), "seed": Field((INTEGER,)), "payload": Field((TABLE,)),
}
PAYLOAD = {"mass": Field((NUMBER,), True), "frame": Field((STRING,), True), "com": Field((NUMBERS,)),
           "inertia": Field(("list of lists",))}
SIMULATION = {
    "duration": Field((NUMBER,), True), "dt": Field((NUMBER,)), "dt_control": Field((NUMBER,)),
    "mode": Field((STRING,)), "integrator": Field((STRING,)), "log_every": Field((INTEGER,)),
}
INITIAL = {"q0": Field((NUMBERS,)), "offset": Field((NUMBERS,)), "v0": Field((NUMBERS,))}
METRICS = {"window": Field((NUMBERS,)), "settling_tolerance": Field((NUMBER,))}


class ScenarioError(PinsmcError, ValueError):
    """A scenario file is invalid; ``file``, ``key`` and ``line`` say where, ``reason`` what."""

    def __init__(self, message: str, *, file: Path | str | None = None, key: str | None = None,
                 line: int | None = None) -> None:
        self.file, self.key, self.line, self.reason = file, key, line, message
        where = str(file) if file else "scenario"
        if line:
            where += f", line {line}"
        super().__init__(f"{where}: {message}")


def kind_of(value: Any) -> str:
    """The schema kind of a TOML value."""
    if isinstance(value, bool):
        return BOOLEAN
    if isinstance(value, int):
        return INTEGER
    if isinstance(value, float):
        return NUMBER
    if isinstance(value, str):
        return STRING
    if isinstance(value, Mapping):
        return TABLE
    if isinstance(value, list):
        if all(isinstance(v, Mapping) for v in value) and value:
            return "array of tables"
        if all(isinstance(v, int | float) and not isinstance(v, bool) for v in value):
            return NUMBERS
        if all(isinstance(v, str) for v in value):
            return STRINGS
        if all(isinstance(v, list) for v in value):
            return "list of lists"
        return "mixed list"
    return type(value).__name__


def accepts(field: Field, value: Any) -> bool:
    """Whether ``value`` is of one of the field's kinds (an integer is a number; [] fits any list)."""
    kind = kind_of(value)
    if ANY in field.kinds or kind in field.kinds:
        return True
    if kind == INTEGER and NUMBER in field.kinds:
        return True
    return isinstance(value, list) and not value and any(k.startswith(("list", "array")) for k in field.kinds)


class Locator:
    """Finds the line of a key in the scenario text (tables, arrays of tables, simple ``key = value``)."""

    _HEADER = re.compile(r"^\s*(\[\[?)\s*([^\]]+?)\s*\]\]?\s*(#.*)?$")
    _KEY = re.compile(r"^\s*([A-Za-z0-9_\-]+|\"[^\"]+\")\s*=")

    def __init__(self, text: str) -> None:
        self.entries: dict[tuple[str, int, str], int] = {}
        self.headers: dict[tuple[str, int], int] = {}
        table, index = "", 0
        counts: dict[str, int] = {}
        for number, line in enumerate(text.splitlines(), 1):
            header = self._HEADER.match(line)
            if header:
                table = header.group(2).replace(" ", "")
                if header.group(1) == "[[":
                    counts[table] = counts.get(table, -1) + 1
                    index = counts[table]
                else:
                    index = counts.get(table.split(".")[0], 0) if "." in table else 0
                self.headers.setdefault((table, index), number)
                continue
            key = self._KEY.match(line)
            if key:
                self.entries.setdefault((table, index, key.group(1).strip('"')), number)

    def line(self, table: str, key: str | None = None, index: int = 0) -> int | None:
        """Line of ``key`` in ``table`` (the ``index``-th of an array of tables), or of the table header."""
        if key is not None and (table, index, key) in self.entries:
            return self.entries[(table, index, key)]
        if key is not None and table == "" and (key, 0) in self.headers:
            return self.headers[(key, 0)]
        if key is not None and (f"{table}.{key}", index) in self.headers:
            return self.headers[(f"{table}.{key}", index)]
        return self.headers.get((table, index))


def check_table(table: Mapping[str, Any], spec: Mapping[str, Field], *, path: str, file: Path | str | None,
                locator: Locator, table_name: str, index: int = 0, allowed: set[str] | None = None,
                error: type[ScenarioError] = ScenarioError) -> None:
    """Raise ``error`` on an unknown key (or one outside ``allowed``), a missing required key or a wrong kind."""
    names = ", ".join(sorted(allowed if allowed is not None else spec))
    for key, value in table.items():
        if key not in spec or (allowed is not None and key not in allowed):
            raise error(f"unknown key '{path}{key}'; allowed keys in {_where(path)}: {names}", file=file,
                        key=path + key, line=locator.line(table_name, key, index))
        if not accepts(spec[key], value):
            raise error(f"key '{path}{key}' must be a {' or a '.join(spec[key].kinds)}, received "
                        f"{value!r} ({kind_of(value)})", file=file, key=path + key,
                        line=locator.line(table_name, key, index))
    for key, field in spec.items():
        if field.required and key not in table:
            raise error(f"missing required key '{path}{key}' in {_where(path)}; allowed keys: {names}",
                        file=file, key=path + key, line=locator.line(table_name, None, index))


def shipped_files(packages: str | tuple[str, ...]) -> dict[str, Path]:
    """Name (stem) -> path of the TOML files shipped in ``packages`` (the first package wins a clash)."""
    found: dict[str, Path] = {}
    for package in (packages,) if isinstance(packages, str) else packages:
        for entry in resources.files(package).iterdir():
            if entry.name.endswith(".toml"):
                found.setdefault(entry.name.removesuffix(".toml"), Path(str(entry)))
    return dict(sorted(found.items()))


def shipped_names(packages: str | tuple[str, ...]) -> list[str]:
    """Names (stems) of the TOML files shipped in ``packages``."""
    return list(shipped_files(packages))


def find_file(source: str | os.PathLike[str], packages: str | tuple[str, ...], kind: str) -> Path:
    """The file ``source`` names: a path, else a shipped ``<source>.toml`` of one of ``packages``.

    Raises UnknownNameError listing the shipped names.
    """
    path = Path(source).expanduser()
    if path.is_file():
        return path
    shipped = shipped_files(packages)
    if not isinstance(source, os.PathLike) and str(source) in shipped:
        return shipped[str(source)]
    raise UnknownNameError(kind, str(source), list(shipped), hint=f"Or pass the path of a {kind} file")


def _where(path: str) -> str:
    return f"[{path.rstrip('.')}]" if path else "the top level"
