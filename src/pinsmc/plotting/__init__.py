"""Figures of simulation results (matplotlib, loaded lazily; install the ``plot`` extra).

Contract: every function takes results and optional axes, returns the figure, and never calls show.
Labels carry units; fault onsets are marked with dashed vertical lines.
"""

from pinsmc.plotting.comparison import plot_comparison, plot_signal
from pinsmc.plotting.margins import plot_margins
from pinsmc.plotting.style import save_figure
from pinsmc.plotting.tracking import plot_tracking

__all__ = ["plot_comparison", "plot_margins", "plot_signal", "plot_tracking", "save_figure"]
