"""Every notebook executes from a clean kernel (a failing cell fails the build)."""

from __future__ import annotations

import re
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

NOTEBOOKS = sorted((Path(__file__).resolve().parent.parent / "notebooks").glob("*.ipynb"))


def test_the_tutorials_are_there():
    names = {p.name for p in NOTEBOOKS}
    assert {"01_quick_start.ipynb", "02_paper000.ipynb", "03_paper001.ipynb", "04_your_robot.ipynb",
            "05_sweep.ipynb"} <= names


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_executes(path, tmp_path):
    book = nbformat.read(path, as_version=4)
    NotebookClient(book, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    outputs = [o for cell in book.cells if cell.cell_type == "code" for o in cell.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    assert any("image/png" in o.get("data", {}) for o in outputs), "a tutorial shows its figures inline"
    if path.stem in ("01_quick_start", "04_your_robot"):
        assert any("text/html" in o.get("data", {}) for o in outputs), "the 3-D playback is shown inline"
    if path.stem == "05_sweep":  # the failure rate of each of paper 000's controllers, as a table
        tables = [o["data"]["text/markdown"] for o in outputs if "text/markdown" in o.get("data", {})]
        rates = [t for t in tables if "failure rate" in t]
        assert rates and all(f"| {label} |" in rates[0] for label in ("ntsmc1", "ntsmc2", "antsmc"))
        assert re.search(r"\| ntsmc1 \|( [^|]*\|){5} \d+(\.\d+)? ?% \|", rates[0]), rates[0]
