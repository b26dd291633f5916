"""The repository explains itself: it cites its own docs/, never files outside it, and every [C] points into docs/."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
OUTSIDE = ("../" + "shared", "/work/" + "shared", "EQUATIONS" + ".md")  # split so this file does not match itself
CHOICE = "[" + "C]"
SOURCES = sorted(p for folder in ("src", "notebooks", "tests", "benchmarks") for p in (ROOT / folder).rglob("*")
                 if p.suffix in (".py", ".md", ".toml", ".ipynb") and p.name != Path(__file__).name)
SOURCES += [ROOT / "README.md", *sorted(DOCS.glob("*.md"))]
# docstrings rewritten by the controllers' owners; the marks are strict: fixing a file must drop it from here
CITES_THE_SEEDS = {"src/pinsmc/controllers/sliding_mode.py", "src/pinsmc/controllers/terminal_sliding.py",
                   "src/pinsmc/controllers/direction_estimating.py"}
UNLINKED_CHOICES = {"src/pinsmc/controllers/antsmc.py", "src/pinsmc/controllers/ntsmc.py",
                    "src/pinsmc/controllers/sliding_mode.py", "src/pinsmc/controllers/terminal_sliding.py"}


def _param(path: Path, pending: set[str]):
    name = str(path.relative_to(ROOT))
    marks = [pytest.mark.xfail(strict=True, reason="owned by the controllers' helpers")] if name in pending else []
    return pytest.param(path, id=name, marks=marks)


def _text(path: Path) -> str:
    if path.suffix == ".ipynb":
        return "\n".join("".join(cell["source"]) for cell in json.loads(path.read_text())["cells"])
    return path.read_text(encoding="utf-8")


def slug(heading: str) -> str:
    """GitHub's anchor of a markdown heading."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def anchors(page: Path) -> set[str]:
    return {slug(line.lstrip("#")) for line in page.read_text().splitlines() if line.startswith("#")}


@pytest.mark.parametrize("path", [_param(p, CITES_THE_SEEDS) for p in SOURCES])
def test_cites_nothing_outside_the_repository(path):
    text = _text(path)
    assert not [o for o in OUTSIDE if o in text]


@pytest.mark.parametrize("path", [_param(p, UNLINKED_CHOICES) for p in SOURCES if CHOICE in _text(p)])
def test_every_choice_mark_points_into_docs(path):
    text = _text(path)
    if path.suffix == ".md":  # each mark is a link [[C]](page.md#section) to an existing page and section
        prose = re.sub(r"`[^`]*`", "", text)
        assert prose.count(CHOICE) == prose.count(CHOICE + "]("), "a [C] that is not a link"
        for target in re.findall(re.escape(CHOICE) + r"\]\(([^)]+)\)", prose):
            file, _, anchor = target.partition("#")
            page = (path.parent / file).resolve() if file else path
            assert page.parent == DOCS and page.is_file(), target
            assert not anchor or anchor in anchors(page), target
    else:  # a file with marks names the docs page that explains them
        pages = re.findall(r"docs/(\w+\.md)", text)
        assert pages and all((DOCS / page).is_file() for page in pages), pages


def test_slug_is_githubs():
    assert slug(" Simulation, results, report") == "simulation-results-report"
    assert slug("The sampling-aware band") == "the-sampling-aware-band"
