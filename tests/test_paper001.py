"""Paper 001 (Han, Tran & Tran 2021): SMC, ASMC, the Nussbaum-ASMC and our unknown-direction laws, in numbers.

Every run is simulated at most once per module (the ``run`` fixture). The paper's claims are judged in
tests/test_claims.py (pinsmc.studies.claims), whose tracking threshold ``TRACKS`` the assertions here share.
The measured values (pinocchio 4.1, numpy 2.4, RK4 plant, zero-order hold at 1 kHz unless said otherwise)
are recorded next to each assertion; the assertions pin what was observed, so a change of behaviour fails a
test. Sections below: 5. B = I; 6. miswired actuators; 7. the sign of the torque a miswired actuator receives.
"""

from __future__ import annotations

import numpy as np
import pytest

import pinsmc
from closed_form import three_link_coriolis, three_link_gravity, three_link_mass
from pinsmc import metrics
from pinsmc.controllers.base import ControlInput
from pinsmc.controllers.registry import available, make
from pinsmc.errors import InvalidParameterError, ShapeError
from pinsmc.studies import paper001 as P
from pinsmc.studies.claims import TRACKS
from pinsmc.studies.wiring_matrix import outcome

SECOND_HALF = (5.0, 10.0)
SMC_ETA = np.array([30.0, 15.0, 15.0])  # Table 2: 15 diag(2, 1, 1)
UR5_HEALTHY = (1.0,) * 6


@pytest.fixture(scope="module")
def run():
    """``run(label, wiring, ur5=False, **kwargs)``: a paper-001 (or UR5) result, simulated once per module.

    ``kwargs`` are controller overrides, plus ``mode``, ``dt``, ``duration`` for :func:`P.paper001_case`;
    continuous runs are logged every millisecond.
    """
    cache: dict[tuple, pinsmc.SimulationResult] = {}

    def get(label: str, wiring: object = "healthy", ur5: bool = False, **kwargs: object) -> pinsmc.SimulationResult:
        key = (label, wiring if isinstance(wiring, str) else tuple(wiring), ur5, tuple(sorted(kwargs.items())))
        if key not in cache:
            if ur5:
                cache[key] = P.ur5_case(label, wiring, **kwargs).run()  # type: ignore[arg-type]
            else:
                case = P.paper001_case(label, wiring, **kwargs)  # type: ignore[arg-type]
                every = max(1, round(P.SAMPLING_PERIOD / case.dt))
                cache[key] = case.run(log_every=every)
        return cache[key]

    return get


def second_half_rms(result: pinsmc.SimulationResult) -> np.ndarray:
    return metrics.rms_error(result, *SECOND_HALF)


def correlation(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.corrcoef(a, b)[0, 1])


# ------------------------------------------------------------------------------------------- the law
def test_the_controllers_are_registered() -> None:
    assert {"han_smc", "han_asmc", "nussbaum_asmc", "han_direction_asmc"} <= set(available())


def test_smc_law_applies_coriolis_to_the_reference_vector() -> None:
    """u = M (q_d'' - lam e') + C(q, q') (q_d' - lam e) + G - k s - eta sign(s), against the closed form."""
    arm = P.robot()
    smc = make("han_smc", arm, lam=10.0, k=3.0, eta=(30.0, 15.0, 15.0))
    rng = np.random.default_rng(7)
    for _ in range(5):
        q, v, q_ref, v_ref, a_ref = (rng.uniform(-1.5, 1.5, 3) for _ in range(5))
        tau = smc.compute(ControlInput(0.0, q, v, q_ref, v_ref, a_ref), smc.initial_state()).tau
        e, de = q - q_ref, v - v_ref
        s = de + 10.0 * e
        C = three_link_coriolis(q, v)
        common = three_link_mass(q) @ (a_ref - 10.0 * de) + three_link_gravity(q) - 3.0 * s - SMC_ETA * np.sign(s)
        np.testing.assert_allclose(tau, common + C @ (v_ref - 10.0 * e), atol=1e-9)
        # C q' in place of C (q_d' - lam e) would be a different law (it differs by C s):
        assert np.abs(tau - (common + C @ v)).max() > 1e-3


