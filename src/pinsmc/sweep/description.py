"""Sweep files: a base scenario, what varies and how, how many samples, which controllers to compare.

::

    name = "sweep_paper000"
    scenario = "paper000_faults"     # base scenario: a path (relative to this file) or a shipped name
    samples = 64                     # random draws (per grid point, when there are grid parameters)
    seed = 2024
    controllers = ["ntsmc1", "ntsmc2", "antsmc"]   # default: every controller of the scenario
    tolerance = 0.05                 # [rad] success: completed and max |e| over the metrics window below it

    [fixed]                          # changes to the base scenario, the same for every sample (target paths)
    simulation.duration = 8.0
    "effects.loss_of_effectiveness.start" = 4.0

    [[parameters]]
    target = "robot.true.mass_scale" # or a list of targets sharing the value
    name = "mass_scale"              # column name (default: the first target)
    distribution = "uniform"         # uniform (low, high), normal (mean, std, clip), integer (low, high),
    low = 0.8                        # choice (values, weights), grid (values, or low, high, num)
    high = 1.5

Targets are dotted paths into the scenario (:mod:`pinsmc.scenarios.scenario`), see
:mod:`pinsmc.sweep.targets`; a number or a list (one value per joint) can be drawn.
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import json
import logging
import math
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

from pinsmc.errors import PinsmcError, echo
from pinsmc.io import file_name_problem
from pinsmc.scenarios import Scenario, ScenarioError, load_scenario, validate_scenario_data
from pinsmc.scenarios.scenario import fit_inherited_window
from pinsmc.scenarios.schema import Locator, find_file, parse_toml, read_text, shipped_names
from pinsmc.sweep import schema
from pinsmc.sweep.columns import METRICS, RESERVED
from pinsmc.sweep.parameters import Parameter, draw_sample, grid_size
from pinsmc.sweep.schema import SweepError
from pinsmc.sweep.targets import assign, flatten

SHIPPED = "pinsmc.sweep.data"
FORMAT = 1
MAX_SAMPLES = 1_000_000
"""Most samples a sweep may have (grid points included)."""
"""Version of the sweep identity (the hash of a sweep's description)."""


@dataclass(frozen=True)
class Sweep:
    """A validated sweep: the base scenario (with ``[fixed]`` applied) and its varied parameters.

    Picklable and self-contained: executors ship it to worker processes (or a Dask cluster) as is.
    """

    name: str
    data: Mapping[str, Any]
    """The sweep file's content."""
    base: Scenario
    """The base scenario as loaded (before ``[fixed]``)."""
    scenario_data: Mapping[str, Any]
    """The base scenario's data with ``[fixed]`` applied: the starting point of every sample."""
    parameters: tuple[Parameter, ...]
    controllers: tuple[str, ...]
    samples: int
    seed: int
    tolerance: float
    path: Path | None = None

    @property
    def total(self) -> int:
        """Number of samples: ``samples`` times the number of grid points."""
        return self.samples * grid_size(self.parameters)

    @cached_property
    def hash(self) -> str:
        """Identity of the sweep: SHA-256 of its description and its base scenario, ``samples`` excluded.

        A sweep resumes only into an output folder written with the same hash; ``samples`` may change
        (more samples extend a sweep: every sample keeps its parameters).
        """
        description = {k: v for k, v in self.data.items() if k != "samples"}
        payload = {"format": FORMAT, "sweep": description, "scenario": self.base.data}
        text = json.dumps(payload, sort_keys=True, separators=(",", ":"), allow_nan=False, default=str)
        return hashlib.sha256(text.encode()).hexdigest()

    def draw(self, index: int) -> dict[str, Any]:
        """The parameter values of sample ``index``, by parameter name."""
        return draw_sample(self.parameters, self.seed, index)

    def sample_data(self, values: Mapping[str, Any]) -> dict[str, Any]:
        """A copy of the scenario data with ``values`` (by parameter name) written to their targets."""
        data = copy.deepcopy(dict(self.scenario_data))
        for parameter in self.parameters:
            for target in parameter.targets:
                assign(data, target, values[parameter.name])
        return data

    def scenario(self, values: Mapping[str, Any]) -> Scenario:
        """The validated scenario for the parameter ``values`` of a sample (raises on an invalid value)."""
        return validate_scenario_data(self.sample_data(values), self.base.name, self.base.path)

    def with_samples(self, samples: int) -> Sweep:
        """The same sweep with another sample count (the same identity: its samples extend or truncate)."""
        if not (isinstance(samples, int) and 1 <= samples * grid_size(self.parameters) <= MAX_SAMPLES):
            raise SweepError(f"samples: expected a whole number >= 1 (at most {MAX_SAMPLES} samples in all), "
                             f"received {samples!r}", file=self.path)
        data = dict(self.data)
        data["samples"] = samples
        return dataclasses.replace(self, data=data, samples=samples)


# -------------------------------------------------------------------------------------------- loading
def shipped_sweeps() -> list[str]:
    """Names of the sweep files shipped inside the package."""
    return shipped_names(SHIPPED)


def load_sweep(source: str | os.PathLike[str]) -> Sweep:
    """Load and validate a sweep: a file path, or the name of a shipped one (see :func:`shipped_sweeps`)."""
    path = find_file(source, SHIPPED, "sweep")
    return parse_sweep(read_text(path, SweepError), path)


def parse_sweep(text: str, path: Path | None = None) -> Sweep:
    """Validate sweep ``text``; ``path`` names the file in messages and anchors a relative scenario path."""
    path = path.resolve() if path is not None else None
    data = parse_toml(text, path, SweepError)
    locator = Locator(text)
    schema.check_table(data, schema.TOP, path="", file=path, locator=locator, table_name="")
    for key, minimum in (("samples", 1), ("seed", 0)):
        if data[key] < minimum:
            raise SweepError(f"key '{key}' must be >= {minimum}, received {data[key]}", file=path, key=key,
                             line=locator.line("", key))
    if data["samples"] > MAX_SAMPLES:
        raise SweepError(f"key 'samples' must be at most {MAX_SAMPLES}, received {data['samples']}", file=path,
                         key="samples", line=locator.line("", "samples"))
    if not (math.isfinite(data["tolerance"]) and data["tolerance"] > 0):
        raise SweepError(f"key 'tolerance' must be a positive error [rad], received {data['tolerance']}",
                         file=path, key="tolerance", line=locator.line("", "tolerance"))
    base = _base_scenario(data["scenario"], path, locator)
    parameters = tuple(_parameter(item, index, path, locator) for index, item in enumerate(data.get("parameters", [])))
    _check_names(parameters, path, locator)
    total = data["samples"] * grid_size(parameters)
    if total > MAX_SAMPLES:
        raise SweepError(f"key 'samples': {data['samples']} samples at each of {grid_size(parameters)} grid points "
                         f"are {total} samples; at most {MAX_SAMPLES} are accepted (fewer samples or grid points)",
                         file=path, key="samples", line=locator.line("", "samples"))
    controllers = _controllers(data, base, path, locator)
    fixed = flatten(data.get("fixed", {}))
    scenario_data = copy.deepcopy(dict(base.data))
    for target, value in fixed.items():
        key = target if locator.line("fixed", target) != locator.line("fixed") else target.split(".")[0]
        _guard(lambda t=target, v=value: assign(scenario_data, t, v), f"fixed.{target}", path, locator, "fixed", 0,
               key)
    if "simulation.duration" in fixed and not any(t.startswith("metrics.window") for t in fixed):
        scenario_data, note = fit_inherited_window(scenario_data, "[fixed] simulation.duration", path,
                                                   locator.line("fixed", "simulation.duration"))
        if note:
            logging.getLogger("pinsmc.sweep").info(note)
    name = data.get("name") or (path.stem if path else "sweep")
    problem = file_name_problem(name)  # the default output folder is out/sweeps/<name>
    if problem is not None:
        raise SweepError(f"the sweep's name {echo(name)} cannot name its output folder: {problem}; give the sweep a "
                         "plain 'name'", file=path, key="name", line=locator.line("", "name"))
    sweep = Sweep(name, data, base, scenario_data, parameters, controllers, data["samples"], data["seed"],
                  float(data["tolerance"]), path)
    _check_probe(sweep, path, locator)
    return sweep


def _base_scenario(source: str, path: Path | None, locator: Locator) -> Scenario:
    candidates = []
    if path is not None:
        beside = path.parent / Path(source).expanduser()
        candidates = [beside, beside.with_name(beside.name + ".toml")]
    for candidate in candidates:
        if candidate.is_file():
            return load_scenario(candidate)
    try:
        return load_scenario(source)
    except ScenarioError:
        raise
    except PinsmcError as exc:
        raise SweepError(f"key 'scenario': {exc}", file=path, key="scenario", line=locator.line("", "scenario")) \
            from exc


def _parameter(item: Mapping[str, Any], index: int, path: Path | None, locator: Locator) -> Parameter:
    where = f"parameters[{index}]."
    schema.check_table(item, schema.PARAMETER, path=where, file=path, locator=locator, table_name="parameters",
                       index=index, allowed=set(schema.PARAMETER))
    kind = item["distribution"]
    if kind not in schema.DISTRIBUTIONS:
        raise SweepError(f"key '{where}distribution': unknown distribution {kind!r}; known: "
                         f"{', '.join(sorted(schema.DISTRIBUTIONS))}", file=path, key=where + "distribution",
                         line=locator.line("parameters", "distribution", index))
    required, optional = schema.DISTRIBUTIONS[kind]
    spec = {k: schema.PARAMETER[k] if k not in required else dataclasses.replace(schema.PARAMETER[k], required=True)
            for k in (*schema.COMMON, *required, *optional)}
    schema.check_table(item, spec, path=where, file=path, locator=locator, table_name="parameters", index=index,
                       allowed=set(spec))
    targets = (item["target"],) if isinstance(item["target"], str) else tuple(item["target"])
    if not targets:
        raise SweepError(f"key '{where}target' must name at least one target", file=path, key=where + "target",
                         line=locator.line("parameters", "target", index))
    options = {k: v for k, v in item.items() if k not in schema.COMMON}
    name = item.get("name", targets[0])
    return _guard(lambda: Parameter(name, targets, kind, options), f"parameters[{index}]", path, locator,
                  "parameters", index, None, f"{where.rstrip('.')}: ")


def _check_names(parameters: tuple[Parameter, ...], path: Path | None, locator: Locator) -> None:
    seen: dict[str, int] = {}
    targets: dict[str, int] = {}
    for index, parameter in enumerate(parameters):
        line = locator.line("parameters", "name", index) or locator.line("parameters", "target", index)
        if parameter.name in RESERVED or parameter.name.split(".")[0] in METRICS:
            raise SweepError(f"key 'parameters[{index}].name': {parameter.name!r} is a column of the results; "
                             "choose another name", file=path, key=f"parameters[{index}].name", line=line)
        if parameter.name in seen:
            raise SweepError(f"key 'parameters[{index}].name': {parameter.name!r} is already the name of "
                             f"parameters[{seen[parameter.name]}]; give each a unique 'name'", file=path,
                             key=f"parameters[{index}].name", line=line)
        seen[parameter.name] = index
        for target in parameter.targets:
            if target in targets:
                raise SweepError(f"key 'parameters[{index}].target': {target!r} is already varied by "
                                 f"parameters[{targets[target]}]", file=path, key=f"parameters[{index}].target",
                                 line=locator.line("parameters", "target", index))
            targets[target] = index


def _controllers(data: Mapping[str, Any], base: Scenario, path: Path | None, locator: Locator) -> tuple[str, ...]:
    labels = data.get("controllers", base.labels)
    if not labels:
        raise SweepError("key 'controllers' must name at least one controller", file=path, key="controllers",
                         line=locator.line("", "controllers"))
    unknown = [lb for lb in labels if lb not in base.labels]
    if unknown or len(set(labels)) != len(labels):
        problem = f"unknown controller labels {unknown}" if unknown else "repeated labels"
        raise SweepError(f"key 'controllers': {problem}; the labels of scenario {base.name!r} are "
                         f"{', '.join(base.labels)}", file=path, key="controllers",
                         line=locator.line("", "controllers"))
    return tuple(labels)


def _check_probe(sweep: Sweep, path: Path | None, locator: Locator) -> None:
    """Every parameter at its probe value (midpoint, mean, first choice) must give a buildable scenario."""
    for index, parameter in enumerate(sweep.parameters):
        for target in parameter.targets:
            _guard(lambda t=target, p=parameter: assign(copy.deepcopy(dict(sweep.scenario_data)), t, p.probe()),
                   f"parameters[{index}].target", path, locator, "parameters", index, "target")
    values = {p.name: p.probe() for p in sweep.parameters}

    def build() -> None:
        scenario = sweep.scenario(values)
        robot = scenario.robot()
        reference = scenario.reference()
        scenario.plant(robot)
        scenario.simulate_kwargs(reference, robot)
        for label in sweep.controllers:
            scenario.controller(label, robot)

    try:
        build()
    except SweepError:
        raise
    except (PinsmcError, TypeError, ValueError, KeyError) as exc:
        key = getattr(exc, "key", None) or ""
        keys = (key, _by_type(key, sweep.sample_data(values)))
        table, index, line_key, best = "", 0, None, 0
        for target in flatten(sweep.data.get("fixed", {})):  # the entry of [fixed] or [[parameters]] closest to key
            if max(_shared(target, k) for k in keys) > best:
                table, index, line_key, best = "fixed", 0, target, max(_shared(target, k) for k in keys)
        for i, parameter in enumerate(sweep.parameters):
            score = max(_shared(t, k) for t in parameter.targets for k in keys)
            if score >= best and score:
                table, index, line_key, best = "parameters", i, "target", score
        raise _sweep_error(exc, key or "parameters", path, locator.line(table, line_key, index),
                           "the base scenario with [fixed] and every parameter at its probe value (midpoint, mean, "
                           "first value) is invalid: ") from exc
    _check_extremes(sweep, values, path, locator)


def _check_extremes(sweep: Sweep, centre: Mapping[str, Any], path: Path | None, locator: Locator) -> None:
    """Each end of each parameter's range (the others at ``centre``) must give a valid scenario file.

    Caught before any sample runs: a range that leaves the run (a fault onset past a shortened duration) would
    otherwise fail every sample drawn beyond it.
    """
    for index, parameter in enumerate(sweep.parameters):
        for key, value in parameter.extremes():
            try:
                sweep.scenario({**centre, parameter.name: value})
            except (PinsmcError, TypeError, ValueError, KeyError) as exc:
                where = f"parameters[{index}].{key}"
                bound = {"low": f"down to its low = {parameter.options.get('low')}",
                         "high": f"up to its high = {parameter.options.get('high')}"}.get(key, f"at {value} (clip)")
                raise _sweep_error(exc, where, path, locator.line("parameters", key, index),
                                   f"key {where!r}: parameter {parameter.name!r} draws values {bound}, where the "
                                   "scenario is invalid: ") from exc


def _by_type(key: str, data: Mapping[str, Any]) -> str:
    """``effects[1].start`` -> ``effects.loss_of_effectiveness.start``: a scenario key as a target names it."""
    match = re.match(r"^(effects|controllers)\[(\d+)\](\..*)?$", key)
    items = data.get(match.group(1), []) if match else []
    if not match or int(match.group(2)) >= len(items):
        return key
    item = items[int(match.group(2))]
    name = item.get("type") if match.group(1) == "effects" else item.get("label", item.get("type"))
    return f"{match.group(1)}.{name}{match.group(3) or ''}"


def _shared(target: str, key: str) -> int:
    """How many leading components a target and a scenario key share (list indices ignored)."""
    count = 0
    for a, b in zip(_schema_key(target).split("."), _schema_key(key).split("."), strict=False):
        if a != b:
            break
        count += 1
    return count


def _schema_key(target: str) -> str:
    """A target without list indices, as the scenario schema names keys."""
    return re.sub(r"\[\d+\]", "", target)


def _sweep_error(exc: BaseException, key: str, path: Path | None, line: int | None, prefix: str) -> SweepError:
    if isinstance(exc, ScenarioError):  # the reason alone: its location is the sweep file's, given here
        message = exc.reason
    else:
        message = str(exc.args[0]) if isinstance(exc, KeyError) and exc.args else str(exc)
    return SweepError(prefix + message, file=path, key=key, line=line)


def _guard(action: Any, key: str, path: Path | None, locator: Locator, table: str, index: int,
           line_key: str | None, prefix: str | None = None) -> Any:
    try:
        return action()
    except SweepError:
        raise
    except (PinsmcError, TypeError, ValueError, KeyError) as exc:
        raise _sweep_error(exc, key, path, locator.line(table, line_key, index),
                           prefix if prefix is not None else f"key {key!r}: ") from exc
