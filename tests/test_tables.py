"""Terminal tables never cut a number, a status or a name: at 80 columns every cell is printed whole."""

from __future__ import annotations

import io
import re

import pytest
from rich.console import Console

from pinsmc.cli import main
from pinsmc.cli.output import metrics_table, table

ANSI = re.compile(r"\x1b\[[0-9;]*m")
METRICS = {"rms_error": [6.616e-08, 1.2345e-3, 0.5], "max_error": [1.0e-7, 2.5e-3, 0.9],
           "torque_total_variation": [123456.7, 7.1, 0.0], "torque_high_frequency_share": [0.5, 0.2, 0.0],
           "torque_high_frequency_rms": [1.23, 45.6, 0.0], "time_in_saturation": [0.0, 0.01, 9.5]}
ROWS = {"direction_asmc": {"status": "completed", "metrics": METRICS},
        "nussbaum_asmc": {"status": "diverged", "diverged_at": 0.4291, "metrics": METRICS}}
JOINTS = {label: ["shoulder_pitch_joint", "elbow_flex_joint", "wrist_3_link_joint"] for label in ROWS}


class Terminal(io.StringIO):
    """stdout as a terminal: what ``pinsmc`` sees in an 80-column window."""

    def isatty(self) -> bool:
        return True


def lines_of(text: str) -> list[str]:
    return [ANSI.sub("", line).rstrip() for line in text.splitlines()]


def assert_whole(lines: list[str], cells: list[str], width: int) -> None:
    assert not any("…" in line for line in lines), "\n".join(lines)
    assert max(len(line) for line in lines) <= width
    for cell in cells:  # each cell whole on one line, between blanks or the line's ends
        assert any(re.search(rf"(^|\s){re.escape(cell)}(\s|$)", line) for line in lines), (cell, "\n".join(lines))


def expected_cells() -> list[str]:
    from pinsmc.cli.output import METRIC_COLUMNS

    cells = ["completed", "diverged at 0.4291 s", *ROWS, *JOINTS["direction_asmc"]]
    for key, _, fmt in METRIC_COLUMNS:
        cells += [format(v, fmt) for v in METRICS[key]]
    return cells


def test_the_metrics_table_keeps_every_cell_whole_in_80_columns(monkeypatch):
    terminal = Terminal()
    monkeypatch.setattr("sys.stdout", terminal)
    monkeypatch.setenv("COLUMNS", "80")
    metrics_table(ROWS, JOINTS)
    lines = lines_of(terminal.getvalue())
    assert_whole(lines, expected_cells(), 80)
    headers = [line for line in lines if line.startswith("run ")]
    assert len(headers) >= 2 and all("joint" in line for line in headers)  # each part names its rows


@pytest.mark.parametrize("width", [60, 80, 120])
def test_a_forced_terminal_console_draws_whole_cells_at_any_width(width):
    buffer = io.StringIO()
    metrics_table(ROWS, JOINTS, console=Console(file=buffer, force_terminal=True, width=width))
    assert_whole(lines_of(buffer.getvalue()), expected_cells(), width)


def test_units_stay_whole_when_a_header_wraps_and_prose_wraps_at_blanks():
    buffer = io.StringIO()
    claim = "After the faults at 10 s, ANTSMC recovers tracking within the bound the paper states for it"
    table(["paper", "verdict", "TV(tau) [N m]", "claim"], [["000", "partly reproduced", "1.235e+04", claim]],
          right=[False, False, True, False], wrap=[False, False, False, True],
          console=Console(file=buffer, force_terminal=True, width=60))
    lines = lines_of(buffer.getvalue())
    assert_whole(lines, ["000", "partly reproduced", "1.235e+04", "[N m]"], 60)
    words = " ".join(line for line in lines).split()
    assert all(word in words for word in claim.split())


def test_inspect_at_80_columns_keeps_joint_names_and_numbers_whole(monkeypatch):
    terminal = Terminal()
    monkeypatch.setattr("sys.stdout", terminal)
    monkeypatch.setenv("COLUMNS", "80")
    assert main(["inspect", "ur5"]) == 0
    lines = [line for line in lines_of(terminal.getvalue())  # the table, not the sentences around it
             if not line.startswith(("robot ur5:", "warning:", "no warnings"))]
    assert_whole(lines, ["shoulder_pan_joint", "shoulder_lift_joint", "wrist_3_joint", "revolute", "3.7", "8.393"],
                 80)