def test_nussbaum_function_and_paper_mode_start() -> None:
    from pinsmc.controllers.nussbaum import nussbaum

    np.testing.assert_allclose(nussbaum(np.array([0.0, 1.0, 2.0, -2.0])),
                               [1.0, 0.0, -np.exp(4.0), -np.exp(4.0)], atol=1e-12)
    ctrl = P.make_controller("nussbaum_asmc")
    assert ctrl.state_layout() == {"eta_hat": 3, "zeta": 3}
    np.testing.assert_array_equal(ctrl.initial_state(), np.zeros(6))  # eta_hat(0) = 0, zeta(0) = 0: N = +1


@pytest.mark.slow
@pytest.mark.parametrize("wiring", ["joint1", "all"])
def test_direction_estimator_runs_in_continuous_mode(wiring: str) -> None:
    """The estimator's update is the jump map at each step's end (1 kHz RK4, the law inside every stage).

    Measured: direction right from 0.03 s; RMS over 5-10 s (0.40, 0.23, 1.6)e-3 rad (actuator 1 reversed),
    (0.11, 0.69, 3.5)e-3 rad (all three)."""
    result = P.paper001_case("direction_asmc", wiring, mode="continuous", dt=1e-3).run()
    assert result.success
    assert np.all(metrics.rms_error(result, 5.0, 10.0) <= 0.01)
    case = outcome(result, P.WIRING_CASES[wiring])
    assert case.direction_right_after is not None and case.direction_right_after <= 0.06


