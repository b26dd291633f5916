"""Scenario: one TOML file describing a robot, its true plant, a reference, controllers and a simulation.

::

    name = "two_link_faults"
    [robot]
    source = "two_link"                  # URDF path (relative to this file), shipped arm or example-robot-data name
    nominal = { mass_scale = 0.8 }       # the controllers' model: the URDF perturbed (default: the URDF)
    true = { mass_scale = 1.0 }          # the plant's model (default: the URDF)
    [[effects]]                          # in any order; they act in the documented stage order
    type = "loss_of_effectiveness"
    effectiveness = [0.8, 0.7]
    start = 10.0                         # onset [s]
    [reference]
    type = "sinusoid"
    amplitude = [0.5, 0.5]               # q_d,i = 0.5 sin(t) [rad]
    [[controllers]]
    label = "antsmc"
    type = "antsmc"
    gamma = [50.0, 50.0, 50.0]
    [simulation]                         # the fields of pinsmc.RunSettings
    duration = 20.0                      # [s]
    dt = 5e-4                            # plant step [s]
    [initial]
    offset = [0.5, -0.5]                 # q(0) = q_d(0) + offset [rad]; or q0 = [...]; v0 = [...] [rad/s]

A table with only the keys ``offset``, ``amplitude``, ``frequency``, ``phase`` is a
:class:`pinsmc.signals.Sine` (bias faults, disturbances, open-loop torques).
"""

from __future__ import annotations

import inspect
import logging
import math
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from pinsmc import controllers as controller_registry
from pinsmc.controllers.base import Controller
from pinsmc.errors import PinsmcError, SettingsError, UnknownNameError, echo
from pinsmc.io import file_name_problem
from pinsmc.model import Payload, RobotModel, load_robot
from pinsmc.model.side_file import looks_like_side_file
from pinsmc.plant import EFFECTS, Actuation, Effect, Plant
from pinsmc.references import REFERENCES
from pinsmc.references.base import Reference
from pinsmc.scenarios import schema
from pinsmc.scenarios.schema import Locator, ScenarioError, check_table
from pinsmc.sensing import MeasurementChain, measurement_chain
from pinsmc.signals import Sine
from pinsmc.simulation import RunSettings, SimulationResult, simulate
from pinsmc.simulation.settings import setting_of

_SINE_KEYS = {"offset", "amplitude", "frequency", "phase"}
log = logging.getLogger("pinsmc.scenarios")
SHIPPED = ("pinsmc.scenarios.data", "pinsmc.studies.data")
"""Packages whose TOML files are shipped scenarios: the library's examples, then the papers' studies."""


