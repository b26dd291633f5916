"""The run-size estimate: it matches the arrays a run really logs, and a huge run is refused before allocating."""

from __future__ import annotations

import pytest

import pinsmc
from pinsmc.errors import InvalidParameterError
from pinsmc.references import Sinusoid
from pinsmc.scenarios import parse_scenario
from pinsmc.simulation import simulate
from pinsmc.simulation.budget import MAX_RUN_BYTES, check_run_size, run_size

SMALL = """
[robot]
source = "two_link"
[reference]
type = "sinusoid"
amplitude = [0.3, 0.2]
[[controllers]]
type = "computed_torque"
kp = 100.0
[simulation]
duration = 0.05
dt = 1e-3
period = 2e-3
log_every = 3
"""


def test_the_estimate_counts_the_rows_and_grid_points_a_run_has():
    scenario = parse_scenario(SMALL)
    result = scenario.run()["computed_torque"]
    size = run_size(0.05, 1e-3, 2e-3, "sampled", 3, 2, 2)
    assert size.grid_points == 26  # 25 control periods and t = 0
    assert size.rows == result.t.size  # samples 0, 3, ..., 24
    logged = sum(getattr(result, n).nbytes for n in ("t", "q", "v", "q_ref", "v_ref", "a_ref", "tau_cmd",
                                                      "tau_applied", "tau_joint", "error", "error_dot"))
    assert size.log_bytes >= logged  # the estimate covers what is kept
    control = result.control_rate.tau_cmd.nbytes + result.control_rate.tau_applied.nbytes  # every control sample
    grid = 26 * (1 + 3 * 2) * 8  # t and the reference at every control sample
    assert size.grid_bytes == 2 * (grid + control)  # held by the simulator, then copied into the result


def test_a_huge_run_is_refused_by_simulate_before_anything_is_allocated():
    scenario = parse_scenario(SMALL)
    robot = scenario.robot()
    with pytest.raises(InvalidParameterError, match=r"duration: 1e\+09 s at period = 0.002 s is 5e\+11 steps; "
                       r"the run would need about .* GiB of memory, over the limit of 2 GiB"):
        simulate(scenario.plant(robot), scenario.controller("computed_torque", robot), scenario.reference(),
                 duration=1e9, dt=1e-3, period=2e-3)


def test_the_advice_names_log_every_only_when_it_helps():
    with pytest.raises(InvalidParameterError, match=r"log_every = \d+ or more \(now 1\)"):
        check_run_size(4e4, 1e-2, 1e-2, "sampled", 1, 2, 2)
    with pytest.raises(InvalidParameterError, match="log_every does not help here"):
        check_run_size(1e7, 1e-3, 1e-3, "sampled", 1, 2, 2)
    assert check_run_size(20.0, 5e-4, 5e-4, "sampled", 1, 7, 7).total_bytes < MAX_RUN_BYTES


def test_a_log_of_only_the_initial_sample_is_refused():
    """log_every beyond the run's control samples would leave one row: every metric measured on the start."""
    robot = pinsmc.load_robot("two_link")
    run = dict(duration=0.1, dt=1e-3)
    with pytest.raises(InvalidParameterError, match="log_every: 101 would log only the initial sample of a run of "
                       "100 control samples; expected at most 100"):
        pinsmc.simulate(pinsmc.Plant(robot), pinsmc.controllers.make("computed_torque", robot),
                        Sinusoid(amplitude=[0.1, 0.1]), log_every=101, **run)
    with pytest.raises(InvalidParameterError, match="of 100 steps"):
        check_run_size(0.1, 1e-3, 1e-3, "continuous", 2**63, 2, 2)
    result = pinsmc.simulate(pinsmc.Plant(robot), pinsmc.controllers.make("computed_torque", robot),
                             Sinusoid(amplitude=[0.1, 0.1]), log_every=100, **run)
    assert result.t.tolist() == [0.0, 0.1]  # the start and the end
