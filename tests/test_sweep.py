"""Monte Carlo sweeps: strict sweep files, reproducible draws, identical rows on every executor, nothing lost
when a Dask worker or the client is killed, and only the missing samples run on resume."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pinsmc.sweep import SweepError, load_sweep, parse_sweep, read_rows, run_sweep, shipped_sweeps
from pinsmc.sweep.targets import assign

# A cheap version of paper000_faults: 1 s at dt = 1 ms, faults from 0.3 s; about 0.1 s per sample.
SWEEP = """
scenario = "paper000_faults"
samples = 40
seed = 7
controllers = ["ntsmc2", "antsmc"]
tolerance = 0.5
[fixed]
simulation = { duration = 1.0, dt = 1e-3 }
metrics = { window = [0.5, 1.0] }
"effects.loss_of_effectiveness.start" = 0.3
"effects.bias.start" = 0.3
[[parameters]]
name = "mass_scale"
target = "robot.true.mass_scale"
distribution = "uniform"
low = 0.8
high = 1.4
[[parameters]]
name = "effectiveness"
target = "effects.loss_of_effectiveness.effectiveness"
distribution = "uniform"
low = [0.4, 0.4]
high = [1.0, 1.0]
[[parameters]]
name = "wiring"
target = "effects.wiring.signs"
distribution = "choice"
values = [[1, 1], [-1, 1]]
weights = [0.8, 0.2]
"""

def write(folder: Path, text: str, name: str = "sweep.toml") -> Path:
    path = folder / name
    path.write_text(text)
    return path


def cli_main(argv: list[str]) -> int:
    from pinsmc.cli import main

    return main(argv)


def sample_stats(out: Path) -> dict[str, tuple[int, int]]:
    return {p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in (out / "samples").glob("[0-9]*.json")}


@pytest.fixture(scope="module")
def sweep_file(tmp_path_factory) -> Path:
    return write(tmp_path_factory.mktemp("sweep"), SWEEP)


@pytest.fixture(scope="module")
def reference(sweep_file, tmp_path_factory):
    """The 40-sample sweep on local worker processes: (rows, Parquet bytes)."""
    out = tmp_path_factory.mktemp("reference")
    outcome = run_sweep(load_sweep(sweep_file), out, executor="local", workers=2, progress=False, figures=False)
    assert outcome.ran == 40
    return outcome.rows, (out / "rows.parquet").read_bytes()


def check_complete(rows, total: int, controllers: list[str]) -> None:
    pairs = list(zip(rows.column("sample").to_pylist(), rows.column("controller").to_pylist(), strict=True))
    assert pairs == [(i, c) for i in range(total) for c in controllers]  # sorted, none missing or duplicated


@pytest.mark.slow
def test_rows_read_with_pandas(reference, tmp_path):
    import pandas as pd

    rows, parquet = reference
    (tmp_path / "rows.parquet").write_bytes(parquet)
    frame = pd.read_parquet(tmp_path / "rows.parquet")
    assert len(frame) == rows.num_rows and list(frame.columns) == rows.column_names
    assert frame["controller"].tolist() == rows.column("controller").to_pylist()


def test_cli_set_changes_the_sweep_and_its_samples(sweep_file, tmp_path, capsys):
    from pinsmc.cli.overrides import sweep_with

    changed = sweep_with(str(sweep_file), ["simulation.duration=0.8", "metrics.window=[0.4, 0.8]", "seed=8"])
    assert changed.scenario_data["simulation"]["duration"] == 0.8 and changed.seed == 8  # [fixed] and the sweep
    assert changed.scenario_data["simulation"]["dt"] == 1e-3 and changed.hash != load_sweep(sweep_file).hash
    out = tmp_path / "set"
    code = cli_main(["-q", "sweep", str(sweep_file), "--executor", "serial", "--out", str(out), "--no-figures",
                     "--set", "samples=2", "--set", "simulation.duration=0.8",
                     "--set", "metrics.window=[0.4, 0.8]"])
    assert code == 0 and "ran 2 of 2 samples" in capsys.readouterr().out
    assert cli_main(["sweep", str(sweep_file), "--out", str(out), "--set", "samples=[1"]) == 2
    assert "--set samples: value '[1' is not a TOML value" in capsys.readouterr().err


# ------------------------------------------------------------------------------------------ imports
@pytest.mark.slow
def test_importing_pinsmc_and_the_sweep_package_loads_no_dask():
    code = ("import sys, pinsmc, pinsmc.sweep, pinsmc.cli.sweeping; print(sorted({m.split('.')[0] for m in sys.modules"
            " if m.split('.')[0] in ('dask', 'distributed', 'pyarrow', 'matplotlib')}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


# ------------------------------------------------------------------------------------------ the file
@pytest.mark.parametrize(("change", "message"), [
    (("seed = 7", "seed = 7\nsamplez = 3"),
     r"sweep.toml, line 5: unknown key 'samplez'; allowed keys in the top level"),
    (('high = 1.4', 'high = 1.4\nstd = 0.1'), r"line 18: unknown key 'parameters\[0\].std'; allowed keys in "
     r"\[parameters\[0\]\]: distribution, high, low, name, target"),
    (('distribution = "choice"', 'distribution = "poisson"'), r"line 27: .*unknown distribution 'poisson'"),
    (('tolerance = 0.5\n', ''), r"missing required key 'tolerance'"),
    (('"antsmc"]', '"antsmc", "pid"]'), r"line 5: key 'controllers': unknown controller labels \['pid'\]"),
    (('"robot.true.mass_scale"', '"robot.true.mass_scal"'), r"line 14: .*unknown key 'robot.true.mass_scal'"),
    (('[fixed]\n', '[fixed]\n"simulation.duratoin" = 2.0\n'), r"unknown key 'simulation.duratoin'"),
    (('low = 0.8', 'low = 1.8'), r"parameters\[0\]: parameter 'mass_scale': low 1.8 exceeds high 1.4"),
    (('"effects.wiring.signs"', '"effects[9].start"'), r"index \[9\] out of range"),
    (('scenario = "paper000_faults"', 'scenario = "paper999"'), r"unknown scenario 'paper999'"),
])
def test_an_invalid_sweep_file_names_key_file_and_line(tmp_path, change, message):
    old, new = change
    assert old in SWEEP
    with pytest.raises(SweepError, match=message):
        load_sweep(write(tmp_path, SWEEP.replace(old, new, 1)))


def test_shipped_sweep_validates_and_errors_are_value_errors():
    assert "sweep_paper000" in shipped_sweeps()
    sweep = load_sweep("sweep_paper000")
    assert sweep.controllers == ("ntsmc1", "ntsmc2", "antsmc") and sweep.total == sweep.samples
    assert {"mass_scale", "payload_mass", "viscous", "fault_onset", "effectiveness", "wiring", "initial_offset"} <= \
        {p.name for p in sweep.parameters}
    data = sweep.sample_data(sweep.draw(3))
    values = sweep.draw(3)
    loe = next(e for e in data["effects"] if e["type"] == "loss_of_effectiveness")
    bias = next(e for e in data["effects"] if e["type"] == "bias")
    assert loe["start"] == bias["start"] == values["fault_onset"]  # one onset for both faults
    assert data["robot"]["true"]["payload"] == {"frame": "tool", "mass": values["payload_mass"]}
    assert data["simulation"]["duration"] == 8.0
    assert issubclass(SweepError, ValueError)


def test_targets_address_tables_effects_by_type_lists_and_controllers():
    data = {"robot": {"source": "two_link"}, "effects": [{"type": "bias", "bias": 1.0}, {"type": "stuck", "joint": 0},
                                                         {"type": "stuck", "joint": 1}],
            "controllers": [{"type": "antsmc", "label": "a"}], "initial": {"offset": [0.0, 0.0]}}
    assign(data, "robot.true.payload.mass", 0.3)
    assign(data, "effects.bias.start", 2.0)
    assign(data, "effects.wiring.signs", [-1, 1])
    assign(data, "effects[2].value", 5.0)
    assign(data, "initial.offset[1]", 0.25)
    assign(data, "controllers.a.gamma", [1.0, 2.0, 3.0])
    assert data["robot"]["true"] == {"payload": {"mass": 0.3}}
    assert data["effects"][0] == {"type": "bias", "bias": 1.0, "start": 2.0}
    assert data["effects"][3] == {"type": "wiring", "signs": [-1, 1]} and data["effects"][2]["value"] == 5.0
    assert data["initial"]["offset"] == [0.0, 0.25] and data["controllers"][0]["gamma"] == [1.0, 2.0, 3.0]
    for target, message in (("effects.stuck.value", "2 effects of type 'stuck'"), ("controllers.b.kp", "no controller"),
                            ("initial.offset[2]", "out of range"), ("robot.source.x", "not a table"),
                            ("robot..true", "malformed")):
        with pytest.raises(ValueError, match=message):
            assign(data, target, 1.0)


# ------------------------------------------------------------------------------------------ draws
def test_draws_depend_only_on_seed_index_and_parameter(tmp_path):
    sweep = parse_sweep(SWEEP)
    head, *blocks = SWEEP.split("[[parameters]]")
    reordered = parse_sweep(head + "[[parameters]]" + "[[parameters]]".join(reversed(blocks)))
    assert [p.name for p in reordered.parameters] == ["wiring", "effectiveness", "mass_scale"]
    forward = [sweep.draw(i) for i in range(40)]
    assert [sweep.draw(i) for i in reversed(range(40))] == forward[::-1]  # no hidden state
    assert [reordered.draw(i) for i in range(40)] == forward  # per-parameter streams
    assert [parse_sweep(SWEEP.replace("seed = 7", "seed = 8")).draw(i) for i in range(40)] != forward
    assert all(0.8 <= d["mass_scale"] <= 1.4 and len(d["effectiveness"]) == 2 for d in forward)
    assert {tuple(d["wiring"]) for d in forward} == {(1, 1), (-1, 1)}


def test_grids_form_a_factorial_design_that_more_samples_extend():
    text = SWEEP.replace("samples = 40", "samples = 2") + """
