"""What the command line prints besides its tables: the sweep's rates and progress, the version, the lists with
their keys, the designable laws, and the mass ``inspect`` leaves out."""

from __future__ import annotations

import inspect
import logging
from importlib.metadata import version

import pytest

from pinsmc.cli import main
from pinsmc.controllers import designable
from pinsmc.plant import EFFECTS
from pinsmc.references import REFERENCES
from pinsmc.sweep import parse_sweep, rates_table, run_sweep

RATE_HEADERS = ("controller", "samples", "succeeded", "inaccurate", "diverged", "failed", "failure_rate",
                "median_max|e|", "p95_max|e|")
SWEEP = """
scenario = "paper000_faults"
samples = 12
seed = 7
controllers = ["ntsmc1", "antsmc"]
tolerance = 0.05
[fixed]
simulation = { duration = 0.4, dt = 1e-3 }
metrics = { window = [0.2, 0.4] }
"effects.loss_of_effectiveness.start" = 0.3
"effects.bias.start" = 0.3
[[parameters]]
name = "mass_scale"
target = "robot.true.mass_scale"
distribution = "uniform"
low = 0.8
high = 1.4
"""


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep")
    return run_sweep(parse_sweep(SWEEP), out, executor="serial", progress=False, figures=False)


def test_sweep_progress_into_a_file_is_plain_lines_not_bars(tmp_path, capsys, caplog):
    caplog.set_level(logging.INFO, logger="pinsmc.sweep")
    run_sweep(parse_sweep(SWEEP), tmp_path, executor="serial", progress=True, figures=False)
    err = capsys.readouterr().err  # stderr is no terminal here
    assert "\r" not in err and "|" not in err and "sample/s" not in err
    lines = [r.getMessage() for r in caplog.records if r.getMessage().startswith("samples: ")]
    assert lines[-1].startswith("samples: 12 of 12 done (100 %)") and 2 <= len(lines) <= 11


def test_the_rates_table_has_one_word_headers_no_rule_and_counts_that_add_up(swept):
    lines = rates_table(swept.summary).splitlines()
    assert tuple(lines[0].split()) == RATE_HEADERS
    assert not any(set(line) <= {"-", " "} for line in lines)
    rows = [line.split() for line in lines[1:3]]
    for row in rows:
        samples, succeeded, inaccurate, diverged, failed = (int(x) for x in row[1:6])
        assert succeeded + inaccurate + diverged + failed == samples == 12
        rate = float(row[6])
        assert rate == pytest.approx(100 * (inaccurate + diverged + failed) / samples, abs=0.05)
    assert any(int(row[3]) > 0 for row in rows)  # ntsmc1's low bound misses the 0.05 rad tolerance
    assert "failure_rate = (inaccurate + diverged + failed) / samples" in lines[3]


def test_the_sweep_command_prints_the_rates_in_a_pipe_as_one_word_columns(tmp_path, capsys):
    path = tmp_path / "sweep.toml"
    path.write_text(SWEEP.replace("samples = 12", "samples = 2"))
    assert main(["-q", "sweep", str(path), "--executor", "serial", "--out", str(tmp_path / "o"), "--no-figures"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert tuple(lines[0].split()) == RATE_HEADERS and len(lines[1].split()) == len(RATE_HEADERS) + 1  # "0.0 %"
    assert not any(set(line) <= {"-", " "} for line in lines)


def test_version(capsys):
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"pinsmc {version('pinsmc')}"


def test_tune_help_names_every_designable_law(capsys):
    assert main(["tune", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert f"the law to design: {', '.join(designable())}" in text


@pytest.mark.parametrize(("what", "registry"), [("effects", EFFECTS), ("references", REFERENCES)])
def test_list_gives_each_name_with_its_keys(what, registry, capsys):
    assert main(["list", what]) == 0
    lines = {line.split(":")[0].strip(): line for line in capsys.readouterr().out.splitlines()[1:]}
    assert set(lines) == set(registry)
    for name, factory in registry.items():
        keys = [p for p in inspect.signature(factory.__init__).parameters if p != "self"]
        listed = [part.split("=")[0].strip() for part in lines[name].split(":", 1)[1].split(",")]
        assert listed == keys, lines[name]
    if what == "effects":
        assert lines["bias"] == "  bias: bias, start = 0.0, end = inf"  # required bare, optional with its default


def test_inspect_says_the_total_mass_leaves_out_the_fixed_base(capsys):
    assert main(["inspect", "ur5"]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert "total mass 16.99 kg (the moving links; the fixed base, 4 kg welded to the world, is left out)" in first
    assert main(["inspect", "two_link"]) == 0  # nothing welded: nothing to say
    assert "left out" not in capsys.readouterr().out
