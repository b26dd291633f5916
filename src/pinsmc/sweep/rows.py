"""Rows: one per (sample, controller), sorted by sample then by the sweep's controller order.

Columns, in order::

    sample (int64), controller (string),
    <parameter columns>            the drawn values (a vector draw: one column per component, name[i])
    status (string)                "completed", "diverged" or "failed"
    success (bool)                 completed and max_abs_error < tolerance
    message (string), diverged_at (float64, null unless diverged) [s]
    max_abs_error (float64)        max over joints of max |e| in the metrics window [rad]
    rms_error.<joint>, max_error.<joint> [rad], torque_total_variation.<joint> [N m],
    torque_high_frequency_share.<joint> [1], time_in_saturation.<joint> [s],
    control_energy.<joint> [N^2 m^2 s]  (float64, null for a failed row)
                                   the chattering measures from the control-rate torque (pinsmc.metrics)
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

from pinsmc.errors import echo, require
from pinsmc.sweep.columns import METRICS
from pinsmc.sweep.schema import SweepError

if TYPE_CHECKING:
    from pinsmc.sweep.description import Sweep


STATUSES = ("completed", "diverged", "failed")


def record_problem(sweep: Sweep, record: Any, index: int, joints: int) -> str | None:
    """What makes ``record`` not the complete record of sample ``index`` of ``sweep``; None when it is one.

    A record (see :func:`pinsmc.sweep.sample.run_sample`) is a JSON object with this sweep's hash, the sample's
    index, a value for every parameter and one row per controller: a known status, a message, ``diverged_at``
    (null or a time) and ``metrics`` (null, or every window metric as ``joints`` numbers or nulls).
    """
    if not isinstance(record, dict):
        return f"it holds a JSON {type(record).__name__ if record is not None else 'null'}, not an object"
    if record.get("hash") != sweep.hash:
        return "it belongs to another sweep description (another hash)"
    if record.get("sample") != index:
        return f"its 'sample' is {echo(record.get('sample'))}, not {index}"
    parameters = record.get("parameters")
    if not isinstance(parameters, dict) or any(p.name not in parameters for p in sweep.parameters):
        return "its 'parameters' do not give every parameter's value"
    rows = record.get("rows")
    if not isinstance(rows, list) or not all(isinstance(row, dict) for row in rows):
        return "its 'rows' are not a list of objects"
    by_label = {row.get("controller"): row for row in rows}
    for label in sweep.controllers:
        row = by_label.get(label)
        if row is None:
            return f"it has no row for controller {label!r}"
        if row.get("status") not in STATUSES or not isinstance(row.get("message"), str):
            return f"the row of {label!r} has no valid 'status' and 'message'"
        if row.get("diverged_at") is not None and not _number(row["diverged_at"]):
            return f"the row of {label!r} has a 'diverged_at' that is not a time"
        values = row.get("metrics", ...)
        if values is ...:
            return f"the row of {label!r} has no 'metrics'"
        if values is not None and not (isinstance(values, dict) and all(
                isinstance(values.get(name), list) and len(values[name]) == joints
                and all(v is None or _number(v) for v in values[name]) for name in METRICS)):
            return f"the row of {label!r} does not hold every metric for {joints} joints"
    return None


def _number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def record_rows(sweep: Sweep, record: Mapping[str, Any], joint_names: Sequence[str]) -> list[dict[str, Any]]:
    """The rows of one sample record (see :func:`pinsmc.sweep.sample.run_sample`), in controller order."""
    parameters: dict[str, Any] = {}
    for parameter in sweep.parameters:
        parameters.update(parameter.columns(record["parameters"][parameter.name]))
    by_label = {row["controller"]: row for row in record["rows"]}
    rows = []
    for label in sweep.controllers:
        row = by_label[label]
        values = row["metrics"]
        worst = None if values is None else max(values["max_error"])
        success = row["status"] == "completed" and worst is not None and worst < sweep.tolerance
        out: dict[str, Any] = {"sample": record["sample"], "controller": label, **parameters,
                               "status": row["status"], "success": success, "message": row["message"],
                               "diverged_at": row["diverged_at"], "max_abs_error": worst}
        for name in METRICS:
            per_joint = [None] * len(joint_names) if values is None else values[name]
            if len(per_joint) != len(joint_names):
                raise SweepError(f"sample {record['sample']}: {len(per_joint)} joints in the metrics, the base "
                                 f"robot has {len(joint_names)} ({', '.join(joint_names)})")
            out.update({f"{name}.{joint}": value for joint, value in zip(joint_names, per_joint, strict=True)})
        rows.append(out)
    return rows


def rows_table(sweep: Sweep, records: Iterable[Mapping[str, Any]], joint_names: Sequence[str]) -> Any:
    """A :class:`pyarrow.Table` of every record's rows, sorted by (sample, controller order)."""
    pa = require("pyarrow", "sweep")
    records = sorted(records, key=lambda r: r["sample"])
    rows = [row for record in records for row in record_rows(sweep, record, joint_names)]
    first = records[0] if records else None
    varied = set(parameter_columns(sweep, first))
    types = {"sample": pa.int64(), "controller": pa.string(), "status": pa.string(), "success": pa.bool_(),
             "message": pa.string(), "diverged_at": pa.float64(), "max_abs_error": pa.float64()}
    names = column_names(sweep, first, joint_names)
    arrays = []
    for column in names:
        values = [row.get(column) for row in rows]
        if column in varied:
            arrays.append(_infer(pa, values))
        else:
            arrays.append(pa.array(values, type=types.get(column, pa.float64())))
    metadata = {"pinsmc.sweep.hash": sweep.hash, "pinsmc.sweep.name": sweep.name,
                "pinsmc.sweep.tolerance_rad": repr(sweep.tolerance)}
    return pa.Table.from_arrays(arrays, names=names).replace_schema_metadata(metadata)


def _infer(pa: Any, values: list[Any]) -> Any:
    """A parameter column: the type pyarrow infers, or JSON text for values of mixed kinds."""
    try:
        return pa.array(values)
    except (pa.ArrowInvalid, pa.ArrowTypeError):
        return pa.array([json.dumps(v) for v in values], type=pa.string())


def column_names(sweep: Sweep, record: Mapping[str, Any] | None, joint_names: Sequence[str]) -> list[str]:
    """The columns of the rows, in order."""
    names = ["sample", "controller", *parameter_columns(sweep, record),
             "status", "success", "message", "diverged_at", "max_abs_error"]
    names += [f"{metric}.{joint}" for metric in METRICS for joint in joint_names]
    return names


def parameter_columns(sweep: Sweep, record: Mapping[str, Any] | None = None) -> list[str]:
    """The parameter columns (from a record's values, or the probe values when ``None``)."""
    names: list[str] = []
    for parameter in sweep.parameters:
        value = record["parameters"][parameter.name] if record else parameter.probe()
        names.extend(parameter.columns(value))
    return names