@pytest.mark.parametrize(("name", "params", "error", "match"), [
    ("han_smc", {"lam": -1.0}, InvalidParameterError, r"lam: expected positive values"),
    ("han_smc", {"k": 0.0}, InvalidParameterError, r"k: expected positive values"),
    ("han_smc", {"eta": [1.0, 2.0]}, ShapeError, r"eta: expected shape \(3,\)"),
    ("han_smc", {"known_direction": [1.0, 0.0, 1.0]}, InvalidParameterError, r"known_direction: expected non-zero"),
    ("han_smc", {"lambda_": 10.0}, InvalidParameterError, r"unknown parameter\(s\) \['lambda_'\]"),
    ("han_smc", {"boundary_layer": -0.1}, InvalidParameterError, r"boundary_layer: expected a finite non-negative"),
    ("han_asmc", {"eps1": 0.0}, InvalidParameterError, r"eps1: expected a finite positive number"),
    ("han_asmc", {"kappa1": [0.01, 0.02]}, ShapeError, r"kappa1: expected shape \(3,\)"),
    ("han_asmc", {"kappa2": -5e-4}, InvalidParameterError, r"kappa2: expected positive values"),
    ("han_asmc", {"eta_hat0": -1.0}, InvalidParameterError, r"eta_hat0: expected non-negative values"),
    ("han_asmc", {"band_rule": "leak"}, InvalidParameterError, r"band_rule: expected one of \['decrease', 'freeze'\]"),
    ("han_asmc", {"mu": -1.0}, InvalidParameterError, r"mu: expected a finite non-negative"),
    ("han_asmc", {"band_factor": 0.0}, InvalidParameterError, r"band_factor: expected a finite positive"),
    ("nussbaum_asmc", {"mode": "robust"}, InvalidParameterError, r"unknown parameter\(s\) \['mode'\]"),
    ("nussbaum_asmc", {"zeta_gain": 0.0}, InvalidParameterError, r"zeta_gain: expected positive values"),
    ("nussbaum_asmc", {"zeta0": [0.0, 0.0]}, ShapeError, r"zeta0: expected shape \(3,\)"),
    ("han_direction_asmc", {"forgetting": 1.0}, InvalidParameterError,
     r"forgetting: expected a factor in \(0, 1\)"),
    ("han_direction_asmc", {"threshold": 0.0}, InvalidParameterError,
     r"threshold: expected a finite positive"),
    ("han_direction_asmc", {"direction0": [1.0, 0.5, 1.0]}, InvalidParameterError,
     r"direction0: expected \+1 or -1"),
    ("han_direction_asmc", {"direction0": [1.0, 1.0]}, ShapeError, r"direction0: expected shape \(3,\)"),
    ("han_direction_asmc", {"integral_gain": 1.0}, InvalidParameterError,
     r"unknown parameter\(s\) \['integral_gain'\]"),
])
def test_parameter_validation(name: str, params: dict, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        make(name, P.robot(), **params)


def test_scalar_parameters_broadcast_per_joint() -> None:
    ctrl = make("han_asmc", P.robot(), lam=5.0, kappa1=0.02, eta_hat0=1.0)
    assert ctrl.lam.shape == ctrl.kappa1.shape == ctrl.eta_hat0.shape == (3,)
    np.testing.assert_array_equal(ctrl.initial_state(), [1.0, 1.0, 1.0])


def test_smooth_sign_option() -> None:
    smc = make("han_smc", P.robot(), boundary_layer=0.1)
    np.testing.assert_allclose(smc.switch(np.array([0.05, -1.0, 0.0])), np.tanh([0.5, -10.0, 0.0]))
    literal = make("han_smc", P.robot())
    np.testing.assert_array_equal(literal.switch(np.array([0.05, -1.0, 0.0])), [1.0, -1.0, 0.0])


def test_adaptation_law_outside_and_inside_the_band() -> None:
    """eq. 13: up at kappa1/kappa2 |s| when ||s||_inf >= eps1; inside, "decrease" (floored at mu) or "freeze"."""
    arm, q = P.robot(), np.zeros(3)
    rate = np.array([50.0, 50.0, 20.0])  # Table 2: kappa1 / kappa2
    decrease = P.make_controller("asmc", arm, mu=0.5)
    s_out, s_in, eta = np.array([2e-3, -1e-4, 0.0]), np.array([5e-4, -2e-4, 1e-4]), np.array([1.0, 0.4, 2.0])
    np.testing.assert_allclose(decrease.gain_rate(q, s_out, eta), rate * np.abs(s_out))
    np.testing.assert_allclose(decrease.gain_rate(q, s_in, eta), [-50 * 5e-4, 0.0, -20 * 1e-4])  # 0.4 <= mu
    np.testing.assert_allclose(decrease.floor_gain(eta, eta - 0.6), [0.5, 0.4, 1.4])  # stops at mu = 0.5
    freeze = P.make_controller("asmc", arm, band_rule="freeze")
    np.testing.assert_array_equal(freeze.gain_rate(q, s_in, eta), 0.0)
    # the sampling-aware band: eps_i = max(eps1, T (|M^-1| eta_hat)_i) contains s_out at these gains
    banded = P.make_controller("asmc", arm, band_period=1e-3)
    np.testing.assert_allclose(banded.gain_rate(q, s_out, np.full(3, 5.0)), -rate * np.abs(s_out))


# ------------------------------------------------------------------------------ 5. B = I, 1 kHz, 10 s
@pytest.mark.parametrize("label", ["smc", "asmc"])
def test_smc_and_asmc_track_with_correct_wiring(run, label: str) -> None:
    result = run(label)
    assert result.success
    # smc: (1.56, 2.61, 7.69)e-3 rad; asmc: (0.62, 0.84, 1.08)e-3 rad
    assert np.all(second_half_rms(result) <= TRACKS)


def test_asmc_gain_stays_below_the_smc_gain(run) -> None:
    eta_hat = run("asmc").signals["eta_hat"]
    assert np.all(eta_hat.max(axis=0) < SMC_ETA)  # max over 10 s = final value
    np.testing.assert_allclose(eta_hat[-1], [6.40, 8.26, 4.61], rtol=0.01)  # docs/paper001.md: ~(6.4, 8.3, 4.6)
    # ... but it is still rising at 10 s: (4.48, 3.46, 2.16) N m at t = 5 s.
    assert np.all(eta_hat[-1] > eta_hat[5000] + 1.0)


def test_reproduces_the_numbers_of_equations_md(run) -> None:
    """docs/paper001.md, "Numerical findings": SMC and ASMC second-half RMS and total variation."""
    smc, asmc = run("smc"), run("asmc")
    np.testing.assert_allclose(second_half_rms(smc), [1.6e-3, 2.6e-3, 7.7e-3], rtol=0.05)
    np.testing.assert_allclose(second_half_rms(asmc), [0.6e-3, 0.8e-3, 1.1e-3], rtol=0.08)
    np.testing.assert_allclose(metrics.torque_total_variation(smc, *SECOND_HALF), [2.8e5, 1.4e5, 1.5e5],
                               rtol=0.05)
    np.testing.assert_allclose(metrics.torque_total_variation(asmc, *SECOND_HALF), [3.1e4, 4.4e4, 2.2e4],
                               rtol=0.03)


@pytest.mark.slow
def test_literal_asmc_gain_runs_away_after_the_paper_horizon(run) -> None:
    """Beyond 10 s the fixed 1e-3 band never contains the sampled chattering: the gain feeds itself."""
    literal = run("asmc", duration=30.0)
    eta_30 = literal.signals["eta_hat"][-1]  # (115, 332, 176) N m; (21, 52, 27) at 20 s
    assert literal.success and np.all(eta_30 > 100.0)
    banded = run("asmc", duration=30.0, band_period=P.SAMPLING_PERIOD)  # our sampling-aware band
    assert np.all(banded.signals["eta_hat"].max(axis=0) < 4.0)  # max (3.90, 2.09, 1.25) N m
    assert np.all(metrics.rms_error(banded, 20.0, 30.0) <= TRACKS)  # (0.2, 1.2, 1.5)e-3 rad


def test_nussbaum_paper_mode_diverges_at_1khz_with_correct_wiring(run) -> None:
    result = run("nussbaum_asmc")
    assert not result.success
    assert result.diverged_at == pytest.approx(0.429, abs=1e-3)  # diverged at 0.429 s
    zeta = result.signals["zeta"]
    first_out = result.t[np.argmax(np.abs(zeta).max(axis=1) > 1.0)]  # 0.418 s: zeta leaves [-1, 1] ...
    assert 0.40 <= first_out <= 0.43
    early = result.t <= 0.4  # ... after tracking well: max |e| (4.4, 6.4, 25.8)e-3 rad until 0.4 s
    assert np.abs(result.error[early]).max() <= 0.03


@pytest.mark.slow
@pytest.mark.parametrize("dt", [1e-4, 5e-5])
def test_nussbaum_paper_mode_diverges_in_continuous_mode_too(run, dt: float) -> None:
    """Evaluated inside every RK4 stage (a Simulink-like continuous model): the same blow-up, whatever the step."""
    result = run("nussbaum_asmc", mode="continuous", dt=dt, duration=0.5)
    assert not result.success
    assert result.diverged_at == pytest.approx(0.4221, abs=1e-3)  # 0.42210 s at 1e-4, 0.42205 s at 5e-5
    # the cause: eta_hat(0) = 0 leaves the Coulomb friction of joint 3 uncompensated, s_3 ~ -0.15 rad/s,
    # zeta_3' = s_3 u0_3 < 0 lowers N_3 below 1, which lowers the torque: a positive feedback.


@pytest.mark.parametrize("dt", [1e-4, 5e-5])
def test_nussbaum_paper_mode_continuous_diverges_with_actuator_1_reversed(run, dt: float) -> None:
    result = run("nussbaum_asmc", "joint1", mode="continuous", dt=dt, duration=0.5)
    assert not result.success and result.diverged_at == pytest.approx(0.0899, abs=1e-3)  # 0.0899 s at both


@pytest.fixture
def small_gain(make_run) -> dict[str, pinsmc.SimulationResult]:
    """``run("nussbaum_asmc", wiring, mode="continuous", dt=1e-4, zeta_gain=0.01)`` by wiring case: the same runs,
    measured once by the report of ``make run`` (conftest's ``make_run``; wiring_matrix.nussbaum_small_gain_runs)."""
    results = make_run.outcome.measured["nussbaum_small_gain"]
    for wiring, result in results.items():
        case = P.paper001_case("nussbaum_asmc", wiring, mode="continuous", dt=1e-4, zeta_gain=0.01)
        assert result.metadata["controller_parameters"] == case.controller.parameters()
        assert [result.metadata[k] for k in ("mode", "dt", "duration", "log_every")] == [
            "continuous", 1e-4, case.duration, round(P.SAMPLING_PERIOD / case.dt)]
    return results


@pytest.mark.slow
@pytest.mark.parametrize("wiring", ["healthy", "joint1"])
def test_nussbaum_with_a_small_zeta_gain_tracks_with_none_or_one_reversed(small_gain, wiring: str) -> None:
    """zeta_gain = 0.01 [C], continuous at 1e-4 s, Table 2's gains: tracks; N < 0 on exactly the reversed joint."""
    result = small_gain[wiring]
    assert result.success
    # RMS over 5-10 s: healthy (0.01, 0.02, 0.13)e-3 rad, joint1 (0.92, 0.34, 0.46)e-3 rad
    assert np.all(second_half_rms(result) <= TRACKS)
    # final N: healthy (0.999, 1.0, 1.0); joint1 (-3.67, 0.90, 1.00)
    np.testing.assert_array_equal(np.sign(result.signals["N"][-1]), P.WIRING_CASES[wiring])
    np.testing.assert_array_equal(result.signals["direction"][-1], P.WIRING_CASES[wiring])


@pytest.mark.slow
@pytest.mark.parametrize(("wiring", "diverged_at"), [("joints12", 0.2867), ("all", 2.0357)])
def test_nussbaum_with_a_small_zeta_gain_diverges_with_two_or_three_reversed(small_gain, wiring: str,
                                                                               diverged_at: float) -> None:
    """The measured outcome with zeta_gain = 0.01, continuous at 1e-4 s: it diverges (reported as is)."""
    result = small_gain[wiring]
    assert not result.success and result.diverged_at == pytest.approx(diverged_at, abs=0.01)


@pytest.mark.slow
def test_nussbaum_paper_law_with_a_positive_initial_gain_tracks_in_continuous_mode_only(run) -> None:
    """eta_hat(0) = (6, 8, 5) N m [C] (about the ASMC's settled gain): continuous tracks, sampled diverges."""
    eta0 = (6.0, 8.0, 5.0)
    continuous = run("nussbaum_asmc", mode="continuous", dt=2e-5, duration=1.0, eta_hat0=eta0)
    assert continuous.success
    assert np.abs(continuous.error).max() <= 1e-4  # max |e| (1.5, 0.6, 2.6)e-5 rad over 1 s
    np.testing.assert_allclose(continuous.signals["N"][-1], 1.0, atol=1e-3)  # N = 0.99997
    sampled = run("nussbaum_asmc", eta_hat0=eta0)
    assert not sampled.success and 0.55 <= sampled.diverged_at <= 0.70  # diverged at 0.628 s


# ---------------------------------------------------------------------------- 6. miswired actuators
@pytest.mark.slow
@pytest.mark.parametrize("wiring", P.MISWIRED_CASES)
def test_direction_estimator_tracks_miswired_three_link(run, wiring: str) -> None:
    result = run("direction_asmc", wiring)
    direction = np.array(P.WIRING_CASES[wiring])
    assert result.success
    # second-half RMS: joint1 (0.6, 1.5, 3.2)e-3, joints12 (0.35, 0.7, 2.0)e-3, all (0.4, 1.1, 3.0)e-3 rad
    assert np.all(second_half_rms(result) <= TRACKS)
    estimate = result.signals["direction"]
    np.testing.assert_array_equal(estimate[-1], direction)  # -1 on exactly the miswired joints
    assert np.all(estimate[result.t >= 0.04] == direction)  # found by 30 ms (hold 10 ms), never changed after
    assert np.all(estimate[:, direction > 0] == 1.0)  # a healthy joint never flipped


@pytest.mark.slow
def test_direction_estimator_keeps_the_healthy_direction(run) -> None:
    result = run("direction_asmc")
    assert np.all(result.signals["direction"] == 1.0)
    assert np.all(second_half_rms(result) <= TRACKS)  # (0.2, 0.4, 2.1)e-3 rad


@pytest.mark.slow
@pytest.mark.parametrize("wiring", P.MISWIRED_CASES)
def test_direction_estimator_tracks_miswired_with_disturbance(run, wiring: str) -> None:
    """The stress case d = [1.0, 0.5, 0.5] sin 2t N m [C] on top of the friction."""
    result = run("direction_asmc", wiring, disturbance=True)
    assert np.all(second_half_rms(result) <= TRACKS)
    np.testing.assert_array_equal(result.signals["direction"][-1], P.WIRING_CASES[wiring])


@pytest.mark.slow
def test_direction_estimator_tracks_miswired_ur5(run) -> None:
    """UR5, joints 1 and 3 reversed; gains P.UR5_CONTROLLERS (Table 2's, scalar kappa1 = 1e-2, band T)."""
    result = run("direction_asmc", P.UR5_MISWIRED, ur5=True)
    assert result.success
    assert np.all(second_half_rms(result) <= TRACKS)  # (0.15, 0.3, 0.4, 0.45, 0.16, 0.7)e-3 rad
    estimate = result.signals["direction"]
    np.testing.assert_array_equal(estimate[-1], P.UR5_MISWIRED)
    # the shoulder lift (healthy) flips and back within 41 ms while the elbow's reversal shakes the arm;
    # from then on the estimate holds (flips per joint: 1, 2, 1, 0, 0, 0):
    assert np.all(estimate[result.t >= 1.0] == P.UR5_MISWIRED)


@pytest.mark.slow
def test_direction_estimator_keeps_the_healthy_ur5_direction(run) -> None:
    result = run("direction_asmc", UR5_HEALTHY, ur5=True)
    assert np.all(second_half_rms(result) <= TRACKS)
    assert np.all(result.signals["direction"] == 1.0)  # never a flip


@pytest.mark.slow
def test_direction_estimator_without_the_band_runs_its_gain_away_and_loses_the_arm_by_40_s(run) -> None:
    """Table 2's gains with the paper's fixed band: fine over the paper's 10 s, then the ASMC gain runaway.

    The gain grows without bound ((28, 51, 24) N m at 10 s, (3034, 8936, 4610) N m at 40 s) and its chattering
    loses the arm (0.88 rad off, 16 rad/s by 40 s); nothing blows up, so the run completes: only a quantity past
    its own limit is a divergence (docs/simulation.md).
    """
    result = run("direction_asmc", "all", duration=40.0, band_period=0.0)
    assert result.status == "completed"
    assert np.all(second_half_rms(result) <= 0.011)  # (3.0, 5.1, 8.2)e-3 rad
    eta_hat = result.signals["eta_hat"]
    assert np.all(eta_hat[-1] >= 100.0 * eta_hat[np.searchsorted(result.t, 10.0)])
    assert metrics.max_error(result, 35.0, 40.0).max() > 0.5  # (0.33, 0.88, 0.47) rad


@pytest.mark.slow
@pytest.mark.parametrize("friction_scale", [1.5, 2.0])
def test_direction_estimator_never_flips_a_healthy_joint_with_more_friction(friction_scale: float) -> None:
    """The former estimator flipped joint 3 of the healthy arm 18 times at friction x1.5; this one never."""
    from pinsmc.plant import Friction, Plant

    for wiring in ("healthy", "joint1"):
        case = P.paper001_case("direction_asmc", wiring)
        effects = [Friction(viscous=friction_scale * e.viscous, coulomb=friction_scale * e.coulomb)
                   if isinstance(e, Friction) else e for e in case.plant.effects]
        result = pinsmc.simulate(Plant(case.plant.robot, effects), case.controller, case.reference, case.settings,
                                 **case.initial)
        truth = np.array(P.WIRING_CASES[wiring])
        estimate = result.signals["direction"]
        assert np.all(estimate[:, truth > 0] == 1.0)  # no healthy joint ever flips
        assert np.all(estimate[result.t >= 0.04] == truth)  # the reversed joint is found by 29 ms
        assert np.all(second_half_rms(result) <= TRACKS)  # x1.5: healthy (0.3, 0.6, 3.2)e-3, joint1 (., ., 4.2)e-3


@pytest.mark.parametrize(("wiring", "diverged_at"), [("joint1", 0.646), ("joints12", 0.543), ("all", 0.606)])
def test_plain_asmc_loses_tracking_when_miswired(run, wiring: str, diverged_at: float) -> None:
    result = run("asmc", wiring)
    assert not result.success
    assert result.diverged_at == pytest.approx(diverged_at, abs=0.05)
    assert metrics.max_error(result, allow_diverged=True).max() > 1.0  # 41, 44, 224 rad before the blow-up


def test_plain_asmc_loses_tracking_on_the_miswired_ur5(run) -> None:
    result = run("asmc", P.UR5_MISWIRED, ur5=True)
    assert not result.success and result.diverged_at == pytest.approx(0.361, abs=0.05)
    assert metrics.max_error(result, allow_diverged=True).max() > 1.0  # 88 rad on the elbow


@pytest.mark.parametrize(("wiring", "diverged_at"), [("joint1", 0.027), ("joints12", 0.041), ("all", 0.044)])
def test_nussbaum_paper_mode_diverges_when_miswired_at_1khz(run, wiring: str, diverged_at: float) -> None:
    result = run("nussbaum_asmc", wiring)
    assert not result.success and result.diverged_at == pytest.approx(diverged_at, abs=0.01)


@pytest.mark.parametrize(("wiring", "diverged_at"), [(UR5_HEALTHY, 1.432), (P.UR5_MISWIRED, 1.594)])
def test_nussbaum_paper_mode_diverges_on_the_ur5(run, wiring: tuple, diverged_at: float) -> None:
    result = run("nussbaum_asmc", wiring, ur5=True)
    assert not result.success and result.diverged_at == pytest.approx(diverged_at, abs=0.1)


@pytest.mark.slow
def test_nussbaum_paper_mode_continuous_survives_all_three_miswired(run) -> None:
    """The one case the literal law handles (dt = 2e-5 s): N turns negative on every joint."""
    result = run("nussbaum_asmc", "all", mode="continuous", dt=2e-5, duration=1.0)
    assert result.success
    assert np.all(result.signals["N"][-1] < 0.0)  # N = (-1.04, -0.98, -4.92), zeta = (-1.17, -1.16, -1.43)
    rms = metrics.rms_error(result, 0.5, 1.0)  # (0.07, 0.68, 18.5)e-3 rad: joint 3 still settling
    assert np.all(rms[:2] <= 1e-3) and 0.01 <= rms[2] <= 0.03
    # (a 10 s run, 52 s of wall time, kept tracking: max |e| <= 0.0114 rad per second from 1 s on)


# ------------------------------------------------------- 7. the torque a miswired actuator receives
@pytest.mark.slow
@pytest.mark.parametrize("wiring", P.MISWIRED_CASES)
def test_miswired_actuator_receives_the_opposite_torque(run, wiring: str) -> None:
    healthy, miswired = run("direction_asmc"), run("direction_asmc", wiring)
    window = healthy.window(*SECOND_HALF)
    for j, b in enumerate(P.WIRING_CASES[wiring]):
        cmd = correlation(healthy.tau_cmd[window, j], miswired.tau_cmd[window, j])
        applied = correlation(healthy.tau_applied[window, j], miswired.tau_applied[window, j])
        # miswired joints: cmd -0.79 .. -0.98; healthy joints: cmd 0.82 .. 0.96; applied = |cmd| (the sliding
        # terms chatter differently after the ~30 ms in which the direction is found)
        assert (cmd < -0.75) if b < 0 else (cmd > 0.8)
        assert applied > 0.75
        mean_healthy, mean_miswired = healthy.tau_cmd[window, j].mean(), miswired.tau_cmd[window, j].mean()
        assert mean_miswired == pytest.approx(b * mean_healthy, rel=0.01)  # (72.80, 27.65, 5.38) N m


@pytest.mark.slow
def test_miswired_ur5_actuators_receive_the_opposite_torque(run) -> None:
    healthy, miswired = run("direction_asmc", UR5_HEALTHY, ur5=True), run("direction_asmc", P.UR5_MISWIRED,
                                                                          ur5=True)
    window = healthy.window(*SECOND_HALF)
    for j in (0, 2):  # joints 1 and 3
        cmd = correlation(healthy.tau_cmd[window, j], miswired.tau_cmd[window, j])  # -0.346 on joint 1
        applied = correlation(healthy.tau_applied[window, j], miswired.tau_applied[window, j])
        assert cmd < -0.3 and applied > 0.3
        mean_healthy, mean_miswired = healthy.tau_cmd[window, j].mean(), miswired.tau_cmd[window, j].mean()
        assert np.sign(mean_miswired) == -np.sign(mean_healthy)  # 0.259 vs -0.261, -13.82 vs 13.82 N m


@pytest.mark.slow
def test_direction_estimator_with_correct_wiring_is_the_banded_asmc(run) -> None:
    """B = I: the paper-form direction_asmc never flips, so it applies exactly the banded ASMC's torque."""
    estimator, banded = run("direction_asmc"), run("asmc_banded")
    np.testing.assert_array_equal(estimator.tau_cmd, banded.tau_cmd)
    np.testing.assert_array_equal(estimator.signals["eta_hat"], banded.signals["eta_hat"])
