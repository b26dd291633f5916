"""Damaged, foreign and inconsistent result files (tests/hostile/results/manifest.toml): a ResultFileError each."""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest

from pinsmc.cli import main
from pinsmc.errors import PinsmcError, ResultFileError
from pinsmc.scenarios import parse_scenario
from pinsmc.simulation import SimulationResult

HERE = Path(__file__).parent / "hostile" / "results"
CASES = tomllib.loads((HERE / "manifest.toml").read_text())["case"]
SMALL = """
[robot]
source = "two_link"
[reference]
type = "sinusoid"
amplitude = [0.3, 0.2]
[[controllers]]
type = "computed_torque"
kp = 100.0
[simulation]
duration = 0.05
dt = 1e-3
"""


def test_the_corpus_is_large_enough():
    assert len(CASES) >= 8


@pytest.mark.parametrize("case", CASES, ids=[c["file"] for c in CASES])
def test_a_damaged_result_file_raises_a_result_file_error(case):
    path = HERE / case["file"]
    with pytest.raises(ResultFileError) as caught:
        SimulationResult.load(path)
    message = str(caught.value)
    assert case["fragment"] in message and str(path) in message
    assert isinstance(caught.value, PinsmcError) and isinstance(caught.value, ValueError)


@pytest.mark.parametrize("case", CASES[:6], ids=[c["file"] for c in CASES[:6]])
def test_pinsmc_plot_of_a_damaged_file_exits_2_with_one_line(case, tmp_path, capsys):
    assert main(["plot", str(HERE / case["file"]), "--out", str(tmp_path / "figures")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("pinsmc plot: error: result file") and case["fragment"] in err and "\n" not in err
    assert not (tmp_path / "figures").exists()


def test_a_saved_result_loads_back_and_a_missing_file_is_named(tmp_path):
    result = parse_scenario(SMALL).run()["computed_torque"]
    path = result.save(tmp_path / "result.npz")
    back = SimulationResult.load(path)
    np.testing.assert_array_equal(back.t, result.t)  # float64 on disk
    for name in ("q", "v", "tau_cmd", "tau_joint", "error"):  # float32 on disk (docs/data.md)
        np.testing.assert_allclose(getattr(back, name), getattr(result, name), rtol=2e-7,
                                   atol=2e-7 * np.abs(getattr(result, name)).max())
    assert back.status == result.status and back.signals.keys() == result.signals.keys()
    with pytest.raises(ResultFileError, match=r"result file '.*nowhere\.npz': does not exist"):
        SimulationResult.load(tmp_path / "nowhere.npz")


def test_a_file_this_process_cannot_hold_is_refused_not_a_memory_error(tmp_path, monkeypatch):
    """Within the declared-size limit but over what the process may allocate (a memory cap): a ResultFileError."""
    from pinsmc.simulation import result_file

    path = parse_scenario(SMALL).run()["computed_torque"].save(tmp_path / "result.npz")

    def no_memory(*args, **kwargs):
        raise MemoryError

    monkeypatch.setattr(result_file.np, "frombuffer", no_memory)
    with pytest.raises(ResultFileError, match="needs more memory than this process can allocate"):
        SimulationResult.load(path)
