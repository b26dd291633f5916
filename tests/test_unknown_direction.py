"""Unknown control direction: the monitoring-function switching, the windowed direction estimate, their gains,
and the wiring matrix (the robot matrix of docs/design.md plus a wiring B = diag(+-1))."""

from __future__ import annotations

import math

import numpy as np
import pytest

import pinsmc
from pinsmc.controllers import design, make
from pinsmc.controllers.base import NO_SIGNALS, ControlInput, Controller, ControlOutput
from pinsmc.controllers.direction_estimator import flip_evidence, huber_weight, least_squares
from pinsmc.controllers.monitoring import monitor, monitoring_threshold, restart_monitor
from pinsmc.controllers.state import StateLayout
from pinsmc.errors import InvalidParameterError
from pinsmc.plant import Friction, Plant, Wiring
from pinsmc.studies.wiring_matrix import all_wirings, outcome, random_wirings
from robot_matrix import load_matrix_robot, plant, reference

UNKNOWN_DIRECTION = ("monitoring_smc", "direction_asmc")


# ------------------------------------------------------------------------------ the monitoring function
def test_monitoring_threshold_is_the_decaying_term_plus_a_growing_offset() -> None:
    offset = np.array([0.1, 0.2])
    np.testing.assert_allclose(monitoring_threshold(np.array([0.5, 0.0]), np.array([0.0, 3.0]), offset, 2.0),
                               [0.6, 1.6])  # c_0 = 0.1; c_3 = 0.2 * 2^3


def test_one_joint_switches_per_sample_the_one_furthest_past_its_function() -> None:
    step = monitor(np.array([0.3, 0.5, 0.05]), np.zeros(3), np.zeros(3), np.full(3, 0.1), 2.0)
    np.testing.assert_array_equal(step.switched, [False, True, False])  # ratios 3, 5, 0.5
    assert not monitor(np.array([0.09, 0.0, 0.0]), np.zeros(3), np.zeros(3), np.full(3, 0.1), 2.0).switched.any()


def test_a_switch_restarts_the_functions_and_counts() -> None:
    abs_s, decaying, count = np.array([0.3, 0.5, 0.05]), np.array([0.0, 0.0, 0.2]), np.zeros(3)
    step = monitor(abs_s, decaying, count, np.full(3, 0.1), 2.0)
    new, new_count = restart_monitor(step, abs_s, decaying, count)
    # the switching joint restarts at |s|; the others at max(value, |s_j|)
    np.testing.assert_allclose(new, [0.3, 0.5, 0.2])
    np.testing.assert_array_equal(new_count, [0, 1, 0])
    quiet = monitor(np.full(3, 0.01), decaying, count, np.full(3, 0.1), 2.0)
    unchanged, same_count = restart_monitor(quiet, np.full(3, 0.01), decaying, count)
    np.testing.assert_array_equal(unchanged, decaying)  # no switch: no jump
    np.testing.assert_array_equal(same_count, count)


def test_the_sampled_flow_decays_the_function_exactly() -> None:
    controller = make("monitoring_smc", load_matrix_robot("three_link"), period=1e-3)
    monitor_part = controller.layout.parts.monitor
    z = controller.initial_state()
    z[monitor_part] = [0.3, 0.0, 1.0]  # the decaying terms
    x = ControlInput(0.0, np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3))
    out = controller.compute(x, z)
    np.testing.assert_allclose(out.state_derivative[monitor_part], -controller.decay * z[monitor_part])  # m' = -a m
    for dt in (1e-3, 0.01):  # its own period and another
        np.testing.assert_allclose(controller.update(x, z, out, dt)[monitor_part],
                                   z[monitor_part] * np.exp(-dt * controller.decay))


