"""A result's columns as a pandas DataFrame or an xarray Dataset (``pip install pinsmc[data]``; imported on call only).

:meth:`SimulationResult.to_pandas` and :meth:`~SimulationResult.to_xarray` give their columns here. Both views hold
the same columns, per velocity coordinate (one per joint, ``nv`` of them):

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

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

Columns = Mapping[str, tuple[np.ndarray, Sequence[str], str]]
"""Quantity -> ``(values (N, k), component names, unit)``, in the order of the views."""
QUANTITIES = ("q", "q_ref", "v", "v_ref", "a_ref", "error", "error_dot", "tau_cmd", "tau_applied", "tau_joint")
SIGNAL_UNIT = "see the controller's docstring"


def to_pandas(t: np.ndarray, columns: Columns, attrs: Mapping[str, Any]) -> Any:
    """The columns at times ``t`` [s] as a ``pandas.DataFrame`` (see the module docstring for the layout)."""
    import pandas as pd

    blocks = [values for values, _, _ in columns.values()]
    index = pd.MultiIndex.from_tuples([(name, label) for name, (_, labels, _) in columns.items() for label in labels],
                                      names=["quantity", "joint"])
    frame = pd.DataFrame(np.hstack(blocks), index=pd.Index(t, name="t"), columns=index)
    frame.attrs = {"units": {"t": "s", **{name: unit for name, (_, _, unit) in columns.items()}}, **attrs}
    return frame


def to_xarray(t: np.ndarray, columns: Columns, joints: Sequence[str], attrs: Mapping[str, Any]) -> Any:
    """The columns at times ``t`` [s] as an ``xarray.Dataset`` (see the module docstring for the layout)."""
    import xarray as xr

    joints = list(joints)
    variables = {}
    for name, (values, labels, unit) in columns.items():
        dim = "joint" if list(labels) == joints else f"{name.replace('/', '_')}_component"
        variables[name] = xr.DataArray(values, dims=("time", dim), coords={dim: list(labels)}, attrs={"units": unit})
    kept = {k: v for k, v in attrs.items() if v is not None}
    return xr.Dataset(variables, coords={"time": ("time", t, {"units": "s"}), "joint": joints}, attrs=kept)
