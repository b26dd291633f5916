"""SimulationResult: the logged arrays of one closed-loop run, with its status."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np

from pinsmc.errors import InvalidParameterError
from pinsmc.io import atomic_write
from pinsmc.simulation import frames
from pinsmc.simulation.result_file import ARRAYS as _ARRAYS
from pinsmc.simulation.result_file import read_result_file

Status = Literal["completed", "diverged"]


@dataclass(frozen=True)
class FaultOnset:
    """A fault of the plant (from ``metadata["plant_effects"]``): its type and activation window [s]."""

    kind: str
    start: float
    end: float = math.inf

    @property
    def label(self) -> str:
        """Short text for a scene or a legend, e.g. ``"FAULT @ 2.00 s"``."""
        return f"FAULT @ {self.start:.2f} s"

    @property
    def name(self) -> str:
        """The fault in words (``"loss of effectiveness"``), for legends and banners."""
        from pinsmc.plant import FAULT_NAMES

        return FAULT_NAMES.get(self.kind) or self.kind
@dataclass(frozen=True)
class ControlRate:
    """The torques at every control sample ``t_k = k period`` [s], kept apart from the (decimated) log.

    Sampled mode: every controller sample; continuous mode: every step ``dt``; variable-step mode: the grid
    ``k dt`` of the dense output. ``tau_cmd`` and ``tau_applied`` have shape ``(K, nv)`` [N m].
    """

    period: float
    tau_cmd: np.ndarray
    tau_applied: np.ndarray

    @property
    def t(self) -> np.ndarray:
        """The sample times [s]."""
        return np.arange(self.tau_cmd.shape[0]) * self.period

    def window(self, start: float = -np.inf, end: float = np.inf) -> np.ndarray:
        """Boolean mask of the samples with ``start <= t <= end`` [s] (1e-9 of a period of slack)."""
        t, slack = self.t, 1e-9 * self.period
        return (t >= start - slack) & (t <= end + slack)


UNITS = {
    "t": "s", "q": "rad (m for prismatic joints)", "v": "rad/s", "q_ref": "rad (m for prismatic joints)",
    "v_ref": "rad/s", "a_ref": "rad/s^2", "error": "rad", "error_dot": "rad/s", "tau_cmd": "N m", "tau_applied": "N m",
    "tau_joint": "N m",
}


@dataclass
class SimulationResult:
    """One run, logged at every control sample (or every ``log_every``-th).

    Attributes:
        status: ``"completed"``, or ``"diverged"`` when the state left the finite range; then the arrays
            stop at the last finite sample, ``diverged_at`` is the time [s] the blow-up was detected and
            ``last_finite_state`` the ``(q, v)`` logged last.
        t: sample times, shape ``(N,)`` [s]. q, q_ref: configurations ``(N, nq)``. v, v_ref, a_ref,
            error (``q (-) q_ref``), error_dot, tau_cmd (controller output), tau_applied (actuator output
            after saturation, wiring and faults), tau_joint (with friction and disturbance): ``(N, nv)``.
        signals: the controller's logged signals (internal states, sliding variables ...), ``(N, k)``.
        metadata: robot, controller, plant and simulation settings, units; a variable-step run adds the
            solver's statistics (``rhs_evaluations``, ``accepted_steps``, ``rejected_steps``, ...).
        control_rate: the torques at every control sample whatever ``log_every`` (:class:`ControlRate`);
            ``None`` for a result built from a log alone.
    """  # noqa: D405

    status: Status
    message: str
    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    q_ref: np.ndarray
    v_ref: np.ndarray
    a_ref: np.ndarray
    error: np.ndarray
    error_dot: np.ndarray
    tau_cmd: np.ndarray
    tau_applied: np.ndarray
    tau_joint: np.ndarray
    signals: dict[str, np.ndarray] = field(default_factory=dict)
    metadata: dict[str, Any] = field(default_factory=dict)
    diverged_at: float | None = None
    last_finite_state: tuple[np.ndarray, np.ndarray] | None = None
    control_rate: ControlRate | None = None
    robot: Any = field(default=None, repr=False, compare=False)
    """The plant's (true) RobotModel in memory; not saved (``metadata["robot_source"]`` rebuilds it)."""
    controller_state: np.ndarray | None = field(default=None, repr=False, compare=False)
    """The controller's internal state at the end of the run (the last finite one), in memory; not saved."""

    def load_robot(self) -> Any:
        """The plant's robot: the in-memory model, else rebuilt from ``metadata["robot_source"]``."""
        if self.robot is not None:
            return self.robot
        from pinsmc.model import load_robot

        source = self.metadata.get("robot_source") or {}
        origin = source.get("name") or source.get("urdf_path")
        if not origin:
            raise InvalidParameterError("metadata: the result records no robot_source to rebuild its robot")
        self.robot = load_robot(origin, lock_joints=source.get("locked_joints", {}),
                                package_dirs=source.get("package_dirs", ()))
        return self.robot

    @property
    def dof_names(self) -> list[str]:
        """One label per velocity coordinate (the columns of ``v``, ``error``, the torques, the metrics).

        A joint's name, or ``name:x``, ``name:y``, ``name:theta`` for each coordinate of a planar joint
        (:func:`pinsmc.model.robot_model.dof_names`); ``"1", "2", ...`` when the metadata do not say.
        """
        from pinsmc.model.robot_model import dof_names

        nv = self.v.shape[1]
        if self.robot is not None and self.robot.nv == nv:
            return list(self.robot.dof_names)
        names = [str(n) for n in self.metadata.get("joint_names") or []]
        if len(names) == nv:
            return names
        layout = self.metadata.get("joint_layout") or []
        labels = dof_names((str(j.get("name")), int(j.get("nv", 1))) for j in layout if isinstance(j, dict))
        return labels if len(labels) == nv else [str(i + 1) for i in range(nv)]

    @property
    def success(self) -> bool:
        """True when the run completed."""
        return self.status == "completed"

    @property
    def duration(self) -> float:
        """Time covered by the log [s]."""
        return float(self.t[-1] - self.t[0]) if self.t.size else 0.0

    @property
    def saturation_limit(self) -> np.ndarray:
        """The plant's saturation limit per joint [N m] (``inf`` without a Saturation effect)."""
        return np.asarray(self.metadata.get("saturation_limit", np.full(self.v.shape[1], np.inf)), float)

    def fault_onsets(self, start: float = -math.inf, end: float = math.inf) -> tuple[FaultOnset, ...]:
        """The plant's faults whose onset lies in ``[start, end]`` [s], sorted by onset (``B = I`` is no fault)."""
        from pinsmc.plant import is_fault_description

        onsets = []
        for effect in self.metadata.get("plant_effects") or ():
            if is_fault_description(effect):
                onset, stop = float(effect.get("start", 0.0)), float(effect.get("end", math.inf))
                if start - 1e-12 <= onset <= end + 1e-12:
                    onsets.append(FaultOnset(str(effect["type"]), onset, stop))
        return tuple(sorted(onsets, key=lambda f: (f.start, f.kind)))

    def joint_angles(self, which: Literal["q", "q_ref"] = "q") -> np.ndarray:
        """Joint coordinates per velocity coordinate, shape ``(N, nv)`` [rad] (prismatic joints [m]).

        A continuous joint is logged as ``(cos, sin)`` in the nq-sized configuration; here it is one angle,
        unwrapped along time (it may leave (-pi, pi]). Other joints give their configuration coordinate.
        ``which`` picks the plant's configuration ``q`` or the reference ``q_ref``.
        """
        if which not in ("q", "q_ref"):
            raise InvalidParameterError(f"which: expected 'q' or 'q_ref', received {which!r}")
        q = getattr(self, which)
        nv = self.v.shape[1]
        if q.shape[1] == nv:
            return np.array(q, dtype=float)
        layout = self.metadata.get("joint_layout")
        if layout and all(j["nq"] == j["nv"] or (j["nq"], j["nv"]) == (2, 1) for j in layout):
            angles = np.empty((q.shape[0], nv))
            for j in layout:
                iq, iv = j["idx_q"], j["idx_v"]
                if j["nq"] == j["nv"]:
                    angles[:, iv:iv + j["nv"]] = q[:, iq:iq + j["nq"]]
                else:  # continuous joint: (cos, sin) -> angle
                    angles[:, iv] = np.unwrap(np.arctan2(q[:, iq + 1], q[:, iq]))
            return angles
        robot = self.load_robot()
        return np.unwrap(np.array([robot.coordinates_from_configuration(row) for row in q]).reshape(-1, nv), axis=0)

    def to_pandas(self) -> Any:
        """A ``pandas.DataFrame``: index ``t`` [s], columns ``(quantity, joint)``, units in ``attrs["units"]``.

        Positions are joint angles per velocity coordinate (:meth:`joint_angles`). Layout:
        :mod:`pinsmc.simulation.frames`. Needs ``pip install pinsmc[data]``.
        """
        return frames.to_pandas(self.t, self._columns(), self._attrs())

    def to_xarray(self) -> Any:
        """An ``xarray.Dataset``: one DataArray per quantity, dims ``(time, joint)``, ``attrs["units"]``."""
        return frames.to_xarray(self.t, self._columns(), self._joint_names(), self._attrs())

    def _columns(self) -> frames.Columns:
        """Every quantity of the views (:mod:`pinsmc.simulation.frames`), then every controller signal."""
        joints = self._joint_names()
        angles = {"q": self.joint_angles("q"), "q_ref": self.joint_angles("q_ref")}
        table = {name: (angles.get(name, getattr(self, name)), joints, UNITS[name]) for name in frames.QUANTITIES}
        for name, values in self.signals.items():
            values = np.asarray(values, dtype=float).reshape(self.t.size, -1)
            labels = joints if values.shape[1] == len(joints) else [str(i) for i in range(values.shape[1])]
            table[f"signal/{name}" if name in table else name] = (values, labels, frames.SIGNAL_UNIT)
        return table

    def _joint_names(self) -> list[str]:
        """The label of each velocity coordinate (:attr:`dof_names`)."""
        return self.dof_names

    def _attrs(self) -> dict[str, Any]:
        meta = self.metadata
        return {"status": self.status, "diverged_at": self.diverged_at, "robot": meta.get("robot"),
                "controller": meta.get("controller_label", meta.get("controller")), "scenario": meta.get("scenario")}

    def window(self, start: float = -np.inf, end: float = np.inf) -> np.ndarray:
        """Boolean mask of the samples with ``start <= t <= end`` [s]."""
        return (self.t >= start) & (self.t <= end)

    def raise_if_diverged(self) -> None:
        """Raise :class:`pinsmc.errors.SimulationDivergedError` when the run diverged."""
        if not self.success:
            from pinsmc.errors import SimulationDivergedError

            raise SimulationDivergedError(self.message)

    # ------------------------------------------------------------------------------------- files
    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write every array, signal and the metadata (with units) to one compact ``.npz``, atomically.

        float32 except the times (see :mod:`pinsmc.simulation.storage` for the format and what stays
        float64); an array equal to another is stored once; :meth:`load` rebuilds them all.
        """
        from pinsmc.simulation import storage

        logged = {name: getattr(self, name) for name in _ARRAYS}
        logged.update({f"signal/{name}": value for name, value in self.signals.items()})
        if self.control_rate is not None:  # stored once where the log keeps every control sample (log_every 1)
            logged["control/tau_cmd"] = self.control_rate.tau_cmd
            logged["control/tau_applied"] = self.control_rate.tau_applied
        entries, table = storage.encode(logged, self.metadata.get("joint_layout"))
        if self.last_finite_state is not None:
            entries["last_finite_q"], entries["last_finite_v"] = self.last_finite_state
        header = {"status": self.status, "message": self.message, "diverged_at": self.diverged_at,
                  "units": UNITS, "arrays": table, "metadata": _jsonable(self.metadata),
                  "control_period": None if self.control_rate is None else self.control_rate.period}
        entries["header"] = storage.header_text(header)
        return atomic_write(path, lambda stream: np.savez_compressed(stream, **entries))

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> SimulationResult:
        """Read a result written by :meth:`save`.

        Raises :class:`pinsmc.errors.ResultFileError` (naming the path and what is wrong) for a missing,
        empty, truncated, foreign or inconsistent file; sizes are checked before any array is loaded.
        """
        content = read_result_file(path)
        header, control = content["header"], content["control"]
        rate = None if control is None else ControlRate(float(header["control_period"]), *control)
        return cls(status=header["status"], message=header["message"], signals=content["signals"],
                   metadata=header["metadata"], diverged_at=header["diverged_at"], last_finite_state=content["last"],
                   control_rate=rate, **content["arrays"])


def _jsonable(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist())
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, float) and not np.isfinite(value):
        return str(value)  # JSON has no inf/nan
    if value is None or isinstance(value, bool | int | float | str):
        return value
    return repr(value)
