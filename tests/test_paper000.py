"""Paper 000 (ANTSMC vs NTSMC, Feng, Yu & Man 2002): the controllers' law and its runs, in numbers.

The paper's claims are judged in tests/test_claims.py (pinsmc.studies.claims). Measured values (pinocchio
4.1, numpy 2.4) are recorded next to each assertion; an independent plain-numpy reimplementation
(closed-form model, explicit Euler) agreed with them to about 1 %.
"""

from __future__ import annotations

import numpy as np
import pytest

import pinsmc
from closed_form import two_link_coriolis_times_v, two_link_gravity, two_link_mass
from pinsmc import metrics
from pinsmc.controllers.base import ControlInput
from pinsmc.controllers.feng_ntsmc import FengNTSMC
from pinsmc.controllers.mpe2021_antsmc import MPE2021ANTSMC
from pinsmc.controllers.registry import available, make
from pinsmc.controllers.surfaces import sig
from pinsmc.errors import InvalidParameterError, ShapeError
from pinsmc.studies import feng_case, nominal_robot, paper000_case
from pinsmc.studies.references import paper001_reference


def worst(values: np.ndarray) -> float:
    return float(np.max(values))


# ------------------------------------------------------------------------------------------ the law
def nominal_closed_form(q, v):
    """The closed form (docs/paper000.md) with the estimated masses (0.4, 1.2 kg): mass terms x 0.8, J exact."""
    rotor = np.diag([5.0, 5.0])
    return (0.8 * (two_link_mass(q) - rotor) + rotor, 0.8 * two_link_coriolis_times_v(q, v),
            0.8 * two_link_gravity(q))


def control_input(q, v, q_ref, v_ref, a_ref, t=0.3):
    return ControlInput(t, *(np.asarray(x, dtype=float) for x in (q, v, q_ref, v_ref, a_ref)))


X = control_input([0.5, -0.4], [0.2, -0.1], [0.45, -0.45], [0.1, 0.3], [0.0, 0.1])


def reference_law(x, bound, p=5, q=3, beta=1.0, delta=1e-5):
    """The NTSMC of docs/paper000.md (eqs. 5-8, the squared chattering form) written out with numpy, independently."""
    r = p / q
    e, de = x.q - x.q_ref, x.v - x.v_ref
    s = e + np.sign(de) * np.abs(de) ** r / beta
    m0, cv, g = nominal_closed_form(x.q, x.v)
    tau0 = m0 @ x.a_ref + cv + g - (q / p) * m0 @ (beta * np.sign(de) * np.abs(de) ** (2 - r))
    a = r / beta * np.diag(np.abs(de) ** (r - 1)) @ np.linalg.inv(m0)
    sta = s @ a
    rho = bound[0] + bound[1] * np.linalg.norm(x.q) + bound[2] * x.v @ x.v
    tau1 = -sta / (np.linalg.norm(sta) + delta) ** 2 * np.linalg.norm(s) * np.linalg.norm(a, 2) * rho
    return tau0 + tau1, s, np.linalg.norm(s) * np.linalg.norm(a, 2)


def test_ntsmc_matches_the_equations():
    ctrl = FengNTSMC(nominal_robot(), bound=(1.0, 2.0, 3.0))
    out = ctrl.compute(X, ctrl.initial_state(), log=True)
    tau, s, _ = reference_law(X, (1.0, 2.0, 3.0))
    np.testing.assert_allclose(out.tau, tau, rtol=1e-10)
    np.testing.assert_allclose(out.signals["s"], s, rtol=1e-12)
    assert out.state_derivative.shape == (0,)


def test_antsmc_matches_the_equations():
    ctrl = MPE2021ANTSMC(nominal_robot(), b_hat0=(0.1, 0.2, 0.3), gamma=(50.0, 40.0, 30.0))
    z = np.array([1.0, 2.0, 3.0])
    out = ctrl.compute(X, z, log=True)
    tau, _, s_a = reference_law(X, z)
    np.testing.assert_allclose(out.tau, tau, rtol=1e-10)
    phi = np.array([1.0, np.linalg.norm(X.q), X.v @ X.v])
    np.testing.assert_allclose(out.state_derivative, np.array([50.0, 40.0, 30.0]) * s_a * phi, rtol=1e-10)
    np.testing.assert_allclose(ctrl.update(X, z, out, 1e-3), z + 1e-3 * out.state_derivative)
    assert ctrl.state_layout() == {"b_hat": 3}
    np.testing.assert_array_equal(ctrl.initial_state(), [0.1, 0.2, 0.3])


