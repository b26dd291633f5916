"""Reference trajectories: velocities and accelerations are the derivatives of the positions."""

from __future__ import annotations

import numpy as np
import pytest

from pinsmc.errors import ShapeError
from pinsmc.references import (
    ExponentialSum,
    MultiSine,
    PointToPoint,
    Sinusoid,
)
from pinsmc.studies.references import feng_benchmark, paper000_reference, paper001_reference

REFERENCES = {
    "sinusoid": Sinusoid(amplitude=[0.5, 0.2], frequency=[1.0, 3.0], phase=[0.0, 1.0], offset=[0.1, -0.2]),
    "multisine": MultiSine([[1.0, 0.5], [0.2, 0.1]], [0.5, 2.0], phases=[[0.0, 0.3], [1.0, 0.0]]),
    "point_to_point": PointToPoint([0.0, 1.0], [1.0, -1.0], duration=2.0, t0=0.5),
    "feng": feng_benchmark(),
    "paper000": paper000_reference(),
    "paper001": paper001_reference(),
}


@pytest.mark.parametrize("name", REFERENCES)
def test_derivatives_match_finite_differences(name):
    ref, h = REFERENCES[name], 1e-5
    for t in (0.3, 1.1, 2.2, 4.0):
        mid, up, down = ref.sample(t), ref.sample(t + h), ref.sample(t - h)
        np.testing.assert_allclose(mid.velocity, (up.position - down.position) / (2 * h), atol=1e-7)
        np.testing.assert_allclose(mid.acceleration, (up.velocity - down.velocity) / (2 * h), atol=1e-6)


@pytest.mark.parametrize("name", REFERENCES)
def test_grid_sampling_equals_pointwise_sampling(name):
    ref = REFERENCES[name]
    times = np.linspace(0.0, 5.0, 7)
    grid = ref.sample_grid(times)
    for i, t in enumerate(times):
        for part in range(3):
            np.testing.assert_allclose(grid[part][i], ref.sample(t)[part], atol=1e-14)


def test_paper_trajectories_known_values():
    feng = feng_benchmark().sample(0.0)
    np.testing.assert_allclose(feng.position, [1.25 - 1.4 + 0.35, 1.25 + 1.0 - 0.25])
    np.testing.assert_allclose(paper000_reference().sample(0.0).position, [0.0, 0.0])
    t = 1.7
    c = np.array([0.1, 0.2, 0.4, 0.8, 1.6, 3.2])
    a = np.array([1, 1, 0.01, 1, 0.01, 0.001])
    np.testing.assert_allclose(paper000_reference().sample(t).position, [a @ np.sin(c * t), -(a @ np.sin(c * t))])
    np.testing.assert_allclose(paper001_reference().sample(t).position, 0.5 * np.sin(t) * np.ones(3))


def test_point_to_point_is_rest_to_rest():
    ref = REFERENCES["point_to_point"]
    for t in (0.0, 0.5, 2.5, 3.0):
        s = ref.sample(t)
        np.testing.assert_allclose(s.velocity, 0.0, atol=1e-12)
        np.testing.assert_allclose(s.acceleration, 0.0, atol=1e-12)
    np.testing.assert_allclose(ref.sample(9.0).position, [1.0, -1.0])


def test_shapes_are_checked():
    with pytest.raises(ShapeError, match="disagree on the joint count"):
        Sinusoid(amplitude=[1.0, 2.0], offset=[0.0, 0.0, 0.0])
    with pytest.raises(ShapeError, match=r"coefficients: expected shape \(2, 2\)"):
        ExponentialSum([1.0, 1.0], [[1.0, 2.0, 3.0]], [1.0, 2.0])


@pytest.mark.parametrize("name", REFERENCES)
def test_a_sample_is_the_grid_at_that_time_to_the_last_bit(name):
    """``sample(t)`` (an error-controlled solver's every stage) and ``sample_grid`` (the fixed-step loops) agree
    exactly: a run's numbers do not depend on which the simulator asks for."""
    ref = REFERENCES[name]
    times = np.concatenate([np.linspace(0.0, 30.0, 301), np.random.default_rng(5).uniform(0.0, 30.0, 200)])
    grid = ref.sample_grid(times)
    for i, t in enumerate(times):
        sample = ref.sample(float(t))
        for got, expected in zip(sample, grid, strict=True):
            np.testing.assert_array_equal(got, expected[i], strict=True)
