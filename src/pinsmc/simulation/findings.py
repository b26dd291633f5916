"""Findings after a run: what a control engineer would flag in the logs (wind-up, saturation, chattering)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

SATURATED_SHARE = 0.05
"""A joint is flagged when its command sits at the saturation limit for more than this share of the run."""
WIND_UP_GROWTH = 10.0
"""An adaptive estimate is flagged when it grows by more than this factor over the second half of the run."""
CHATTER_SHARE = 0.2
"""A joint chatters when its torque increment reverses sign on more than this share of the samples ..."""
CHATTER_STEP = 0.01
"""... each reversal a step above this share of the joint's torque scale (limit, or largest command)."""


def findings(tau_cmd: np.ndarray, limit: np.ndarray, t: np.ndarray, signals: dict[str, np.ndarray],
             adaptive: Sequence[str], joint_names: Sequence[str]) -> list[str]:
    """Messages about a run: saturation and chattering, wind-up of its adaptive estimates.

    ``tau_cmd`` is the command [N m] at every control sample, whatever the log keeps (so the saturated share
    and the reversals do not depend on ``log_every``); ``limit`` [N m]; ``signals`` as logged at times ``t`` [s].
    """
    messages: list[str] = []
    if tau_cmd.shape[0] < 4:
        return messages
    if len(joint_names) != tau_cmd.shape[1]:  # a joint of several degrees of freedom: name the coordinates
        joint_names = [str(i + 1) for i in range(tau_cmd.shape[1])]
    share = (np.abs(tau_cmd) >= limit).mean(axis=0)
    for j in np.flatnonzero(share > SATURATED_SHARE):
        messages.append(f"saturated: joint {joint_names[int(j)]!r} at its torque limit {limit[j]:g} N m for "
                        f"{100 * share[j]:.1f} % of the run (more than {100 * SATURATED_SHARE:g} %)")
    half = int(np.searchsorted(t, 0.5 * t[-1])) if t.size else 0
    for name in adaptive:
        values = signals.get(name)
        if values is None or t.size < 4 or values.shape[0] <= half:
            continue
        start, end = np.abs(values[half]), np.abs(values[-1])
        grown = end > WIND_UP_GROWTH * np.maximum(start, 1e-12)
        for i in np.flatnonzero(grown & (end > 1e-9)):
            messages.append(f"wind-up: adaptive estimate {name}[{i}] grew from {start[i]:.3g} to {end[i]:.3g} over "
                            f"the second half of the run (more than {WIND_UP_GROWTH:g} times)")
    scale = np.where(np.isfinite(limit), limit, np.abs(tau_cmd).max(axis=0))
    chatter = chattering_share(tau_cmd, scale)
    for j in np.flatnonzero(chatter > CHATTER_SHARE):
        messages.append(f"chattering: joint {joint_names[int(j)]!r} torque reverses by more than "
                        f"{100 * CHATTER_STEP:g} % of {scale[j]:.3g} N m on {100 * chatter[j]:.0f} % of the samples")
    return messages


def chattering_share(tau: np.ndarray, scale: np.ndarray | float) -> np.ndarray:
    """Per joint, the share of the samples where the torque step reverses sign, both steps large.

    Large: above :data:`CHATTER_STEP` times ``scale`` [N m]. ``tau`` is ``(N, nv)`` [N m]; 0 with fewer than 3
    samples.
    """
    tau = np.asarray(tau, dtype=float)
    if tau.shape[0] < 3:
        return np.zeros(tau.shape[1:])
    return reversals(tau, scale).mean(axis=0)


def reversals(tau: np.ndarray, scale: np.ndarray | float) -> np.ndarray:
    """``(N - 2, nv)``: True at each sample where the torque step reverses sign, both steps large.

    Large as for :func:`chattering_share`.
    """
    step = np.diff(np.asarray(tau, dtype=float), axis=0)
    big = np.abs(step) > CHATTER_STEP * np.maximum(scale, 1e-12)
    return (np.sign(step[1:]) * np.sign(step[:-1]) < 0) & big[1:] & big[:-1]
