"""The claim checks: their outcomes, the report's headline, and a mutation test for every claim.

A mutation test replaces the runs a claim is judged on by runs with the mechanism the claim is about
disabled (the adaptation, the fault, the saturation, the Nussbaum gain, the direction estimate, the
sampling), kept as short as the claim's windows allow, and shows that the checks' outcomes change. The
thresholds are the claims' own (``pinsmc.studies.claims``); this file copies none.
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from pinsmc.studies import claims as C
from pinsmc.studies.claims import BY_KEY, CLAIMS, NOT_REPRODUCED, PARTLY, REPRODUCED, Run

NO_ADAPTATION_ANTSMC = (("gamma", 1e-12),)
LOW_BOUND, HIGH_BOUND, NO_BOUND = ((("bound", (1.0, 2.0, 3.0)),), (("bound", (10.0, 20.0, 30.0)),),
                                   (("bound", (0.0, 0.0, 0.0)),))
NO_DIRECTION_ESTIMATE = (("threshold", 1e12),)  # |S_yu| never exceeds it: the estimate stays +1
NO_ADAPTATION_ASMC = (("kappa1", 1e-12),)


def _miswired_mutations() -> dict[str, tuple[dict[Run, Run], tuple[bool, ...]]]:
    table = {}
    for scenario, _ in C.MISWIRED:
        name = scenario.removeprefix("paper001_")
        table[f"001.{name}.proposed"] = (  # the Nussbaum gain replaced by the direction estimate
            {Run(scenario, "nussbaum_asmc"): Run(scenario, "direction_asmc"),
             C.P1["nussbaum_asmc"]: C.P1["direction_asmc"]}, (True, True, True))
        table[f"001.{name}.asmc_fails"] = ({Run(scenario, "asmc"): C.P1["asmc"]}, (False,))  # the fault removed
        table[f"001.{name}.ours"] = (  # the direction estimate off
            {Run(scenario, "direction_asmc"): Run(scenario, "direction_asmc", duration=3.0,
                                                  overrides=NO_DIRECTION_ESTIMATE)}, (False, False, False))
    return table


MUTATIONS: dict[str, tuple[dict[Run, Run], tuple[bool, ...]]] = {
    # claim key: ({run judged: the run with the mechanism disabled}, the checks' outcomes then)
    "000.feng": ({C.FENG: replace(C.FENG, duration=4.0, overrides=NO_BOUND)}, (False,)),  # no robust term
    "000.all_converge": ({C.P0["ntsmc2"]: replace(C.P0["ntsmc2"], duration=3.0, overrides=NO_BOUND)},
                         (False, False, True)),
    "000.antsmc_tracks": ({C.P0["antsmc"]: replace(C.P0["antsmc"], duration=6.0, overrides=NO_ADAPTATION_ANTSMC)},
                          (False,)),
    "000.ntsmc1_window": ({C.P0["ntsmc1"]: replace(C.P0["ntsmc1"], duration=10.0, overrides=HIGH_BOUND)},
                          (True, False, True)),  # the bound no longer too low
    "000.ntsmc2_chatters": ({C.P0["ntsmc2"]: replace(C.P0["ntsmc2"], duration=1.5, overrides=LOW_BOUND)},
                            (False,) * len(C.CHATTER_MEASURES)),  # the bound no longer high
    "000.ntsmc2_saturates": ({C.P0["ntsmc2"]: replace(C.P0["ntsmc2"], duration=1.5, without=("saturation",))},
                             (False,)),
    "000.antsmc_smooth": ({C.P0["antsmc"]: replace(C.P0["antsmc"], mode=C.CONTINUOUS),  # the sampling removed
                           C.P0F["antsmc"]: replace(C.P0F["antsmc"], mode=C.CONTINUOUS)},
                          (True,) * (2 * len(C.CHATTER_MEASURES))),
    "000.estimates": ({C.P0["antsmc"]: replace(C.P0["antsmc"], duration=12.0, overrides=NO_ADAPTATION_ANTSMC)},
                      (False, False)),
    "000.faults_antsmc": ({C.P0F["antsmc"]: replace(C.P0F["antsmc"], duration=14.0, overrides=NO_ADAPTATION_ANTSMC)},
                          (False,)),
    "000.faults_ntsmc2": ({C.P0F["ntsmc2"]: replace(C.P0F["ntsmc2"], duration=14.0, overrides=LOW_BOUND)},
                          (False,)),
    "000.faults_ntsmc1": ({C.P0F["ntsmc1"]: C.P0["ntsmc1"]}, (True, False)),  # the faults removed
    "001.smc": ({C.P1["smc"]: Run("paper001_joint1", "smc", duration=2.0)}, (False,)),  # B = I no longer
    "001.asmc": ({C.P1["asmc"]: Run("paper001_joint1", "asmc")}, (False,)),
    "001.asmc_chatters_less": ({C.P1["asmc"]: replace(C.P1["asmc"], overrides=(*NO_ADAPTATION_ASMC,
                                                                                ("eta_hat0", (30.0, 15.0, 15.0))))},
                               (False,) * len(C.CHATTER_MEASURES)),  # the gain frozen at the SMC's
    "001.asmc_gain": ({C.P1["asmc"]: replace(C.P1["asmc"], overrides=NO_ADAPTATION_ASMC),
                       C.ASMC_30S: replace(C.ASMC_30S, overrides=NO_ADAPTATION_ASMC)}, (True, True)),
    "001.proposed": ({C.P1["nussbaum_asmc"]: C.P1["asmc"]}, (True, True)),  # N = 1: exactly the ASMC
    "001.proposed_variable_step": ({C.NUSSBAUM_VARIABLE: replace(C.NUSSBAUM_VARIABLE, mode=C.CONTINUOUS)},
                                   (False, False, False)),  # the error control removed: fixed RK4 at 50 us
    "001.reduce_to_banded": ({C.P1["direction_asmc"]: Run("paper001_joint1", "direction_asmc",
                                                          duration=C.P1["direction_asmc"].duration)},
                             (False,)),  # B != I
    **_miswired_mutations(),
    "001.ur5": ({C.UR5: replace(C.UR5, duration=2.0, overrides=NO_DIRECTION_ESTIMATE)}, (False, False)),
}

_CACHE: dict[Run, object] = {}


@pytest.fixture
def reported(make_run) -> None:
    """Every run the report of ``make run`` measured (conftest's ``make_run``) is a run of this cache: the same
    simulation, done once."""
    _CACHE.update({run: result for run, result in make_run.outcome.results.items() if run not in _CACHE})


def _runs(runs: list[Run]) -> dict:
    _CACHE.update(C.simulate_runs([r for r in runs if r not in _CACHE], _CACHE))  # type: ignore[arg-type]
    return {run: _CACHE[run] for run in runs}


PINNED = {
    "000.feng": REPRODUCED, "000.all_converge": PARTLY, "000.antsmc_tracks": REPRODUCED,
    "000.ntsmc1_window": PARTLY, "000.ntsmc2_chatters": PARTLY, "000.ntsmc2_saturates": REPRODUCED,
    "000.antsmc_smooth": PARTLY, "000.estimates": REPRODUCED, "000.faults_antsmc": REPRODUCED,
    "000.faults_ntsmc2": REPRODUCED, "000.faults_ntsmc1": REPRODUCED,
    "001.smc": REPRODUCED, "001.asmc": REPRODUCED, "001.asmc_chatters_less": PARTLY, "001.asmc_gain": PARTLY,
    "001.proposed": NOT_REPRODUCED, "001.proposed_variable_step": REPRODUCED, "001.reduce_to_banded": REPRODUCED,
    **{f"001.{w}.{c}": outcome for w in ("joint1", "joints12", "all")
       for c, outcome in (("proposed", NOT_REPRODUCED), ("asmc_fails", REPRODUCED), ("ours", REPRODUCED))},
    "001.ur5": REPRODUCED,
}
"""Every claim's verdict, written out here: a change of a verdict must change this table too (the mutation
tests check that each claim's measured verdict is its ``expected``)."""


def test_every_verdict_is_pinned_here():
    assert {claim.key: claim.expected for claim in CLAIMS} == PINNED


def test_every_claim_has_a_mutation_test():
    assert set(MUTATIONS) == set(BY_KEY)
    assert len(BY_KEY) == len(CLAIMS)  # keys are unique


@pytest.mark.slow
@pytest.mark.parametrize("key", list(MUTATIONS))
def test_disabling_the_mechanism_changes_the_verdict(key, reported):
    claim = BY_KEY[key]
    substitutions, mutated_held = MUTATIONS[key]
    assert set(substitutions) <= set(claim.judged_runs), "a mutation must replace a run the claim judges"
    original = claim.evaluate(_runs(list(claim.judged_runs)))
    assert original.outcome == claim.expected, original
    mutated_runs = _runs([substitutions.get(run, run) for run in claim.judged_runs])
    mutated = claim.evaluate({run: mutated_runs[substitutions.get(run, run)] for run in claim.judged_runs})
    assert mutated.held == mutated_held, mutated
    assert mutated.held != original.held


# ------------------------------------------------------------------------------------------ outcomes, headline
def _verdict(held: tuple[bool, ...], source: str = "paper", expected: str = REPRODUCED) -> C.Verdict:
    checks = tuple(C.Check(f"check {i}", (), lambda runs: 0.0, "<=", 1.0) for i in range(len(held)))
    claim = C.Claim("x", "000", "a claim", checks, expected, source=source)
    return C.Verdict(claim, (0.0,) * len(held), held, (None,) * len(held))


def test_outcome_is_reproduced_partly_or_not():
    assert _verdict((True, True)).outcome == REPRODUCED
    assert _verdict((True, False)).outcome == PARTLY
    assert _verdict((False, False)).outcome == NOT_REPRODUCED


def test_headline_counts_each_outcome_separately_for_the_papers_and_for_ours():
    verdicts = [_verdict((True,)), _verdict((True, False), expected=PARTLY), _verdict((False,)),
                _verdict((False,), expected=NOT_REPRODUCED), _verdict((True,), source="ours")]
    assert C.headline(verdicts) == (
        "**The papers' claims: 1 reproduced, 1 partly reproduced, 2 not reproduced (of 4). "
        "Our extensions: 1 reproduced, 0 partly reproduced, 0 not reproduced (of 1). "
        "4 of 5 verdicts are the expected ones (the test suite checks each claim's verdict; a different "
        "one means a result changed).**")


def test_a_check_compares_with_its_threshold_and_nan_never_holds():
    check = C.Check("x", (), lambda runs: 0.0, ">=", 10.0, "x")
    assert check.condition == ">= 10 x"
    assert check.holds(10.0) and not check.holds(9.99) and not check.holds(float("nan"))
    never = C.Check("x", (), lambda runs: 0.0, "==", float("inf"), "s")
    assert never.holds(float("inf")) and not never.holds(0.43) and never.condition == "never (completes)"
    assert C.Check("x", (), lambda runs: 0.0, "<=", 1 / 3, "x").condition == "<= 0.333 x"


def test_chattering_checks_have_one_check_per_measure_and_the_other_mode():
    for key in ("000.ntsmc2_chatters", "001.asmc_chatters_less"):
        checks = BY_KEY[key].checks
        assert len(checks) == len(C.CHATTER_MEASURES)
        assert all(c.other_mode is not None and all(r.mode == C.CONTINUOUS for r in c.other_mode.runs)
                   for c in checks)
        assert all(r.mode == C.SAMPLED for c in checks for r in c.runs)


def test_the_papers_settings_are_judged_sampled_and_ours_are_marked():
    for claim in CLAIMS:
        if claim.key not in ("000.antsmc_smooth", "001.proposed_variable_step"):  # about a mode, by definition
            assert all(run.mode == C.SAMPLED for run in claim.judged_runs), claim.key
    assert {c.key for c in CLAIMS if c.source == "ours"} == {
        "001.proposed_variable_step", "001.reduce_to_banded", "001.joint1.ours", "001.joints12.ours", "001.all.ours",
        "001.ur5"}
