"""The simulator's log: preallocated arrays filled sample by sample, cut at divergence."""

from __future__ import annotations

import numpy as np

from pinsmc.controllers.base import ControlInput, ControlOutput, Controller
from pinsmc.simulation.result import SimulationResult


class Log:
    """Rows of t, q, v, reference, torques and the controller's signals, written in place."""

    def __init__(self, controller: Controller, rows: int, nq: int, nv: int) -> None:
        self.rows = rows
        self.count = 0
        self.t = np.empty(rows)
        self.q, self.q_ref = np.empty((rows, nq)), np.empty((rows, nq))
        names = ("v", "v_ref", "a_ref", "error", "error_dot", "tau_cmd", "tau_applied", "tau_joint")
        for name in names:
            setattr(self, name, np.empty((rows, nv)))
        self.signals: dict[str, np.ndarray] = {}
        self._layout = controller.state_layout()
        self.status, self.message = "completed", "completed"
        self.diverged_at: float | None = None
        self.final_controller_state = controller.initial_state()

    def record(self, x: ControlInput, z: np.ndarray, out: ControlOutput, tau_applied: np.ndarray,
               tau_joint: np.ndarray, controller: Controller) -> None:
        """Write one row."""
        i = self.count
        self.t[i] = x.t
        self.q[i], self.v[i], self.q_ref[i], self.v_ref[i], self.a_ref[i] = x.q, x.v, x.q_ref, x.v_ref, x.a_ref
        self.error[i], self.error_dot[i] = controller.tracking_error(x)
        self.tau_cmd[i], self.tau_applied[i], self.tau_joint[i] = out.tau, tau_applied, tau_joint
        start = 0
        for name, size in self._layout.items():
            self._signal(name, size)[i] = z[start:start + size]
            start += size
        for name, value in out.signals.items():
            self._signal(name, np.size(value))[i] = value
        self.count = i + 1

    def _signal(self, name: str, size: int) -> np.ndarray:
        array = self.signals.get(name)
        if array is None:
            array = self.signals[name] = np.full((self.rows, size), np.nan)
        return array

    def diverged(self, t: float, controller: Controller, z: np.ndarray) -> Log:
        """Close the log at a blow-up detected at time ``t`` [s]."""
        self.status = "diverged"
        self.diverged_at = float(t)
        last = f"{self.t[self.count - 1]:.6g} s" if self.count else "none"
        self.message = (f"diverged: the state or torque left the finite range at t = {t:.6g} s; "
                        f"last finite sample at {last}")
        self.final_controller_state = z if np.all(np.isfinite(z)) else controller.initial_state()
        return self

    def completed(self, z: np.ndarray) -> Log:
        """Close the log at the end of the run."""
        self.final_controller_state = z
        return self

    def result(self, metadata: dict[str, object]) -> SimulationResult:
        """The result, arrays cut to the rows written (all finite)."""
        n = self.count
        cut = {name: getattr(self, name)[:n].copy() for name in
               ("t", "q", "v", "q_ref", "v_ref", "a_ref", "error", "error_dot", "tau_cmd", "tau_applied",
                "tau_joint")}
        last = (cut["q"][-1].copy(), cut["v"][-1].copy()) if self.status == "diverged" and n else None
        return SimulationResult(status=self.status, message=self.message,  # type: ignore[arg-type]
                                signals={k: v[:n].copy() for k, v in self.signals.items()},
                                metadata=metadata, diverged_at=self.diverged_at, last_finite_state=last,
                                **cut)
