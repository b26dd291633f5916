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
  ``{"same_as": name}``; ``q`` is rebuilt as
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

from pinsmc.errors import InvalidParameterError

FORMAT = 2
EXACT = ("t",)
"""Arrays kept in float64."""
_BASES = ("q_ref", "v_ref", "a_ref", "error", "error_dot")
"""What ``q`` and ``v`` are rebuilt from: never stored as a copy of them."""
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
            rebuilt = [n for n in seen if "rebuilt" in table[n]]
            duplicate = _duplicate(name, arrays, [n for n in seen if name not in _BASES or n not in rebuilt])
            seen.append(name)
            if duplicate is not None:
                table[name] = duplicate
                if duplicate["same_as"] in decoded:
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
    """``{"same_as": other}`` when ``arrays[name]`` equals an array before it, else None."""
    array = arrays[name]
    for other in seen:
        candidate = arrays[other]
        if candidate.shape != array.shape:
            continue
        if np.array_equal(candidate, array, equal_nan=True):
            return {"same_as": other}
    return None


def decode(archive: Any, table: Mapping[str, Any], layout: Sequence[Mapping[str, int]] | None
           ) -> dict[str, np.ndarray]:
    """The float64 arrays of a version-2 archive."""
    arrays: dict[str, np.ndarray] = {}
    payloads: dict[str, np.ndarray] = {}  # of arrays stored relative to another
    for name, entry in table.items():
        if "dtype" in entry:
            raw = _unshuffle(archive[name], np.dtype(entry["dtype"]), tuple(entry["shape"]))
            if "xor" in entry:
                payloads[name] = raw.view(np.int32)  # a bit pattern: as a float some would be NaNs
            elif "minus" in entry:
                payloads[name] = raw.astype(np.float64)
            else:
                arrays[name] = raw.astype(np.float64)
    pending = [name for name in table if name not in arrays]
    while pending:  # each entry once the arrays it is built from are there
        ready = [name for name in pending if all(d in arrays for d in _sources(name, table[name]))]
        if not ready:
            raise InvalidParameterError(f"result file: arrays {pending} refer to arrays it does not hold")
        for name in ready:
            arrays[name] = _rebuild(name, table[name], arrays, payloads, layout or ())
            pending.remove(name)
    return arrays


def header_text(header: Mapping[str, Any]) -> np.ndarray:
    """The header as the 0-d string array stored under ``"header"``."""
    return np.array(json.dumps({"format": FORMAT, **header}))


def _sources(name: str, entry: Mapping[str, Any]) -> list[str]:
    """The arrays an entry is rebuilt from."""
    if "rebuilt" in entry:
        return ["q_ref", "error"] if name == "q" else ["v_ref", "error_dot"]
    return [entry[key] for key in ("same_as", "xor", "minus") if key in entry]


def _rebuild(name: str, entry: Mapping[str, Any], arrays: Mapping[str, np.ndarray],
             payloads: Mapping[str, np.ndarray], layout: Sequence[Mapping[str, int]]) -> np.ndarray:
    if "rebuilt" in entry:
        if name == "q":
            return _integrate(arrays["q_ref"], arrays["error"], layout)
        return arrays["v_ref"] + arrays["error_dot"]
    if "xor" in entry:
        base = arrays[entry["xor"]].astype(np.float32).view(np.int32)
        return (payloads[name] ^ base).view(np.float32).astype(np.float64)
    if "minus" in entry:
        return arrays[entry["minus"]] + payloads[name]
    return arrays[entry["same_as"]].copy()


# -------------------------------------------------------------------------------------------- helpers
_BITS = {4: np.int32, 8: np.int64}


def _shuffle(array: np.ndarray) -> np.ndarray:
    columns = np.ascontiguousarray(array.T if array.ndim == 2 else array[None, :])  # one joint's series a row
    bits = columns.view(_BITS[array.dtype.itemsize])
    delta = np.diff(bits, axis=1, prepend=np.zeros((bits.shape[0], 1), bits.dtype))  # wraps: exact modulo 2^k
    return np.ascontiguousarray(delta).view(np.uint8).reshape(-1, array.dtype.itemsize).T.copy()


def _unshuffle(packed: np.ndarray, dtype: np.dtype, shape: tuple[int, ...]) -> np.ndarray:
    """The stored values of ``dtype`` (bit-exact: no conversion), shape ``shape``."""
    integer = _BITS[dtype.itemsize]
    series = (shape[1], shape[0]) if len(shape) == 2 else (1, shape[0])
    delta = np.ascontiguousarray(packed.T).view(integer).reshape(series)
    values = np.cumsum(delta, axis=1, dtype=integer).view(dtype)
    return np.ascontiguousarray(values.T if len(shape) == 2 else values[0])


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