@pytest.mark.parametrize("chattering_form", ["squared", "piecewise", "unit_vector"])
@pytest.mark.parametrize("de", [[0.0, 0.0], [0.0, 0.3], [-0.2, 0.0]])
def test_finite_where_a_loses_rank(chattering_form, de):
    """A = 0 (or rank-deficient) when some e'_i = 0: the chattering form turns 0/0 into a finite torque."""
    x = control_input([0.5, -0.4], np.array([0.1, 0.3]) + de, [0.45, -0.45], [0.1, 0.3], [0.0, 0.1])
    for ctrl in (FengNTSMC(nominal_robot(), chattering_form=chattering_form),
                 MPE2021ANTSMC(nominal_robot(), chattering_form=chattering_form)):
        out = ctrl.compute(x, ctrl.initial_state(), log=True)
        assert np.all(np.isfinite(out.tau)) and np.all(np.isfinite(out.state_derivative))
        if de == [0.0, 0.0]:  # on e' = 0 the robust part vanishes: tau = M0 q_d'' + C0 q' + G0
            m0, cv, g = nominal_closed_form(x.q, x.v)
            np.testing.assert_allclose(out.tau, m0 @ x.a_ref + cv + g, rtol=1e-10)


def test_signed_power_is_finite_at_zero():
    np.testing.assert_array_equal(sig(np.array([-8.0, 0.0, 8.0]), 1 / 3), [-2.0, 0.0, 2.0])
    assert np.all(np.isfinite(sig(np.zeros(3), 2 / 3)))


def test_registered_and_parameters_json_friendly():
    assert {"feng_ntsmc", "mpe2021_antsmc"} <= set(available())
    ctrl = make("mpe2021_antsmc", nominal_robot(), gamma=10.0, beta=[1.0, 2.0])
    params = ctrl.parameters()
    assert params["gamma"] == [10.0, 10.0, 10.0] and params["beta"] == [1.0, 2.0] and params["p_num"] == 5
    assert make("feng_ntsmc", nominal_robot()).parameters()["bound"] == [1.0, 2.0, 3.0]


# ------------------------------------------------------------------------------------------ validation
@pytest.mark.parametrize(("kwargs", "error", "match"), [
    ({"p_num": 4}, InvalidParameterError, r"^p_num: expected a positive odd integer, received 4$"),
    ({"q_den": 2}, InvalidParameterError, r"^q_den: expected a positive odd integer, received 2$"),
    ({"p_num": -5}, InvalidParameterError, r"^p_num: expected a positive odd integer, received -5$"),
    ({"p_num": 5.0}, InvalidParameterError, r"^p_num: expected a positive odd integer, received 5\.0$"),
    ({"p_num": True}, InvalidParameterError, r"^p_num: expected a positive odd integer, received True$"),
    ({"p_num": 7, "q_den": 3}, InvalidParameterError,
     r"^p_num, q_den: expected 1 < p_num / q_den < 2, received p_num=7, q_den=3"),
    ({"p_num": 3, "q_den": 3}, InvalidParameterError,
     r"^p_num, q_den: expected 1 < p_num / q_den < 2, received p_num=3, q_den=3"),
    ({"p_num": 3, "q_den": 5}, InvalidParameterError, r"p_num / q_den = 0\.6"),
    ({"beta": 0.0}, InvalidParameterError, r"^beta: expected positive values"),
    ({"beta": [1.0, 1.0, 1.0]}, ShapeError, r"^beta: expected shape \(2,\)"),
    ({"delta": 0.0}, InvalidParameterError, r"^delta: expected a finite positive number, received 0\.0"),
    ({"chattering_form": "tanh"}, InvalidParameterError, r"^chattering_form: expected one of .*received 'tanh'"),
])
def test_common_parameter_errors(kwargs, error, match):
    for cls in (FengNTSMC, MPE2021ANTSMC):
        with pytest.raises(error, match=match):
            cls(nominal_robot(), **kwargs)


@pytest.mark.parametrize(("kwargs", "error", "match"), [
    ({"gamma": (50.0, 0.0, 50.0)}, InvalidParameterError, r"^gamma: expected positive values, received \[50"),
    ({"gamma": -1.0}, InvalidParameterError, r"^gamma: expected positive values"),
    ({"gamma": (1.0, 2.0)}, ShapeError, r"^gamma: expected shape \(3,\) or a scalar, received shape \(2,\)"),
    ({"b_hat0": (0.1, 0.2, 0.3, 0.4)}, ShapeError, r"^b_hat0: expected shape \(3,\)"),
    ({"b_hat0": (-0.1, 0.2, 0.3)}, InvalidParameterError, r"^b_hat0: expected non-negative values"),
    ({"b_max": (5.0, 0.1, 5.0)}, InvalidParameterError, r"^b_max: expected values >= b_hat0"),
    ({"adapt_on": "q"}, InvalidParameterError, r"^adapt_on: expected 's' or 'e', received 'q'"),
    ({"dead_zone": -1.0}, InvalidParameterError, r"^dead_zone: expected a finite non-negative number, received -1\.0"),
])
def test_antsmc_parameter_errors(kwargs, error, match):
    with pytest.raises(error, match=match):
        MPE2021ANTSMC(nominal_robot(), **kwargs)