def test_switches_are_finite_on_a_scalar_loop_with_unknown_sign() -> None:
    """s' = b (-d k s) + delta, b = +-1: the monitoring rule finds sign(b) and stops switching; |s| <= phi."""
    dt, k, decay, offset = 1e-3, 20.0, 5.0, 0.05
    for b in (1.0, -1.0):
        s, d, m, count = 0.01, 1.0, 0.0, 0.0
        last_switch, bounded = -1.0, True
        for i in range(5000):
            t = i * dt
            step = monitor(np.array([abs(s)]), np.array([m]), np.array([count]), np.array([offset]), 2.0)
            if step.switched[0]:
                d, last_switch = -d, t
            elif t > last_switch + 0.5:
                bounded &= abs(s) <= step.threshold[0]
            mm, cc = restart_monitor(step, np.array([abs(s)]), np.array([m]), np.array([count]))
            m, count = float(mm[0]) * math.exp(-decay * dt), float(cc[0])
            s += dt * (b * (-d * k * s) + 0.2 * math.sin(3.0 * t))
        assert d == b and count <= 3 and last_switch < 0.5 and bounded


# ------------------------------------------------------------------------------ the windowed estimate
def test_least_squares_recovers_gain_and_friction_from_increments() -> None:
    rng = np.random.default_rng(3)
    phi = rng.normal(size=(500, 2, 3))  # two joints
    theta = np.array([[-0.8, 0.5, 2.0], [1.2, 0.0, -0.3]])
    y = np.einsum("kij,ij->ki", phi, theta)
    normal = np.einsum("kij,kil->ijl", phi, phi)
    moment = np.einsum("kij,ki->ij", phi, y)
    estimate, inflation = least_squares(normal, moment)
    np.testing.assert_allclose(estimate, theta, rtol=1e-6, atol=1e-9)
    assert np.all(inflation < 1.2)  # independent regressors: inflation about 1
    assert np.all(least_squares(np.zeros((2, 3, 3)), np.zeros((2, 3)))[1] == np.inf)  # no data: undetermined


def test_a_sample_beyond_three_residual_deviations_weighs_huber() -> None:
    squares, determined = np.array([4.0, 4.0, 4.0, 0.0]), np.ones(4, bool)
    weight = huber_weight(np.array([5.0, -60.0, 60.0, 60.0]), squares, 1.0, determined)
    np.testing.assert_allclose(weight, [1.0, 0.1, 0.1, 1.0])  # sigma = 2: the bound is 6; no sigma yet: 1
    undetermined = huber_weight(np.array([60.0]), squares[:1], 1.0, np.array([False]))
    assert undetermined[0] == 1.0
    assert huber_weight(np.array([60.0]), squares[:1], 0.0, determined[:1])[0] == 1.0  # no sample yet: no sigma


def test_a_flip_needs_the_evidence_to_hold_with_hysteresis() -> None:
    direction, held, dt = np.array([1.0]), np.zeros(1), 1e-3
    for _ in range(9):  # 9 ms against (hold 10 ms): no flip yet
        direction, held = flip_evidence(np.array([-0.5]), direction, held, 0.3, 0.01, dt)
    assert direction[0] == 1.0 and held[0] == pytest.approx(0.009)
    direction, held = flip_evidence(np.array([-0.1]), direction, held, 0.3, 0.01, dt)  # dead zone: kept
    assert held[0] == pytest.approx(0.009)
    direction, held = flip_evidence(np.array([-0.5]), direction, held, 0.3, 0.01, dt, determined=np.array([False]))
    assert held[0] == pytest.approx(0.009)  # an undetermined estimate neither adds nor clears
    direction, held = flip_evidence(np.array([-0.5]), direction, held, 0.3, 0.01, dt)
    assert direction[0] == -1.0 and held[0] == 0.0  # the 10th millisecond: flipped
    _, held = flip_evidence(np.array([0.5]), np.array([1.0]), np.array([0.005]), 0.3, 0.01, dt)
    assert held[0] == 0.0  # agreement beyond the threshold clears the evidence


