"""What a playback shows, frame by frame, computed from a result without any viewer (pure numpy/Pinocchio).

:func:`compute_playback` decimates the log to ``fps`` frames per second: frame ``k`` is shown at
``t[0] + k / fps`` and holds the logged sample nearest to that time (no interpolation, so every frame is a
state the simulator actually logged, and continuous joints need no manifold interpolation). For each frame
it gives the world transform of every visual item on the robot (configuration ``q``) and on the reference
"ghost" (``q_ref``); these are exactly the transforms every viewer sends (:mod:`pinsmc.viz.commands`).

The end-effector trace is the world position of ``ee_frame`` (default :func:`default_ee_frame`) along the
log, thinned to at most ``max_trace_points`` samples. Fault onsets come from ``metadata["plant_effects"]``:
every effect whose type is one of the fault classes of :mod:`pinsmc.plant.faults` gives one onset at its
``start`` (and a clearance at a finite ``end``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from pinsmc.errors import InvalidParameterError, check_positive
from pinsmc.model.robot_model import RobotModel
from pinsmc.simulation.result import FaultOnset
from pinsmc.viz.visuals import VisualModel, build_visual_model

EE_FRAME_HINTS = ("tcp", "tool0", "tool", "ee_link", "end_effector", "ee")
"""Frame-name endings searched, in order, for the default end effector."""


@dataclass(frozen=True)
class Playback:
    """Per-frame content of a playback (see the module doc).

    Attributes:
        fps: frame rate [1/s]; frame ``k`` is displayed ``k / fps`` seconds after the start.
        frame_times: simulated time displayed at each frame, ``t[0] + k / fps``, shape ``(F,)`` [s].
        sample_index: index into the result's arrays of the sample each frame shows, ``(F,)``.
        robot: world transforms of the items at ``q``, ``(F, K, 4, 4)``.
        ghost: world transforms of the items at ``q_ref``, ``(F, K, 4, 4)``, or None without a ghost.
        ee_frame: the traced frame.
        trace_times, trace, trace_reference: times ``(M,)`` [s] and end-effector positions ``(M, 3)`` [m]
            at ``q`` and at ``q_ref``.
        faults: the fault onsets within the log.
        status, diverged_at: the result's status and divergence time [s] (None if it completed).
    """  # noqa: D405

    fps: float
    frame_times: np.ndarray
    sample_index: np.ndarray
    robot: np.ndarray
    ghost: np.ndarray | None
    ee_frame: str
    trace_times: np.ndarray
    trace: np.ndarray
    trace_reference: np.ndarray
    faults: tuple[FaultOnset, ...]
    status: str = "completed"
    diverged_at: float | None = None

    @property
    def n_frames(self) -> int:
        """Number of frames F."""
        return int(self.frame_times.size)

    @property
    def start_time(self) -> float:
        """Simulated time of frame 0 [s]."""
        return float(self.frame_times[0])

    @property
    def end_time(self) -> float:
        """Simulated time of the last frame [s]."""
        return float(self.frame_times[-1])


def frame_samples(t: np.ndarray, fps: float) -> tuple[np.ndarray, np.ndarray]:
    """Frame times ``t[0] + k / fps`` over the log and, for each, the index of the nearest sample."""
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size == 0:
        raise InvalidParameterError(f"result.t: expected a non-empty time vector, received shape {t.shape}")
    fps = check_positive("fps", fps)
    n = int(math.floor((t[-1] - t[0]) * fps + 1e-9)) + 1
    times = t[0] + np.arange(n) / fps
    right = np.clip(np.searchsorted(t, times), 0, t.size - 1)
    left = np.clip(right - 1, 0, t.size - 1)
    nearer_left = np.abs(t[left] - times) <= np.abs(t[right] - times)
    return times, np.where(nearer_left, left, right)


def default_ee_frame(robot: RobotModel) -> str:
    """The end-effector frame of ``robot``.

    The last frame whose name is or ends with ``_`` + one of :data:`EE_FRAME_HINTS` (in that order), else
    the last body frame of the deepest joint.
    """
    model = robot.pin_model
    frames = [model.frames[i] for i in range(model.nframes)]
    for hint in EE_FRAME_HINTS:
        for frame in reversed(frames):
            name = str(frame.name).lower()
            if name == hint or name.endswith("_" + hint):
                return str(frame.name)
    deepest = max(int(f.parentJoint) for f in frames)
    bodies = [f for f in frames if int(f.parentJoint) == deepest and f.type == pin.FrameType.BODY]
    return str((bodies or [f for f in frames if int(f.parentJoint) == deepest])[-1].name)


def compute_playback(result: Any, fps: float = 30.0, *, robot: RobotModel | None = None,
                     visual_model: VisualModel | None = None, ee_frame: str | None = None,
                     ghost: bool = True, max_trace_points: int = 2000) -> Playback:
    """The frames of ``result`` (a :class:`pinsmc.SimulationResult`) at ``fps``; see the module doc.

    Args:
        result: the run to show; its robot is ``robot``, else ``result.load_robot()``.
        fps: frames per second of the playback.
        robot: the robot to draw (default: the result's plant robot).
        visual_model: a prebuilt :func:`build_visual_model` of that robot (built when omitted).
        ee_frame: the frame whose path is traced (default :func:`default_ee_frame`).
        ghost: include the reference configuration's transforms.
        max_trace_points: most samples in each trace line.
    """
    robot = robot if robot is not None else result.load_robot()
    visual_model = visual_model if visual_model is not None else build_visual_model(robot)
    if visual_model.robot.nq != robot.nq:
        raise InvalidParameterError(f"visual_model: built for robot {visual_model.robot.name!r}, "
                                    f"not for {robot.name!r}")
    q = np.asarray(result.q, dtype=float)
    q_ref = np.asarray(result.q_ref, dtype=float)
    if q.ndim != 2 or q.shape[1] != robot.nq or q.shape[0] != np.asarray(result.t).size:
        raise InvalidParameterError(f"result.q: expected shape (N, {robot.nq}) for robot {robot.name!r}, "
                                    f"received {q.shape}")
    frame_times, index = frame_samples(result.t, fps)
    robot_T = np.stack([visual_model.placements(q[i]) for i in index])
    ghost_T = np.stack([visual_model.placements(q_ref[i]) for i in index]) if ghost else None
    ee = ee_frame or default_ee_frame(robot)
    robot.frame_id(ee)  # UnknownNameError listing the frames
    step = max(1, int(math.ceil(q.shape[0] / max(2, int(max_trace_points)))))
    trace_index = np.unique(np.append(np.arange(0, q.shape[0], step), q.shape[0] - 1))
    trace = np.array([robot.frame_placement(q[i], ee).translation for i in trace_index])
    trace_ref = np.array([robot.frame_placement(q_ref[i], ee).translation for i in trace_index])
    t = np.asarray(result.t, dtype=float)
    return Playback(fps=float(fps), frame_times=frame_times, sample_index=index,
                    robot=robot_T, ghost=ghost_T, ee_frame=ee, trace_times=t[trace_index], trace=trace,
                    trace_reference=trace_ref, faults=result.fault_onsets(t[0], t[-1]),
                    status=str(result.status), diverged_at=result.diverged_at)
