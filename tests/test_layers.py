"""The architecture holds: imports run downward, controllers never see the plant, faces load lazily."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parent.parent / "src" / "pinsmc"
LAYER = {"errors": 0, "io": 0, "lifeline": 0, "signals": 0, "model": 1, "references": 1, "plant": 2,
         "controllers": 2, "tuning": 2, "simulation": 3, "metrics": 4, "scenarios": 5, "plotting": 6, "viz": 6,
         "artifacts": 7, "cli": 8, "sweep": 8, "studies": 8}


def _imports(path: Path) -> set[str]:
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("pinsmc."):
            names.add(node.module.split(".")[1])
        elif isinstance(node, ast.Import):
            names.update(a.name.split(".")[1] for a in node.names if a.name.startswith("pinsmc."))
    return names


def _package_of(path: Path) -> str:
    return path.relative_to(SRC).parts[0].removesuffix(".py")


@pytest.mark.parametrize("path", sorted(p for p in SRC.rglob("*.py") if p.name != "__init__.py" or p.parent != SRC),
                         ids=lambda p: str(p.relative_to(SRC)))
def test_imports_only_run_downward(path):
    own = _package_of(path)
    assert own in LAYER, f"{own} has no layer: add it to LAYER"
    for imported in _imports(path):
        assert LAYER[imported] <= LAYER[own], f"{path.relative_to(SRC)} imports pinsmc.{imported} (a higher layer)"


def test_controllers_never_import_the_plant():
    for path in (SRC / "controllers").rglob("*.py"):
        assert "plant" not in _imports(path), path.name
        assert "simulation" not in _imports(path), path.name


@pytest.mark.slow
def test_importing_pinsmc_loads_no_face():
    code = ("import sys, pinsmc; bad = [m for m in sys.modules if m.split('.')[0] in "
            "('matplotlib', 'meshcat', 'dask', 'distributed', 'yourdfpy', 'IPython')]; print(bad)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


@pytest.mark.slow
@pytest.mark.parametrize("module", ["pinsmc", "pinsmc.studies", "pinsmc.studies.report"])
def test_importing_reads_no_data_file(module):
    """Importing opens no file of the package but its code: no scenario, robot or data file is parsed."""
    code = (f"import sys\nopened = []\n"
            f"sys.addaudithook(lambda event, args: opened.append(str(args[0])) if event == 'open' else None)\n"
            f"import {module}\n"
            f"print([p for p in opened if p.startswith({str(SRC)!r}) and not p.endswith(('.py', '.pyc'))])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


@pytest.mark.slow
def test_the_audit_hook_sees_a_data_file_read():
    """The check above would see a scenario file being read (here: on purpose, after the import)."""
    code = ("import sys\nopened = []\n"
            "sys.addaudithook(lambda event, args: opened.append(str(args[0])) if event == 'open' else None)\n"
            "import pinsmc.studies.paper001 as P\nP.SAMPLING_PERIOD\n"
            "print([p for p in opened if p.endswith('.toml')])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert "paper001.toml" in out