# ------------------------------------------------------------------------------ gains and contract
@pytest.mark.parametrize("name", UNKNOWN_DIRECTION)
def test_gains_are_designed_from_the_period(name: str) -> None:
    arm = load_matrix_robot("ur5")
    fast, slow = design(name, arm, 1e-3), design(name, arm, 4e-3)
    assert fast.params["linear_gain"] == pytest.approx(100.0) and slow.params["linear_gain"] == pytest.approx(50.0)
    assert set(fast.params) == set(fast.reasons)
    controller = make(name, arm, period=1e-3)
    np.testing.assert_allclose(controller.parameters()["lam"], 25.0)


def test_monitoring_smc_refuses_a_growth_of_one() -> None:
    with pytest.raises(InvalidParameterError, match="growth: expected a factor greater than 1"):
        make("monitoring_smc", load_matrix_robot("three_link"), period=1e-3, growth=1.0)


# ------------------------------------------------------------------------------ the hybrid contract
class SampleAndHold(Controller):
    """A jump-only law: the jump stores (t, q) of the instant; the torque pushes towards the stored q."""

    name = "sample_and_hold_test"

    def __init__(self, robot: pinsmc.RobotModel) -> None:
        super().__init__(robot)
        self.layout = StateLayout(t_jump=1, q_held=self.nv, jumps=1)

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        return ControlOutput(-10.0 * (x.q - z[1:1 + self.nv]), np.zeros(z.size), NO_SIGNALS)

    def jump(self, x: ControlInput, z: np.ndarray, dt: float) -> np.ndarray:
        return np.concatenate([[x.t], x.q, [z[-1] + dt]])


@pytest.mark.parametrize("mode", ["sampled", "continuous"])
def test_both_loops_apply_the_jump_at_every_instant_before_the_law(mode: str) -> None:
    robot = load_matrix_robot("three_link")
    ref = reference(robot)
    result = pinsmc.simulate(Plant(robot, []), SampleAndHold(robot), ref, duration=0.05, dt=1e-3, mode=mode)
    t_jump, q_held, jumps = (result.signals[name] for name in ("t_jump", "q_held", "jumps"))
    np.testing.assert_allclose(t_jump[:, 0], result.t)  # the logged state is the one right after the jump
    np.testing.assert_allclose(q_held, result.q)
    np.testing.assert_allclose(jumps[:, 0], result.t + 1e-3)  # one jump per instant, t = 0 included
    np.testing.assert_allclose(result.tau_cmd, 0.0, atol=1e-12)  # the law saw the jumped state


def test_continuous_mode_refuses_a_law_without_a_continuous_form() -> None:
    class SampledOnly(SampleAndHold):
        continuous = False

    robot = load_matrix_robot("three_link")
    with pytest.raises(InvalidParameterError, match="has a discrete-time law only"):
        pinsmc.simulate(Plant(robot, []), SampledOnly(robot), reference(robot), duration=0.01, mode="continuous")


def test_the_stateful_step_jumps_first() -> None:
    robot = load_matrix_robot("three_link")
    controller = SampleAndHold(robot)
    x = ControlInput(0.3, np.full(3, 0.2), np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3))
    np.testing.assert_allclose(controller.step(x, 1e-3), 0.0)
    np.testing.assert_allclose(controller.state, [0.3, 0.2, 0.2, 0.2, 1e-3])


# ------------------------------------------------------------------------------ the wiring matrix
SEEDS = {"ur5": 5, "panda": 7}


def _cases() -> list[tuple[str, tuple[float, ...], float]]:
    cases = [("three_link", w, f) for f in (1.0, 1.5, 2.0) for w in all_wirings(3)]
    for name, seed in SEEDS.items():
        nv = load_matrix_robot(name).nv
        cases += [(name, w, 1.0) for w in random_wirings(nv, 12, seed)]
    return cases


@pytest.fixture(scope="module")
def arms() -> dict[str, tuple[pinsmc.RobotModel, object, Plant]]:
    table = {}
    for name in ("three_link", *SEEDS):
        robot = load_matrix_robot(name)
        ref = reference(robot)
        table[name] = (robot, ref, plant(robot, ref))
    return table


def _wired(base: Plant, signs: tuple[float, ...], friction_scale: float) -> Plant:
    effects = [Friction(viscous=friction_scale * e.viscous, coulomb=friction_scale * e.coulomb)
               if isinstance(e, Friction) else e for e in base.effects]
    return Plant(base.robot, [*effects, Wiring(list(signs))])


