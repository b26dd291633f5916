"""Data out: joint angles of continuous joints, pandas / xarray views of a result, compact files."""

from __future__ import annotations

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


def test_joint_angles_without_the_layout_rebuild_the_robot(spinning_wrist, tmp_path):
    loaded = pinsmc.SimulationResult.load(spinning_wrist.save(tmp_path / "result.npz"))
    del loaded.metadata["joint_layout"]
    np.testing.assert_allclose(loaded.joint_angles("q_ref"), spinning_wrist.joint_angles("q_ref"), atol=1e-6)
    with pytest.raises(pinsmc.errors.InvalidParameterError, match="which: expected 'q' or 'q_ref'"):
        loaded.joint_angles("v")
