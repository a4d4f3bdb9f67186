"""Independent tasks on worker processes: in this process, a local Dask cluster, or a remote one.

``Executor(workers=..., scheduler=...).run(fn, payloads)`` yields ``(index, result)`` as tasks
finish, in completion order (``run_tasks`` does both in one call). One worker and no scheduler runs the tasks here, one after the
other (no processes to start; an exception propagates at once). Several workers start a
``dask.distributed.LocalCluster`` of single-threaded worker processes on the loopback address;
a scheduler address (``tcp://host:port``) connects to a running Dask cluster instead, which is
how a campaign goes to an HPC queue (dask-jobqueue) or Kubernetes (dask-kubernetes): they start
the scheduler and workers, this module only submits. A lost worker's tasks are rerun by Dask on
another worker. ``fn`` must be importable by the workers (a module-level function of an
installed package), and results must not depend on which process computes them.
"""

from __future__ import annotations

import logging
import os
import re
import time
import uuid
from concurrent.futures import CancelledError
from typing import Callable, Iterator, Sequence

CONNECT_TIMEOUT_S = 10.0
_ADDRESS = re.compile(r"^(tcp|tls|ws|wss)://[^\s/:]+:\d+$")


WARM_PRIORITY = 10**9  # a local worker's ``warm`` runs before any task given to it
MAX_RESUBMITS = 2  # per task, after a lost worker took its payload


class SchedulerError(RuntimeError):
    """The Dask scheduler cannot be reached or the address is malformed."""


def default_workers() -> int:
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1))


def check_workers(workers: int) -> int:
    if isinstance(workers, bool) or int(workers) != workers or workers < 1:
        raise ValueError(f"--workers {workers!r}: expected a positive number of worker processes")
    return int(workers)


def check_address(address: str) -> str:
    if not _ADDRESS.match(address or ""):
        raise SchedulerError(f"--scheduler {address!r}: expected a Dask scheduler address such as tcp://10.0.0.5:8786")
    return address


def connect(address: str, timeout_s: float = CONNECT_TIMEOUT_S):
    """A ``dask.distributed.Client`` on ``address``, or SchedulerError within ``timeout_s``."""
    from dask.distributed import Client

    check_address(address)
    try:
        return Client(address, timeout=f"{timeout_s}s", set_as_default=False)
    except (OSError, TimeoutError) as exc:
        raise SchedulerError(f"Dask scheduler {address} not reachable within {timeout_s:g} s: {exc}") from None


# What a worker imports before its first task; the fork server imports them once for all workers.
PRELOAD = ("distributed", "numpy", "scipy", "mujoco", "rig.campaign.runs", "rig.model.build", "rig.experiment.loop",
           "rig.analysis.disturbance_gain", "rig.controllers.suite")


def start_method() -> str:
    """How a local worker process starts: forked from a fork server where the platform has one
    (a fresh single-threaded process that imports ``PRELOAD`` once, then forks each worker with
    those imports made: measured in the README, Scaling), else spawned (Dask's default, each
    worker importing everything again). Not forked from this process: its threads (Rerun's,
    Dask's) would be missing in the child with their locks held (an identification recording
    on forked workers hung)."""
    import multiprocessing

    if "forkserver" not in multiprocessing.get_all_start_methods():
        return "spawn"
    from distributed.utils import get_mp_context

    with _config(multiprocessing_method="forkserver"):
        get_mp_context()  # Dask sets its own preload list once; ours, set after, replaces it
    multiprocessing.get_context("forkserver").set_forkserver_preload(list(PRELOAD))
    return "forkserver"


def stop_forkserver() -> None:
    """Stop this process's fork server (the next local cluster starts it again, its imports made
    anew): for a benchmark whose every round must start cold, as a new command does. Uses the
    standard library's own stop (``ForkServer._stop``, there for its tests); a no-op without it."""
    import multiprocessing.forkserver

    stop = getattr(multiprocessing.forkserver._forkserver, "_stop", None)
    if stop is not None:
        stop()


def _config(multiprocessing_method: str):
    import dask

    # No statistical profiler on the workers: it samples every task's stack every 10 ms for a
    # dashboard a campaign does not open (half of an idle worker's CPU, README Scaling).
    return dask.config.set({"distributed.worker.multiprocessing-method": multiprocessing_method,
                            "distributed.worker.profile.enabled": False})


def local_cluster(workers: int):
    """A LocalCluster of ``workers`` single-threaded processes on 127.0.0.1 and its Client."""
    from dask.distributed import Client, LocalCluster

    with _config(start_method()):
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address=None, silence_logs=logging.ERROR)
    return cluster, Client(cluster, set_as_default=False)


def process_cpu_s() -> float:
    """CPU time (s, user + system) of the calling process, all its threads."""
    import resource

    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


class Done:
    """A task computed at once in this process, with a Dask future's ``result`` (which raises
    what the task raised, as a future's does)."""

    def __init__(self, fn: Callable, args: tuple):
        self.value = self.error = None
        try:
            self.value = fn(*(a.result() if isinstance(a, Done) else a for a in args))
        except Exception as exc:  # noqa: BLE001 - re-raised by result(), where a future raises it
            self.error = exc

    def result(self):
        if self.error is not None:
            raise self.error
        return self.value


def submit_here(fn: Callable, *args, priority: int = 0) -> Done:
    """``Executor.submit`` without an executor: computed here at once."""
    return Done(fn, args)


