"""Lazy imports of the ``viz`` extra: nothing here runs at ``import pinsmc`` or ``import pinsmc.viz``."""

from __future__ import annotations

from types import ModuleType
from typing import cast

from pinsmc.errors import require


def meshcat() -> ModuleType:
    """The ``meshcat`` package, or :class:`pinsmc.errors.MissingDependencyError` naming the extra."""
    return cast(ModuleType, require("meshcat", "viz"))


def umsgpack() -> ModuleType:
    """The msgpack codec meshcat ships with (``u-msgpack-python``), checked through meshcat first."""
    meshcat()
    return cast(ModuleType, require("umsgpack", "viz"))
