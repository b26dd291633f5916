"""Sampled-data checks of given gains, before a run (the messages of :class:`pinsmc.errors.GainWarning`)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from pinsmc.model import RobotModel
from pinsmc.tuning.workspace import workspace

LINEAR_BOUND = 1.0
"""A per-joint linear gain g [1/s] (acceleration per rad/s) is flagged when ``g dt`` exceeds it (instability
sets in at 2 for a first-order loop under a zero-order hold; 1 keeps a margin)."""
TERMINAL_BOUND = 0.5
"""A terminal layer is flagged when its natural frequency times ``dt`` exceeds this."""
PAPER_TORQUE_LAWS = ("smc", "asmc", "direction_asmc", "nussbaum_asmc")
"""The laws whose paper form is paper 001's torque-level sliding law, with its gain ``k`` [N m s/rad]."""


def check_gains(controller: str, form: str, params: Mapping[str, Any], robot: RobotModel, dt: float) -> list[str]:
    """The sampled-data bounds ``params`` of ``controller`` (in ``form``) violate at period ``dt`` [s].

    Paper form of :data:`PAPER_TORQUE_LAWS` (torque-level gain ``k`` [N m s/rad]): ``k dt max_q (M^-1)_jj <= 1``
    per joint j. Designed first-order forms: ``(k + eta / boundary_layer) dt <= 1``; designed terminal forms
    (registered subclasses of ``TerminalSlidingMode``): ``sqrt(k + eta / boundary_layer) dt <= 0.5``, with
    ``eta`` the largest switching gain the law can reach (an adaptive one's ceiling: ``eta_max``, or
    ``rho_ceiling eta``). One message per violating joint, naming it and the bound.
    """
    names = robot.joint_names
    n = robot.nv
    messages = []
    if form == "paper" and controller in PAPER_TORQUE_LAWS and "k" in params:
        inverse = workspace(robot).inverse_diag_max
        k = np.broadcast_to(np.asarray(params["k"], float), (n,))
        value = k * dt * inverse
        for j in np.flatnonzero(value > LINEAR_BOUND):
            messages.append(f"{controller}: joint {names[j]!r} (index {j}) violates the sampled-data bound "
                            f"k dt (M^-1)_jj <= {LINEAR_BOUND:g}: k = {k[j]:g} N m s/rad, dt = {dt:g} s, "
                            f"max (M^-1)_jj = {inverse[j]:.4g} 1/(kg m^2) gives "
                            f"{value[j]:.3g}; the joint is too light for these gains at this period (use the "
                            "designed form, or pinsmc tune)")
    elif form == "designed" and "boundary_layer" in params and ({"eta", "eta_max"} & set(params)):
        largest = params["eta_max"] if "eta_max" in params else (
            np.asarray(params["eta"], float) * float(params.get("rho_ceiling", 1.0)))
        eta = np.broadcast_to(np.asarray(largest, float), (n,))
        layer = np.broadcast_to(np.asarray(params["boundary_layer"], float), (n,))
        linear = np.broadcast_to(np.asarray(params.get("k", 0.0), float), (n,))
        if _is_terminal(controller):
            value = np.sqrt(linear + eta / layer) * dt
            bound, text = TERMINAL_BOUND, "sqrt(k + eta / boundary_layer) dt"
        else:
            value = (linear + eta / layer) * dt
            bound, text = LINEAR_BOUND, "(k + eta / boundary_layer) dt"
        for j in np.flatnonzero(value > bound):
            messages.append(f"{controller}: joint {names[j]!r} (index {j}) violates the sampled-data bound "
                            f"{text} <= {bound:g}: {value[j]:.3g} at dt = {dt:g} s")
    return messages


def _is_terminal(controller: str) -> bool:
    """Whether the registered law ``controller`` has a terminal (second-order) boundary layer."""
    from pinsmc.controllers.registry import REGISTRY
    from pinsmc.controllers.terminal_sliding import TerminalSlidingMode

    law = REGISTRY.get(controller)
    return law is not None and issubclass(law, TerminalSlidingMode)
