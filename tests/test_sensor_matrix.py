"""The robot matrix on a real sensor: encoders, a one-sample computation delay, gains designed for them.

Every arm and law of tests/robot_matrix.py (B = I) at 1 kHz, with :func:`robot_matrix.realistic_chain`'s
encoder and delay and the velocity estimator the sensor-aware design picks: 16 bits within 0.02 rad over
6-10 s and a torque RMS above 10 Hz of at most 5 % of each joint's effort; 12 bits within 0.05 rad and 10 %.
"""

from __future__ import annotations

import numpy as np
import pytest

from pinsmc import metrics
from pinsmc.errors import SettingsError
from robot_matrix import DURATION, MATRIX_CONTROLLERS, MATRIX_ROBOTS, load_matrix_robot, sensed_case

ANGLE_ONLY = ["stress_arm", "kinova"]
"""Arms with continuous joints: the chain reads joint angles only and refuses them (the test below)."""
SENSED_ROBOTS = [name for name in MATRIX_ROBOTS if name not in ANGLE_ONLY]

BOUNDS = {16: (0.02, 0.05), 12: (0.05, 0.10)}
"""Encoder bits -> (max |e| over 6-10 s [rad], torque RMS above 10 Hz over each joint's effort [-])."""


KNOWN_FAILURES = {
    ("z1", "smc", 16): "torque RMS above 10 Hz 5.3 % of effort: the 30 % loss of effectiveness on joint 2 from 5 s "
                       "doubles the noise, which the per-joint prediction does not see",
    ("xarm7", "ntsmc", 12): "max |e| 6.1e-2 rad: the bandwidth that keeps a 12-bit encoder's noise within 10 % is "
                            "too low for the terminal law to track",
    ("xarm7", "antsmc", 12): "max |e| 0.108 rad (as above)",
    ("z1", "antsmc", 12): "max |e| 7.3e-2 rad (as above)",
}
"""Cases where the sensor-aware design misses its bounds today (docs/sensing.md, "Limits"): pinned, strict."""


def cases() -> list:
    """Every (robot, law, bits), the known failures marked."""
    return [pytest.param(r, c, b, marks=[pytest.mark.xfail(reason=KNOWN_FAILURES[(r, c, b)], strict=True)]
                         if (r, c, b) in KNOWN_FAILURES else [])
            for r in SENSED_ROBOTS for c in MATRIX_CONTROLLERS for b in sorted(BOUNDS, reverse=True)]


@pytest.mark.slow
@pytest.mark.parametrize(("robot_name", "controller", "bits"), cases())
def test_designed_for_the_encoder(robot_name: str, controller: str, bits: int) -> None:
    error_bound, share_bound = BOUNDS[bits]
    outcome, design = sensed_case(robot_name, controller, bits, share_bound)
    assert outcome.status == "completed", (outcome.status, design.bandwidth_scale, design.velocity)
    share = metrics.torque_high_frequency_effort_share(outcome.result, 6.0, DURATION)
    assert float(np.max(outcome.max_error)) <= error_bound, (outcome.max_error, design.bandwidth_scale)
    limited = np.isfinite(share)  # a joint without an effort limit has no budget
    assert np.all(share[limited] <= share_bound), (share, design.predicted_share)


@pytest.mark.parametrize("robot_name", ANGLE_ONLY)
def test_arms_with_continuous_joints_are_refused_the_encoder(robot_name: str) -> None:
    assert load_matrix_robot(robot_name).has_continuous_joints
    with pytest.raises(SettingsError, match="continuous joints"):
        sensed_case(robot_name, "smc", 16, 0.05)
