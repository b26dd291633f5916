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
* **no duplicates**: an array equal to one before it (``tau_applied`` when nothing acts between the
  controller and the joints, ``tau_joint`` without friction or disturbance) is stored as
  ``{"same_as": name}``, one equal to another delayed by a sample (a controller state holding the previous
  velocity or command) as ``{"same_as": name, "shift": 1, "first": row 0}``; ``q`` is rebuilt as
  ``q_ref (+) error`` (``pin.integrate`` on the manifold: a continuous joint's angle advanced by its error)
  and ``v`` as ``v_ref + error_dot``. ``tau_applied`` and ``tau_joint`` may be stored relative to a torque
  before them in the chain controller -> actuators -> joints, whichever compresses best: ``{"xor": ref}``
  (the XOR of the float32 bit patterns: exact; a miswired joint differs in the sign bit only) or
  ``{"minus": ref}`` (the float32 residual ``tau - ref``: saturation clips, friction).
* each stored array is delta-coded and byte-shuffled, column by column (one joint's series at a time): the
  bit patterns of successive values (as int32 / int64) are differenced, wrapping, which is exact, and the
  k-th byte of every difference is stored together. A smooth signal then has mostly zero high bytes, which
  zlib compresses two to three times better than the plain floats. Key ``name`` holds the ``uint8`` array
  of shape ``(itemsize, size)``; the header gives its ``dtype`` and ``shape``.

Loading gives float64 arrays, of the shapes the simulator logged. Version 1 files (plain float64 arrays,
no ``arrays`` table) are read as they are.
"""

from __future__ import annotations

import json
import zlib
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

FORMAT = 2
EXACT = ("t",)
"""Arrays kept in float64."""
_CHAIN = ("tau_cmd", "tau_applied", "tau_joint")
"""The torques from the controller to the joints: each may be stored relative to one before it."""


def encode(arrays: Mapping[str, np.ndarray], layout: Sequence[Mapping[str, int]] | None
           ) -> tuple[dict[str, Any], dict[str, Any]]:
    """The ``.npz`` entries of ``arrays`` (logged name -> array) and the header's ``arrays`` table."""
    entries: dict[str, Any] = {}
    table: dict[str, Any] = {}
    seen: list[str] = []  # the arrays before this one, whatever their storage
    decoded: dict[str, np.ndarray] = {}  # torques as decode() will give them back
    for name, array in arrays.items():
        if name == "q" and _rebuildable(arrays, layout):
            table[name] = {"rebuilt": "q_ref (+) error"}
            seen.append(name)
            continue
        if name == "v" and arrays["v"].shape == arrays["v_ref"].shape:
            table[name] = {"rebuilt": "v_ref + error_dot"}
            seen.append(name)
            continue
        if name not in EXACT:
            duplicate = _duplicate(name, arrays, seen)
            seen.append(name)
            if duplicate is not None:
                table[name] = duplicate
                if duplicate["same_as"] in decoded and not duplicate.get("shift"):
                    decoded[name] = decoded[duplicate["same_as"]]
                continue
        dtype = np.float64 if name in EXACT else np.float32
        coding: dict[str, str] = {}
        payload = np.asarray(array, dtype=dtype)
        if name in _CHAIN:
            coding, payload, decoded[name] = _smallest_coding(name, np.asarray(array, dtype=float), decoded)
        entries[name] = _shuffle(payload)
        table[name] = {"dtype": np.dtype(dtype).name, "shape": list(np.shape(array)), **coding}
    return entries, table


def _smallest_coding(name: str, array: np.ndarray, decoded: Mapping[str, np.ndarray]
                     ) -> tuple[dict[str, str], np.ndarray, np.ndarray]:
    """The float32 coding of a torque that compresses best: plain, or relative to a torque before it.

    ``{"xor": ref}`` stores the XOR of the bit patterns with ``ref``'s (exact; a flipped wiring sign or an
    untouched joint leaves almost nothing), ``{"minus": ref}`` the difference ``array - ref`` (a saturated or
    friction-shifted torque: a small, smooth residual). Returns (header keys, payload, values as decoded).
    """
    plain = array.astype(np.float32)
    options: list[tuple[dict[str, str], np.ndarray, np.ndarray]] = [({}, plain, plain.astype(np.float64))]
    for ref in _CHAIN[:_CHAIN.index(name)]:
        if ref in decoded:
            base = decoded[ref].astype(np.float32)
            options.append(({"xor": ref}, (plain.view(np.int32) ^ base.view(np.int32)).view(np.float32),
                            plain.astype(np.float64)))
            residual = (array - decoded[ref]).astype(np.float32)
            options.append(({"minus": ref}, residual, decoded[ref] + residual.astype(np.float64)))
    sizes = [len(zlib.compress(_shuffle(payload).tobytes(), 1)) for _, payload, _ in options]
    return options[int(np.argmin(sizes))]


def _duplicate(name: str, arrays: Mapping[str, np.ndarray], seen: Sequence[str]) -> dict[str, Any] | None:
    """How ``arrays[name]`` repeats an array before it, or None.

    ``{"same_as": other}`` for an equal array; ``{"same_as": other, "shift": 1, "first": row 0}`` for one a
    sample behind (a controller state holding the previous velocity or command).
    """
    array = arrays[name]
    for other in seen:
        candidate = arrays[other]
        if candidate.shape != array.shape:
            continue
        if np.array_equal(candidate, array, equal_nan=True):
            return {"same_as": other}
        if array.ndim == 2 and len(array) > 1 and np.array_equal(candidate[:-1], array[1:], equal_nan=True):
            return {"same_as": other, "shift": 1, "first": array[0].tolist()}
    return None


def decode(archive: Any, table: Mapping[str, Any], layout: Sequence[Mapping[str, int]] | None
           ) -> dict[str, np.ndarray]:
    """The float64 arrays of a version-2 archive."""
    arrays: dict[str, np.ndarray] = {}
    for name, entry in table.items():
        if "dtype" in entry:
            arrays[name] = _unshuffle(archive[name], np.dtype(entry["dtype"]), tuple(entry["shape"]))
    if "v" in table and "rebuilt" in table["v"]:
        arrays["v"] = arrays["v_ref"] + arrays["error_dot"]
    if "q" in table and "rebuilt" in table["q"]:
        arrays["q"] = _integrate(arrays["q_ref"], arrays["error"], layout or ())
    for name, entry in table.items():  # in order: a coding refers to an array before it
        if "xor" in entry:
            base = arrays[entry["xor"]].astype(np.float32).view(np.int32)
            arrays[name] = (arrays[name].astype(np.float32).view(np.int32) ^ base).view(np.float32).astype(float)
        elif "minus" in entry:
            arrays[name] = arrays[entry["minus"]] + arrays[name]
        elif "same_as" in entry:
            source = arrays[entry["same_as"]]
            if entry.get("shift"):
                arrays[name] = np.vstack([np.asarray(entry["first"], dtype=float)[None, :], source[:-1]])
            else:
                arrays[name] = source.copy()
    return arrays


def header_text(header: Mapping[str, Any]) -> np.ndarray:
    """The header as the 0-d string array stored under ``"header"``."""
    return np.array(json.dumps({"format": FORMAT, **header}))


# -------------------------------------------------------------------------------------------- helpers
_BITS = {4: np.int32, 8: np.int64}


def _shuffle(array: np.ndarray) -> np.ndarray:
    columns = np.ascontiguousarray(array.T if array.ndim == 2 else array[None, :])  # one joint's series a row
    bits = columns.view(_BITS[array.dtype.itemsize])
    delta = np.diff(bits, axis=1, prepend=np.zeros((bits.shape[0], 1), bits.dtype))  # wraps: exact modulo 2^k
    return np.ascontiguousarray(delta).view(np.uint8).reshape(-1, array.dtype.itemsize).T.copy()


def _unshuffle(packed: np.ndarray, dtype: np.dtype, shape: tuple[int, ...]) -> np.ndarray:
    integer = _BITS[dtype.itemsize]
    series = (shape[1], shape[0]) if len(shape) == 2 else (1, shape[0])
    delta = np.ascontiguousarray(packed.T).view(integer).reshape(series)
    values = np.cumsum(delta, axis=1, dtype=integer).view(dtype)
    return (values.T if len(shape) == 2 else values[0]).astype(np.float64)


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
