"""Execute notebooks from a clean kernel and store them with their outputs (``make notebooks``).

Usage: ``python scripts/run_notebooks.py notebooks/*.ipynb``. Each notebook runs in its own folder (so the
``playback/...`` pages its 3-D cells write land in ``notebooks/playback/``, where the repository keeps them: a
stored 3-D view shows on a fresh clone) and is written back only when every cell succeeded; a failing notebook
is reported and left as it was (exit status 1).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError


def run(path: Path) -> bool:
    """Execute ``path`` and write it back with its outputs; False (and the error on stderr) if a cell failed."""
    book = nbformat.read(path, as_version=4)
    start = time.monotonic()
    try:
        NotebookClient(book, timeout=1800, kernel_name="python3",
                       resources={"metadata": {"path": str(path.parent)}}).execute()
    except CellExecutionError as error:
        print(f"{path}: FAILED\n{error}", file=sys.stderr)
        return False
    for cell in book.cells:
        cell.metadata.pop("execution", None)  # wall-clock stamps would change every run
    nbformat.write(book, path)
    print(f"{path}: executed in {time.monotonic() - start:.0f} s, {path.stat().st_size / 1e3:.0f} kB", file=sys.stderr)
    return True


def main(paths: list[str]) -> int:
    """Run every notebook of ``paths``; 0 when all succeeded, 1 when one failed, 2 without arguments."""
    if not paths:
        print("usage: run_notebooks.py NOTEBOOK.ipynb ...", file=sys.stderr)
        return 2
    results = [run(Path(p)) for p in paths]
    return 0 if all(results) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
