"""ClosedLoop: a plant, a controller and a reference that fit together, with the run settings and what the loops need.

The settings are checked on their own by :class:`~pinsmc.simulation.settings.RunSettings`; here the checks that
need the objects (sizes, a discrete-time law in continuous mode, discrete transitions with an error-controlled
solver, the measurement and actuation chains a mode cannot honour) and the run's memory on this robot.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pinocchio as pin

from pinsmc.controllers.base import Controller
from pinsmc.errors import InvalidParameterError, SettingsError, ShapeError
from pinsmc.model import RobotModel
from pinsmc.plant import Plant
from pinsmc.references.base import Reference, ReferenceSample
from pinsmc.sensing import MeasurementChain
from pinsmc.simulation.compiled import CompiledStep, compiled_step
from pinsmc.simulation.integrators import Advance, get_integrator
from pinsmc.simulation.settings import RunSettings


class ClosedLoop:
    """The checked objects and settings of one run, and the precomputed pieces the loops share."""

    def __init__(self, plant: Plant, controller: Controller, reference: Reference, settings: RunSettings,
                 progress: Callable[[float], None] | None, sensing: MeasurementChain | None = None) -> None:
        if not isinstance(plant, Plant):
            raise InvalidParameterError(f"plant: expected a Plant, received {type(plant).__name__}")
        if not isinstance(controller, Controller):
            raise InvalidParameterError(f"controller: expected a Controller, received "
                                        f"{type(controller).__name__}")
        if not isinstance(reference, Reference):
            raise InvalidParameterError(f"reference: expected a Reference, received {type(reference).__name__}")
        if controller.robot.nq != plant.nq or controller.nv != plant.nv:
            raise ShapeError(f"controller: its nominal robot has nq={controller.robot.nq}, nv={controller.nv}; "
                             f"the plant has nq={plant.nq}, nv={plant.nv}")
        if reference.size != plant.nv:
            raise ShapeError(f"reference: size {reference.size} does not match the plant's nv={plant.nv}")
        if settings.mode == "continuous" and not controller.continuous:
            raise SettingsError(f"controller {controller.name!r} has a discrete-time law only; use mode='sampled'",
                                key="mode")
        if settings.error_controlled and overrides(controller, "jump"):
            raise SettingsError(f"{settings.integrator!r} cannot apply the discrete transitions (jump) of controller "
                                f"{controller.name!r}; use integrator='rk4' (its jumps act between steps) or "
                                "mode='sampled'", key="integrator")
        if sensing is not None and not isinstance(sensing, MeasurementChain):
            raise InvalidParameterError(f"sensing: expected a MeasurementChain, received {type(sensing).__name__}")
        self.sensing: MeasurementChain | None = None
        """The bound measurement chain, None when the controller reads the true state."""
        if sensing is not None and not sensing.is_perfect:
            self.sensing = sensing.bind(plant.robot)
            if settings.mode == "continuous":
                self.sensing.check_continuous()
        self.actuated = not plant.actuation.is_ideal
        """True when the plant's actuation chain delays, rate-limits or lags the command (sampled mode only)."""
        if self.actuated:
            if settings.mode == "continuous":
                raise SettingsError("continuous mode cannot honour the plant's actuation chain "
                                    f"({plant.actuation!r}): its computation delay, rate limit and lag act per "
                                    "control sample; use mode='sampled'", key="actuation")
            plant.actuation.delay(settings.control_period)  # a fractional delay is refused before the run
        if self.sensing is not None and self.sensing.delay is not None:
            self.sensing.delay.delay(settings.control_period)
        settings.check_size(plant.nq, plant.nv)
        self.plant, self.controller, self.reference, self.settings = plant, controller, reference, settings
        self.progress = progress
        self.progress_stride = max(1, settings.samples // 100)
        self.step = get_integrator("rk4" if settings.error_controlled else settings.integrator, settings.dt)
        """The plant's step of length dt (error-controlled runs: unused)."""
        self.compiled: CompiledStep | None
        """The plant's held samples in C++ (sampled mode), or None: the Python path, for ``python_reason``."""
        self.python_reason: str | None
        self.compiled, self.python_reason = compiled_step(plant, settings.mode == "sampled", settings.integrator,
                                                          settings.dt, settings.substeps)
        robot = plant.robot
        self.advance: Advance
        if robot.has_continuous_joints:
            model = robot.pin_model
            self.advance = lambda q, dq: pin.integrate(model, q, dq)
        else:
            self.advance = np.add

    def reading(self, t: float, q: np.ndarray) -> np.ndarray:
        """The configuration the controller reads at ``t`` [s] in continuous mode: ``q`` quantised while active."""
        quantiser = None if self.sensing is None else self.sensing.quantiser
        return quantiser.apply(q) if quantiser is not None and quantiser.active(t) else q

    def reference_grid(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Reference configurations ``(N, nq)``, velocities and accelerations ``(N, nv)`` at ``times``."""
        grid: ReferenceSample = self.reference.sample_grid(times)
        robot = self.plant.robot
        if robot.has_continuous_joints:
            q_ref = np.array([robot.configuration_from_coordinates(p) for p in grid.position])
        else:
            q_ref = np.ascontiguousarray(grid.position)
        return q_ref, np.ascontiguousarray(grid.velocity), np.ascontiguousarray(grid.acceleration)

    def metadata(self) -> dict[str, object]:
        """What was run, for the result."""
        robot = self.plant.robot
        return {
            "robot": robot.name, "joint_names": robot.joint_names, "nq": robot.nq, "nv": robot.nv,
            "joint_layout": joint_layout(robot),
            "robot_source": {"name": robot.source.registry_name, "urdf_path": robot.source.urdf_path,
                             "package_dirs": list(robot.source.package_dirs),
                             "locked_joints": dict(robot.source.locked_joints)},
            "controller": self.controller.name or type(self.controller).__name__,
            "controller_parameters": self.controller.parameters(),
            "plant_effects": self.plant.describe(),
            **({"actuation": self.plant.actuation.describe()} if self.actuated else {}),
            **({"sensing": self.sensing.describe()} if self.sensing is not None else {}),
            "perturbation": robot.perturbation.as_dict() if robot.perturbation else None,
            "reference": self.reference.describe(),
            **self.settings.describe(),
            "saturation_limit": self.plant.saturation_limit.tolist(),
            "plant_step": "python" if self.compiled is None else "compiled",
            "plant_step_reason": self.python_reason,
        }


def joint_layout(robot: RobotModel) -> list[dict[str, object]]:
    """Where each joint sits in the configuration (``idx_q``, ``nq``) and velocity (``idx_v``, ``nv``)."""
    model = robot.pin_model
    return [{"name": name, "idx_q": int(model.joints[i].idx_q), "nq": int(model.joints[i].nq),
             "idx_v": int(model.joints[i].idx_v), "nv": int(model.joints[i].nv)}
            for i, name in enumerate(robot.joint_names, 1)]


def overrides(controller: Controller, method: str) -> bool:
    """True when ``controller``'s class replaces the base's default ``method``."""
    return getattr(type(controller), method) is not getattr(Controller, method)
