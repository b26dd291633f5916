"""The Dask worker plugin that ties a ``LocalCluster``'s worker processes to the client process.

Imported only by :class:`pinsmc.sweep.dask_executor.DaskExecutor` when it starts a local cluster
(``distributed`` is imported here).
"""

from __future__ import annotations

import os
from typing import Any

from distributed.diagnostics.plugin import WorkerPlugin

from pinsmc.lifeline import exit_when_parent_dies


class ExitWithClient(WorkerPlugin):
    """The worker process ends when the client process dies, however it dies (see :mod:`pinsmc.lifeline`).

    Registered on the client, it is set up on every worker, restarted ones included; it acts only in a
    worker process whose parent is the client (a ``LocalCluster``'s), never on a remote cluster.
    """

    def __init__(self, client_pid: int) -> None:
        self.client_pid = client_pid

    def setup(self, worker: Any) -> None:
        if os.getppid() == self.client_pid:
            exit_when_parent_dies(self.client_pid)
