"""Perturbed inertial parameters: the "true" robot that the controller's nominal model only estimates.

Bodies are named by the joint that carries them (a link merged into its parent by a fixed joint belongs
to that parent's body); a link name is accepted too and resolved to its carrying joint.

For each body ``i`` (``u ~ U(-1, 1)`` drawn from ``seed``):

* mass ``m_i' = m_i * mass_scale_i * (1 + mass_spread * u)``; the rotational inertia about the centre of
  mass scales with it (same shape, denser material);
* rotational inertia additionally ``I_i' = I_i' * inertia_scale_i * (1 + inertia_spread * u)``;
* centre of mass ``c_i' = c_i + com_offset_i + com_spread * u3`` [m], in the body frame.

A payload (point mass or rigid body) is added on a chosen frame. Rotor inertia (armature) is untouched.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from pinsmc.errors import InvalidParameterError, ShapeError, UnknownNameError, check_positive, echo


@dataclass(frozen=True)
class Payload:
    """A rigid payload attached to ``frame``.

    Attributes:
        mass: payload mass [kg], positive.
        frame: name of the frame it is attached to (e.g. the end effector).
        com: centre of mass in that frame [m].
        inertia: 3x3 rotational inertia about the centre of mass [kg m^2]; ``None`` for a point mass.
    """

    mass: float
    frame: str
    com: tuple[float, float, float] = (0.0, 0.0, 0.0)
    inertia: Any = None

    def __post_init__(self) -> None:
        if not (np.isfinite(self.mass) and self.mass > 0):
            raise InvalidParameterError(f"payload.mass: expected a positive mass [kg], received {echo(self.mass)}")
        if np.shape(self.com) != (3,):
            raise ShapeError(f"payload.com: expected 3 coordinates [m], received shape {np.shape(self.com)}")
        if not np.all(np.isfinite(np.asarray(self.com, dtype=float))):
            raise InvalidParameterError(f"payload.com: expected 3 finite coordinates [m], received {echo(self.com)}")
        if self.inertia is not None and np.shape(self.inertia) != (3, 3):
            raise ShapeError(f"payload.inertia: expected a 3x3 matrix [kg m^2], "
                             f"received shape {np.shape(self.inertia)}")
        if self.inertia is not None and not np.all(np.isfinite(np.asarray(self.inertia, dtype=float))):
            raise InvalidParameterError(f"payload.inertia: expected finite values [kg m^2], received "
                                        f"{echo(self.inertia)}")


@dataclass(frozen=True)
class BodyChange:
    """What changed on one body: values before and after."""

    body: str
    mass_before: float
    mass_after: float
    com_before: np.ndarray
    com_after: np.ndarray
    inertia_before: np.ndarray
    inertia_after: np.ndarray


@dataclass(frozen=True)
class PerturbationRecord:
    """Exactly what :func:`perturb_inertias` changed, with the arguments that produced it."""

    bodies: tuple[BodyChange, ...]
    payload: Payload | None
    seed: int | None
    arguments: Mapping[str, Any]

    def mass_ratios(self) -> dict[str, float]:
        """True-to-nominal mass ratio per body (payload excluded)."""
        return {b.body: (b.mass_after / b.mass_before if b.mass_before > 0 else float("nan"))
                for b in self.bodies}

    def as_dict(self) -> dict[str, Any]:
        """A JSON-friendly description."""
        return {
            "seed": self.seed,
            "arguments": {k: (v if not isinstance(v, np.ndarray) else v.tolist())
                          for k, v in self.arguments.items()},
            "bodies": [{"body": b.body, "mass": [b.mass_before, b.mass_after],
                        "com": [b.com_before.tolist(), b.com_after.tolist()]} for b in self.bodies],
            "payload": None if self.payload is None else {
                "mass": self.payload.mass, "frame": self.payload.frame, "com": list(self.payload.com)},
        }


def perturb_inertias(model: pin.Model, bodies: Sequence[str], frame_id: Callable[[str], int], *,
                     mass_scale: float | Mapping[str, float] = 1.0,
                     inertia_scale: float | Mapping[str, float] = 1.0, com_offset: Any = None,
                     payload: Payload | None = None, mass_spread: float = 0.0, inertia_spread: float = 0.0,
                     com_spread: float = 0.0, seed: int | None = None) -> tuple[pin.Model, PerturbationRecord]:
    """A copy of the Pinocchio ``model`` with perturbed inertias, and the record of the changes.

    Args:
        model: the nominal model's Pinocchio model (not changed).
        bodies: the body names, by carrying joint, in joint order (``RobotModel.body_joint_names``).
        frame_id: the index of a frame by name, raising UnknownNameError (``RobotModel.frame_id``).
        mass_scale: factor on every body's mass (a number), or ``{body: factor}``.
        inertia_scale: extra factor on rotational inertias, a number or ``{body: factor}``.
        com_offset: centre-of-mass offset [m], a 3-vector for every body or ``{body: 3-vector}``.
        payload: a :class:`Payload` to attach.
        mass_spread, inertia_spread: relative half-width of a uniform random factor (0.2 -> +-20 %).
        com_spread: half-width of a uniform random centre-of-mass offset per axis [m].
        seed: seed of the random part (required when any spread is non-zero).
    """
    if any(s != 0.0 for s in (mass_spread, inertia_spread, com_spread)) and seed is None:
        raise InvalidParameterError("seed: random perturbations (a non-zero spread) need a seed, received None")
    for name, spread in (("mass_spread", mass_spread), ("inertia_spread", inertia_spread)):
        if not 0.0 <= spread < 1.0:
            raise InvalidParameterError(f"{name}: expected a value in [0, 1), received {spread!r}")
    if not (np.isfinite(com_spread) and com_spread >= 0):
        raise InvalidParameterError(f"com_spread: expected a non-negative length [m], received {com_spread!r}")
    mass_factor = _per_body("mass_scale", mass_scale, model, bodies, positive=True)
    inertia_factor = _per_body("inertia_scale", inertia_scale, model, bodies, positive=True)
    offsets = _per_body_vector("com_offset", com_offset, model, bodies)
    rng = np.random.default_rng(seed)
    model = model.copy()
    changes = []
    for i, body in enumerate(bodies, 1):
        old = pin.Inertia(model.inertias[i])  # a copy: the element itself is overwritten below
        u_mass, u_inertia = rng.uniform(-1.0, 1.0, 2)
        u_com = rng.uniform(-1.0, 1.0, 3)
        density = mass_factor[i - 1] * (1.0 + mass_spread * u_mass)
        rotational = density * inertia_factor[i - 1] * (1.0 + inertia_spread * u_inertia)
        com = old.lever + offsets[i - 1] + com_spread * u_com
        new = pin.Inertia(old.mass * density, com, old.inertia * rotational)
        model.inertias[i] = new
        changes.append(BodyChange(body, float(old.mass), float(new.mass), old.lever.copy(), new.lever.copy(),
                                  old.inertia.copy(), new.inertia.copy()))
    if payload is not None:
        frame = model.frames[frame_id(payload.frame)]
        rotational = np.zeros((3, 3)) if payload.inertia is None else np.asarray(payload.inertia, float)
        local = pin.Inertia(float(payload.mass), np.asarray(payload.com, float), rotational)
        model.inertias[frame.parentJoint] = model.inertias[frame.parentJoint] + frame.placement.act(local)
    record = PerturbationRecord(tuple(changes), payload, seed, {
        "mass_scale": mass_scale, "inertia_scale": inertia_scale, "com_offset": com_offset,
        "mass_spread": mass_spread, "inertia_spread": inertia_spread, "com_spread": com_spread})
    return model, record


def _body_index(model: pin.Model, bodies: Sequence[str], name: str, argument: str) -> int:
    if name in bodies:
        return list(bodies).index(name)
    if model.existBodyName(name):
        return int(model.frames[model.getBodyId(name)].parentJoint) - 1
    raise UnknownNameError("body", name, bodies, hint=f"{argument}: name a joint or a link")


def _per_body(argument: str, value: float | Mapping[str, float], model: pin.Model, bodies: Sequence[str],
              positive: bool) -> np.ndarray:
    factors = np.ones(len(bodies))
    items = value.items() if isinstance(value, Mapping) else [(None, value)]
    for body, factor in items:
        number = check_positive(f"{argument}[{body}]" if body else argument, factor) if positive else factor
        if body is None:
            factors[:] = number
        else:
            factors[_body_index(model, bodies, body, argument)] = number
    return factors


def _per_body_vector(argument: str, value: Any, model: pin.Model, bodies: Sequence[str]) -> np.ndarray:
    offsets = np.zeros((len(bodies), 3))
    if value is None:
        return offsets
    items = value.items() if isinstance(value, Mapping) else [(None, value)]
    for body, vector in items:
        array = np.asarray(vector, dtype=float)
        if array.shape != (3,):
            raise ShapeError(f"{argument}: expected 3 coordinates [m] per body, received shape {array.shape}")
        if not np.all(np.isfinite(array)):
            raise InvalidParameterError(f"{argument}{f'[{body}]' if body else ''}: expected 3 finite coordinates [m], "
                                        f"received {echo(vector)}")
        if body is None:
            offsets[:] = array
        else:
            offsets[_body_index(model, bodies, body, argument)] = array
    return offsets