@pytest.mark.slow
@pytest.mark.parametrize("controller", UNKNOWN_DIRECTION)
@pytest.mark.parametrize(("robot_name", "signs", "friction_scale"), _cases())
def test_wiring_matrix(arms, controller: str, robot_name: str, signs: tuple[float, ...],
                       friction_scale: float) -> None:
    """Measured, 1 kHz: max |e| over 6-10 s <= 0.0052 rad; direction = B from <= 0.1 s on (both laws)."""
    robot, ref, base = arms[robot_name]
    result = pinsmc.simulate(_wired(base, signs, friction_scale), make(controller, robot), ref, duration=10.0,
                             dt=1e-3)
    case = outcome(result, signs)
    assert case.completed
    assert case.max_error <= 0.02
    assert case.direction_right_after is not None and case.direction_right_after <= 1.0


UNSEEN_ARMS = ("kinova", "xarm7", "z1", "double_pendulum")
"""Arms of example-robot-data that no design constant was chosen on."""
UNSEEN_FAILURES: dict[tuple[str, str, tuple[float, ...]], str] = {}
"""Measured failures, pinned strict (docs/unknown_direction.md, "Known limits")."""


def _unseen_cases() -> list:
    cases = []
    for seed, name in enumerate(UNSEEN_ARMS):
        nv = load_matrix_robot(name).nv
        for signs in [(-1.0,) * nv, *random_wirings(nv, 1, 100 + seed)]:
            for controller in UNKNOWN_DIRECTION:
                reason = UNSEEN_FAILURES.get((controller, name, signs))
                cases.append(pytest.param(controller, name, signs,
                                          marks=[pytest.mark.xfail(strict=True, raises=AssertionError,
                                                                   reason=reason)] if reason else [],
                                          id=f"{controller}-{name}-{''.join('+' if b > 0 else '-' for b in signs)}"))
    return cases


@pytest.mark.slow
@pytest.mark.parametrize(("controller", "robot_name", "signs"), _unseen_cases())
def test_unseen_arms_find_their_wiring(controller: str, robot_name: str, signs: tuple[float, ...]) -> None:
    """The robot matrix's plant on arms nobody tuned for, B = -I and one random wiring each, 1 kHz: completes,
    max |e| over 6-10 s <= 0.02 rad, direction = B from <= 1 s on, for both laws in every case."""
    robot = load_matrix_robot(robot_name)
    ref = reference(robot)
    result = pinsmc.simulate(_wired(plant(robot, ref), signs, 1.0), make(controller, robot), ref, duration=10.0,
                             dt=1e-3)
    case = outcome(result, signs)
    assert case.completed
    assert case.max_error <= 0.02
    assert case.direction_right_after is not None and case.direction_right_after <= 1.0


CONTINUOUS_CASES = [(c, w, f) for c in UNKNOWN_DIRECTION for f in (1.0, 1.5, 2.0) for w in all_wirings(3)]
"""The 3-link arm's 8 wirings at friction x1, x1.5, x2."""


@pytest.mark.slow
@pytest.mark.parametrize(("controller", "signs", "friction_scale"), CONTINUOUS_CASES)
def test_wiring_matrix_continuous(arms, controller: str, signs: tuple[float, ...], friction_scale: float) -> None:
    """Continuous mode: the law inside every RK4 stage at 1 kHz, the switches and the estimator's update as the
    jump map at each step's end. Measured: max |e| over 6-10 s 3.2e-4 / 4.8e-4 / 6.5e-4 rad at friction
    x1 / x1.5 / x2; direction = B from <= 0.037 s (monitoring_smc) and <= 0.013 s (direction_asmc) on."""
    robot, ref, base = arms["three_link"]
    result = pinsmc.simulate(_wired(base, signs, friction_scale), make(controller, robot), ref, duration=10.0,
                             dt=1e-3, mode="continuous")
    case = outcome(result, signs)
    assert case.completed
    assert case.max_error <= 0.02
    assert case.direction_right_after is not None and case.direction_right_after <= 1.0


