"""Reading a result file (``.npz``) defensively: every damage or inconsistency is a ResultFileError.

Before any array is loaded, the archive's table of contents and each member's NumPy header are read and
checked: the members a result needs are present, their declared dtype is numeric (no pickles), the
declared size matches the member's size in the archive (so a forged header cannot make us allocate what
the file does not hold), and the archive's declared sizes fit in :data:`MAX_LOADED_BYTES`. Then the JSON
header is parsed, a format-2 file's arrays are rebuilt from its ``arrays`` table
(:mod:`pinsmc.simulation.storage`), and the arrays' shapes are checked against each other (one length N, one
nq, one nv).
"""

from __future__ import annotations

import json
import math
import os
import zipfile
import zlib
from pathlib import Path
from typing import Any

import numpy as np

from pinsmc.errors import ResultFileError
from pinsmc.simulation.budget import MAX_RUN_BYTES

ARRAYS = ("t", "q", "v", "q_ref", "v_ref", "a_ref", "error", "error_dot", "tau_cmd", "tau_applied", "tau_joint")
_CONFIGURATIONS = ("q", "q_ref")
MAX_LOADED_BYTES = MAX_RUN_BYTES
"""Largest memory the arrays of one result file may take once loaded (float64) [bytes]: what no run pinsmc
simulates can exceed (:data:`pinsmc.simulation.budget.MAX_RUN_BYTES`); a larger declaration is a forged or
foreign archive, refused before any array is read."""


