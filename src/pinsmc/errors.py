"""The exception hierarchy of pinsmc.

Every error pinsmc raises on bad input derives from :class:`PinsmcError` and also from the built-in
exception a caller would naturally catch (``ValueError``, ``FileNotFoundError``, ``KeyError`` ...), so
``except ValueError`` keeps working. Messages name the argument, the value received and what was expected.
"""

from __future__ import annotations

from collections.abc import Iterable, Sized
from typing import Any

import numpy as np

MAX_ECHO = 200
"""Most characters of a value an error message echoes; a longer value shows its start and its size."""


def echo(value: object, limit: int = MAX_ECHO) -> str:
    """``repr(value)`` as an error message shows it: whole, or its first ``limit`` characters and its size.

    Every refusal that echoes a value it received goes through here, so that a message stays one readable line
    however large the value (a 100 000-number array, a URDF text taken for a file name).
    """
    try:
        text = repr(value.tolist() if isinstance(value, np.ndarray) else value)
    except RecursionError:
        return f"<a {type(value).__name__} nested too deeply to show>"
    if len(text) <= limit:
        return text
    size = f"{len(value)} items, " if isinstance(value, Sized) and not isinstance(value, str | bytes) else ""
    return f"{text[:limit]}... ({size}{len(text)} characters)"


class PinsmcError(Exception):
    """Base class of every pinsmc error."""


class InvalidParameterError(PinsmcError, ValueError):
    """A parameter has a value outside what it accepts (non-positive gain, bad option, ...)."""


class SettingsError(InvalidParameterError):
    """A run setting (a field of :class:`pinsmc.simulation.settings.RunSettings`) is invalid.

    ``key`` names the field, ``reason`` says what was received and expected; the message is ``"<key>: <reason>"``.
    """

    def __init__(self, reason: str, *, key: str | None = None) -> None:
        self.key, self.reason = key, reason
        super().__init__(f"{key}: {reason}" if key else reason)

    def __reduce__(self) -> tuple[Any, ...]:
        return _settings_error, (type(self), self.reason, self.key)


def _settings_error(cls: type[SettingsError], reason: str, key: str | None) -> SettingsError:
    return cls(reason, key=key)


class ShapeError(InvalidParameterError):
    """An array argument has the wrong shape."""


class RobotFileNotFoundError(PinsmcError, FileNotFoundError):
    """A URDF, side file or mesh directory named by the caller does not exist."""


class URDFError(PinsmcError, ValueError):
    """A URDF describes no robot pinsmc can simulate (the base of the URDF errors; see docs/validation.md)."""


class URDFParseError(URDFError):
    """A URDF (file or XML string) or its side file cannot be parsed: encoding, XML, a non-numeric value."""


class URDFStructureError(URDFError):
    """The kinematic tree is wrong: a missing link, an unknown joint type, a loop, a bad mimic, no DOF."""


class URDFPhysicsError(URDFError, InvalidParameterError):
    """Inertial or joint data are not physical: negative or zero moving mass, bad inertia, zero axis, limits."""


class UnknownNameError(PinsmcError, KeyError):
    """A name (robot, joint, frame, controller, ...) is not among the known ones."""

    def __init__(self, kind: str, name: object, known: Iterable[str], hint: str = "") -> None:
        self.kind = kind
        self.name = name
        self.known = sorted(known)
        message = f"unknown {kind} {echo(name)}; known {kind}s: {', '.join(self.known) or '(none)'}"
        if hint:
            message += f". {hint}"
        super().__init__(message)

    def __str__(self) -> str:
        # KeyError quotes its argument; show the message as written.
        return str(self.args[0])

    def __reduce__(self) -> tuple[Any, ...]:
        # pickles (e.g. back from a worker process) with the arguments it was made from, not its message
        return _unknown_name, (self.kind, self.name, self.known, str(self.args[0]))


def _unknown_name(kind: str, name: object, known: list[str], message: str) -> UnknownNameError:
    error = UnknownNameError(kind, name, known)
    error.args = (message,)
    return error


class FloatingBaseError(PinsmcError, ValueError):
    """The model has a floating base; pinsmc simulates fixed-base arms."""


class SingularMassMatrixError(PinsmcError, np.linalg.LinAlgError):
    """A mass matrix is singular or not positive definite (e.g. zero-mass links without rotor inertia)."""


class MissingDependencyError(PinsmcError, ImportError):
    """An optional dependency is not installed; the message names the extra that provides it."""


def require(module: str, extra: str) -> Any:
    """Import an optional module or raise :class:`MissingDependencyError` naming the pinsmc extra."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise MissingDependencyError(
            f"{module} is needed for this feature; install it with: pip install 'pinsmc[{extra}]'"
        ) from exc


def check_vector(name: str, value: object, size: int, *, positive: bool = False,
                 nonnegative: bool = False) -> np.ndarray:
    """Return ``value`` as a float array of shape ``(size,)``, broadcasting scalars.

    Raises ShapeError on a wrong shape and InvalidParameterError on non-finite values or a sign violation.
    """
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidParameterError(f"{name}: expected a number or an array of {size} numbers, "
                                    f"received {echo(value)}") from exc
    if array.ndim == 0:
        array = np.full(size, float(array))
    if array.shape != (size,):
        raise ShapeError(f"{name}: expected shape ({size},) or a scalar, received shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise InvalidParameterError(f"{name}: expected finite values, received {echo(array)}")
    if positive and not np.all(array > 0):
        raise InvalidParameterError(f"{name}: expected positive values, received {echo(array)}")
    if nonnegative and not np.all(array >= 0):
        raise InvalidParameterError(f"{name}: expected non-negative values, received {echo(array)}")
    return array.copy()


def check_number(name: str, value: object, *, positive: bool = False) -> float:
    """Return ``value`` as a finite non-negative (or, with ``positive``, positive) float.

    Raises InvalidParameterError naming ``name`` and the value received.
    """
    kind = "positive" if positive else "non-negative"
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError) as exc:
        raise InvalidParameterError(f"{name}: expected a {kind} number, received {echo(value)}") from exc
    if not np.isfinite(number) or number < 0 or (positive and number == 0):
        raise InvalidParameterError(f"{name}: expected a finite {kind} number, received {echo(value)}")
    return number


def check_positive(name: str, value: object) -> float:
    """Return ``value`` as a positive finite float or raise InvalidParameterError."""
    return check_number(name, value, positive=True)


class ResultFileError(PinsmcError, ValueError):
    """A result file is damaged (truncated, empty, not an archive), foreign or inconsistent (path and reason)."""


class SimulationDivergedError(PinsmcError, ArithmeticError):
    """A simulation left the finite range (raised on request, e.g. ``result.raise_if_diverged()``)."""


class GainWarning(UserWarning):
    """Gains that a sampled loop cannot realise (sampled-data bound violated, a joint too light for the period).

    Issued before a run by :meth:`pinsmc.controllers.Controller.check_period`; the CLI prints it. Filter it with
    ``warnings.simplefilter("error", GainWarning)`` to make such a run fail instead.
    """


class WorkerWarning(RuntimeWarning):
    """Worker processes stopped before finishing their jobs; those ran in the calling process instead.

    Typically a script that spawns workers without ``if __name__ == "__main__":`` (each worker imports it).
    The numbers are the same.
    """
