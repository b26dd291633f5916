"""Shared fixtures: the robots every property test runs on."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

import pinsmc

sys.path.insert(0, str(Path(__file__).parent))

PANDA_FINGERS = ["panda_finger_joint1", "panda_finger_joint2"]
ROBOT_NAMES = ["two_link", "three_link", "ur5", "panda", "double_pendulum_continuous"]
_CACHE: dict[str, pinsmc.RobotModel] = {}


def load(name: str) -> pinsmc.RobotModel:
    """Load (once per test process) one of the test robots; the Panda with its fingers locked."""
    if name not in _CACHE:
        _CACHE[name] = pinsmc.load_robot(name, lock_joints=PANDA_FINGERS if name == "panda" else ())
    return _CACHE[name]


@pytest.fixture(params=ROBOT_NAMES)
def any_robot(request: pytest.FixtureRequest) -> pinsmc.RobotModel:
    return load(request.param)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)
