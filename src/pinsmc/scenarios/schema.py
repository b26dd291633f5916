"""The strict schema of scenario files: allowed keys, their types, and where in the file they are.

A scenario file is TOML. Every table lists the keys it allows; an unknown key, a wrong type or a missing
required key raises :class:`ScenarioError` naming the key, the file and (where it can be found) the line.
"""

from __future__ import annotations

import dataclasses
import os
import re
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from pinsmc.errors import PinsmcError, UnknownNameError, echo
from pinsmc.simulation.settings import RunSettings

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
    "initial": Field((TABLE,)), "metrics": Field((TABLE,)), "sensing": Field((TABLE,)), "actuation": Field((TABLE,)),
    "margins": Field((TABLE,)),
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


def _kinds(annotation: Any) -> tuple[str, ...]:
    """The schema kinds of a settings field's type (``float | None`` -> number: an absent key is None)."""
    origin = typing.get_origin(annotation)
    if origin is typing.Literal:
        return (STRING,)
    if origin in (typing.Union, types.UnionType):
        return tuple(k for arg in typing.get_args(annotation) if arg is not type(None) for k in _kinds(arg))
    return {bool: (BOOLEAN,), int: (INTEGER,), float: (NUMBER,), str: (STRING,)}[annotation]


def _settings_table() -> dict[str, Field]:
    """The ``[simulation]`` table: a key per field of RunSettings, of its type, required when it has no default."""
    hints = typing.get_type_hints(RunSettings)
    return {f.name: Field(_kinds(hints[f.name]), f.default is dataclasses.MISSING)
            for f in dataclasses.fields(RunSettings)}


SIMULATION = _settings_table()
"""The keys of ``[simulation]``: the fields of :class:`pinsmc.simulation.settings.RunSettings`, checked there."""
PER_JOINT = (NUMBER, NUMBERS, TABLE)
SENSING = {
    "resolution": Field(PER_JOINT), "counts_per_revolution": Field(PER_JOINT), "position_std": Field(PER_JOINT),
    "velocity_std": Field(PER_JOINT), "delay_samples": Field((INTEGER,)), "delay_time": Field((NUMBER,)),
    "velocity": Field((STRING,)), "time_constant": Field(PER_JOINT), "acceleration_bound": Field(PER_JOINT),
    "seed": Field((INTEGER,)), "start": Field((NUMBER,)), "end": Field((NUMBER,)),
}
"""The keys of ``[sensing]``: :func:`pinsmc.sensing.measurement_chain`'s parameters."""
ACTUATION = {"delay_samples": Field((INTEGER,)), "delay_time": Field((NUMBER,)), "rate_limit": Field(PER_JOINT),
             "bandwidth": Field(PER_JOINT)}
"""The keys of ``[actuation]``: :class:`pinsmc.plant.Actuation`'s parameters."""
INITIAL = {"q0": Field((NUMBERS,)), "offset": Field((NUMBERS,)), "v0": Field((NUMBERS,))}
METRICS = {"window": Field((NUMBERS,)), "settling_tolerance": Field((NUMBER,))}
MARGINS = {"controllers": Field((STRINGS,)), "axes": Field((STRINGS,)), "tolerance": Field((NUMBER,)),
           "saturated_share": Field((NUMBER,)), "high_frequency_rms": Field((NUMBER, NUMBERS)),
           "checks": Field((INTEGER,)), "resolution": Field((TABLE,))}
"""The keys of ``[margins]``: a margin study's defaults (:mod:`pinsmc.margins.study`, which checks their values)."""


class ScenarioError(PinsmcError, ValueError):
    """A scenario file is invalid; ``file``, ``key`` and ``line`` say where, ``reason`` what."""

    def __init__(self, message: str, *, file: Path | str | None = None, key: str | None = None,
                 line: int | None = None) -> None:
        self.file, self.key, self.line, self.reason = file, key, line, message
        where = str(file) if file else "scenario"
        if line:
            where += f", line {line}"
        super().__init__(f"{where}: {message}")

    def __reduce__(self) -> tuple[Any, ...]:
        # pickles (e.g. back from a worker process) from its parts, so the message is not prefixed twice
        return _rebuild_error, (type(self), self.reason, self.file, self.key, self.line)


def _rebuild_error(cls: type[ScenarioError], message: str, file: Path | str | None, key: str | None,
                   line: int | None) -> ScenarioError:
    return cls(message, file=file, key=key, line=line)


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
    """Finds the line of a key in the scenario text.

    Tables, arrays of tables, ``key = value``, dotted keys (``simulation.dt = ...``) and inline tables
    (``nominal = { mass_scale = 0.8 }``: the line of ``nominal``).
    """

    _HEADER = re.compile(r"^\s*(\[\[?)\s*([^\]]+?)\s*\]\]?\s*(#.*)?$")
    _KEY = re.compile(r"^\s*((?:[A-Za-z0-9_\-]+|\"[^\"]+\")(?:\s*\.\s*(?:[A-Za-z0-9_\-]+|\"[^\"]+\"))*)\s*=")

    def __init__(self, text: str) -> None:
        self.entries: dict[tuple[str, int, str], int] = {}
        self.headers: dict[tuple[str, int], int] = {}
        table, index = "", 0
        counts: dict[str, int] = {}
        for number, line in enumerate(text.removeprefix(BOM).splitlines(), 1):
            header = self._HEADER.match(line)
            if header:
                table = _dotted(header.group(2))
                if header.group(1) == "[[":
                    counts[table] = counts.get(table, -1) + 1
                    index = counts[table]
                else:
                    index = counts.get(table.split(".")[0], 0) if "." in table else 0
                self.headers.setdefault((table, index), number)
                continue
            key = self._KEY.match(line)
            if key:
                self.entries.setdefault((table, index, _dotted(key.group(1))), number)

    def line(self, table: str, key: str | None = None, index: int = 0) -> int | None:
        """Line of ``key`` in ``table`` (the ``index``-th of an array of tables), or of the table header.

        A key not written on a line of its own is found through the closest written prefix of its dotted
        path (an inline table, a dotted key, a table header).
        """
        if (table, index) in self.headers and key is None:
            return self.headers[(table, index)]
        parts = [p for p in f"{table}.{key or ''}".split(".") if p]
        for cut in range(len(parts), 0, -1):
            found = self._find(".".join(parts[:cut]), index)
            if found is not None:
                return found
        prefix = ".".join(parts) + "."  # a key written as part of a longer dotted key
        below = [n for (t, i, k), n in self.entries.items() if i == index and f"{t}.{k}".lstrip(".").startswith(prefix)]
        return min(below, default=None)

    def _find(self, path: str, index: int) -> int | None:
        if (path, index) in self.headers:
            return self.headers[(path, index)]
        parts = path.split(".")
        for split in range(len(parts) - 1, -1, -1):  # the longest table prefix holding the rest as a key
            table, key = ".".join(parts[:split]), ".".join(parts[split:])
            if (table, index, key) in self.entries:
                return self.entries[(table, index, key)]
        return None


