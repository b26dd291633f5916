"""Design constants shared by more than one law's design (docs/design.md) [C]."""

CEILING = 4.0
"""Adaptive estimates stay within ``[0, CEILING x their designed value]`` (and the effort bound) [C]."""
