"""The margins as tables: Arrow (the Parquet file), pandas, text rows, and read back from an output folder."""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from pinsmc.errors import require
from pinsmc.margins.search import MARGIN, NO_MARGIN, Margin

MARGINS_JSON = "margins.json"
MARGINS_PARQUET = "margins.parquet"
COLUMNS = ("law", "axis", "unit", "verdict", "margin", "last_pass", "first_fail", "resolution", "nominal", "end",
           "failed_checks", "reason", "runs")


def margins_table(margins: Sequence[Margin]) -> Any:
    """A :class:`pyarrow.Table`: a row per law and axis, the columns of :data:`COLUMNS`."""
    pa = require("pyarrow", "sweep")
    rows = [m.as_dict() for m in margins]
    types = {"law": pa.string(), "axis": pa.string(), "unit": pa.string(), "verdict": pa.string(),
             "failed_checks": pa.list_(pa.float64()), "reason": pa.string(), "runs": pa.int64()}
    arrays = [pa.array([row[c] for row in rows], type=types.get(c, pa.float64())) for c in COLUMNS]
    return pa.Table.from_arrays(arrays, names=list(COLUMNS))


def to_pandas(margins: Sequence[Margin]) -> Any:
    """The margins as a :class:`pandas.DataFrame` (the columns of :data:`COLUMNS`)."""
    require("pandas", "sweep")
    return margins_table(margins).to_pandas()


def read_margins(out: str | os.PathLike[str]) -> list[Margin]:
    """The margins a finished search wrote in ``out`` (``margins.json``)."""
    from pinsmc.errors import InvalidParameterError

    path = Path(out) / MARGINS_JSON
    try:
        payload = json.loads(path.read_bytes())
        return [Margin(**{**entry, "failed_checks": tuple(entry["failed_checks"])}) for entry in payload["margins"]]
    except FileNotFoundError as exc:
        raise InvalidParameterError(f"{path} does not exist: the margins in {str(out)!r} have not been found yet "
                                    "(run the search to completion)") from exc
    except (ValueError, KeyError, TypeError) as exc:
        raise InvalidParameterError(f"{path} is not the margins file a search writes ({exc})") from exc


def value_text(value: float | None) -> str:
    """A value of an axis, short."""
    return "-" if value is None else f"{value:.4g}"


def text_rows(margins: Sequence[Margin]) -> tuple[list[str], list[list[str]]]:
    """Headers and rows of the law x axis table: the margin with its bracket, or the verdict."""
    headers = ["law", "axis", "margin", "bracket (last pass, first fail)", "resolution", "runs", "verdict / first fail"]
    rows = []
    for m in margins:
        unit = "" if m.unit == "1" else f" {m.unit}"
        if m.verdict == MARGIN:
            margin = f"{value_text(m.margin)}{unit}"
            bracket = f"({value_text(m.last_pass)}, {value_text(m.first_fail)})"
        elif m.verdict == NO_MARGIN:
            margin = f">= {value_text(m.end)}{unit}"
            bracket = f"({value_text(m.last_pass)}, -)"
        else:
            margin = "-"
            bracket = f"({value_text(m.last_pass)}, {value_text(m.first_fail)})"
        note = m.verdict if m.verdict != MARGIN else m.reason
        if m.verdict == NO_MARGIN:
            note = f"no margin found up to {value_text(m.end)}{unit}"
        elif m.failed_checks:
            note = f"non-monotone: fails at {', '.join(value_text(v) for v in m.failed_checks)} ({m.reason})"
        elif m.verdict != MARGIN:
            note = f"{m.verdict}: {m.reason}"
        rows.append([m.law, m.axis, margin, bracket, f"{m.resolution:.3g}", str(m.runs), note])
    return headers, rows
