"""Hypothesis profiles, chosen by the environment variable ``PINSMC_HYPOTHESIS``.

``ci`` (the default, ``make test``): every property test runs the number of examples it states. ``dev``
(``make check``, the inner loop): a tenth of them. A test states its count as ``examples(500)``.
"""

from __future__ import annotations

import os

from hypothesis import settings

SHARES = {"ci": 1.0, "dev": 0.1}
"""Profile -> the share of each test's stated examples it runs."""
VARIABLE = "PINSMC_HYPOTHESIS"


def profile() -> str:
    """The profile named by ``PINSMC_HYPOTHESIS`` (default ``ci``); an unknown name is refused by name."""
    name = os.environ.get(VARIABLE, "ci")
    if name not in SHARES:
        raise ValueError(f"{VARIABLE}: expected one of {sorted(SHARES)}, received {name!r}")
    return name


def examples(stated: int) -> int:
    """The examples a property test that states ``stated`` runs under the current profile (at least 1)."""
    return max(1, round(stated * SHARES[profile()]))


def load() -> str:
    """Register both profiles (hypothesis's default of 100 examples, scaled) and load the chosen one."""
    for name in SHARES:
        settings.register_profile(name, max_examples=max(1, round(100 * SHARES[name])))
    name = profile()
    settings.load_profile(name)
    return name