[[parameters]]
name = "onset"
target = ["effects.loss_of_effectiveness.start", "effects.bias.start"]
distribution = "grid"
low = 0.2
high = 0.6
num = 3
[[parameters]]
name = "gain"
target = "controllers.antsmc.beta"
distribution = "grid"
values = [1.0, 2.0]
"""
    sweep = parse_sweep(text)
    assert sweep.total == 12
    points = [(sweep.draw(i)["onset"], sweep.draw(i)["gain"]) for i in range(12)]
    grid = [(o, g) for o in (0.2, 0.4, 0.6) for g in (1.0, 2.0)]
    assert points == grid + grid  # i % 6 is the grid point, i // 6 the repetition
    longer = sweep.with_samples(3)
    assert longer.total == 18 and longer.hash == sweep.hash
    assert [longer.draw(i) for i in range(12)] == [sweep.draw(i) for i in range(12)]


# ------------------------------------------------------------------------------------------ rows
def test_diverged_and_failed_samples_are_rows_not_crashes(tmp_path):
    write(tmp_path, """
[robot]
source = "two_link"
[reference]
type = "sinusoid"
amplitude = [0.5, 0.5]
[[controllers]]
type = "computed_torque"
kp = 100.0
kd = 20.0
[[controllers]]
label = "soft"
type = "computed_torque"
kp = 25.0
kd = 10.0
[simulation]
duration = 1.0
dt = 1e-3
period = 2e-2
[initial]
offset = [0.1, 0.0]
""", "base.toml")
    sweep = load_sweep(write(tmp_path, """
