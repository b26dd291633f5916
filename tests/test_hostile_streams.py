"""The command line against its environment (tests/hostile/streams/manifest.toml), each case in a process of
its own: closed streams, a reader that left, an ASCII locale, a scenario with a BOM, a folder not named in UTF-8."""

from __future__ import annotations

import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

HOSTILE = Path(__file__).parent / "hostile"
CASES = tomllib.loads((HOSTILE / "streams" / "manifest.toml").read_text())["case"]
SRC = Path(__file__).resolve().parents[1] / "src"
NON_UTF8 = os.fsdecode(b"\xff")  # a file name that is not UTF-8, as Python holds it (surrogateescape)
CLOSE = {"stdin": "<&-", "stdout": ">&-", "stderr": "2>&-"}


def test_the_corpus_covers_every_stream_and_the_locale():
    assert len(CASES) >= 8 and len({c["name"] for c in CASES}) == len(CASES)
    assert {c.get(s) for c in CASES for s in CLOSE} >= {"closed", "reader-gone"} and any("env" in c for c in CASES)


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_the_command_line_copes_with_its_environment(case, tmp_path):
    def fill(text: str) -> str:
        return text.format(tmp=tmp_path, hostile=HOSTILE, nonutf8=NON_UTF8)

    command = [sys.executable, "-m", "pinsmc.cli", *(fill(a) for a in case["args"])]
    closed = " ".join(CLOSE[s] for s in CLOSE if case.get(s) == "closed")
    if closed:  # as a shell closes them: `pinsmc list >&-`
        command = ["sh", "-c", f'exec "$@" {closed}', "sh", *command]
    env = {**os.environ, "PYTHONPATH": str(SRC), **case.get("env", {})}
    read, write = os.pipe()
    try:
        if case.get("stdout") == "reader-gone":  # `| head -1` once head has left
            os.close(read)
            read = -1
        stdout = write if case.get("stdout") == "reader-gone" else subprocess.PIPE
        done = subprocess.run(command, stdin=subprocess.DEVNULL if case.get("stdin") != "closed" else None,
                              stdout=stdout, stderr=subprocess.PIPE, env=env, cwd=tmp_path, timeout=600)
    finally:
        for fd in (read, write):
            if fd >= 0:
                os.close(fd)
    out = (done.stdout or b"").decode("utf-8", "surrogateescape")
    err = done.stderr.decode("utf-8", "surrogateescape")
    assert done.returncode == case["exit"], err
    assert "Traceback" not in err + out and "Exception ignored" not in err and "Broken pipe" not in err, err
    if case.get("quiet"):
        assert err == ""
    if "stdout_fragment" in case:
        assert fill(case["stdout_fragment"]) in out, out
    for file in case.get("files", []):
        assert Path(fill(file)).is_file(), file
    if "rows" in case:
        from pinsmc.sweep import read_rows

        rows = read_rows(fill(case["rows"]))
        assert rows.num_rows == 2 and rows.column("sample").to_pylist() == [0, 1]
