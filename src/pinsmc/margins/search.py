"""The search for one law on one axis: bracketing, bisection, then checks below the margin.

Distances ``u`` are measured from the axis's nominal value towards its end (:meth:`Axis.at`):

1. the nominal run must pass (else the verdict is ``"fails at nominal"``);
2. bracketing: ``u = span / 16, span / 8, ...`` (doubling, the last one the end itself) until the first failing
   run; a law that passes at the end gets ``"no margin found"`` (up to the end);
3. bisection between the last passing and the first failing distance until they are at most the resolution apart
   (or, on an integer axis, adjacent);
4. checks: :data:`CHECKS` more runs spread evenly below the last pass (``k / (CHECKS + 1)`` of its distance).
   A failing check makes the verdict ``"non-monotone"``: the spec fails below what would be the margin, so none
   is reported.

:func:`plan` is pure: it walks these steps over the judgements known so far and returns either the values it
needs next or the finished :class:`Margin`. The runner calls it again as runs finish; the same judgements give
the same walk, so a resumed or redistributed search takes exactly the same steps.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass
from typing import Any

from pinsmc.margins.axes import BRACKET_STEPS, Axis
from pinsmc.margins.specification import Judgement

CHECKS = 3
"""Default number of checks below the margin."""
MARGIN, NO_MARGIN, NON_MONOTONE, FAILS_AT_NOMINAL = "margin", "no margin found", "non-monotone", "fails at nominal"
VERDICTS = (MARGIN, NO_MARGIN, NON_MONOTONE, FAILS_AT_NOMINAL)
MAX_BISECTIONS = 60
"""Bisection steps at most (a resolution far below the span stops there)."""


@dataclass(frozen=True)
class Margin:
    """The outcome of one search.

    Attributes:
        law: the controller label.
        axis: the axis name; ``unit`` its unit.
        verdict: ``"margin"``, ``"no margin found"`` (it passed at ``end``), ``"non-monotone"`` (a check below the
            bracket failed) or ``"fails at nominal"``.
        margin: the largest value that passed (``last_pass``) for ``"margin"`` and ``"no margin found"``, else None.
        last_pass, first_fail: the bracket: the farthest passing value and the nearest failing one (None where
            there is none).
        resolution: the bracket's target width, in the axis's unit.
        nominal, end: the axis's nominal value and end.
        failed_checks: the values below the bracket where a check failed (``"non-monotone"``).
        reason: why the spec failed at ``first_fail`` (or at the first failed check, or at the nominal).
        runs: the distinct values this search judged.
    """

    law: str
    axis: str
    unit: str
    verdict: str
    margin: float | None
    last_pass: float | None
    first_fail: float | None
    resolution: float
    nominal: float
    end: float
    failed_checks: tuple[float, ...] = ()
    reason: str = ""
    runs: int = 0

    def as_dict(self) -> dict[str, Any]:
        """JSON-friendly."""
        out = asdict(self)
        out["failed_checks"] = list(self.failed_checks)
        return out


Lookup = Callable[[float], Judgement | None]
"""``lookup(value)``: the judgement of the run at ``value``, or None when it has not run yet."""


def plan(law: str, axis: Axis, resolution: float, lookup: Lookup, checks: int = CHECKS) -> list[float] | Margin:
    """The values to run next (a non-empty list), or the finished :class:`Margin` (module docstring)."""
    judged: dict[float, Judgement] = {}

    def ask(value: float) -> Judgement | None:
        found = lookup(value)
        if found is not None:
            judged[value] = found
        return found

    def outcome(verdict: str, margin: float | None, last: float | None, first: float | None,
                failed: tuple[float, ...] = (), reason: str = "") -> Margin:
        return Margin(law, axis.name, axis.unit, verdict, margin, last, first, resolution, axis.nominal, axis.end,
                      failed, reason, len(judged))

    nominal = ask(axis.nominal)
    if nominal is None:
        return [axis.nominal]
    if not nominal.passed:
        return outcome(FAILS_AT_NOMINAL, None, None, axis.nominal, reason=nominal.reason)
    # 2. bracketing
    passed_u, step = 0.0, axis.span / BRACKET_STEPS
    failed_u: float | None = None
    reason = ""
    while True:
        u = min(step, axis.span)
        found = ask(axis.at(u))
        if found is None:
            return [axis.at(u)]
        if not found.passed:
            failed_u, reason = u, found.reason
            break
        passed_u = u
        if u >= axis.span:
            break
        step *= 2.0
    # 3. bisection
    if failed_u is not None:
        for _ in range(MAX_BISECTIONS):
            if axis.distance(axis.at(failed_u)) - axis.distance(axis.at(passed_u)) <= resolution * (1 + 1e-9):
                break
            middle = 0.5 * (passed_u + failed_u)
            value = axis.at(middle)
            if value in (axis.at(passed_u), axis.at(failed_u)):  # an integer axis: adjacent values
                break
            found = ask(value)
            if found is None:
                return [value]
            if found.passed:
                passed_u = middle
            else:
                failed_u, reason = middle, found.reason
    # 4. checks below the last pass
    last = axis.at(passed_u)
    points = []
    for k in range(1, checks + 1):
        value = axis.at(passed_u * k / (checks + 1))
        if value not in points and value != axis.nominal and value != last:
            points.append(value)
    waiting = [value for value in points if ask(value) is None]
    if waiting:
        return waiting
    failed = tuple(value for value in points if not judged[value].passed)
    first = None if failed_u is None else axis.at(failed_u)
    if failed:
        return outcome(NON_MONOTONE, None, last, first, failed, judged[failed[0]].reason)
    if failed_u is None:
        return outcome(NO_MARGIN, last, last, None)
    return outcome(MARGIN, last, last, first, reason=reason)