def light_wrist_plant(robot: pinsmc.RobotModel, ref, coulomb_acceleration: float) -> Plant:
    """The matrix's plant of the stress arm with the light wrist's Coulomb friction ``coulomb_acceleration``
    [rad/s^2] times the wrist's inertia as the plant's joint sees it (its M_ii, masses x1.2)."""
    base = plant(robot, ref)
    q = robot.configuration_from_coordinates(ref.sample(0.0).position)
    wrist = robot.nv - 1
    inertia = base.robot.mass_matrix(q)[wrist, wrist]
    effects = []
    for effect in base.effects:
        if isinstance(effect, Friction):
            coulomb = np.array(effect.coulomb, dtype=float)
            coulomb[wrist] = coulomb_acceleration * inertia
            effect = Friction(viscous=effect.viscous, coulomb=coulomb)
        effects.append(effect)
    return Plant(base.robot, effects)


@pytest.mark.slow
@pytest.mark.parametrize("controller", UNKNOWN_DIRECTION)
@pytest.mark.parametrize("coulomb_acceleration", [20.0, 100.0])
@pytest.mark.parametrize("reversed_wiring", [False, True], ids=["B=I", "B=-I"])
def test_the_switching_gain_covers_a_light_wrists_friction(controller: str, coulomb_acceleration: float,
                                                           reversed_wiring: bool) -> None:
    """The stress arm's wrist (2e-4 kg m^2, 2 N m) with Coulomb friction of 20 and 100 rad/s^2, 1 kHz: both laws
    track within 0.02 rad over 6-10 s with B = I and with the wiring reversed, the direction right from 1 s on.
    The switching gain is designed from the uncertainty (hundreds of rad/s^2 on this wrist); at the former fixed
    omega / 5 = 10 rad/s^2 the 100 rad/s^2 case missed (0.021 rad, and monitoring_smc switched the wrong way
    after 1 s with B = -I). Measured: 3.2e-3 rad at 20 rad/s^2, 1.4e-2 rad at 100 rad/s^2, either wiring."""
    robot = load_matrix_robot("stress_arm")
    ref = reference(robot)
    signs = (-1.0 if reversed_wiring else 1.0,) * robot.nv
    base = light_wrist_plant(robot, ref, coulomb_acceleration)
    result = pinsmc.simulate(Plant(base.robot, [*base.effects, Wiring(list(signs))]), make(controller, robot), ref,
                             duration=10.0, dt=1e-3)
    case = outcome(result, signs)
    assert case.completed
    assert case.max_error <= 0.02
    assert case.direction_right_after is not None and case.direction_right_after <= 1.0


@pytest.mark.slow
def test_the_outlier_weight_keeps_the_healthy_joint_3_at_the_fault(arms, monkeypatch) -> None:
    """Continuous, friction x2, B = I: the 5 s fault on joint 2 is a step of its y with no increment of any
    regressor. Weighted (Huber), no direction is ever wrong after 1 s; every sample weighing 1 (the gate off),
    the healthy joint 3's gain_hat dips below -threshold and its direction is wrong within 5.0-5.03 s."""
    from pinsmc.controllers import direction_estimator

    robot, ref, base = arms["three_link"]
    signs = (1.0, 1.0, 1.0)

    def wrong_times(outlier: float) -> np.ndarray:
        monkeypatch.setattr(direction_estimator, "OUTLIER", outlier)
        result = pinsmc.simulate(_wired(base, signs, 2.0), make("direction_asmc", robot), ref, duration=6.0,
                                 dt=1e-3, mode="continuous")
        after = result.t > 1.0
        return result.t[after][np.any(result.signals["direction"][after] != np.array(signs), axis=1)]

    assert wrong_times(3.0).size == 0
    ungated = wrong_times(np.inf)
    assert ungated.size and 5.0 < ungated.min() and ungated.max() < 5.03


