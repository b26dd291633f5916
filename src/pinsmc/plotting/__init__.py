"""Figures of simulation results (matplotlib, loaded lazily; install the ``plot`` extra).

Contract: every function takes a result and optional axes, returns the figure, and never calls show.
"""

from pinsmc.plotting.tracking import plot_tracking, save_figure

__all__ = ["plot_tracking", "save_figure"]