class Executor:
    """Where tasks run: this process (one worker, no scheduler), a LocalCluster of ``workers``
    processes (started at once, so that it starts while the caller prepares its tasks), or
    the Dask cluster at ``scheduler`` (connected at once: an unreachable one fails here).
    ``warm``: an importable function each local worker runs on start (imports, caches).
    Close it (or use it as a context manager) to stop the cluster it started."""

    def __init__(self, workers: int = 1, scheduler: str | None = None, warm: Callable | None = None):
        self.cluster = self.client = None
        self.workers = check_workers(workers)
        t = time.perf_counter()
        if scheduler is not None:
            self.client = connect(scheduler)
        elif self.workers > 1:
            self.cluster, self.client = local_cluster(self.workers)
            if warm is not None:
                self._warming = [self.client.submit(warm, workers=[w], pure=False, allow_other_workers=False, priority=WARM_PRIORITY)
                                 for w in self.client.scheduler_info()["workers"]]
        self.start_s = time.perf_counter() - t  # s to start the cluster or connect (its workers may still be warming)
        self.workers_cpu_s: float | None = None  # a local cluster's workers' CPU time (s), taken at close

    @property
    def local(self) -> bool:
        """Whether the tasks run on this machine (in this process or a local cluster), seeing its files."""
        return self.client is None or self.cluster is not None

    def submit(self, fn: Callable, *args, priority: int = 0):
        """One task ``fn(*args)``: a Dask future on a cluster (``args`` may hold other futures: it
        waits for them on the cluster), else computed here at once. ``result()`` gives its value
        or raises what ``fn`` raised."""
        if self.client is None:
            return submit_here(fn, *args)
        return self.client.submit(fn, *args, pure=False, priority=int(priority))

    def run(self, fn: Callable, payloads: Sequence, names: Sequence[str] | None = None) -> Iterator[tuple[int, object]]:
        """Yield (index into ``payloads``, fn(payload)) as each task completes."""
        batch = self.batch(fn)
        batch.add(payloads, names)
        yield from batch

    def batch(self, fn: Callable) -> "Batch":
        """An empty ``Batch`` of ``fn`` tasks on this executor."""
        return Batch(self, fn)

    def close(self) -> None:
        if self.cluster is not None and self.client is not None:
            try:
                self.workers_cpu_s = float(sum(self.client.run(process_cpu_s).values()))
            except Exception:  # noqa: BLE001 - a figure for benchmarks only; closing must not fail for it
                self.workers_cpu_s = None
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()
        self.client = self.cluster = None

    def __enter__(self) -> "Executor":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def run_tasks(fn: Callable, payloads: Sequence, *, workers: int = 1, scheduler: str | None = None,
              names: Sequence[str] | None = None) -> Iterator[tuple[int, object]]:
    """``Executor(workers, scheduler).run(fn, payloads, names)``, the executor closed at the end."""
    with Executor(workers, scheduler) as ex:
        yield from ex.run(fn, payloads, names)


class Batch:
    """Tasks of one function added in parts while the first ones already run: ``add`` submits at
    once (on a cluster; in this process nothing runs until iterated), iterating yields (index in
    the order added, result) in completion order until every task added so far is done. A
    campaign adds its open-loop runs, designs its controllers meanwhile, adds theirs, then
    iterates."""

    def __init__(self, executor: Executor, fn: Callable):
        self.executor, self.fn = executor, fn
        self.payloads: list = []
        self.names: list[str] = []
        self.priorities: list[int] = []
        self._futures: list = []

    def __len__(self) -> int:
        return len(self.payloads)

    def add(self, payloads: Sequence, names: Sequence[str] | None = None, priorities: Sequence[int] | None = None) -> range:
        """Submit ``payloads``; returns their indices. ``priorities``: a cluster runs the waiting
        task of the highest first (default: in the order added)."""
        first = len(self.payloads)
        payloads = list(payloads)
        self.payloads += payloads
        self.names += [str(first + i) for i in range(len(payloads))] if names is None else list(names)
        self.priorities += [0] * len(payloads) if priorities is None else list(priorities)
        client = self.executor.client
        if client is not None and payloads:
            # Payloads go to the workers as data, not inside the task graph (identification's records
            # are tens of MB: embedded, every one would travel with the graph), and to every worker,
            # so that a lost worker loses no payload and Dask can rerun its task elsewhere.
            data = client.scatter(payloads, broadcast=True)
            if priorities is None:
                kw = {"key": [f"{self.fn.__name__}-{n}" for n in names]} if names is not None else {}  # else Dask's unique keys
                self._futures += client.map(self.fn, data, pure=False, **kw)
            else:
                self._futures += [client.submit(self.fn, d, pure=False, priority=int(pr),
                                                **({"key": f"{self.fn.__name__}-{n}"} if names is not None else {}))
                                  for d, n, pr in zip(data, names or [None] * len(data), priorities)]
        return range(first, len(self.payloads))

    def __iter__(self) -> Iterator[tuple[int, object]]:
        client = self.executor.client
        if client is None:
            for i, p in enumerate(self.payloads):
                yield i, self.fn(p)
            return
        if not self._futures:
            return
        from dask.distributed import as_completed

        index = {f.key: i for i, f in enumerate(self._futures)}
        retries = dict.fromkeys(range(len(self.payloads)), 0)
        pending = as_completed(self._futures, loop=client.loop)
        for fut in pending:
            i = index[fut.key]
            try:
                result = fut.result()
            except CancelledError:
                # A worker lost with the only copy of a payload (a restarted worker holds none):
                # send the payload again, with its task, a bounded number of times.
                if retries[i] >= MAX_RESUBMITS:
                    raise
                retries[i] += 1
                again = client.submit(self.fn, self.payloads[i], pure=False, priority=self.priorities[i],
                                      key=f"{self.fn.__name__}-{self.names[i]}-retry{retries[i]}-{uuid.uuid4().hex[:8]}")
                index[again.key] = i
                pending.add(again)
                continue
            yield i, result
