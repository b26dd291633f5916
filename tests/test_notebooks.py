"""The notebooks: stored with their outputs (``make notebooks``), public API only, and they run from a clean kernel."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

NOTEBOOKS = sorted((Path(__file__).resolve().parent.parent / "notebooks").glob("*.ipynb"))
FIGURE_CALL = re.compile(r"\b(plot_\w+|Image)\(")
"""A code cell calling one of these makes a figure."""
PUBLIC_MODULES = {"pinsmc", "pinsmc.controllers", "pinsmc.metrics", "pinsmc.references", "pinsmc.errors",
                  "pinsmc.plotting", "pinsmc.viz", "pinsmc.scenarios", "pinsmc.sweep", "pinsmc.margins",
                  "pinsmc.studies", "pinsmc.studies.claims"}
"""The packages a notebook may import from (their ``__init__``: the documented API), and the claims module
the glossary documents."""
MAX_NOTEBOOK_BYTES = 1_500_000
MAX_HTML_OUTPUT = 20_000


def _code(book) -> list:
    return [cell for cell in book.cells if cell.cell_type == "code"]


def _has_png(cell) -> bool:
    return any("image/png" in o.get("data", {}) for o in cell.get("outputs", []))


def _imports(source: str) -> set[str]:
    python = "\n".join(line for line in source.splitlines() if not line.lstrip().startswith(("%", "!")))
    names = set()
    for node in ast.walk(ast.parse(python)):
        if isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
        elif isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
    return {n for n in names if n.split(".")[0] == "pinsmc"}


def test_the_tutorials_are_there():
    names = {p.name for p in NOTEBOOKS}
    assert {"01_quick_start.ipynb", "02_paper000.ipynb", "03_paper001.ipynb", "04_your_robot.ipynb",
            "05_sweep.ipynb"} <= names


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_stored_notebook_holds_its_outputs(path):
    """Every code cell was executed, none failed, every cell that draws a figure holds its PNG; small files."""
    book = nbformat.read(path, as_version=4)
    cells = _code(book)
    assert cells and all(cell.get("execution_count") for cell in cells), f"{path.name}: run `make notebooks`"
    assert [cell.execution_count for cell in cells] == list(range(1, len(cells) + 1)), "one clean run, in order"
    outputs = [o for cell in cells for o in cell.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    drawing = [cell for cell in cells if FIGURE_CALL.search(cell.source)]
    assert drawing, f"{path.name} shows no figure"
    missing = [cell.source.splitlines()[0] for cell in drawing if not _has_png(cell)]
    assert not missing, f"{path.name}: cells without their figure (run `make notebooks`): {missing}"
    assert path.stat().st_size < MAX_NOTEBOOK_BYTES
    html = [len(o["data"]["text/html"]) for o in outputs if "text/html" in o.get("data", {})]
    assert all(size < MAX_HTML_OUTPUT for size in html), html


REFERENCE = re.compile(r"""\b(?:src|href)\s*=\s*["']([^"'#]+)["']""")
"""A file an HTML output (or a page it shows) loads or links to."""
MIN_DPI = 100


def _tracked(path: Path) -> bool:
    """True when git tracks ``path`` (a fresh clone has it)."""
    import subprocess

    result = subprocess.run(["git", "ls-files", "--error-unmatch", path.name], cwd=path.parent, capture_output=True)
    return result.returncode == 0


def _local_references(html: str) -> list[str]:
    return [ref for ref in REFERENCE.findall(html) if not re.match(r"^[a-z][a-z0-9+.-]*:", ref)]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_stored_outputs_reference_only_tracked_files(path):
    """What a stored cell shows (an iframe's page, the viewer script that page loads) is in the repository: a
    fresh clone shows it without running the notebook."""
    book = nbformat.read(path, as_version=4)
    pages = [o["data"]["text/html"] for cell in _code(book) for o in cell.get("outputs", [])
             if "text/html" in o.get("data", {})]
    seen = []
    for html in pages:
        for reference in _local_references(html):
            target = (path.parent / reference).resolve()
            assert target.is_file() and _tracked(target), f"{path.name} shows {reference}, which git does not track"
            seen.append(target)
            if target.suffix == ".html":
                for inner in _local_references(target.read_text(encoding="utf-8")):
                    loaded = (target.parent / inner).resolve()
                    assert loaded.is_file() and _tracked(loaded), f"{reference} loads {inner}, which git does not track"
    if path.stem in ("01_quick_start", "04_your_robot"):
        assert any(p.suffix == ".html" for p in seen), "the stored 3-D playback"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_stored_figures_are_drawn_at_100_dpi_or_more(path):
    import base64
    import io

    from PIL import Image

    book = nbformat.read(path, as_version=4)
    figures = [base64.b64decode(o["data"]["image/png"]) for cell in _code(book) for o in cell.get("outputs", [])
               if "image/png" in o.get("data", {})]
    assert figures
    for data in figures:
        with Image.open(io.BytesIO(data)) as image:
            assert image.info.get("dpi", (0, 0))[0] >= MIN_DPI - 0.5, (path.name, image.info.get("dpi"), image.size)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebooks_use_the_public_api_only(path):
    book = nbformat.read(path, as_version=4)
    used = set().union(*(_imports(cell.source) for cell in _code(book)))
    assert used <= PUBLIC_MODULES, f"{path.name} imports internal modules: {sorted(used - PUBLIC_MODULES)}"


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_executes_and_its_stored_figures_are_current(path, tmp_path):
    stored = nbformat.read(path, as_version=4)
    book = nbformat.read(path, as_version=4)
    NotebookClient(book, timeout=1200, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    cells = _code(book)
    outputs = [o for cell in cells for o in cell.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    # Current enough: every cell that draws a figure now held one when the notebook was stored.
    for fresh, kept in zip(cells, _code(stored), strict=True):
        assert fresh.source == kept.source
        if _has_png(fresh):
            assert _has_png(kept), f"{path.name}: the stored outputs lack the figure of {fresh.source[:60]!r}"
    assert any(_has_png(cell) for cell in cells), "a tutorial shows its figures inline"
    if path.stem in ("01_quick_start", "04_your_robot"):
        assert any("text/html" in o.get("data", {}) for o in outputs), "the 3-D playback is shown inline"
        assert list(tmp_path.glob("playback/*.html")) and (tmp_path / "playback" / "meshcat.js").is_file()
    if path.stem == "05_sweep":  # the failure rate of each of paper 000's controllers, as a table
        tables = [o["data"]["text/markdown"] for o in outputs if "text/markdown" in o.get("data", {})]
        rates = [t for t in tables if "failure rate" in t]
        assert rates and all(f"| {label} |" in rates[0] for label in ("ntsmc1", "ntsmc2", "antsmc"))
        assert re.search(r"\| ntsmc1 \|( [^|]*\|){5} \d+(\.\d+)? ?% \|", rates[0]), rates[0]
