"""A diverging simulation returns status "diverged" with the time and the last finite state."""

from __future__ import annotations

import numpy as np
import pytest

import pinsmc
from conftest import load
from pinsmc import metrics
from pinsmc.errors import SimulationDivergedError
from pinsmc.references import Sinusoid


@pytest.fixture(scope="module")
def diverged():
    robot = load("two_link")
    # A stiff PD sampled far too slowly: the discrete loop is unstable and the state grows geometrically.
    ctrl = pinsmc.controllers.make("computed_torque", robot, kp=1e5, kd=1e3)
    reference = Sinusoid(amplitude=0.5, frequency=1.0, size=2)
    return pinsmc.simulate(pinsmc.Plant(robot), ctrl, reference, duration=5.0, dt=1e-3, period=2e-2,
                           q0=[0.1, 0.0])


def test_status_time_and_last_finite_state(diverged):
    assert diverged.status == "diverged" and not diverged.success
    assert diverged.diverged_at is not None and 0.0 < diverged.diverged_at < 5.0
    assert "diverged" in diverged.message and f"{diverged.diverged_at:.6g}" in diverged.message
    q_last, v_last = diverged.last_finite_state
    np.testing.assert_array_equal(q_last, diverged.q[-1])
    np.testing.assert_array_equal(v_last, diverged.v[-1])
    assert diverged.t[-1] < diverged.diverged_at


def test_no_nan_is_handed_on(diverged):
    for name in ("t", "q", "v", "q_ref", "error", "tau_cmd", "tau_applied", "tau_joint"):
        assert np.all(np.isfinite(getattr(diverged, name))), name


def test_metrics_refuse_a_window_past_the_blow_up(diverged):
    with pytest.raises(SimulationDivergedError, match="allow_diverged=True"):
        metrics.rms_error(diverged, 0.0, 5.0)
    assert np.all(np.isfinite(metrics.rms_error(diverged, 0.0, 5.0, allow_diverged=True)))
    with pytest.raises(SimulationDivergedError):
        diverged.raise_if_diverged()


def test_diverged_result_round_trips(diverged, tmp_path):
    loaded = pinsmc.SimulationResult.load(diverged.save(tmp_path / "d.npz"))
    assert loaded.status == "diverged" and loaded.diverged_at == diverged.diverged_at
    np.testing.assert_array_equal(loaded.last_finite_state[0], diverged.last_finite_state[0])


# ------------------------------------------------------------------------------ each quantity in its own unit
class LargeSums(pinsmc.controllers.Controller):
    """A PD law with a bookkeeping sum that starts at 1e10 and grows at 1e12 per second (or turns NaN).

    ``limit``: the limit the sum's part declares (None: the default ``STATE_LIMIT``).
    """

    name = "large_sums_test"

    def __init__(self, robot, limit: float | None = 1e20, nan_at: float | None = None) -> None:
        super().__init__(robot)
        layout = pinsmc.controllers.StateLayout(sums=1)
        self.layout = layout if limit is None else layout.with_limits(sums=limit)
        self.limit, self.nan_at = limit, nan_at

    def initial_state(self) -> np.ndarray:
        return np.array([1e10])

    def compute(self, x, z, log=False):
        e, de = self.tracking_error(x)
        tau = self.robot.inverse_dynamics(x.q, x.v, x.a_ref - 100.0 * e - 20.0 * de)
        rate = np.array([np.nan if self.nan_at is not None and x.t >= self.nan_at else 1e12])
        return pinsmc.controllers.ControlOutput(tau, rate, {})


def _large_sums_run(controller_options: dict, mode: str = "sampled", **options) -> pinsmc.SimulationResult:
    robot = load("two_link")
    reference = Sinusoid(amplitude=0.2, frequency=1.0, size=2)
    return pinsmc.simulate(pinsmc.Plant(robot), LargeSums(robot, **controller_options), reference, duration=0.1,
                           dt=1e-3, mode=mode, **options)


@pytest.mark.parametrize(("mode", "integrator"), [("sampled", None), ("continuous", None), ("continuous", "RK45")])
def test_large_controller_sums_on_a_bounded_arm_complete(mode, integrator):
    """The arm stays bounded while the law's sum passes 1e10 (to 1e11), inside the limit its part declares."""
    result = _large_sums_run({}, mode, integrator=integrator)
    assert result.status == "completed"
    assert result.controller_state[0] > 1e11 and np.abs(result.v).max() < 10.0


@pytest.mark.parametrize(("mode", "integrator"), [("sampled", None), ("continuous", None), ("continuous", "RK45")])
def test_a_state_part_past_its_own_limit_is_a_divergence(mode, integrator):
    """The same sum against the default limit (1e8) diverges at once, and a limit of 5e10 at about 0.04 s."""
    default = _large_sums_run({"limit": None}, mode, integrator=integrator)
    assert default.status == "diverged" and default.diverged_at == 0.0
    assert "'sums'" in default.message
    declared = _large_sums_run({"limit": 5e10}, mode, integrator=integrator)
    assert declared.status == "diverged" and declared.diverged_at == pytest.approx(0.04, abs=1.5e-3)


def test_a_controller_state_that_is_not_finite_is_a_divergence():
    result = _large_sums_run({"limit": np.inf, "nan_at": 0.05})
    assert result.status == "diverged" and 0.05 <= result.diverged_at <= 0.052


def test_the_direction_estimator_sums_of_a_heavy_arm_are_no_divergence():
    """A UR10 a thousand times heavier, no effort limits, 0.2 rad off: the least-squares sums reach 1.2e9.

    Judged in their own unit ((N m)^2 times the estimator's memory) they are no blow-up; the arm tracks. (The
    reaching phase closes the offset gently, so a lighter arm's sums stay far below 1e8.)
    """
    base = load("ur10")
    model = base.pin_model.copy()
    model.effortLimit[:] = 0.0  # read as "not given"
    heavy = base.with_pin_model(model, None).perturbed(mass_scale=1000.0)
    reference = Sinusoid(amplitude=0.2, frequency=0.25, size=heavy.nv)
    q0 = heavy.configuration_from_coordinates(reference.sample(0.0).position + 0.2)
    result = pinsmc.simulate(pinsmc.Plant(heavy.perturbed(mass_scale=1.2)),
                             pinsmc.controllers.make("direction_asmc", heavy), reference,
                             duration=0.3, dt=1e-3, q0=q0)
    assert result.status == "completed"
    assert np.abs(result.controller_state).max() > 1e8  # the sums (1.2e9 at 0.3 s)
    assert np.abs(result.v).max() < 5.0 and np.abs(result.error[-1]).max() < 0.2