def _dotted(name: str) -> str:
    """A TOML key path without spaces and quotes: ``a . "b"`` -> ``a.b``."""
    return ".".join(part.strip().strip('"') for part in name.split("."))


MAX_FILE_BYTES = 1 << 20
"""Largest scenario or sweep file read [bytes] (they are a few KiB)."""
MAX_DEPTH = 16
"""Deepest nesting of tables and arrays accepted in a scenario or sweep file."""


BOM = "\ufeff"
"""The byte-order mark some editors put at the start of a UTF-8 file; dropped, as TOML does not allow it."""


def read_text(path: Path, error: type[ScenarioError] = ScenarioError) -> str:
    """The UTF-8 text of a scenario or sweep file, a byte-order mark dropped; ``error`` if huge, binary, not UTF-8."""
    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise error(f"the file is {size} bytes; a scenario or sweep file is text of at most "
                        f"{MAX_FILE_BYTES} bytes", file=path)
        raw = path.read_bytes()
    except OSError as exc:
        raise error(f"cannot read the file ({exc.strerror or exc})", file=path) from exc
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[:exc.start].count(b"\n") + 1
        raise error(f"not UTF-8 text: byte {raw[exc.start]:#04x} at offset {exc.start} cannot be decoded "
                    "(a binary file?)", file=path, line=line) from exc
    if "\x00" in text:
        line = text[:text.index("\x00")].count("\n") + 1
        raise error("not a text file: it contains NUL bytes", file=path, line=line)
    return text.removeprefix(BOM)


def parse_toml(text: str, path: Path | None, error: type[ScenarioError] = ScenarioError) -> dict[str, Any]:
    """Parse TOML ``text``; raise ``error`` on invalid TOML or nesting deeper than :data:`MAX_DEPTH`."""
    import tomllib

    try:
        data = tomllib.loads(text.removeprefix(BOM))
    except tomllib.TOMLDecodeError as exc:
        raise error(f"invalid TOML: {exc}", file=path) from exc
    except RecursionError as exc:
        raise error(f"invalid TOML: arrays or inline tables nested too deeply (at most {MAX_DEPTH} levels)",
                    file=path) from exc
    check_depth(data, path, Locator(text), error)
    return data


def check_depth(data: Mapping[str, Any], path: Path | None, locator: Locator,
                error: type[ScenarioError] = ScenarioError) -> None:
    """Raise ``error`` naming the first key nested deeper than :data:`MAX_DEPTH` (a file's, or built by a program)."""
    deepest = _deepest(data)
    if deepest is not None:
        key, depth = deepest
        raise error(f"key {echo(key)}: tables and arrays nested {depth} levels deep; at most {MAX_DEPTH} are "
                    "accepted", file=path, key=key, line=locator.line("", key))


def _deepest(data: Mapping[str, Any]) -> tuple[str, int] | None:
    """The first key path nested deeper than MAX_DEPTH (iterative: no recursion limit), or None."""
    stack: list[tuple[Any, str, int]] = [(data, "", 0)]
    while stack:
        value, path, depth = stack.pop()
        if depth > MAX_DEPTH:
            return path.split("[")[0] or "(top level)", depth
        if isinstance(value, Mapping):
            stack.extend((v, f"{path}.{k}" if path else str(k), depth + 1) for k, v in value.items())
        elif isinstance(value, list):
            stack.extend((v, f"{path}[{i}]", depth + 1) for i, v in enumerate(value))
    return None


def check_table(table: Mapping[str, Any], spec: Mapping[str, Field], *, path: str, file: Path | str | None,
                locator: Locator, table_name: str, index: int = 0, allowed: set[str] | None = None,
                error: type[ScenarioError] = ScenarioError) -> None:
    """Raise ``error`` on an unknown key (or one outside ``allowed``), a missing required key or a wrong kind."""
    names = ", ".join(sorted(allowed if allowed is not None else spec))
    for key, value in table.items():
        if key not in spec or (allowed is not None and key not in allowed):
            raise error(f"unknown key {echo(path + key)}; allowed keys in {_where(path)}: {names}", file=file,
                        key=path + key, line=locator.line(table_name, key, index))
        if not accepts(spec[key], value):
            raise error(f"key '{path}{key}' must be a {' or a '.join(spec[key].kinds)}, received "
                        f"{echo(value)} ({kind_of(value)})", file=file, key=path + key,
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