def test_ntsmc_bound_errors():
    with pytest.raises(ShapeError, match=r"^bound: expected shape \(3,\) or a scalar, received shape \(2,\)"):
        FengNTSMC(nominal_robot(), bound=(1.0, 2.0))
    with pytest.raises(InvalidParameterError, match=r"^bound: expected non-negative values"):
        FengNTSMC(nominal_robot(), bound=(1.0, -2.0, 3.0))


# ------------------------------------------------------------------------------------------ Section 5
# The paper's claims (convergence, NTSMC1's window, chattering, saturation, faults) are judged by
# pinsmc.studies.claims, with their thresholds, in tests/test_claims.py and the report.
@pytest.mark.slow
def test_feng_benchmark_settles_and_stays():
    result = feng_case("ntsmc1").run()  # 10 s, (b0, b1, b2) = (1, 2, 3)
    assert result.success
    # measured: settling times (2.60, 1.46) s; max |e| over 3-10 s (0.0039, 0.0074) rad
    np.testing.assert_allclose(metrics.settling_time(result, 0.01), [2.60, 1.46], atol=0.02)
    assert worst(metrics.max_error(result, 3.0, 10.0)) < 0.01


@pytest.mark.slow
def test_antsmc_estimates_start_at_b_hat0_and_never_decrease():
    b_hat = paper000_case("antsmc").run(duration=5.0).signals["b_hat"]
    np.testing.assert_array_equal(b_hat[0], [0.1, 0.2, 0.3])
    assert np.all(np.diff(b_hat, axis=0) >= 0)  # the laws' rates are non-negative
    # measured at 5 s: (7.328, 5.847, 2.190); (7.336, 5.857, 2.196) at 20 s
    np.testing.assert_allclose(b_hat[-1], [7.328, 5.847, 2.190], rtol=0.01)


# ------------------------------------------------------------------------------------------ modes, n-DOF
@pytest.mark.parametrize("label", ["ntsmc2", "antsmc"])
def test_continuous_mode_runs(label):
    result = paper000_case(label, True, mode="continuous").run(duration=0.5)
    assert result.success and result.metadata["mode"] == "continuous"
    assert np.all(np.isfinite(result.tau_cmd)) and np.all(np.isfinite(result.signals["s"]))
    if label == "antsmc":
        assert np.all(result.signals["b_hat"][-1] > result.signals["b_hat"][0])


def test_generic_three_dof():
    """A 3-DOF arm (the SVD branch of ||A||), sampled at 0.5 ms for 1 s, started 0.1 rad off."""
    true = pinsmc.load_robot("three_link")
    nominal = true.perturbed(mass_scale=0.9)
    reference = paper001_reference()
    # gamma = 1: with the paper's gamma = 50 (or 10) the estimates run away on this arm at 0.5 ms (the
    # law's gain scales with M0^-1); measured max |e| over 0.8-1 s: NTSMC (0.036, 0.041, 0.002),
    # ANTSMC (0.048, 0.037, 0.018) rad.
    for ctrl in (FengNTSMC(nominal, bound=(5.0, 1.0, 1.0)), MPE2021ANTSMC(nominal, gamma=1.0)):
        result = pinsmc.simulate(pinsmc.Plant(true), ctrl, reference, duration=1.0, dt=5e-4,
                                 q0=reference.sample(0.0).position + 0.1)
        assert result.success and result.signals["s"].shape == (result.t.size, 3)
        assert worst(metrics.max_error(result, 0.8, 1.0)) < 0.06


def test_continuous_joints_use_the_manifold_error():
    """nq != nv (revolute joints without limits): e = q (-) q_d wraps around, the law stays finite."""
    nominal = pinsmc.load_robot("double_pendulum_continuous").perturbed(mass_scale=0.9)
    q = nominal.configuration_from_coordinates(np.array([3.0, -3.0]))
    q_ref = nominal.configuration_from_coordinates(np.array([-3.0, 3.0]))
    x = ControlInput(0.0, q, np.array([0.1, 0.0]), q_ref, np.zeros(2), np.zeros(2))
    wrapped = np.array([6.0 - 2 * np.pi, 2 * np.pi - 6.0])
    for ctrl in (FengNTSMC(nominal, bound=(0.05, 0.01, 0.01)),
                 MPE2021ANTSMC(nominal, b_hat0=0.01, gamma=1.0)):
        out = ctrl.compute(x, ctrl.initial_state(), log=True)
        np.testing.assert_allclose(out.signals["s"], wrapped + np.array([0.1 ** (5 / 3), 0.0]), atol=1e-12)
        assert np.all(np.isfinite(out.tau)) and np.all(np.isfinite(out.state_derivative))