@dataclass(frozen=True)
class Scenario:
    """A validated scenario: the file's data, and builders for every object of the run."""

    name: str
    data: Mapping[str, Any]
    path: Path | None = None

    def __post_init__(self) -> None:
        problem = file_name_problem(self.name)  # the name is the folder of the scenario's results
        if problem is not None:
            raise ScenarioError(f"the scenario's name {echo(self.name)} cannot name its output folder: {problem}; "
                                "give the scenario a plain 'name'", file=self.path, key="name")

    # ------------------------------------------------------------------------------------ building
    @property
    def labels(self) -> list[str]:
        """Controller labels, in file order."""
        return [c.get("label", c["type"]) for c in self.data["controllers"]]

    @property
    def metrics_window(self) -> tuple[float, float]:
        """The ``[metrics] window`` [s] over which runs are judged, or the whole run."""
        window = self.data.get("metrics", {}).get("window")
        if window:
            return float(window[0]), float(window[1])
        return 0.0, float(self.data["simulation"]["duration"])

    def robot(self) -> RobotModel:
        """The URDF model, unperturbed (relative ``package_dirs`` are folders relative to this file)."""
        spec = self.data["robot"]
        options = {k: spec[k] for k in ("lock_joints", "package_dirs", "fix_base", "side_file") if k in spec}
        if "package_dirs" in options and self.path is not None:
            options["package_dirs"] = [str(self.path.parent / Path(d).expanduser()) for d in options["package_dirs"]]
        return self._wrap("robot", lambda: load_robot(self._resolve(spec["source"]), **options))

    def check_meshes(self, robot: RobotModel | None = None) -> None:
        """Raise a ScenarioError naming ``robot.package_dirs`` when a visual mesh of the robot cannot be found.

        A 3-D playback (``pinsmc run --html``, :mod:`pinsmc.viz`) draws those meshes: checked before any run.
        """
        from pinsmc.model.meshes import describe_missing, missing_meshes

        robot = robot or self.robot()
        missing = missing_meshes(robot)
        if missing:
            where = ("robot", "package_dirs" if "package_dirs" in self.data["robot"] else "source")
            raise self._error("robot.package_dirs", f"key 'robot.package_dirs': {len(missing)} visual mesh file(s) of "
                              f"robot {robot.name!r} cannot be found, and the 3-D playback draws them: "
                              f"{describe_missing(robot, missing)} (robot.package_dirs, a list of folders relative "
                              "to this file)", where)

    def nominal_robot(self, robot: RobotModel | None = None) -> RobotModel:
        """The controllers' model: ``robot.nominal`` perturbation of the URDF (or the URDF)."""
        return self._perturb(robot or self.robot(), "nominal")

    def true_robot(self, robot: RobotModel | None = None) -> RobotModel:
        """The plant's model: ``robot.true`` perturbation of the URDF (or the URDF)."""
        return self._perturb(robot or self.robot(), "true")

    def plant(self, robot: RobotModel | None = None) -> Plant:
        """The true plant with every effect of the file."""
        true = self.true_robot(robot)
        effects = []
        for index, spec in enumerate(self.data.get("effects", [])):
            cls = EFFECTS[spec["type"]]
            params = {k: _signal(v) for k, v in spec.items() if k != "type"}
            effects.append(self._wrap(f"effects[{index}]", partial(_bound_effect, cls, params, true),
                                      ("effects", index)))
        actuation = self.actuation()
        return self._wrap("actuation", lambda: Plant(true, effects, actuation), ("actuation", 0))

    def actuation(self) -> Actuation | None:
        """The plant's actuation chain: the ``[actuation]`` table (None without one)."""
        spec = self.data.get("actuation")
        return None if spec is None else self._wrap("actuation", lambda: Actuation(**spec), ("actuation", 0))

    def sensing(self) -> MeasurementChain | None:
        """The measurement chain: the ``[sensing]`` table (None without one: the controller reads the true state)."""
        spec = self.data.get("sensing")
        return None if spec is None else self._wrap("sensing", lambda: measurement_chain(**spec), ("sensing", 0))

    def reference(self) -> Reference:
        """The reference trajectory."""
        spec = dict(self.data["reference"])
        factory: Callable[..., Reference] = REFERENCES[spec.pop("type")]  # type: ignore[assignment]
        return self._wrap("reference", lambda: factory(**spec), ("reference", 0))

    def controller(self, label: str, robot: RobotModel | None = None, **overrides: Any) -> Controller:
        """Controller ``label`` on the nominal model (``overrides`` replace parameters of the file)."""
        if label not in self.labels:
            raise UnknownNameError("controller label", label, self.labels)
        index = self.labels.index(label)
        spec = dict(self.data["controllers"][index])
        spec.pop("label", None)
        kind = spec.pop("type")
        nominal = self.nominal_robot(robot)
        params = {"period": self.settings().control_period, **{k: _signal(v) for k, v in spec.items()}, **overrides}
        return self._wrap(f"controllers[{index}]", lambda: controller_registry.make(kind, nominal, **params),
                          ("controllers", index))

    def settings(self) -> RunSettings:
        """The run settings: the ``[simulation]`` table (checked when the file was loaded)."""
        return RunSettings(**self.data["simulation"])

    def simulate_kwargs(self, reference: Reference | None = None, robot: RobotModel | None = None
                        ) -> dict[str, Any]:
        """Keyword arguments of :func:`pinsmc.simulate`: ``settings`` (``[simulation]``), ``q0``, ``v0``, ``sensing``.

        ``reference`` and ``robot`` are built from the file when not given; the run's memory on the robot is
        checked here.
        """
        settings = self.settings()
        kwargs: dict[str, Any] = {"settings": settings}
        sensing = self.sensing()
        robot = robot or self.robot()
        if sensing is not None:
            true = self.true_robot(robot)
            kwargs["sensing"] = self._wrap("sensing", lambda: sensing.bind(true), ("sensing", 0))
        initial = self.data.get("initial", {})
        reference = reference or self.reference()
        if reference.size != robot.nv:
            raise self._error("reference", f"[reference]: the reference has {reference.size} joints, the robot "
                              f"{robot.nv} (nv); give its arrays {robot.nv} values", ("reference", None))
        for key, size, what in (("q0", robot.nq, "nq"), ("offset", robot.nv, "nv"), ("v0", robot.nv, "nv")):
            if key in initial and len(initial[key]) != size:
                raise self._error(f"initial.{key}", f"key 'initial.{key}' must hold {size} numbers (the robot's "
                                  f"{what}), received {len(initial[key])}: {echo(initial[key])}", ("initial", key))
        if "q0" in initial:
            kwargs["q0"] = np.asarray(initial["q0"], dtype=float)
        elif "offset" in initial:
            start = reference.sample(0.0).position
            kwargs["q0"] = robot.configuration_from_coordinates(start + np.asarray(initial["offset"], float))
        if "v0" in initial:
            kwargs["v0"] = np.asarray(initial["v0"], dtype=float)
        try:
            settings.check_size(robot.nq, robot.nv)
        except SettingsError as exc:
            raise self._error("simulation.duration", f"key 'simulation.duration': {exc.reason}",
                              ("simulation", "duration")) from exc
        return kwargs

    def run(self, labels: list[str] | None = None,
            on_result: Callable[[str, SimulationResult], None] | None = None,
            progress: Callable[[str], Callable[[float], None]] | None = None) -> dict[str, SimulationResult]:
        """Simulate every controller (or ``labels``).

        Args:
            labels: controller labels to run (default: all, in file order); all are checked first.
            on_result: called as ``on_result(label, result)`` after each run.
            progress: ``progress(label)`` returns the progress callback of that run (see :func:`simulate`).
        """
        robot = self.robot()
        reference = self.reference()
        chosen = labels or self.labels
        controllers = {label: self.controller(label, robot) for label in chosen}  # bad labels fail up front
        kwargs = self._wrap("simulation", lambda: self.simulate_kwargs(reference, robot), ("simulation", 0))
        results = {}
        for label in chosen:
            callback = progress(label) if progress else None
            result = self._wrap("simulation", partial(simulate, self.plant(robot), controllers[label], reference,
                                                      progress=callback, **kwargs), ("simulation", 0))
            result.metadata["scenario"] = self.name
            result.metadata["controller_label"] = label
            results[label] = result
            if on_result:
                on_result(label, result)
        return results

    def replace(self, **tables: Any) -> Scenario:
        """A copy with top-level tables or arrays replaced (e.g. ``effects=[...]``), revalidated."""
        return validate_scenario_data({**_plain(self.data), **tables}, self.name, self.path)

    # ------------------------------------------------------------------------------------ writing
    def to_toml(self) -> str:
        """The scenario as TOML (file paths made absolute, so the text runs from anywhere)."""
        import tomli_w

        data = _plain(self.data)
        source = data["robot"]["source"]
        resolved = self._resolve(source)
        if resolved != source:
            data["robot"]["source"] = resolved
        return tomli_w.dumps(data)

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write :meth:`to_toml` to ``path`` atomically."""
        from pinsmc.io import atomic_write

        text = self.to_toml().encode()
        return atomic_write(path, lambda stream: stream.write(text))

    # ------------------------------------------------------------------------------------ helpers
    def _resolve(self, source: str) -> str:
        if self.path is not None and (source.endswith((".urdf", ".xml", ".xacro")) or "/" in source):
            candidate = Path(source).expanduser()
            if not candidate.is_absolute():
                return str((self.path.parent / candidate).resolve())
        return source

    def _perturb(self, robot: RobotModel, which: str) -> RobotModel:
        spec = dict(self.data["robot"].get(which, {}))
        if not spec:
            return robot
        if "payload" in spec:  # checked like the rest, so that an error names the file and the line
            spec["payload"] = self._wrap(f"robot.{which}.payload", lambda: Payload(**spec["payload"]),
                                         ("robot." + which, 0))
        return self._wrap(f"robot.{which}", lambda: robot.perturbed(**spec), ("robot." + which, 0))

    def _error(self, key: str, message: str, where: tuple[str, str | None]) -> ScenarioError:
        line = None
        if self.path is not None and self.path.is_file():
            line = Locator(schema.read_text(self.path)).line(*where)
        return ScenarioError(message, file=self.path, key=key, line=line)

    def _wrap(self, key: str, build: Callable[[], Any], where: tuple[str, int] | None = None) -> Any:
        try:
            return build()
        except ScenarioError:
            raise
        except (PinsmcError, TypeError, ValueError, KeyError) as exc:
            line = None
            if self.path is not None and where is not None and self.path.is_file():
                line = Locator(schema.read_text(self.path)).line(where[0], None, where[1])
            message = str(exc.args[0]) if isinstance(exc, KeyError) and exc.args else str(exc)
            raise ScenarioError(f"[{key}]: {message}", file=self.path, key=key, line=line) from exc


def _bound_effect(cls: type[Effect], params: Mapping[str, Any], robot: RobotModel) -> Effect:
    return cls(**params).bind(robot)


def _signal(value: Any) -> Any:
    if isinstance(value, Mapping) and value and set(value) <= _SINE_KEYS:
        return Sine(**value)
    return value


def _plain(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_plain(v) for v in value]
    return value


# ---------------------------------------------------------------------------------------- loading
def shipped_scenarios() -> list[str]:
    """Names of the scenarios shipped inside the package."""
    return schema.shipped_names(SHIPPED)


def load_scenario(source: str | os.PathLike[str]) -> Scenario:
    """Load and validate a scenario: a file path, or the name of a shipped one (see :func:`shipped_scenarios`)."""
    return _load(source, ())


MAX_EXTENDS = 8
"""Longest chain of ``extends`` (a file extending a file extending ...)."""


def _load(source: str | os.PathLike[str], chain: tuple[Path, ...]) -> Scenario:
    path = schema.find_file(source, SHIPPED, "scenario")
    return _parse(schema.read_text(path), path, chain)


def validate_scenario_data(data: Mapping[str, Any], name: str, path: Path | None = None) -> Scenario:
    """A scenario from already-parsed data (e.g. built by a program), validated like a file.

    ``path`` anchors relative URDF paths and names the file in messages (no line numbers: there is no text).
    """
    schema.check_depth(data, path, Locator(""))  # before any recursion over it
    plain = _plain(data)
    _validate(plain, path, Locator(""))
    return Scenario(name, plain, path)


def parse_scenario(text: str, path: Path | None = None) -> Scenario:
    """Validate scenario ``text`` (``path`` names the file in messages and anchors relative URDF paths).

    With ``extends = "<shipped name or path>"`` the file starts from that scenario: its ``robot``,
    ``simulation`` and ``metrics`` tables update the base's key by key; any other table or array it gives
    (``reference``, ``initial``, ``effects``, ``controllers``) replaces the base's whole.
    """
    return _parse(text, path, ())


def _parse(text: str, path: Path | None, chain: tuple[Path, ...]) -> Scenario:
    data = schema.parse_toml(text, path)
    if looks_like_side_file(data):
        raise ScenarioError("this looks like a URDF's side file (only description, gravity, armature, friction), "
                            "not a scenario; a side file is named <urdf stem>.side.toml and is read with its URDF. "
                            "A scenario has [robot], [reference], [[controllers]] and [simulation]", file=path)
    locator = Locator(text)
    if "extends" in data:
        data = _extend(data, path, locator, chain)
    _validate(data, path, locator)
    name = data.get("name") or (path.stem if path else "scenario")
    return Scenario(name, data, path.resolve() if path else None)


_MERGED_TABLES = ("robot", "simulation", "metrics", "margins")


def _extend(data: dict[str, Any], path: Path | None, locator: Locator, chain: tuple[Path, ...]) -> dict[str, Any]:
    base_name = data["extends"]
    line = locator.line("", "extends")
    if not isinstance(base_name, str):
        raise ScenarioError(f"key 'extends' must be a string, received {echo(base_name)}", file=path, key="extends",
                            line=line)
    here = path.resolve() if path is not None else None
    chain = (*chain, here) if here is not None else chain
    relative = path is not None and (path.parent / base_name).is_file()
    source: str | Path = path.parent / base_name if relative and path is not None else base_name
    try:
        base_path = schema.find_file(source, SHIPPED, "scenario").resolve()
    except PinsmcError as exc:
        raise ScenarioError(f"key 'extends': {exc}", file=path, key="extends", line=line) from exc
    if base_path in chain:
        cycle = " -> ".join(str(p) for p in (*chain[chain.index(base_path):], base_path))
        what = "extends itself" if base_path == here else f"closes a cycle of extends: {cycle}"
        raise ScenarioError(f"key 'extends' = {base_name!r} {what}", file=path, key="extends", line=line)
    if len(chain) >= MAX_EXTENDS:
        raise ScenarioError(f"key 'extends': more than {MAX_EXTENDS} files extend one another", file=path,
                            key="extends", line=line)
    try:
        base = _load(base_path, chain)
    except PinsmcError as exc:
        raise ScenarioError(f"key 'extends' = {base_name!r}: the base scenario is invalid: {exc}", file=path,
                            key="extends", line=line) from exc
    merged = {k: v for k, v in base.data.items() if k not in ("name", "description")}
    for key, value in data.items():
        if key in _MERGED_TABLES and isinstance(value, Mapping) and isinstance(merged.get(key), Mapping):
            merged[key] = {**merged[key], **value}
        elif key != "extends":
            merged[key] = value
    if base.path is not None and "/" in str(merged["robot"]["source"]):
        merged["robot"] = {**merged["robot"], "source": base._resolve(merged["robot"]["source"])}
    if _sets(data, "simulation", "duration") and not _sets(data, "metrics", "window"):
        merged, note = fit_inherited_window(merged, f"simulation.duration of {path.name if path else 'this file'}",
                                            path, locator.line("simulation", "duration"))
        if note:
            log.info(note)
    return merged


def _sets(data: Mapping[str, Any], table: str, key: str) -> bool:
    return isinstance(data.get(table), Mapping) and key in data[table]


def fit_inherited_window(data: Mapping[str, Any], cause: str, file: Path | None = None, line: int | None = None
                         ) -> tuple[dict[str, Any], str | None]:
    """Fit a metrics window that was written for a longer run to the run's (shortened) duration.

    ``cause`` names what shortened the run (``"--set simulation.duration"``), for the messages. Returns a copy
    of ``data`` and a note: a window ending after the duration ends at the duration instead (the note says so);
    a window starting at or after the end of the run is refused, naming ``metrics.window``. Data whose window
    or duration is not a number yet is returned unchanged, for the validation to report.
    """
    metrics: Mapping[str, Any] = data.get("metrics") or {}
    simulation: Mapping[str, Any] = data.get("simulation") or {}
    window: Any = metrics.get("window") if isinstance(metrics, Mapping) else None
    duration: Any = simulation.get("duration") if isinstance(simulation, Mapping) else None
    numbers = isinstance(window, list) and len(window) == 2 and all(_is_number(v) for v in window)
    if not (numbers and _is_number(duration) and duration > 0) or window[1] <= duration * (1 + 1e-9):
        return dict(data), None
    if window[0] >= duration:
        raise ScenarioError(f"key 'metrics.window' = {window} starts at or after the end of the run, shortened to "
                            f"{duration:g} s by {cause}; give a window inside [0, {duration:g}] s as well (e.g. "
                            f"metrics.window = [0, {duration:g}])", file=file, key="metrics.window", line=line)
    fitted = {**data, "metrics": {**metrics, "window": [window[0], duration]}}
    return fitted, (f"note: metrics.window {window} ends after the run, shortened to {duration:g} s by {cause}: "
                    f"clipped to [{window[0]:g}, {duration:g}] s")


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def _validate(data: Mapping[str, Any], file: Path | None, locator: Locator) -> None:
    check = _checker(file, locator)
    check(data, schema.TOP, "", "")
    if data.get("name"):
        _check_file_name("name", data["name"], "the scenario's name", file, locator.line("", "name"))
    robot = data["robot"]
    check(robot, schema.ROBOT, "robot.", "robot")
    for which in ("nominal", "true"):
        if which in robot:
            check(robot[which], schema.PERTURBATION, f"robot.{which}.", f"robot.{which}")
            if "payload" in robot[which]:
                check(robot[which]["payload"], schema.PAYLOAD, f"robot.{which}.payload.", f"robot.{which}")
    check(data["simulation"], schema.SIMULATION, "simulation.", "simulation")
    if "initial" in data:
        check(data["initial"], schema.INITIAL, "initial.", "initial")
        if "q0" in data["initial"] and "offset" in data["initial"]:
            raise ScenarioError("keys 'initial.q0' and 'initial.offset' exclude each other; give one",
                                file=file, key="initial.offset", line=locator.line("initial", "offset"))
    if "metrics" in data:
        check(data["metrics"], schema.METRICS, "metrics.", "metrics")
    for table, spec, build in (("sensing", schema.SENSING, measurement_chain),
                               ("actuation", schema.ACTUATION, Actuation)):
        if table in data:
            check(data[table], spec, f"{table}.", table)
            try:
                build(**data[table])
            except PinsmcError as exc:
                raise ScenarioError(f"[{table}]: {exc}", file=file, key=table, line=locator.line(table)) from exc
    if "margins" in data:
        check(data["margins"], schema.MARGINS, "margins.", "margins")
    _check_typed("reference", [data["reference"]], REFERENCES, file, locator, array=False)
    _check_typed("effects", data.get("effects", []), EFFECTS, file, locator)
    _check_typed("controllers", data["controllers"], controller_registry.registry.REGISTRY, file, locator)
    labels = [c.get("label", c.get("type")) for c in data["controllers"]]
    duplicates = sorted({lb for lb in labels if labels.count(lb) > 1})
    if duplicates:
        raise ScenarioError(f"controller labels must be unique; repeated: {echo(duplicates)} (give each a 'label')",
                            file=file, key="controllers.label")
    settings = _check_settings(data["simulation"], file, locator)
    duration = settings.duration
    _check_log_every(settings, file, locator)
    if "metrics" in data:
        _check_metrics(data["metrics"], duration, file, locator)
    for key in ("q0", "offset", "v0"):
        values = data.get("initial", {}).get(key, [])
        if not all(math.isfinite(v) for v in values):
            raise ScenarioError(f"key 'initial.{key}' must hold finite numbers, received {echo(values)}", file=file,
                                key=f"initial.{key}", line=locator.line("initial", key))
    for index, effect in enumerate(data.get("effects", [])):
        start = effect.get("start", 0.0)
        if isinstance(start, int | float) and not 0.0 <= start < duration:
            raise ScenarioError(f"key 'effects[{index}].start' ({effect['type']} onset) must be a time in "
                                f"[0, duration={duration:g}) s, received {start}; move the onset (effects[{index}]"
                                ".start) inside the run, or lengthen simulation.duration", file=file,
                                key=f"effects[{index}].start", line=locator.line("effects", "start", index))
    _check_finite(data, file, locator)


_INFINITE_OK = ("end", "limit")
"""Keys of an effect that may be infinite: an effect that never ends, a saturation limit that does not clip."""


def _check_finite(data: Mapping[str, Any], file: Path | None, locator: Locator) -> None:
    """Every physical input (``[robot]``, ``[reference]``, ``[[effects]]``) must be finite; NaN is refused anywhere.

    Refused with the key and its line before anything is built: a NaN centre-of-mass offset or an infinite
    friction coefficient would otherwise run, and fail (or not) far from its cause. A controller's parameters
    are its own to judge, except NaN.
    """
    tables: list[tuple[str, str, int, Mapping[str, Any]]] = [
        (name, name, 0, data[name]) for name in ("robot", "reference", "initial", "metrics", "simulation", "sensing",
                                                 "actuation")
        if isinstance(data.get(name), Mapping)]
    for name in ("effects", "controllers"):
        tables += [(f"{name}[{i}]", name, i, item) for i, item in enumerate(data.get(name, []))]
    for where, table, index, values in tables:
        stack: list[tuple[str, Any]] = list(reversed(list(values.items())))
        while stack:
            key, value = stack.pop()
            if isinstance(value, Mapping):
                stack.extend(reversed([(f"{key}.{k}", v) for k, v in value.items()]))
                continue
            numbers = _numbers_in(value)
            infinite_ok = table == "controllers" or (table == "effects" and key in _INFINITE_OK) or (
                table == "sensing" and key == "end") or (table == "actuation" and key == "rate_limit")
            if any(math.isnan(x) or (math.isinf(x) and not infinite_ok) for x in numbers):
                what = "numbers, not NaN" if infinite_ok else "finite numbers (no NaN or inf)"
                raise ScenarioError(f"key '{where}.{key}' must hold {what}, received {echo(value)}", file=file,
                                    key=f"{where}.{key}", line=locator.line(table, key, index))


def _numbers_in(value: Any) -> list[float]:
    """The floats in a value (a number, or lists of them, nested); other kinds give none."""
    found, stack = [], [value]
    while stack:
        item = stack.pop()
        if isinstance(item, float):
            found.append(item)
        elif isinstance(item, list):
            stack.extend(item)
    return found


def _check_log_every(settings: RunSettings, file: Path | None, locator: Locator) -> None:
    """``log_every`` must leave more than the initial sample in the log (at most one log row per control sample)."""
    samples = settings.samples
    if settings.log_every > samples:
        continuous = settings.mode == "continuous"
        name = "step" if continuous else "control sample"
        raise ScenarioError(f"key 'simulation.log_every' = {settings.log_every} would log only the initial sample of "
                            f"a run of {samples} {name}s (duration / {'dt' if continuous else 'period'}); give at "
                            f"most {samples}", file=file, key="simulation.log_every",
                            line=locator.line("simulation", "log_every"))


def _check_file_name(key: str, name: object, what: str, file: Path | None, line: int | None) -> None:
    """A name that becomes an output folder must be one plain file name (:func:`pinsmc.io.file_name_problem`)."""
    problem = file_name_problem(name)
    if problem is not None:
        raise ScenarioError(f"key '{key}' = {echo(name)} cannot be {what} (it names an output folder): {problem}; "
                            "give a plain name (letters, digits, '_', '-', '.', spaces)", file=file, key=key, line=line)


def _check_settings(simulation: Mapping[str, Any], file: Path | None, locator: Locator) -> RunSettings:
    """The ``[simulation]`` table as RunSettings; an invalid value raises ScenarioError naming its key."""
    try:
        return RunSettings(**simulation)
    except PinsmcError as exc:
        key = setting_of(exc)
        if key is None:
            raise
        reason = exc.reason if isinstance(exc, SettingsError) else str(exc)
        raise ScenarioError(f"key 'simulation.{key}': {reason}", file=file, key=f"simulation.{key}",
                            line=locator.line("simulation", key)) from exc


def _check_metrics(metrics: Mapping[str, Any], duration: float, file: Path | None, locator: Locator) -> None:
    """The metrics window must be two times with ``0 <= start < end <= duration``."""
    if "window" in metrics:
        window = metrics["window"]
        if len(window) != 2 or not all(math.isfinite(v) for v in window) or \
                not 0 <= window[0] < window[1] <= duration * (1 + 1e-9):
            raise ScenarioError(f"key 'metrics.window' must be [start, end] [s] with 0 <= start < end <= "
                                f"duration = {duration:g} s, received {echo(window)}", file=file, key="metrics.window",
                                line=locator.line("metrics", "window"))
    tolerance = metrics.get("settling_tolerance", 1.0)
    if not (math.isfinite(tolerance) and tolerance > 0):
        raise ScenarioError(f"key 'metrics.settling_tolerance' must be a positive error [rad], received "
                            f"{tolerance}", file=file, key="metrics.settling_tolerance",
                            line=locator.line("metrics", "settling_tolerance"))


def _checker(file: Path | None, locator: Locator) -> Callable[..., None]:
    def check(table: Mapping[str, Any], spec: Mapping[str, schema.Field], path: str, name: str) -> None:
        check_table(table, spec, path=path, file=file, locator=locator, table_name=name)

    return check


def _check_typed(table: str, items: list[Mapping[str, Any]], registry: Mapping[str, Any], file: Path | None,
                 locator: Locator, array: bool = True) -> None:
    for index, item in enumerate(items):
        where = f"{table}[{index}]" if array else table
        line = locator.line(table, None, index)
        if "type" not in item:
            raise ScenarioError(f"missing required key '{where}.type'; known types: {', '.join(sorted(registry))}",
                                file=file, key=f"{where}.type", line=line)
        kind = item["type"]
        if not isinstance(kind, str) or kind not in registry:
            raise ScenarioError(f"key '{where}.type': unknown {table.rstrip('s')} type {echo(kind)}; known types: "
                                f"{', '.join(sorted(registry))}", file=file, key=f"{where}.type",
                                line=locator.line(table, "type", index))
        accepted = _parameters(registry[kind])
        extra = {"label"} if table == "controllers" else set()
        if "label" in extra and not isinstance(item.get("label", ""), str):
            raise ScenarioError(f"key '{where}.label' must be a string, received {echo(item['label'])}", file=file,
                                key=f"{where}.label", line=locator.line(table, "label", index))
        if "label" in extra and "label" in item:
            _check_file_name(f"{where}.label", item["label"], "a controller label", file,
                             locator.line(table, "label", index))
        for key in item:
            if key != "type" and key not in accepted and key not in extra:
                raise ScenarioError(f"unknown key {echo(f'{where}.{key}')} for {table.rstrip('s')} type {kind!r}; "
                                    f"allowed keys: {', '.join(sorted({'type', *accepted, *extra}))}", file=file,
                                    key=f"{where}.{key}", line=locator.line(table, key, index))


def _parameters(factory: Any) -> list[str]:
    target = factory.__init__ if isinstance(factory, type) else factory  # type: ignore[misc]
    return [p for p in inspect.signature(target).parameters if p not in ("self", "robot")]
