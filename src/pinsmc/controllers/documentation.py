"""A controller's parameters as its code documents them: name, default and unit (``pinsmc list controllers``).

Derived, never listed by hand: the names and defaults come from the signature of the class's ``__init__``,
the unit and the description from the ``Args:`` section of its docstring (or of a base class's, for
a parameter it documents without a unit), where an entry reads ``name: text with the unit in brackets
[rad/s]`` (or ``a, b: ...`` for several parameters). No bracket: no unit (a count, a ratio, a choice).
"""

from __future__ import annotations

import inspect
import re
from dataclasses import dataclass

from pinsmc.controllers.registry import REGISTRY
from pinsmc.errors import UnknownNameError

_ENTRY = re.compile(r"^(\s*)([A-Za-z_][A-Za-z0-9_]*(?:\s*,\s*[A-Za-z_][A-Za-z0-9_]*)*)\s*:\s*(.*)$")
_UNIT = re.compile(r"\[([^\[\]]+)\]")


@dataclass(frozen=True)
class ParameterDoc:
    """One keyword parameter: its default as text, its unit and its description.

    The default reads ``designed`` for a designed gain, ``none`` for no value, ``(required)`` when there is none.
    """

    name: str
    default: str
    unit: str
    description: str


def parameter_docs(name: str) -> list[ParameterDoc]:
    """The keyword parameters of the registered controller ``name`` (``robot`` excluded), in signature order."""
    if name not in REGISTRY:
        raise UnknownNameError("controller", name, REGISTRY)
    cls = REGISTRY[name]
    sections = [_args_section(inspect.getdoc(k) or "") for k in cls.__mro__]  # a subclass may say "as for ..."
    sections += [_args_section(inspect.getdoc(cls.__init__) or "")]
    docs = []
    for parameter in inspect.signature(cls.__init__).parameters.values():
        if parameter.name in ("self", "robot") or parameter.kind in (parameter.VAR_POSITIONAL,
                                                                      parameter.VAR_KEYWORD):
            continue
        default = "(required)" if parameter.default is parameter.empty else _default_text(parameter.default)
        texts = [section[parameter.name] for section in sections if parameter.name in section]
        units = [match.group(1) for match in map(_UNIT.search, texts) if match]
        docs.append(ParameterDoc(parameter.name, default, units[0] if units else "", texts[0] if texts else ""))
    return docs


def _default_text(value: object) -> str:
    if value is None:
        return "none"
    if isinstance(value, tuple):
        value = list(value)
    return repr(value) if isinstance(value, str) else str(value)


def _args_section(doc: str) -> dict[str, str]:
    """``{parameter: its description}`` from a Google-style ``Args:`` section (continuation lines joined)."""
    lines = doc.splitlines()
    try:
        start = next(i for i, line in enumerate(lines) if line.strip() in ("Args:", "Arguments:", "Parameters:"))
    except StopIteration:
        return {}
    texts: dict[str, str] = {}
    current: list[str] = []
    indent = None
    for line in lines[start + 1:]:
        if not line.strip():
            if texts:
                break
            continue
        match = _ENTRY.match(line)
        depth = len(line) - len(line.lstrip())
        if indent is None:
            indent = depth
        if depth < indent:
            break
        if match and depth == indent:
            current = [n.strip() for n in match.group(2).split(",")]
            for parameter in current:
                texts[parameter] = match.group(3).strip()
        else:
            for parameter in current:
                texts[parameter] += " " + line.strip()
    return texts
