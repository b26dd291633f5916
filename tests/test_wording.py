"""The product speaks of the product: no text of the repository tells how its work was organised.

Every file of README.md, docs/, src/, tests/, benchmarks/ and notebooks/ is read, this one included: the patterns
below are written (with a bracketed letter) so that their own text does not match them. A technical use of one of
the words (pytest's fixture scope, a sweep parameter's named value) is allowed by its own pattern, removed from
the line before the line is judged.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FOLDERS = ("docs", "src", "tests", "benchmarks", "notebooks")
GENERATED = {"meshcat.js"}
"""Files that are not our prose: meshcat's own viewer script, which the notebooks' stored playback pages load."""
BINARY = {".pyc", ".png", ".jpg", ".jpeg", ".gif", ".ico", ".npz", ".npy", ".gz", ".zip", ".parquet", ".stl", ".dae",
          ".obj", ".woff", ".woff2"}
PROCESS = {
    "an issue number": r"\bis[s]ues?\s*(?:#\s*)?\d+",
    "acceptance wording": r"\bdon[e]\s+means\b",
    "a sitting of the work": r"\bsessio[n]s?\b",
    "the assignment": r"\bthe\s+brie[f]s?\b|\bbrie[f]s\b",
    "an investigation": r"\b(?:a|the|this|that|our)\s+prob[e]\b|\bprob[e]'s\b|\bprob[e]s\b",
    "a tracker entry": r"\bticke[t]s?\b",
    "a planning unit": r"\bwork\s+item[s]?\b",
    "a checkout of the work": r"\bworktre[e]s?\b",
    "a dated measurement": r"\b20\d\d-[01]\d-[0-3]\d\b",
    "a measurement tied to one machine": r"\b(?:project's|loaded|busier)(?:\s+\d-core)?\s+machin[e]s?\b",
}
"""What the text must not say, by kind."""
TECHNICAL = {
    "pytest's fixture scope and run object": r"scope\s*=\s*[\"']sessio[n][\"']|\b(?:request|item)\.sessio[n]\b"
                                          r"|\bpytest[_ ]sessio[n]\w*",
    "a sweep parameter's value at its midpoint (Parameter.probe)": r"\bprob[e]\s+values?\b",
}
"""Technical uses of those words, allowed."""
_PROCESS = re.compile("|".join(f"(?P<k{i}>{p})" for i, p in enumerate(PROCESS.values())), re.IGNORECASE)
_TECHNICAL = re.compile("|".join(TECHNICAL.values()), re.IGNORECASE)
_KINDS = list(PROCESS)


def findings(text: str) -> list[tuple[int, str, str]]:
    """``(line, kind, words)`` of every process wording in ``text``."""
    found = []
    for number, line in enumerate(text.splitlines(), 1):
        for match in _PROCESS.finditer(_TECHNICAL.sub(" ", line)):
            kind = _KINDS[int(next(name for name, value in match.groupdict().items() if value)[1:])]
            found.append((number, kind, match.group(0)))
    return found


def sources() -> list[Path]:
    """README.md and every text file under the folders: the repository's files, not what git ignores (build and
    run artifacts, an installed package's copy of the README); compiled and binary files have no prose."""
    try:
        listed = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z", "--",
                                 "README.md", *FOLDERS], cwd=ROOT, capture_output=True, check=True).stdout
        paths = [ROOT / name for name in listed.decode().split("\0") if name]
    except (OSError, subprocess.CalledProcessError):  # not a git checkout: every file but the usual artifacts
        paths = [ROOT / "README.md", *(p for folder in FOLDERS for p in (ROOT / folder).rglob("*")
                                       if not {"__pycache__", ".ipynb_checkpoints"} & set(p.parts)
                                       and not any(part.endswith(".egg-info") for part in p.parts))]
    return sorted(p for p in paths if p.is_file() and p.suffix.lower() not in BINARY and p.name not in GENERATED)


def test_the_repository_never_tells_how_its_work_was_organised():
    files = sources()
    assert Path(__file__).resolve() in files and len(files) > 300
    hits = [f"{path.relative_to(ROOT)}:{line}: {kind}: {words!r}" for path in files
            for line, kind, words in findings(path.read_bytes().decode("utf-8", errors="replace"))]
    assert hits == [], "process wording:\n" + "\n".join(hits)


def test_the_check_sees_every_kind_and_allows_the_technical_uses():
    i, d, s, b, p, t = "is" + "sue", "do" + "ne", "ses" + "sion", "bri" + "ef", "pro" + "be", "tic" + "ket"
    flagged = {
        f"{i} 12's targets (1.0x MuJoCo)": "an issue number",
        f"see {i}s #3 and 15": "an issue number",
        f"({i} 14, {d} means 1)": "an issue number",
        f"{d.title()} means: the suite passes": "acceptance wording",
        f"a helper {s} measured it": "a sitting of the work",
        f"Sections follow the {b}: 5, 6, 7": "the assignment",
        f"the export {b}s asked for": "the assignment",
        f"the defective export the {p} found": "an investigation",
        f"the {p}'s arms": "an investigation",
        f"A {p} of 28 arms": "an investigation",
        f"closed by {t} 7": "a tracker entry",
        "work" + " items of the week": "a planning unit",
        "merged from my work" + "tree": "a checkout of the work",
        "measured on 2026-12" + "-15": "a dated measurement",
        "on the project's " + "2-core machine": "a measurement tied to one machine",
        "(loaded " + "machine: 764 s)": "a measurement tied to one machine",
    }
    for text, kind in flagged.items():
        assert [k for _, k, _ in findings(text)][:1] == [kind], text
    allowed = [f'@pytest.fixture(scope="{s}")', f"request.{s}.config",
               f"def pytest_{s}finish", f"the base scenario at every parameter's {p} value",
               f"or the {p} values when None", "a brief description", "one issue at a time",
               "open it in a browser on this machine", "issued 3 commands"]
    for text in allowed:
        assert findings(text) == [], text
    assert findings(f"line one\nthe {p} found\n") == [(2, "an investigation", f"the {p}")]
