"""Monte Carlo robustness sweeps: many perturbed, faulty variants of a scenario, every controller on each.

Contract: :func:`load_sweep` returns a validated :class:`Sweep` (or raises :class:`SweepError` naming the
key, the file and the line); :func:`run_sweep` runs its missing samples on local processes (default), in
this process or on a Dask cluster, writing each finished sample atomically, and consolidates one row per
(sample, controller) into ``rows.parquet``, ``summary.json`` and figures. The same seed gives the same rows
whatever the executor and the worker count. Importing this package loads neither Dask nor pyarrow nor
matplotlib.
"""

from pinsmc.sweep.description import Sweep, load_sweep, parse_sweep, shipped_sweeps
from pinsmc.sweep.parameters import Parameter
from pinsmc.sweep.runner import SweepOutcome, consolidate, run_sweep
from pinsmc.sweep.schema import SweepError
from pinsmc.sweep.store import SweepStore, read_rows
from pinsmc.sweep.summary import rates_rows, rates_table

__all__ = ["Parameter", "Sweep", "SweepError", "SweepOutcome", "SweepStore", "consolidate", "load_sweep",
           "parse_sweep", "rates_rows", "rates_table", "read_rows", "run_sweep", "shipped_sweeps"]
