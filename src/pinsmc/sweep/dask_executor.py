"""Dask distributed executor: an existing cluster (``tcp://HOST:PORT``) or a loopback ``LocalCluster``.

``distributed`` is imported here only, when the executor starts (``import pinsmc`` never loads Dask).
Each sample is one task (key ``pinsmc-sweep-<hash>-<index>``); the client writes the records as they
arrive, so the workers need no shared file system, only pinsmc installed. A worker that dies mid-task has
its tasks rescheduled by the scheduler; a sample that keeps killing its workers (``KilledWorker``, after
``distributed.scheduler.allowed-failures`` deaths) is not recorded (the cluster's health is not a result of
the sample): the others finish, then the sweep stops with an error and a rerun retries it. Any other task
error (e.g. a worker that cannot import pinsmc) stops the sweep at once, also without recording the sample.
"""

from __future__ import annotations

import asyncio
import logging
import os
import socket
import threading
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from pinsmc.errors import InvalidParameterError, require
from pinsmc.lifeline import cpu_count
from pinsmc.sweep.sample import Batch, OnDone, task_of
from pinsmc.sweep.schema import SweepError

if TYPE_CHECKING:
    from pinsmc.sweep.description import Sweep

log = logging.getLogger("pinsmc.sweep")
_QUIET = logging.getLogger("distributed")


CONNECT_TIMEOUT = 10.0
"""Seconds to reach a Dask scheduler given by address, then to connect the client to it [s]."""
SCHEMES = ("tcp", "tls", "ws", "wss")


def check_address(address: object) -> tuple[str, str, int]:
    """``(scheme, host, port)`` of a scheduler address ``[scheme://]HOST:PORT``; InvalidParameterError otherwise."""
    def fail(why: str) -> InvalidParameterError:
        return InvalidParameterError(f"--scheduler: {address!r} {why}; expected an address like tcp://HOST:PORT "
                                     f"(schemes: {', '.join(SCHEMES)})")

    if not isinstance(address, str) or not address.strip():
        raise fail("is not an address")
    scheme, _, rest = address.rpartition("://") if "://" in address else ("tcp", "", address)
    if scheme not in SCHEMES:
        raise fail(f"has the unknown scheme {scheme!r}")
    host, colon, port = rest.rpartition(":")
    host = host.strip("[]")
    if not colon or not host or "/" in rest or any(c.isspace() for c in rest):
        raise fail("has no HOST:PORT")
    if not port.isdigit() or not 1 <= int(port) <= 65535:
        raise fail(f"has the port {port!r}, expected a number in 1..65535")
    return scheme, host, int(port)


def check_reachable(address: str, timeout: float = CONNECT_TIMEOUT) -> None:
    """Open (and close) a TCP connection to the scheduler; SweepError within ``timeout`` [s] when it fails."""
    _, host, port = check_address(address)
    try:
        with socket.create_connection((host, port), timeout=timeout):
            pass
    except TimeoutError as exc:
        raise SweepError(f"--scheduler: no answer from {address} within {timeout:g} s (connect timeout); is the "
                         "scheduler running and reachable from here?") from exc
    except OSError as exc:
        raise SweepError(f"--scheduler: cannot reach {address} ({exc.strerror or exc}); is the scheduler "
                         "running?") from exc


def _handshake(address: str, timeout: float) -> None:
    """Open a Dask comm to ``address`` and close it; TimeoutError after ``timeout`` [s].

    ``distributed.Client`` waits without bound for a peer that accepts TCP but never answers the Dask
    handshake; this check runs on its own event loop in a thread (so it also works under a running loop,
    e.g. in a notebook) and is cancelled at the timeout.
    """
    from distributed.comm import connect

    outcome: list[BaseException | None] = []

    async def shake() -> None:
        comm = await asyncio.wait_for(connect(address, timeout=timeout), timeout)
        await comm.close()

    def run() -> None:
        try:
            asyncio.run(shake())
            outcome.append(None)
        except BaseException as exc:  # handed to the calling thread
            outcome.append(exc)

    thread = threading.Thread(target=run, name="pinsmc-dask-handshake", daemon=True)
    thread.start()
    thread.join(timeout + 5.0)
    if not outcome:
        raise TimeoutError(f"no Dask handshake from {address} within {timeout:g} s")
    error = outcome[0]
    if isinstance(error, asyncio.TimeoutError | TimeoutError):
        raise TimeoutError(f"no Dask handshake from {address} within {timeout:g} s") from error
    if error is not None:
        raise OSError(f"{type(error).__name__}: {error}") from error


