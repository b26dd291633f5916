"""A posture to test a design around: the least gravity-loaded one that leaves room for a sinusoid."""

from __future__ import annotations

import numpy as np

from pinsmc.model import RobotModel

TEST_AMPLITUDE = 0.3
"""[rad]: the largest amplitude of a test sinusoid; also at most a sixth of the joint's range."""


def coordinate_limits(robot: RobotModel) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper limits per velocity coordinate [rad] (``-inf, inf``: continuous, or no range given)."""
    model = robot.pin_model
    q_lower, q_upper = robot.position_limits  # no range given in the URDF: unlimited
    lower, upper = np.full(robot.nv, -np.inf), np.full(robot.nv, np.inf)
    for joint in model.joints[1:]:
        if joint.nq == joint.nv:
            for k in range(joint.nv):
                lower[joint.idx_v + k] = q_lower[joint.idx_q + k]
                upper[joint.idx_v + k] = q_upper[joint.idx_q + k]
    return lower, upper


def sinusoid_amplitudes(robot: RobotModel) -> np.ndarray:
    """``min(0.3 rad, range / 6)`` per joint (0.3 rad for continuous joints)."""
    lower, upper = coordinate_limits(robot)
    return np.minimum(TEST_AMPLITUDE, (upper - lower) / 6.0)


def quiet_posture(robot: RobotModel, *, samples: int = 256, seed: int = 0) -> np.ndarray:
    """Joint coordinates [rad] of the least gravity-loaded posture with room for the test sinusoid.

    The rule: among the mid-range posture and ``samples`` seeded postures at least one amplitude
    (:func:`sinusoid_amplitudes`) inside every limit, the one with the smallest ``max_i |G_i(q)| / effort_i``
    over the joints with an effort limit; among equals (every posture, when no joint has a limit), the one
    with the smallest ``max_i |G_i(q)|`` [N m] over the joints without one.
    """
    lower, upper = coordinate_limits(robot)
    amplitude = sinusoid_amplitudes(robot)
    low = np.where(np.isfinite(lower), lower + amplitude, -np.pi)
    high = np.where(np.isfinite(upper), upper - amplitude, np.pi)
    rng = np.random.default_rng(seed)
    candidates = [0.5 * (low + high)] + [rng.uniform(low, high) for _ in range(samples)]
    loads = np.abs([robot.gravity(robot.configuration_from_coordinates(theta)) for theta in candidates])
    limited = np.isfinite(robot.effort_limit)
    share = (loads[:, limited] / robot.effort_limit[limited]).max(axis=1, initial=0.0)
    unlimited = loads[:, ~limited].max(axis=1, initial=0.0)
    return candidates[int(np.lexsort((unlimited, share))[0])]
