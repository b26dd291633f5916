"""The architecture holds: imports run downward, no module imports itself around a circle, faces load lazily.

The import graph is read from the source (every ``import`` and ``from ... import`` of every module, relative
ones resolved, those inside functions and under ``TYPE_CHECKING`` included: a deferred import is still an arrow).
The layers are the table of docs/architecture.md.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from collections.abc import Iterable, Mapping
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parent.parent / "src" / "pinsmc"
LAYERS = (
    ("errors",),
    ("io", "lifeline", "signals"),
    ("model", "references"),
    ("plant", "controllers"),
    ("sensing",),
    ("simulation",),
    ("metrics",),
    ("scenarios", "plotting", "viz", "pinsmc"),  # "pinsmc": the package's own __init__ (the public API)
    ("artifacts",),
    ("sweep",),
    ("margins",),
    ("studies",),
    ("cli",),
)
"""Bottom to top. A package imports only packages of lower layers (never one of its own layer)."""
LAYER = {package: level for level, packages in enumerate(LAYERS) for package in packages}


def module_names(root: Path = SRC) -> dict[str, Path]:
    """Dotted module name -> file, for every module of the package under ``root``."""
    modules = {}
    for path in sorted(root.rglob("*.py")):
        parts = list(path.relative_to(root.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        modules[".".join(parts)] = path
    return modules


def imports_of(name: str, path: Path, modules: Mapping[str, Path]) -> set[str]:
    """The modules of the package that module ``name`` imports, wherever the import statement stands."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    root = name.split(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names if alias.name.split(".")[0] == root)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[:len(package.split(".")) - node.level + 1]
                source = ".".join([*base, node.module] if node.module else base)
            else:
                source = node.module or ""
            if source.split(".")[0] != root:
                continue
            for alias in node.names:  # `from pinsmc.simulation import storage` imports the module storage
                sub = f"{source}.{alias.name}"
                found.add(sub if sub in modules else source)
    found.discard(name)
    return found


def import_graph(root: Path = SRC) -> dict[str, set[str]]:
    """Module -> the modules it imports (its arrows)."""
    modules = module_names(root)
    return {name: imports_of(name, path, modules) for name, path in modules.items()}


def cycles(graph: Mapping[str, Iterable[str]]) -> list[list[str]]:
    """Every strongly connected set of more than one module (each holds at least one circle), sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found = []
    for start in sorted(graph):
        if start in index:
            continue
        work = [(start, iter(sorted(graph.get(start, ()))))]  # iterative Tarjan: no recursion limit
        index[start] = low[start] = len(index)
        stack.append(start)
        on_stack.add(start)
        while work:
            node, successors = work[-1]
            for succ in successors:
                if succ not in index:
                    index[succ] = low[succ] = len(index)
                    stack.append(succ)
                    on_stack.add(succ)
                    work.append((succ, iter(sorted(graph.get(succ, ())))))
                    break
                if succ in on_stack:
                    low[node] = min(low[node], index[succ])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[node])
                if low[node] == index[node]:
                    component = []
                    while True:
                        member = stack.pop()
                        on_stack.discard(member)
                        component.append(member)
                        if member == node:
                            break
                    if len(component) > 1:
                        found.append(sorted(component))
    return sorted(found)


def package_of(module: str) -> str:
    """``pinsmc.sim.x`` -> ``sim``; the top-level ``pinsmc`` -> ``pinsmc``."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else parts[0]


def without(graph: Mapping[str, set[str]], edges: set[tuple[str, str]]) -> dict[str, set[str]]:
    return {name: {b for b in out if (name, b) not in edges} for name, out in graph.items()}


GRAPH = import_graph()


def test_every_package_has_a_layer():
    assert sorted({package_of(m) for m in GRAPH} - set(LAYER)) == []


def test_the_import_graph_has_no_circle():
    assert cycles(GRAPH) == []


def test_imports_only_run_down_the_layers():
    upward = sorted((a, b) for a, out in GRAPH.items() for b in out
                    if package_of(a) != package_of(b) and LAYER[package_of(b)] >= LAYER[package_of(a)])
    assert upward == []


def test_the_graph_sees_every_kind_of_import(tmp_path):
    """Relative, deferred (inside a function) and type-checking imports are arrows; a circle is found."""
    package = tmp_path / "pkg"
    (package / "sub").mkdir(parents=True)
    (package / "__init__.py").write_text("")
    (package / "sub" / "__init__.py").write_text("from pkg.sub.b import B\n")
    (package / "a.py").write_text("def f():\n    from .sub import b\n    return b\n")
    (package / "sub" / "b.py").write_text("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
                                          "    from ..a import f\nB = 1\n")
    (package / "sub" / "c.py").write_text("import pkg.a\nfrom . import b\nfrom pkg.sub import B\nimport os\n")
    graph = import_graph(package)
    assert graph == {"pkg": set(), "pkg.sub": {"pkg.sub.b"}, "pkg.a": {"pkg.sub.b"}, "pkg.sub.b": {"pkg.a"},
                     "pkg.sub.c": {"pkg.a", "pkg.sub.b", "pkg.sub"}}
    assert cycles(graph) == [["pkg.a", "pkg.sub.b"]]
    assert cycles(without(graph, {("pkg.a", "pkg.sub.b")})) == []


def test_controllers_never_import_the_plant():
    for name, out in GRAPH.items():
        if package_of(name) == "controllers":
            assert not {package_of(b) for b in out} & {"plant", "simulation"}, name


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
