"""The README's Python example: ANTSMC on the UR5 with designed gains (no hand-picked gains), and it runs."""

from __future__ import annotations

import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def python_examples() -> list[str]:
    return re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)


def test_the_python_example_designs_antsmc_on_the_ur5_and_runs(tmp_path, monkeypatch, capsys):
    example = next(block for block in python_examples() if 'load_robot("ur5")' in block)
    assert 'load_robot("ur5")' in example and 'controllers.design("antsmc", robot' in example
    made = re.findall(r"controllers\.make\((.*?)\)", example)
    assert made == ['"antsmc", robot, period=1e-3, **gains.params']  # no gain typed by hand
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    exec(compile(example, "README.md", "exec"), namespace)  # noqa: S102 - our own README
    out = capsys.readouterr().out
    from pinsmc import metrics

    result = namespace["res"]
    assert metrics.max_error(result, 1.0, 6.0).max() < 4e-3 and result.metadata["findings"] == []  # as it says
    assert "ceiling_ratio = " in out and "# " in out  # each designed parameter printed with its reason
    assert "completed" in out and (tmp_path / "out" / "ur5.npz").is_file()


# ------------------------------------------------------------------------------------------ the command line
HEAVY = ("pinsmc run paper001_all", "pinsmc compare", "pinsmc report")
"""Lines whose runs take minutes (every controller of paper 001 with playbacks, six 20 s runs, the main job):
parsed here; the main job runs in tests/test_report.py."""


def command_lines() -> list[str]:
    """The ``pinsmc`` lines of the README's "The command line" block, as printed (comments dropped)."""
    section = README.read_text().split("## The command line", 1)[1]
    block = re.search(r"```sh\n(.*?)```", section, flags=re.S).group(1)
    return [line.split("#", 1)[0].strip() for line in block.splitlines() if line.startswith("pinsmc ")]


def test_every_command_line_of_the_readme_runs_as_printed(tmp_path, monkeypatch, capsys):
    import json
    import shlex

    from pinsmc.cli import build_parser, main

    lines = command_lines()
    assert "pinsmc run paper000 --set simulation.duration=5 --set controllers.antsmc.gamma=[10,10,10]" in lines
    monkeypatch.chdir(tmp_path)
    for line in lines:
        argv = shlex.split(line)[1:]
        if line.startswith(HEAVY):
            build_parser().parse_args(argv)  # a valid command line; argparse exits on a bad one
            continue
        code = main(argv)
        out, err = capsys.readouterr()
        assert code == 0, f"{line}: exit {code}\n{err}"
        assert "error" not in err, f"{line}: {err}"
    summary = json.loads((tmp_path / "out" / "paper000" / "antsmc" / "metrics.json").read_text())
    assert summary["window_s"] == [2.0, 5.0]  # the file's [2, 20] window, clipped to the shortened run
    assert (tmp_path / "ur5_antsmc.toml").is_file()
    assert (tmp_path / "out" / "paper000" / "antsmc" / "tracking.png").is_file()