def read_result_file(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The header (a dict), arrays, signals and last finite state of a result file; raise ResultFileError."""
    file = Path(path)

    def fail(what: str) -> ResultFileError:
        return ResultFileError(f"result file {str(file)!r}: {what}")

    if not file.is_file():
        raise fail("does not exist" if not file.exists() else "is not a file")
    if file.stat().st_size == 0:
        raise fail("is empty (0 bytes): an interrupted write? Run the simulation again")
    try:
        with zipfile.ZipFile(file) as archive:
            members = _members(archive, fail)
            loaded = {name: _load_member(archive, info, fail) for name, info in members.items()}
    except zipfile.BadZipFile as exc:
        raise fail(f"is not a pinsmc result (.npz) or is damaged/truncated ({exc})") from exc
    except (OSError, EOFError, zlib.error) as exc:
        raise fail(f"is damaged or truncated ({type(exc).__name__}: {exc})") from exc
    except MemoryError as exc:  # within the limit above, but more than this process may allocate
        raise fail("needs more memory than this process can allocate") from exc
    header = _header(loaded.pop("header"), fail)
    if "arrays" in header:
        loaded = _decoded(loaded, header, fail)
    missing = [name for name in ARRAYS if name not in loaded]
    if missing:
        raise fail(f"arrays missing: {', '.join(missing)}")
    control = _control_rate({k: loaded.pop(k) for k in list(loaded) if k.startswith("control/")}, header, fail)
    _check_shapes(loaded, fail)
    return {"header": header,
            "arrays": {name: loaded[name] for name in ARRAYS},
            "signals": {k.split("/", 1)[1]: v for k, v in loaded.items() if k.startswith("signal/")},
            "last": (loaded["last_finite_q"], loaded["last_finite_v"]) if "last_finite_q" in loaded else None,
            "control": control}


def _control_rate(arrays: dict[str, np.ndarray], header: dict[str, Any], fail: Any
                  ) -> tuple[np.ndarray, np.ndarray] | None:
    """The control-rate torques ``(tau_cmd, tau_applied)``, each ``(K, nv)``, or None when the file has none."""
    period = header.get("control_period")
    if not arrays and period is None:
        return None
    if sorted(arrays) != ["control/tau_applied", "control/tau_cmd"] or not (
            isinstance(period, int | float) and not isinstance(period, bool) and period > 0):
        raise fail(f"its control-rate torques are incomplete (arrays {sorted(arrays)}, control_period {period!r})")
    cmd, applied = arrays["control/tau_cmd"], arrays["control/tau_applied"]
    if cmd.ndim != 2 or cmd.shape != applied.shape or not np.all(np.isfinite(cmd)) or not np.all(np.isfinite(applied)):
        raise fail(f"its control-rate torques have shapes {cmd.shape} and {applied.shape}, expected one finite (K, nv)")
    return cmd, applied


def _members(archive: zipfile.ZipFile, fail: Any) -> dict[str, zipfile.ZipInfo]:
    members = {}
    for info in archive.infolist():
        if not info.filename.endswith(".npy"):
            raise fail(f"member {info.filename!r} is not a NumPy array: not a pinsmc result")
        members[info.filename[:-4]] = info
    if "header" not in members:
        raise fail("has no 'header' member: not a pinsmc result")
    if ("last_finite_q" in members) != ("last_finite_v" in members):
        raise fail("holds only one of last_finite_q and last_finite_v")
    total = sum(info.file_size for info in members.values())
    loaded = 2 * total  # the float32 arrays (and their packed bytes) become float64
    if loaded > MAX_LOADED_BYTES:
        raise fail(f"its arrays declare {total} bytes, about {loaded / 2**30:.3g} GiB once loaded, over the "
                   f"{MAX_LOADED_BYTES / 2**30:.3g} GiB a pinsmc result can hold: a forged or foreign archive")
    return members


def _load_member(archive: zipfile.ZipFile, info: zipfile.ZipInfo, fail: Any) -> np.ndarray:
    name = info.filename[:-4]
    with archive.open(info) as stream:
        try:
            version = np.lib.format.read_magic(stream)
            if version == (1, 0):
                shape, fortran, dtype = np.lib.format.read_array_header_1_0(stream)
            elif version in ((2, 0), (3, 0)):
                shape, fortran, dtype = np.lib.format.read_array_header_2_0(stream)
            else:
                raise ValueError(f"unsupported .npy version {version}")
        except ValueError as exc:
            raise fail(f"array {name!r} has a damaged NumPy header ({exc})") from exc
        packed = dtype == np.uint8  # a format-2 array's delta-coded bytes (pinsmc.simulation.storage)
        expected = "U" if name == "header" else "f"
        if (dtype.kind != expected and not (packed and name != "header")) or dtype.hasobject:
            what = "a text" if name == "header" else "a float array (or a format-2 file's uint8 bytes)"
            raise fail(f"array {name!r} is {dtype} of shape {shape}, expected {what}")
        declared = math.prod(shape) * dtype.itemsize
        if declared != info.file_size - stream.tell():
            raise fail(f"array {name!r} declares shape {shape} ({declared} bytes) but the file holds "
                       f"{info.file_size - stream.tell()} bytes: damaged or inconsistent")
        data = stream.read(declared)
    if len(data) != declared:
        raise fail(f"array {name!r} is truncated")
    array = np.frombuffer(data, dtype=dtype).reshape(shape, order="F" if fortran else "C")
    return array.astype(dtype.newbyteorder("="), copy=True)


def _decoded(loaded: dict[str, np.ndarray], header: dict[str, Any], fail: Any) -> dict[str, np.ndarray]:
    """The logged arrays of a format-2 file, rebuilt from its members as its ``arrays`` table says."""
    from pinsmc.simulation import storage

    table, metadata = header["arrays"], header["metadata"]
    if not isinstance(table, dict) or not all(isinstance(entry, dict) for entry in table.values()):
        raise fail("the header's 'arrays' table is not a table of entries")
    try:
        arrays = storage.decode(loaded, table, metadata.get("joint_layout"))
    except (KeyError, IndexError, TypeError, ValueError) as exc:  # InvalidParameterError is a ValueError
        raise fail(f"its arrays do not match the header's 'arrays' table ({type(exc).__name__}: {exc})") from exc
    for name in ("last_finite_q", "last_finite_v"):
        if name in loaded:
            arrays[name] = loaded[name]
    return arrays


def _header(value: np.ndarray, fail: Any) -> dict[str, Any]:
    if value.shape != ():
        raise fail(f"the header is an array of shape {value.shape}, expected one JSON text")
    try:
        header = json.loads(str(value))
    except json.JSONDecodeError as exc:
        raise fail(f"the header is not JSON ({exc})") from exc
    if not isinstance(header, dict):
        raise fail(f"the header is JSON {type(header).__name__}, expected an object")
    checks = {"status": lambda v: v in ("completed", "diverged"), "message": lambda v: isinstance(v, str),
              "metadata": lambda v: isinstance(v, dict),
              "diverged_at": lambda v: v is None or (isinstance(v, int | float) and not isinstance(v, bool))}
    for key, valid in checks.items():
        if key not in header:
            raise fail(f"the header has no {key!r}")
        if not valid(header[key]):
            raise fail(f"the header's {key!r} is {header[key]!r}")
    return header


def _check_shapes(arrays: dict[str, np.ndarray], fail: Any) -> None:
    t = arrays["t"]
    if t.ndim != 1:
        raise fail(f"array 't' has shape {t.shape}, expected (N,)")
    n = t.size
    widths: dict[str, int] = {}
    for name in ARRAYS[1:]:
        array = arrays[name]
        kind = "nq" if name in _CONFIGURATIONS else "nv"
        if array.ndim != 2 or array.shape[0] != n:
            raise fail(f"array {name!r} has shape {array.shape}, expected ({n}, {kind}) (N = {n} from 't')")
        if widths.setdefault(kind, array.shape[1]) != array.shape[1]:
            raise fail(f"array {name!r} has {array.shape[1]} columns, the other ({kind}) arrays {widths[kind]}")
    for name, array in arrays.items():
        if name.startswith("signal/") and (array.ndim != 2 or array.shape[0] != n):
            raise fail(f"signal {name[7:]!r} has shape {array.shape}, expected ({n}, k)")
    for name, kind in (("last_finite_q", "nq"), ("last_finite_v", "nv")):
        if name in arrays and arrays[name].shape != (widths[kind],):
            raise fail(f"array {name!r} has shape {arrays[name].shape}, expected ({widths[kind]},)")
    for name in ARRAYS:
        if not np.all(np.isfinite(arrays[name])):
            raise fail(f"array {name!r} holds non-finite values; a pinsmc result is finite")
    if n > 1 and not np.all(np.diff(t) > 0):
        raise fail("array 't' is not increasing")
