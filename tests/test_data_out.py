"""Data out: joint angles of continuous joints, pandas / xarray views of a result, compact files."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

import pinsmc
from pinsmc.references import Sinusoid

WRIST = Path(__file__).parent / "data" / "continuous_wrist.urdf"


@pytest.fixture(scope="module")
def spinning_wrist():
    """The wrist (a continuous joint, not last) turns through 4 rad, beyond the (-pi, pi] of atan2."""
    robot = pinsmc.load_robot(WRIST)
    reference = Sinusoid(amplitude=[0.3, 4.0, 0.2], frequency=[1.0, 1.5, 2.0], size=3)
    controller = pinsmc.controllers.make("computed_torque", robot)
    return pinsmc.simulate(pinsmc.Plant(robot), controller, reference, duration=2.0, dt=1e-3)


def test_joint_angles_unwrap_a_continuous_joint_that_is_not_last(spinning_wrist):
    result = spinning_wrist
    assert result.q.shape[1] == 4 and result.v.shape[1] == 3
    expected = Sinusoid(amplitude=[0.3, 4.0, 0.2], frequency=[1.0, 1.5, 2.0], size=3).sample_grid(result.t).position
    np.testing.assert_allclose(result.joint_angles("q_ref"), expected, atol=1e-12)
    assert result.joint_angles("q_ref")[:, 1].max() > 3.9  # unwrapped: beyond pi
    # the plant's angles differ from the reference's by the logged (manifold) error, joint by joint
    np.testing.assert_allclose(result.joint_angles() - result.joint_angles("q_ref"), result.error, atol=1e-9)


def test_joint_angles_without_the_layout_use_the_robot(spinning_wrist):
    bare = dataclasses.replace(spinning_wrist, metadata={k: v for k, v in spinning_wrist.metadata.items()
                                                         if k != "joint_layout"})
    np.testing.assert_allclose(bare.joint_angles("q_ref"), spinning_wrist.joint_angles("q_ref"), atol=1e-9)
    with pytest.raises(pinsmc.errors.InvalidParameterError, match="which: expected 'q' or 'q_ref'"):
        bare.joint_angles("v")


def _close(a, b):
    """Equal within float32 rounding of the larger magnitude (the storage precision)."""
    scale = max(float(np.abs(a).max()), 1e-30)
    np.testing.assert_allclose(a, b, rtol=0, atol=2e-7 * scale)


def test_file_round_trip_within_float32_and_on_the_manifold(spinning_wrist, tmp_path):
    result = spinning_wrist
    path = result.save(tmp_path / "result.npz")
    loaded = pinsmc.SimulationResult.load(path)
    for name in ("q", "v", "q_ref", "v_ref", "a_ref", "error", "error_dot", "tau_cmd", "tau_applied", "tau_joint"):
        assert getattr(loaded, name).dtype == np.float64 and getattr(loaded, name).shape == getattr(result, name).shape
        _close(getattr(loaded, name), getattr(result, name))
    np.testing.assert_array_equal(loaded.t, result.t)  # times stay float64
    c, s = loaded.q[:, 1], loaded.q[:, 2]  # the wrist's (cos, sin), rebuilt as q_ref (+) error
    np.testing.assert_allclose(c * c + s * s, 1.0, atol=1e-12)
    np.testing.assert_allclose(loaded.joint_angles(), result.joint_angles(), atol=1e-6)
    with np.load(path) as archive:
        header = json.loads(str(archive["header"]))
        stored = set(archive.files)
    table = header["arrays"]
    assert table["tau_joint"] == {"same_as": "tau_cmd"} and table["tau_applied"] == {"same_as": "tau_cmd"}
    assert table["q"] == {"rebuilt": "q_ref (+) error"} and table["v"] == {"rebuilt": "v_ref + error_dot"}
    assert {"q", "v", "tau_applied", "tau_joint"}.isdisjoint(stored)
    assert table["t"]["dtype"] == "float64" and table["error"]["dtype"] == "float32"


def test_float32_storage_is_a_fraction_of_plain_float64(spinning_wrist, tmp_path):
    compact = spinning_wrist.save(tmp_path / "result.npz").stat().st_size
    plain = tmp_path / "plain.npz"
    np.savez_compressed(plain, **{name: getattr(spinning_wrist, name) for name in
                                  ("t", "q", "v", "q_ref", "v_ref", "a_ref", "error", "error_dot", "tau_cmd",
                                   "tau_applied", "tau_joint")})
    assert compact < 0.4 * plain.stat().st_size


def test_format_1_files_still_load(spinning_wrist, tmp_path):
    result = spinning_wrist
    arrays = {name: getattr(result, name) for name in ("t", "q", "v", "q_ref", "v_ref", "a_ref", "error",
                                                       "error_dot", "tau_cmd", "tau_applied", "tau_joint")}
    header = {"status": result.status, "message": result.message, "diverged_at": None, "units": {},
              "metadata": {"joint_names": result.metadata["joint_names"]}}
    np.savez_compressed(tmp_path / "old.npz", header=np.array(json.dumps(header)), **arrays)
    loaded = pinsmc.SimulationResult.load(tmp_path / "old.npz")
    np.testing.assert_array_equal(loaded.q, result.q)


def test_to_pandas_round_trips_every_logged_array_with_its_unit(spinning_wrist):
    result = spinning_wrist
    frame = result.to_pandas()
    joints = ["shoulder", "wrist", "elbow"]
    np.testing.assert_array_equal(frame.index.to_numpy(), result.t)
    assert frame.index.name == "t" and frame.attrs["units"]["t"] == "s"
    assert frame.columns.names == ["quantity", "joint"]
    for name in ("v", "v_ref", "a_ref", "error", "error_dot", "tau_cmd", "tau_applied", "tau_joint"):
        assert list(frame[name].columns) == joints
        np.testing.assert_array_equal(frame[name].to_numpy(), getattr(result, name))
    np.testing.assert_array_equal(frame["q"].to_numpy(), result.joint_angles())  # angles, not (cos, sin)
    np.testing.assert_array_equal(frame[("q_ref", "wrist")].to_numpy(), result.joint_angles("q_ref")[:, 1])
    assert frame.attrs["units"]["tau_cmd"] == "N m" and frame.attrs["units"]["error"] == "rad"
    assert frame.attrs["units"]["v"] == "rad/s" and frame.attrs["status"] == "completed"
    from pinsmc.simulation.result import UNITS

    assert all(frame.attrs["units"][k] == UNITS[k] for k in UNITS)  # one table of units, q_ref's included


def test_to_pandas_keeps_the_controller_signals(tmp_path):
    robot = pinsmc.load_robot("two_link")
    result = pinsmc.simulate(pinsmc.Plant(robot), pinsmc.controllers.make("antsmc", robot),
                             Sinusoid(amplitude=0.3, frequency=1.0, size=2), duration=0.2, dt=1e-3)
    frame = result.to_pandas()
    np.testing.assert_array_equal(frame["bound_factors"].to_numpy(), result.signals["bound_factors"])
    assert list(frame["bound_factors"].columns) == ["0", "1", "2"] and list(frame["s"].columns) == ["shoulder", "elbow"]
    path = tmp_path / "run.parquet"
    frame.to_parquet(path)
    import pandas as pd

    back = pd.read_parquet(path)
    np.testing.assert_array_equal(back[("error", "elbow")].to_numpy(), result.error[:, 1])


def test_to_xarray_has_time_and_joint_dims_with_units(spinning_wrist):
    result = spinning_wrist
    data = result.to_xarray()
    assert data["time"].attrs["units"] == "s" and list(data["joint"].values) == ["shoulder", "wrist", "elbow"]
    for name in ("v", "error", "tau_cmd", "tau_applied", "tau_joint", "a_ref"):
        assert data[name].dims == ("time", "joint")
        np.testing.assert_array_equal(data[name].values, getattr(result, name))
        assert data[name].attrs["units"] == result.to_pandas().attrs["units"][name]
    np.testing.assert_array_equal(data["q"].sel(joint="wrist").values, result.joint_angles()[:, 1])
    assert data["tau_cmd"].attrs["units"] == "N m" and data.attrs["status"] == "completed"


@pytest.mark.slow
def test_import_pinsmc_does_not_import_pandas_or_xarray():
    code = ("import sys, pinsmc; r = pinsmc.SimulationResult; "
            "print(any(m in sys.modules for m in ('pandas', 'xarray')))")
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=300)
    assert out.stdout.strip() == "False"


def test_a_state_equal_to_another_array_is_stored_once(tmp_path):
    robot = pinsmc.load_robot("three_link")
    controller = pinsmc.controllers.make("direction_asmc", robot)
    result = pinsmc.simulate(pinsmc.Plant(robot), controller, Sinusoid(amplitude=0.2, frequency=1.0, size=3),
                             duration=0.3, dt=1e-3)
    # the jump at each sample sets the estimator's v_prev to the velocity measured there (docs/unknown_direction.md)
    np.testing.assert_array_equal(result.signals["v_prev"], result.v)
    path = result.save(tmp_path / "result.npz")
    with np.load(path) as archive:
        table = json.loads(str(archive["header"]))["arrays"]
        assert "signal/v_prev" not in archive.files
    assert table["signal/v_prev"] == {"same_as": "v"}
    loaded = pinsmc.SimulationResult.load(path)
    for name, values in result.signals.items():
        _close(loaded.signals[name], values)


def test_torques_are_stored_relative_to_the_torque_before_them(tmp_path):
    """All three actuators miswired (applied = -command: only the sign bit differs) and joint friction."""
    from pinsmc.cli.overrides import scenario_with
    from pinsmc.scenarios import load_scenario

    scenario = scenario_with(load_scenario("paper001_all"), ["simulation.duration=0.3", "metrics.window=[0.0, 0.3]"])
    result = scenario.run(["direction_asmc"])["direction_asmc"]
    np.testing.assert_array_equal(result.tau_applied, -result.tau_cmd)
    path = result.save(tmp_path / "result.npz")
    with np.load(path) as archive:
        table = json.loads(str(archive["header"]))["arrays"]
    assert table["tau_applied"]["xor"] == "tau_cmd" and "minus" in table["tau_joint"]  # friction: a residual
    loaded = pinsmc.SimulationResult.load(path)
    np.testing.assert_array_equal(loaded.tau_applied, -loaded.tau_cmd)  # XOR is exact on the float32 values
    for name in ("tau_cmd", "tau_applied", "tau_joint"):
        _close(getattr(loaded, name), getattr(result, name))


def test_xor_coding_is_bit_exact_when_the_payload_looks_like_nans():
    """An XOR payload is a bit pattern, not a float: some patterns are signalling NaNs (a diverged run)."""
    from pinsmc.simulation import storage

    rng = np.random.default_rng(3)
    n = 2000
    tau_cmd = (rng.normal(size=(n, 2)) * 1e6).astype(np.float32).astype(float)
    flipped = tau_cmd.astype(np.float32)
    flipped[::97, 0] = (flipped[::97, 0].view(np.int32) ^ np.int32(0x7F800001)).view(np.float32)  # sNaN payloads
    tau_applied = flipped.astype(float)
    zeros = np.zeros((n, 2))
    logged = {"t": np.arange(n) * 1e-3, "q": zeros, "v": zeros, "q_ref": zeros, "v_ref": zeros, "a_ref": zeros,
              "error": zeros, "error_dot": zeros, "tau_cmd": tau_cmd, "tau_applied": tau_applied,
              "tau_joint": tau_applied + 1.0}
    entries, table = storage.encode(logged, None)
    assert table["tau_applied"].get("xor") == "tau_cmd"
    decoded = storage.decode(entries, table, None)
    np.testing.assert_array_equal(decoded["tau_applied"], tau_applied)
    np.testing.assert_array_equal(decoded["tau_cmd"], tau_cmd)
