"""A result as a pandas DataFrame or an xarray Dataset (``pip install pinsmc[data]``; imported on call only).

Both views hold the same columns, per velocity coordinate (one per joint, ``nv`` of them):

* ``q``, ``q_ref``: joint angles [rad] (prismatic joints [m]) from :meth:`SimulationResult.joint_angles`;
  a continuous joint is one unwrapped angle, not the ``(cos, sin)`` pair of the configuration.
* ``v``, ``v_ref`` [rad/s], ``a_ref`` [rad/s^2], ``error`` [rad], ``error_dot`` [rad/s], ``tau_cmd``,
  ``tau_applied``, ``tau_joint`` [N m]: the logged arrays as they are.
* each controller signal (``s``, ``b_hat``, ``N`` ...) under its own name (``signal/<name>`` if that name is
  one of the above); its components are the joints when it has ``nv`` of them, else ``0, 1, ...``.

pandas: the index is the time ``t`` [s]; the columns a two-level MultiIndex ``(quantity, joint)``:
``frame["error"]["shoulder"]`` or ``frame[("tau_cmd", "elbow")]``. ``frame.attrs["units"]`` maps each
quantity to its unit; ``frame.attrs`` also holds ``status``, ``diverged_at``, ``robot``, ``controller``.

xarray: one DataArray per quantity, dims ``("time", "joint")`` (a signal with another width:
``("time", "<name>_component")``), each with ``attrs["units"]``; the coordinate ``time`` is in [s].
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from pinsmc.simulation.result import UNITS

if TYPE_CHECKING:
    from pinsmc.simulation.result import SimulationResult

QUANTITIES = ("q", "q_ref", "v", "v_ref", "a_ref", "error", "error_dot", "tau_cmd", "tau_applied", "tau_joint")
SIGNAL_UNIT = "see the controller's docstring"


def columns(result: SimulationResult) -> dict[str, tuple[np.ndarray, list[str], str]]:
    """Every quantity as ``(values (N, k), component names, unit)``, in the order of the views."""
    joints = joint_names(result)
    angles = {"q": result.joint_angles("q"), "q_ref": result.joint_angles("q_ref")}
    table = {name: (angles.get(name, getattr(result, name)), joints, UNITS[name]) for name in QUANTITIES}
    for name, values in result.signals.items():
        values = np.asarray(values, dtype=float).reshape(result.t.size, -1)
        labels = joints if values.shape[1] == len(joints) else [str(i) for i in range(values.shape[1])]
        table[f"signal/{name}" if name in table else name] = (values, labels, SIGNAL_UNIT)
    return table


def joint_names(result: SimulationResult) -> list[str]:
    """The label of each velocity coordinate (:attr:`SimulationResult.dof_names`)."""
    return result.dof_names


def _attrs(result: SimulationResult) -> dict[str, Any]:
    meta = result.metadata
    return {"status": result.status, "diverged_at": result.diverged_at, "robot": meta.get("robot"),
            "controller": meta.get("controller_label", meta.get("controller")), "scenario": meta.get("scenario")}


def to_pandas(result: SimulationResult) -> Any:
    """The result as a ``pandas.DataFrame`` (see the module docstring for the layout)."""
    import pandas as pd

    table = columns(result)
    blocks = [values for values, _, _ in table.values()]
    index = pd.MultiIndex.from_tuples([(name, label) for name, (_, labels, _) in table.items() for label in labels],
                                      names=["quantity", "joint"])
    frame = pd.DataFrame(np.hstack(blocks), index=pd.Index(result.t, name="t"), columns=index)
    frame.attrs = {"units": {"t": "s", **{name: unit for name, (_, _, unit) in table.items()}}, **_attrs(result)}
    return frame


def to_xarray(result: SimulationResult) -> Any:
    """The result as an ``xarray.Dataset`` (see the module docstring for the layout)."""
    import xarray as xr

    joints = joint_names(result)
    variables = {}
    for name, (values, labels, unit) in columns(result).items():
        dim = "joint" if labels == joints else f"{name.replace('/', '_')}_component"
        variables[name] = xr.DataArray(values, dims=("time", dim), coords={dim: labels}, attrs={"units": unit})
    attrs = {k: v for k, v in _attrs(result).items() if v is not None}
    return xr.Dataset(variables, coords={"time": ("time", result.t, {"units": "s"}), "joint": joints}, attrs=attrs)