scenario = "base"
samples = 4
seed = 3
tolerance = 0.2
[[parameters]]
name = "kp"
target = "controllers.computed_torque.kp"
distribution = "grid"
values = [100.0, 1e5]          # 1e5 sampled every 20 ms diverges
[[parameters]]
name = "mass_scale"
target = "robot.true.mass_scale"
distribution = "normal"        # sample 5 draws a negative mass scale: an invalid sample
mean = 1.0
std = 0.8
"""))
    outcome = run_sweep(sweep, tmp_path / "out", executor="serial", progress=False)
    rows = outcome.rows.to_pydict()
    check_complete(outcome.rows, 8, ["computed_torque", "soft"])
    status = dict(zip(zip(rows["sample"], rows["controller"], strict=True), rows["status"], strict=True))
    assert {status[(i, "computed_torque")] for i in (1, 3, 7)} == {"diverged"}
    assert status[(5, "computed_torque")] == status[(5, "soft")] == "failed" and rows["mass_scale"][10] < 0
    assert "mass_scale" in rows["message"][10] and rows["max_abs_error"][10] is None
    diverged = [i for i, s in enumerate(rows["status"]) if s == "diverged"]
    assert all(0 < rows["diverged_at"][i] < 1.0 and not rows["success"][i] for i in diverged)
    for i, s in enumerate(rows["status"]):
        assert rows["success"][i] == (s == "completed" and rows["max_abs_error"][i] < 0.2)
        if s != "failed":
            assert rows["max_abs_error"][i] == max(rows["max_error.shoulder"][i], rows["max_error.elbow"][i])
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    ct = summary["controllers"]["computed_torque"]
    assert (ct["samples"], ct["completed"], ct["diverged"], ct["failed"]) == (8, 4, 3, 1)
    assert ct["success_rate"] == ct["successes"] / 8 and ct["quantiles"]["max_abs_error"]["q50"] is not None
    assert read_rows(tmp_path / "out").equals(outcome.rows)
    figures = sorted(p.name for p in (tmp_path / "out" / "figures").iterdir())
    assert figures == ["distributions.png", "vs_kp.png", "vs_mass_scale.png"]


def test_a_changed_description_is_refused_but_more_samples_extend(tmp_path):
    small = SWEEP.replace("samples = 40", "samples = 3")
    out = tmp_path / "out"
    assert run_sweep(parse_sweep(small), out, executor="serial", progress=False, figures=False).ran == 3
    with pytest.raises(SweepError, match="holds the results of another sweep description"):
        run_sweep(parse_sweep(small.replace("tolerance = 0.5", "tolerance = 0.1")), out, executor="serial",
                  progress=False)
    before = sample_stats(out)
    outcome = run_sweep(parse_sweep(small).with_samples(5), out, executor="serial", progress=False, figures=False)
    assert outcome.ran == 2 and len(outcome.rows) == 10
    assert {k: v for k, v in sample_stats(out).items() if k in before} == before


# ------------------------------------------------------------------------------------------ executors
@pytest.mark.slow
def test_local_processes_and_a_dask_local_cluster_give_identical_rows(sweep_file, reference, tmp_path):
    rows, parquet = reference
    check_complete(rows, 40, ["ntsmc2", "antsmc"])
    statuses = set(rows.column("status").to_pylist())
    assert statuses <= {"completed", "diverged"} and len(set(rows.column("max_abs_error").to_pylist())) == 80
    from distributed import Client, LocalCluster, get_task_stream

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None,
                      silence_logs=40) as cluster, Client(cluster) as client, get_task_stream(client) as tasks:
        outcome = run_sweep(load_sweep(sweep_file), tmp_path, scheduler=cluster.scheduler_address, progress=False,
                            figures=False)
    assert outcome.ran == 40
    assert outcome.rows.equals(rows, check_metadata=True)
    assert (tmp_path / "rows.parquet").read_bytes() == parquet
    # ... and the samples really ran on the cluster: 40 sweep tasks, spread over both loopback workers
    sweep_tasks = [t for t in tasks.data if str(t["key"]).startswith("pinsmc-sweep-")]
    assert len({t["key"] for t in sweep_tasks}) == 40
    workers = {t["worker"] for t in sweep_tasks}
    assert len(workers) == 2 and all(w.startswith("tcp://127.0.0.1:") for w in workers)


@pytest.mark.slow
def test_dask_local_executor_starts_a_two_worker_loopback_cluster():
    from pinsmc.sweep.executors import make_executor

    with make_executor("dask-local", workers=2) as executor:
        addresses = list(executor.client.scheduler_info()["workers"])
        assert len(addresses) == 2 and all(a.startswith("tcp://127.0.0.1:") for a in addresses)
        assert executor.client.scheduler.address.startswith("tcp://127.0.0.1:")


@pytest.mark.slow
def test_the_dask_executor_tracks_its_futures_on_its_own_loop_inside_another_client(monkeypatch, tmp_path):
    """Regression: as_completed(loop=None) takes the *current* client's loop; inside `with Client(...)` that is
    another client's, and a future's asyncio.Event got bound to the wrong loop (RuntimeError under load)."""
    import distributed
    from distributed import Client, LocalCluster

    from pinsmc.sweep.dask_executor import DaskExecutor

    loops = []
    original = distributed.as_completed

    def spy(futures, *args, **kwargs):
        loops.append(kwargs.get("loop"))
        return original(futures, *args, **kwargs)

    monkeypatch.setattr(distributed, "as_completed", spy)
    sweep = load_sweep(write(tmp_path, SWEEP.replace("samples = 40", "samples = 2")))
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None,
                      silence_logs=40) as cluster, Client(cluster) as other:
        with DaskExecutor(address=cluster.scheduler_address) as executor:
            assert executor.client.loop is not other.loop
            records = []
            executor.run(sweep, [0, 1], lambda index, record: records.append(index))
            assert loops == [executor.client.loop] and sorted(records) == [0, 1]


@pytest.mark.slow
def test_a_killed_dask_worker_loses_and_duplicates_no_sample(sweep_file, reference, tmp_path):
    from distributed import Client, LocalCluster

    killed: dict[str, object] = {}
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None,
                      silence_logs=40) as cluster, Client(cluster) as client:

        def kill_a_busy_worker(index, record):
            if killed:
                return
            busy = {w: keys for w, keys in client.processing().items() if keys}
            if busy:
                address, keys = next(iter(busy.items()))
                pid = client.run(os.getpid, workers=[address])[address]
                os.kill(pid, signal.SIGKILL)  # the worker process this test's cluster started
                killed.update(address=address, keys=list(keys), pid=pid)

        outcome = run_sweep(load_sweep(sweep_file), tmp_path, scheduler=cluster.scheduler_address, progress=False,
                            figures=False, on_sample=kill_a_busy_worker)
    assert killed and any(str(k).startswith("pinsmc-sweep-") for k in killed["keys"])  # it was running samples
    assert outcome.ran == 40 and len(list((tmp_path / "samples").glob("*.json"))) == 40
    check_complete(outcome.rows, 40, ["ntsmc2", "antsmc"])
    assert outcome.rows.equals(reference[0])


GATE = """
import os, time
import pinsmc.sweep.executors as _executors
import pinsmc.sweep.sample as _sample

