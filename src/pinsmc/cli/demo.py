"""``pinsmc demo``: the embedded default run of ``make run``."""

from __future__ import annotations

import logging
from pathlib import Path

import pinsmc
from pinsmc import metrics

log = logging.getLogger(__name__)


def run_demo(out: Path, duration: float) -> int:
    """Computed torque on Feng's two-link arm with +20 % true masses; write result, metrics and plot."""
    from pinsmc.cli import EXIT_FAILED, EXIT_OK, write_json

    robot = pinsmc.load_robot("two_link")
    plant = pinsmc.Plant(robot.perturbed(mass_scale=1.2), [pinsmc.Saturation()])
    controller = pinsmc.controllers.make("computed_torque", robot, kp=100.0, kd=20.0)
    reference = pinsmc.references.paper000_reference()
    q0 = reference.sample(0.0).position + [0.5, -0.5]
    result = pinsmc.simulate(plant, controller, reference, duration=duration, dt=5e-4, q0=q0)
    folder = out / "demo"
    result.save(folder / "result.npz")
    summary = metrics.summary(result, 2.0, duration, allow_diverged=True)
    write_json(folder / "metrics.json", {"status": result.status, "window_s": [2.0, duration], **summary})
    from pinsmc.plotting import plot_tracking, save_figure

    save_figure(plot_tracking(result), folder / "tracking.png")
    log.info("%s: max |e| over [2, %g] s = %s rad; wrote %s", result.status, duration,
             [round(x, 5) for x in summary["max_error"]], folder)
    return EXIT_OK if result.success else EXIT_FAILED
