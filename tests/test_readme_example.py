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
