"""Targets: where a sampled value goes in a scenario's data, as a dotted path.

::

    robot.true.mass_scale                        a key of a table (missing tables are created)
    robot.true.payload.mass                      (give the payload's frame in [fixed])
    initial.offset[1]                            one element of a list
    effects.loss_of_effectiveness.effectiveness  the effect of that type (appended when the scenario has none)
    effects[2].start                             the third effect of the file
    effects.bias.bias.offset                     a key inside an effect's table (here the bias Sine)
    controllers.antsmc.gamma                     the controller with that label

A path names keys only; whether the value is allowed there is the scenario schema's job.
"""

from __future__ import annotations

import copy
import re
from collections.abc import MutableMapping
from typing import Any

from pinsmc.errors import InvalidParameterError, echo

_SEGMENT = re.compile(r"^([A-Za-z0-9_\-]+)((?:\[\d+\])*)$")
_INDEX = re.compile(r"\[(\d+)\]")


def parse_target(target: str) -> list[str | int]:
    """The keys (str) and list indices (int) of ``target``; raise on a malformed path."""
    tokens: list[str | int] = []
    for segment in target.split("."):
        match = _SEGMENT.match(segment)
        if not match:
            raise InvalidParameterError(f"target {echo(target)}: malformed segment {echo(segment)} (expected "
                                        "key or key[index], joined by dots)")
        tokens.append(match.group(1))
        tokens.extend(int(i) for i in _INDEX.findall(match.group(2)))
    return tokens


def assign(data: MutableMapping[str, Any], target: str, value: Any) -> None:
    """Set ``target`` in the scenario ``data`` (in place) to a copy of ``value``."""
    tokens = parse_target(target)
    node: Any = data
    position = 0
    if len(tokens) > 2 and tokens[0] in ("effects", "controllers") and isinstance(tokens[1], str):
        node = _effect(data, tokens[1], target) if tokens[0] == "effects" else _controller(data, tokens[1], target)
        position = 2
    for token in tokens[position:-1]:
        node = _step(node, token, target)
    last = tokens[-1]
    if isinstance(last, int):
        _check_index(node, last, target)
    elif not isinstance(node, MutableMapping):
        raise InvalidParameterError(f"target {echo(target)}: {last!r} is set inside a {type(node).__name__}, "
                                    "not a table")
    node[last] = copy.deepcopy(value)


def _step(node: Any, token: str | int, target: str) -> Any:
    if isinstance(token, int):
        _check_index(node, token, target)
        return node[token]
    if not isinstance(node, MutableMapping):
        raise InvalidParameterError(f"target {echo(target)}: key {token!r} is looked up in a {type(node).__name__}, "
                                    "not a table")
    child = node.setdefault(token, {})
    if not isinstance(child, MutableMapping | list):
        raise InvalidParameterError(f"target {echo(target)}: {token!r} holds {child!r}, not a table or a list")
    return child


def _check_index(node: Any, index: int, target: str) -> None:
    if not isinstance(node, list):
        raise InvalidParameterError(f"target {echo(target)}: index [{index}] into a {type(node).__name__}, "
                                    "not a list")
    if index >= len(node):
        raise InvalidParameterError(f"target {echo(target)}: index [{index}] out of range (the list has "
                                    f"{len(node)} items)")


def _effect(data: MutableMapping[str, Any], kind: str, target: str) -> MutableMapping[str, Any]:
    effects = data.setdefault("effects", [])
    matches = [e for e in effects if e.get("type") == kind]
    if len(matches) > 1:
        indices = [i for i, e in enumerate(effects) if e.get("type") == kind]
        raise InvalidParameterError(f"target {echo(target)}: the scenario has {len(matches)} effects of type "
                                    f"{kind!r} (effects{indices}); name one as effects[i]")
    if matches:
        return matches[0]
    effects.append({"type": kind})
    return effects[-1]


def _controller(data: MutableMapping[str, Any], label: str, target: str) -> MutableMapping[str, Any]:
    controllers = data.get("controllers", [])
    for spec in controllers:
        if spec.get("label", spec.get("type")) == label:
            return spec
    known = ", ".join(str(c.get("label", c.get("type"))) for c in controllers)
    raise InvalidParameterError(f"target {echo(target)}: no controller labelled {label!r}; labels: {known}")


def flatten(table: MutableMapping[str, Any] | Any, prefix: str = "") -> dict[str, Any]:
    """``{"a": {"b": 1}, "c.d": 2}`` -> ``{"a.b": 1, "c.d": 2}``: a ``[fixed]`` table as target paths."""
    paths: dict[str, Any] = {}
    for key, value in table.items():
        path = f"{prefix}{key}"
        if isinstance(value, MutableMapping) and value:
            paths.update(flatten(value, path + "."))
        else:
            paths[path] = value
    return paths
