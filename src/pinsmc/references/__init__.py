"""Reference trajectories: ``sample(t)`` gives joint positions [rad], velocities and accelerations.

Contract: a :class:`Reference` has ``size`` (joint count) and returns a :class:`ReferenceSample` of three
``(size,)`` arrays, exact derivatives of one another.
"""

from pinsmc.references.base import Reference, ReferenceSample
from pinsmc.references.exponential import ExponentialSum
from pinsmc.references.polynomial import PointToPoint
from pinsmc.references.sines import MultiSine, Sinusoid

REFERENCES = {
    "sinusoid": Sinusoid,
    "multisine": MultiSine,
    "point_to_point": PointToPoint,
    "exponential": ExponentialSum,
}
"""Reference trajectories by name, for scenario files and the CLI."""

__all__ = [
    "REFERENCES",
    "ExponentialSum",
    "MultiSine",
    "PointToPoint",
    "Reference",
    "ReferenceSample",
    "Sinusoid",
]
