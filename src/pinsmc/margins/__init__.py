"""Robustness margins: for each law and each axis of degradation, the largest severity at which a specification holds.

Contract: :func:`make_setup` builds a validated :class:`MarginSetup` from a scenario (its ``[margins]`` table giving
the defaults) or :func:`robot_scenario` (the designed laws on an arm); :func:`run_margins` searches every law on
every axis by bracketing and bisection to the stated resolution, checks the specification below each margin, and
reports a :class:`Margin` with its bracket (or ``"no margin found"``, ``"non-monotone"``, ``"fails at
nominal"``). It runs on the sweep's executors (local processes by default, Dask when asked), is resumable, and
gives the same margins on any executor and worker count. Axes are :class:`Axis` objects; :func:`register_axis`
adds one. Definitions, guarantees and limits: docs/margins.md. Importing this package loads neither Dask nor
pyarrow nor matplotlib.
"""

from pinsmc.margins.axes import AXES, Axis, assigner, known_axes, make_axis, register_axis
from pinsmc.margins.results import read_margins, text_rows, to_pandas
from pinsmc.margins.runner import MarginsOutcome, run_margins
from pinsmc.margins.search import FAILS_AT_NOMINAL, MARGIN, NO_MARGIN, NON_MONOTONE, Margin, plan
from pinsmc.margins.setup import DEFAULT_AXES, DEFAULT_LAWS, MarginSetup, make_setup, robot_scenario
from pinsmc.margins.specification import Judgement, Specification

__all__ = ["AXES", "DEFAULT_AXES", "DEFAULT_LAWS", "FAILS_AT_NOMINAL", "MARGIN", "NON_MONOTONE", "NO_MARGIN", "Axis",
           "Judgement", "Margin", "MarginSetup", "MarginsOutcome", "Specification", "assigner", "known_axes",
           "make_axis", "make_setup", "plan", "read_margins", "register_axis", "robot_scenario", "run_margins",
           "text_rows", "to_pandas"]