def test_the_wiring_table_lists_status_rms_and_direction() -> None:
    from pinsmc.studies.wiring_matrix import CaseOutcome, markdown_table

    outcomes = {("a", (1.0, -1.0)): CaseOutcome((1.0, -1.0), True, None, 1e-3, 5e-4, 0.02),
                ("a", (1.0, 1.0)): CaseOutcome((1.0, 1.0), True, None, 1e-3, 4e-4, None),
                ("b", (1.0, -1.0)): CaseOutcome((1.0, -1.0), False, 0.43, math.inf, math.inf, None),
                ("b", (1.0, 1.0)): CaseOutcome((1.0, 1.0), True, None, 1e-3, 4e-4, 0.0)}
    lines = markdown_table(outcomes)
    assert lines[0] == "| controller | B = diag(+1, +1) | B = diag(+1, -1) |"
    assert lines[2] == ("| `a` | completed, RMS 4.00e-04 rad, direction **wrong** | "
                        "completed, RMS 5.00e-04 rad, direction right from 0.02 s |")
    assert lines[3] == "| `b` | completed, RMS 4.00e-04 rad, direction right from 0 s | diverged at 0.43 s |"


def test_outcome_reads_when_the_direction_settled() -> None:
    from pinsmc.simulation import SimulationResult

    t, zeros = np.arange(5) * 0.1, np.zeros((5, 2))
    direction = np.array([[1, 1], [1, 1], [-1, 1], [-1, 1], [-1, 1]], dtype=float)
    result = SimulationResult(status="completed", message="", t=t, q=zeros, v=zeros, q_ref=zeros, v_ref=zeros,
                              a_ref=zeros, error=zeros, error_dot=zeros, tau_cmd=zeros, tau_applied=zeros,
                              tau_joint=zeros, signals={"direction": direction})
    assert outcome(result, (-1.0, 1.0), window=(0.0, 0.4)).direction_right_after == pytest.approx(0.2)
    assert outcome(result, (1.0, 1.0), window=(0.0, 0.4)).direction_right_after is None


def test_the_scenarios_run_the_wiring_table_cases_of_their_wiring() -> None:
    """The report reads these cases of the table from the scenarios' own runs: the same simulation, to the bit."""
    from pinsmc.studies.claims import Run
    from pinsmc.studies.paper001 import paper001_case
    from pinsmc.studies.wiring_matrix import TABLE_CONTROLLERS, all_wirings, scenario_wirings

    wired = scenario_wirings()
    assert sorted(wired.values()) == ["paper001", "paper001_all", "paper001_joint1", "paper001_joints12"]
    assert set(wired) < set(all_wirings(3))
    for signs, name in wired.items():
        for label in TABLE_CONTROLLERS:
            table, scenario = paper001_case(label, signs, duration=0.2).run(), Run(name, label, duration=0.2).simulate()
            assert table.metadata["plant_effects"] == scenario.metadata["plant_effects"]
            assert table.metadata["controller_parameters"] == scenario.metadata["controller_parameters"]
            for quantity in ("q", "v", "tau_cmd", "tau_applied", "tau_joint"):
                np.testing.assert_array_equal(getattr(table, quantity), getattr(scenario, quantity))


@pytest.mark.slow
def test_paper001_wiring_table_measures_every_wiring(make_run) -> None:
    """The report's table: on the paper's arm the paper's law diverges in all 8 wirings (0.024-0.429 s); the
    two unknown-direction laws complete all 8 with the right direction (RMS 1.5e-4 and 1.9-5.0e-3 rad).
    The outcomes are the ones the report of ``make run`` measured (conftest's ``make_run``)."""
    outcomes = make_run.outcome.measured["wiring_outcomes"]
    assert len(outcomes) == 24
    for (label, _), case in outcomes.items():
        if label == "nussbaum_asmc":
            assert not case.completed and case.diverged_at is not None and case.diverged_at < 0.5
        else:
            assert case.completed and case.rms_error <= 0.01 and case.direction_right
            assert case.direction_right_after is not None and case.direction_right_after <= 0.06