def _worker_check() -> str:
    import pinsmc

    return pinsmc.__version__


class DaskExecutor:
    """Run samples on a Dask cluster.

    Args:
        address: scheduler address of an existing cluster (``tcp://HOST:PORT``; reached within
            :data:`CONNECT_TIMEOUT` seconds or an error says so); ``None`` starts a ``distributed.LocalCluster``
            of ``workers`` single-threaded worker processes on the loopback interface (127.0.0.1).
        workers: local cluster size (default: every core); ignored with ``address``.
        connect_timeout: seconds the client waits for the scheduler at ``address`` [s].
    """

    def __init__(self, address: str | None = None, workers: int | None = None,
                 connect_timeout: float = CONNECT_TIMEOUT) -> None:
        self.address = address
        self.connect_timeout = connect_timeout
        self.workers = workers or cpu_count()
        self.name = f"dask {address}" if address else f"dask-local ({self.workers} workers)"
        self.cluster: Any = None
        self.client: Any = None

    def __enter__(self) -> DaskExecutor:
        require("distributed", "sweep")
        self._log_level = _QUIET.level
        _QUIET.setLevel(max(logging.WARNING, self._log_level))  # no scheduler/nanny chatter in our output
        from distributed import Client, LocalCluster

        if self.address is None:
            self.cluster = LocalCluster(n_workers=self.workers, threads_per_worker=1, processes=True,
                                        host="127.0.0.1", dashboard_address=None, silence_logs=logging.ERROR)
            self.client = Client(self.cluster)
            from pinsmc.sweep.dask_plugin import ExitWithClient

            self.client.register_plugin(ExitWithClient(os.getpid()), name="pinsmc-exit-with-client")
        else:
            try:
                _handshake(self.address, self.connect_timeout)
                self.client = Client(self.address, timeout=self.connect_timeout)
            except (OSError, TimeoutError) as exc:
                raise SweepError(f"--scheduler: could not connect to the Dask scheduler at {self.address} within "
                                 f"{self.connect_timeout:g} s (connect timeout): {exc}") from exc
        try:
            versions = self.client.run(_worker_check)
        except Exception as exc:
            self.__exit__(type(exc), exc, None)
            raise SweepError(f"the Dask workers cannot run pinsmc ({type(exc).__name__}: {exc}); install pinsmc "
                             "in the workers' environment") from exc
        log.debug("Dask workers: %s", versions)
        return self

    def __exit__(self, *exc: object) -> None:
        client, cluster, self.client, self.cluster = self.client, self.cluster, None, None
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
        _QUIET.setLevel(getattr(self, "_log_level", logging.NOTSET))

    def run(self, sweep: Sweep | Batch, indices: Sequence[int], on_done: OnDone) -> None:
        from distributed import as_completed
        from distributed.scheduler import KilledWorker

        if self.client is None:
            raise RuntimeError("DaskExecutor.run outside its 'with' block")
        prefix = f"pinsmc-sweep-{sweep.hash[:16]}-"
        futures = [self.client.submit(task_of(sweep), sweep, i, key=f"{prefix}{i}") for i in indices]
        index_of = {f.key: i for f, i in zip(futures, indices, strict=True)}
        lost: list[int] = []  # samples whose workers kept dying: not results, so not recorded (a rerun retries)
        try:
            # the futures are tracked on their own client's event loop: as_completed defaults to the *current*
            # client's loop, which is another client's when the caller works inside `with Client(...)`, and an
            # asyncio.Event of a future then gets bound to the wrong loop (RuntimeError, depending on timing)
            for future in as_completed(futures, loop=self.client.loop):
                index = index_of[future.key]
                if future.status != "finished":
                    error = future.exception() if future.status == "error" else None
                    if not isinstance(error, KilledWorker):
                        raise SweepError(f"sample {index} could not run on the cluster ({future.status}: "
                                         f"{type(error).__name__}: {error}); the finished samples are saved, rerun "
                                         "to resume", file=sweep.path)
                    lost.append(index)
                    continue
                record = future.result()
                future.release()
                on_done(index, record)
        finally:
            self.client.cancel([f for f in futures if not f.done()])
        if lost:
            raise SweepError(f"{len(lost)} samples kept killing their Dask workers (KilledWorker): "
                             f"{sorted(lost)[:10]}; the finished samples are saved, rerun the same command to retry "
                             "the others", file=sweep.path)
