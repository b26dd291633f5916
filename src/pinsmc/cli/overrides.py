"""``--set key.path=value``: change a key of a scenario (``run``) or a sweep (``sweep``) from the command line.

The key is a dotted path as in a sweep's targets (:mod:`pinsmc.sweep.targets`): ``simulation.duration``,
``initial.offset[1]``, ``controllers.antsmc.gamma``, ``effects.friction.viscous``. The value is read as a TOML
value (``2.5``, ``[1, 2]``, ``true``, ``"text"``, ``{ mass = 0.1, frame = "tool" }``); a bare word that is
not TOML (``boundary_layer``) is taken as a string. The changed scenario is validated as a file is: an
error names the key.

A run shortened by ``--set simulation.duration`` (without ``--set metrics.window``) keeps the metrics window
the file gave for the longer run, its end clipped to the new duration (a note on stderr says so); a window that
starts at or after the new end, or a fault onset past it, is an error naming the key to change.
"""

from __future__ import annotations

import copy
import tomllib
from collections.abc import Sequence
from typing import Any

from pinsmc.cli.output import note
from pinsmc.errors import InvalidParameterError, PinsmcError, echo
from pinsmc.scenarios.schema import MAX_DEPTH

SWEEP_KEYS = ("name", "description", "scenario", "samples", "seed", "controllers", "tolerance", "fixed",
              "parameters")
"""Top-level keys of a sweep file; any other ``--set`` key of ``pinsmc sweep`` goes to its ``[fixed]`` table."""


def parse_assignment(text: str) -> tuple[str, Any]:
    """``"simulation.duration=2"`` -> ``("simulation.duration", 2)``; raise naming the key on a bad value."""
    key, equals, raw = text.partition("=")
    key = key.strip()
    if not equals or not key:
        raise InvalidParameterError(f"--set: expected KEY=VALUE (e.g. simulation.duration=2.0), received {echo(text)}")
    depth = key.count(".") + key.count("[") + 1
    if depth > MAX_DEPTH:
        raise InvalidParameterError(f"--set {echo(key)}: the key is {depth} levels deep; a scenario's tables and "
                                    f"arrays nest at most {MAX_DEPTH} levels")
    raw = raw.strip()
    try:
        return key, tomllib.loads(f"value = {raw}")["value"]
    except tomllib.TOMLDecodeError as exc:
        if raw and raw.replace("_", "").replace("-", "").isalnum():
            return key, raw  # a bare word: a string
        raise InvalidParameterError(f"--set {key}: value {echo(raw)} is not a TOML value (a number, true/false, "
                                    f"\"text\", [list] or {{table}}): {exc}") from exc


def apply(data: dict[str, Any], assignments: Sequence[str], prefix: str = "") -> dict[str, Any]:
    """A deep copy of ``data`` with every ``KEY=VALUE`` written at its dotted path."""
    from pinsmc.sweep.targets import assign

    changed = copy.deepcopy(data)
    for text in assignments:
        key, value = parse_assignment(text)
        try:
            assign(changed, prefix + key, value)
        except PinsmcError as exc:
            raise InvalidParameterError(f"--set {key}: {exc}") from exc
    return changed


def scenario_with(scenario: Any, assignments: Sequence[str]) -> Any:
    """The :class:`~pinsmc.scenarios.Scenario` with the assignments applied, validated again."""
    if not assignments:
        return scenario
    from pinsmc.scenarios import validate_scenario_data
    from pinsmc.scenarios.scenario import fit_inherited_window

    data = apply(dict(scenario.data), assignments)
    if shortens_the_run(assignments):
        data, message = fit_inherited_window(data, "--set simulation.duration", scenario.path)
        if message:
            note(message)
    return validate_scenario_data(data, scenario.name, scenario.path)


def shortens_the_run(assignments: Sequence[str]) -> bool:
    """True when the assignments set ``simulation.duration`` but not ``metrics.window``."""
    keys = [parse_assignment(text)[0] for text in assignments]
    return "simulation.duration" in keys and not any(k.startswith("metrics.window") for k in keys)


def sweep_with(source: str, assignments: Sequence[str]) -> Any:
    """Load sweep ``source`` with the assignments.

    A sweep key (``samples=16``) changes the sweep file; any other key (``simulation.duration=4``) the base
    scenario of every sample (the sweep's ``[fixed]`` table).
    """
    from pinsmc.sweep import load_sweep

    if not assignments:
        return load_sweep(source)
    import tomli_w

    from pinsmc.scenarios.schema import find_file, parse_toml, read_text
    from pinsmc.sweep.description import SHIPPED, parse_sweep
    from pinsmc.sweep.schema import SweepError

    path = find_file(source, SHIPPED, "sweep")
    data = parse_toml(read_text(path, SweepError), path, SweepError)
    from pinsmc.sweep.targets import flatten

    for text in assignments:
        key, value = parse_assignment(text)
        if key.split(".")[0].split("[")[0] in SWEEP_KEYS:
            data = apply(data, [text])
        else:  # one flat table of target paths, so that this value is the one [fixed] ends with
            data["fixed"] = {**flatten(data.get("fixed", {})), key: value}
    fixed = data.get("fixed", {})
    if shortens_the_run(assignments) and "metrics.window" in fixed:  # the sweep file's window, for a longer run
        from pinsmc.scenarios.scenario import fit_inherited_window

        fitted, message = fit_inherited_window({"metrics": {"window": fixed["metrics.window"]},
                                                "simulation": {"duration": fixed["simulation.duration"]}},
                                               "--set simulation.duration", path)
        if message:
            note(message)
            data["fixed"] = {**fixed, "metrics.window": fitted["metrics"]["window"]}
    return parse_sweep(tomli_w.dumps(data), path)