_run_sample = _sample.run_sample


def run_sample(sweep, index):
    \"\"\"The sweep's own run_sample, except that samples from the 8th on wait for the gate file.\"\"\"
    while index >= 8 and not os.path.exists(os.environ["PINSMC_TEST_GATE"]):
        time.sleep(0.01)
    return _run_sample(sweep, index)


run_sample.__module__ = _run_sample.__module__  # pickled by reference: the same name in every process
_sample.run_sample = _executors.run_sample = run_sample
"""
"""A ``sitecustomize`` (imported by the client and its spawned workers at start-up) that holds every sample from
the 8th on until a gate file exists: the killed client has exactly 8 samples, however fast the machine is."""


@pytest.mark.slow
def test_a_killed_client_resumes_with_only_the_missing_samples(sweep_file, reference, tmp_path):
    out = tmp_path / "out"
    command = [sys.executable, "-m", "pinsmc.cli", "sweep", str(sweep_file), "--out", str(out), "--workers", "2"]
    (tmp_path / "gate").mkdir()
    (tmp_path / "gate" / "sitecustomize.py").write_text(GATE)
    gated = {**os.environ, "PINSMC_TEST_GATE": str(tmp_path / "gate" / "open"),
             "PYTHONPATH": os.pathsep.join(filter(None, [str(tmp_path / "gate"), os.environ.get("PYTHONPATH")]))}
    with open(tmp_path / "first.log", "w") as log:
        process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, start_new_session=True, env=gated)
        deadline = time.monotonic() + 600  # a bound for a hung run only: the wait ends on the 8th sample
        while process.poll() is None and len(sample_stats(out)) < 8 and time.monotonic() < deadline:
            time.sleep(0.01)
        os.killpg(process.pid, signal.SIGKILL)  # the client and its worker processes, like a lost terminal
        process.wait()
    before = sample_stats(out)
    assert len(before) == 8, (tmp_path / "first.log").read_text()  # the later ones wait for the gate
    assert not (out / "rows.parquet").exists()
    second = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert second.returncode == 0, second.stderr
    assert f"running {40 - len(before)} on local" in second.stderr
    assert f"ran {40 - len(before)} of 40 samples" in second.stdout  # a result: stdout
    after = sample_stats(out)
    assert len(after) == 40 and {k: after[k] for k in before} == before  # the saved samples were not run again
    assert read_rows(out).equals(reference[0])
    assert (out / "rows.parquet").read_bytes() == reference[1]


@pytest.mark.slow
def test_ctrl_c_keeps_the_finished_samples_and_a_rerun_completes(sweep_file, reference, tmp_path):
    sweep = load_sweep(sweep_file).with_samples(12)
    seen = []

    def interrupt(index, record):
        seen.append(index)
        if len(seen) == 5:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(sweep, tmp_path, executor="local", workers=2, progress=False, on_sample=interrupt)
    assert len(sample_stats(tmp_path)) == 5
    outcome = run_sweep(sweep, tmp_path, executor="local", workers=2, progress=False, figures=False)
    assert outcome.ran == 7
    assert outcome.rows.equals(reference[0].slice(0, 24))


def test_cli_exit_codes_and_table(sweep_file, tmp_path, capsys):
    bad = write(tmp_path, SWEEP.replace("seed = 7", "seed = 7\nworkers = 2"), "bad.toml")
    assert cli_main(["sweep", str(bad), "--out", str(tmp_path / "bad")]) == 2
    assert cli_main(["sweep", "nope"]) == 2
    capsys.readouterr()
    code = cli_main(["sweep", str(sweep_file), "--samples", "4", "--executor", "serial", "--out", str(tmp_path / "o"),
                     "--no-figures"])
    out = capsys.readouterr().out
    assert code == 0 and "failure_rate" in out and "ran 4 of 4 samples" in out  # results on stdout
    assert cli_main(["sweep", str(sweep_file), "--executor", "serial", "--scheduler", "tcp://127.0.0.1:1"]) == 2


def _sweep_into(sweep_file: str, out: str, role: int, stagger: bool) -> str:
    """Run the sweep into ``out`` once the other runner is ready; ``stagger``: runner 1 starts (and resumes) the
    moment runner 0 has a sample's temporary file in ``samples/`` (a write under way), or has finished."""
    folder = Path(out)
    sweep = load_sweep(sweep_file)
    (folder.parent / f"{folder.name}.ready.{role}").touch()
    deadline = time.monotonic() + 300  # a bound for a hung pool only: each wait ends on a file
    other = folder.parent / f"{folder.name}.ready.{1 - role}"
    while not other.exists() and time.monotonic() < deadline:
        time.sleep(0.001)
    while stagger and role == 1 and time.monotonic() < deadline:
        if any((folder / "samples").glob(".*.tmp")) or (folder / "rows.parquet").exists():
            break
        time.sleep(0.0002)
    try:
        outcome = run_sweep(sweep, folder, executor="serial", progress=False, figures=False)
    except SweepError as exc:
        return f"refused: {exc}"
    return f"ran {outcome.ran}"


