"""The ``result.npz`` format: compact, exact where it matters, every array rebuilt on load.

An ``.npz`` (a zip of ``.npy`` files) with a JSON ``header`` (status, message, units, metadata and the
``arrays`` table saying how each logged array is stored). Version 2 (written by
:meth:`SimulationResult.save`) keeps the files small:

* **float32** for the logged signals (``q_ref``, ``v_ref``, ``a_ref``, ``error``, ``error_dot``, the torques
  and the controller's signals): 7 significant digits, far below what a figure, a metric or a comparison
  resolves. ``error`` and ``error_dot`` are stored themselves (relative precision), never recomputed from
  two rounded configurations.
* **float64** stays for the sample times ``t`` (window boundaries compare exactly) and the
  ``last_finite_q``/``last_finite_v`` of a diverged run (to restart from it).
* **no duplicates**: an array equal to one stored before (``tau_applied`` when nothing acts between the
  controller and the joints, ``tau_joint`` without friction or disturbance) is stored as
  ``{"same_as": name}``; ``q`` is rebuilt as ``q_ref (+) error`` (``pin.integrate`` on the manifold: a
  continuous joint's angle advanced by its error) and ``v`` as ``v_ref + error_dot``.
* each stored array is byte-shuffled (the k-th byte of every value together, column by column), which
  lets zlib compress smooth float signals about a third better. Key ``name`` holds the ``uint8`` array of
  shape ``(itemsize, size)``; the header gives its ``dtype`` and ``shape``.

Loading gives float64 arrays, of the shapes the simulator logged. Version 1 files (plain float64 arrays,
no ``arrays`` table) are read as they are.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

FORMAT = 2
EXACT = ("t",)
"""Arrays kept in float64."""
_TORQUES = ("tau_cmd", "tau_applied", "tau_joint")


def encode(arrays: Mapping[str, np.ndarray], layout: Sequence[Mapping[str, int]] | None
           ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """The ``.npz`` entries of ``arrays`` (logged name -> array) and the header's ``arrays`` table."""
    entries: dict[str, np.ndarray] = {}
    table: dict[str, Any] = {}
    stored: list[str] = []
    for name, array in arrays.items():
        if name == "q" and _rebuildable(arrays, layout):
            table[name] = {"rebuilt": "q_ref (+) error"}
            continue
        if name == "v" and arrays["v"].shape == arrays["v_ref"].shape:
            table[name] = {"rebuilt": "v_ref + error_dot"}
            continue
        same = next((other for other in stored if other in _TORQUES and name in _TORQUES
                     and np.array_equal(arrays[other], array)), None)
        if same is not None:
            table[name] = {"same_as": same}
            continue
        dtype = np.float64 if name in EXACT else np.float32
        entries[name] = _shuffle(np.asarray(array, dtype=dtype))
        table[name] = {"dtype": np.dtype(dtype).name, "shape": list(np.shape(array))}
        stored.append(name)
    return entries, table


def decode(archive: Any, table: Mapping[str, Any], layout: Sequence[Mapping[str, int]] | None
           ) -> dict[str, np.ndarray]:
    """The float64 arrays of a version-2 archive."""
    arrays: dict[str, np.ndarray] = {}
    for name, entry in table.items():
        if "dtype" in entry:
            arrays[name] = _unshuffle(archive[name], np.dtype(entry["dtype"]), tuple(entry["shape"]))
    for name, entry in table.items():
        if "same_as" in entry:
            arrays[name] = arrays[entry["same_as"]].copy()
    if "v" in table and "rebuilt" in table["v"]:
        arrays["v"] = arrays["v_ref"] + arrays["error_dot"]
    if "q" in table and "rebuilt" in table["q"]:
        arrays["q"] = _integrate(arrays["q_ref"], arrays["error"], layout or ())
    return arrays


def header_text(header: Mapping[str, Any]) -> np.ndarray:
    """The header as the 0-d string array stored under ``"header"``."""
    return np.array(json.dumps({"format": FORMAT, **header}))


# -------------------------------------------------------------------------------------------- helpers
def _shuffle(array: np.ndarray) -> np.ndarray:
    columns = np.ascontiguousarray(array.T if array.ndim == 2 else array)  # one joint's series together
    return columns.view(np.uint8).reshape(-1, array.dtype.itemsize).T.copy()


def _unshuffle(packed: np.ndarray, dtype: np.dtype, shape: tuple[int, ...]) -> np.ndarray:
    values = np.ascontiguousarray(packed.T).view(dtype).reshape(-1)
    if len(shape) == 2:
        return values.reshape(shape[1], shape[0]).T.astype(np.float64)
    return values.reshape(shape).astype(np.float64)


def _rebuildable(arrays: Mapping[str, np.ndarray], layout: Sequence[Mapping[str, int]] | None) -> bool:
    """``q`` can be rebuilt when every joint is a plain coordinate or a continuous (cos, sin) joint."""
    if arrays["q"].shape != arrays["q_ref"].shape:
        return False
    if arrays["q"].shape[1] == arrays["error"].shape[1]:
        return True
    return bool(layout) and all(j["nq"] == j["nv"] or (j["nq"], j["nv"]) == (2, 1) for j in layout or ())


def _integrate(q_ref: np.ndarray, error: np.ndarray, layout: Sequence[Mapping[str, int]]) -> np.ndarray:
    """``q_ref (+) error`` row by row: added coordinates, continuous joints turned by their error angle."""
    if q_ref.shape[1] == error.shape[1]:
        return q_ref + error
    q = np.empty_like(q_ref)
    for j in layout:
        iq, iv, nq = j["idx_q"], j["idx_v"], j["nq"]
        if nq == j["nv"]:
            q[:, iq:iq + nq] = q_ref[:, iq:iq + nq] + error[:, iv:iv + nq]
        else:
            angle = np.arctan2(q_ref[:, iq + 1], q_ref[:, iq]) + error[:, iv]
            q[:, iq], q[:, iq + 1] = np.cos(angle), np.sin(angle)
    return q