def test_two_sweeps_writing_one_folder_at_once_complete_and_every_sample_loads(tmp_path):
    """Twenty times, two processes run one sweep into one fresh folder at once (every other time the second
    starts, and resumes, the moment the first is writing a sample): both complete, no sample is lost or damaged,
    and no temporary file is left. (A resume that removed the other's temporary file failed the other's write;
    tests/hostile/stores holds that cause without a race: a live writer's temporary file is kept.)"""
    from pinsmc.lifeline import stop_pool, worker_pool
    from pinsmc.sweep.rows import record_problem

    tiny = SWEEP.replace("samples = 40", "samples = 2").replace("duration = 1.0", "duration = 0.4")
    sweep_file = write(tmp_path, tiny.replace("window = [0.5, 1.0]", "window = [0.3, 0.4]"))
    sweep = load_sweep(sweep_file)
    pool = worker_pool(2)
    try:
        for repetition in range(20):
            out = tmp_path / f"out{repetition}"
            runs = [pool.submit(_sweep_into, str(sweep_file), str(out), role, repetition % 2 == 1) for role in (0, 1)]
            outcomes = [run.result(timeout=600) for run in runs]
            assert all(o.startswith("ran ") for o in outcomes), outcomes
            check_complete(read_rows(out), 2, ["ntsmc2", "antsmc"])
            for index in range(2):
                record = json.loads((out / "samples" / f"{index:06d}.json").read_bytes())
                assert record_problem(sweep, record, index, 2) is None
            assert not list((out / "samples").glob(".*.tmp")) and not list(out.glob(".*.tmp"))
    finally:
        stop_pool(pool)
