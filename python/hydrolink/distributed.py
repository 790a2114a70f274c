"""The same batches on dask.distributed: jobs go to the workers in chunks (each chunk one
C++ batch on the worker, so a task is worth its scheduling overhead) and come back as a
pandas DataFrame of metrics with the design parameters as columns.

    from dask.distributed import Client
    client = Client("tcp://scheduler:8786")            # a real cluster
    df = hl.distributed.run_batch(jobs, metrics=fn, client=client, columns={"a": areas})

Without a client, a LocalCluster with one single-threaded worker per core is started and
closed again. Every worker needs hydrolink installed (the same version).

Chunks by default follow the measured cost of a job (:func:`plan_chunks`): the first job
of each worker goes alone, timed on the worker; the rest are cut into runs of consecutive
jobs of about ``TARGET_CHUNK`` seconds each (a job's cost estimated as the pilots' seconds
per simulated second times its simulated duration), at least two chunks per worker and
their number a multiple of the workers, so the workers finish together. ``chunk_size=k``
gives fixed chunks of k jobs instead."""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Dict, List, Optional, Tuple

import numpy as np

from ._worker import show_progress
from .batch import BatchResult, Job, JobError, MetricsFunction, prepare_jobs, run_batch as _local_batch, table
from .simulation import RunArgs

if TYPE_CHECKING:
    import pandas as pd
    from dask.distributed import Client, Future


#: s of work a chunk aims at: Dask's cost per task (scheduling, pickling the jobs and the
#: metrics) is a few ms, so it stays around 1 % of a chunk (benchmarks/dask_chunking.py).
TARGET_CHUNK = 0.5


def _run_chunk(jobs: List[Job], metrics: MetricsFunction, threads: int) -> Tuple[float, List[BatchResult]]:
    """The chunk's results and the seconds they took on the worker."""
    start = time.perf_counter()
    results = _local_batch(jobs, threads=threads, progress=False, metrics=metrics)
    return time.perf_counter() - start, results


def plan_chunks(costs: Sequence[float], n_workers: int, target: float = TARGET_CHUNK) -> List[Tuple[int, int]]:
    """Consecutive chunks [(start, stop)] of jobs of estimated ``costs`` [s]: as many chunks
    as make each about ``target`` s, at least two per worker, rounded up to a multiple of
    the workers (so equal jobs end together) and at most one per job; the jobs are cut
    where their cumulative cost crosses equal shares (a job belongs to the share its
    middle falls in), so a costly job is a chunk of its own."""
    n = len(costs)
    if n == 0:
        return []
    w = max(1, int(n_workers))
    cost = np.maximum(np.asarray(costs, dtype=float), 0.0)
    total = float(cost.sum())
    wanted = max(2 * w, math.ceil(total / target)) if total > 0 else 2 * w
    m = min(n, math.ceil(wanted / w) * w)
    middle = np.cumsum(cost) - 0.5 * cost
    share = np.minimum((middle / total * m).astype(int), m - 1) if total > 0 else np.arange(n) * m // n
    starts = np.flatnonzero(np.diff(share, prepend=-1))
    return [(int(a), int(b)) for a, b in zip(starts, list(starts[1:]) + [n])]


def _duration(prepared_args: RunArgs) -> float:
    """The simulated duration [s] of a prepared job (its output grid's span): what a job's
    cost is taken to be proportional to."""
    times = prepared_args[3]
    return max(float(times[-1] - times[0]), 1e-9) if len(times) else 1e-9


def run_batch(jobs: Sequence[Job], metrics: MetricsFunction, client: Optional[Client] = None,
              chunk_size: Optional[int] = None, columns: Optional[Mapping[str, Sequence[object]]] = None,
              progress: Optional[bool] = None, threads_per_task: int = 1) -> pd.DataFrame:
    """Run ``jobs`` (as hl.run_batch) on Dask and return hl.batch.table(...) of their
    metrics. Every job is checked here first (ValueError naming the job and key, before
    anything is sent). ``metrics`` (of ``(result)`` or ``(result, job)``) must be picklable (a
    module-level function); ``chunk_size`` jobs per task, by default chosen from the
    measured cost of the first jobs (module docstring); ``progress``: as for hl.run_batch.
    Needs ``pip install "hydrolink[dask]"``."""
    prepared = prepare_jobs(jobs)
    if chunk_size is not None and (isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1):
        raise ValueError(f"chunk_size: expected an int >= 1 or None, got {chunk_size!r}")
    try:
        from dask.distributed import Client, LocalCluster, as_completed
    except ImportError as e:
        raise ImportError('hl.distributed needs dask.distributed: pip install "hydrolink[dask]"') from e

    own = client is None
    cluster = None
    if client is None:
        import os

        cluster = LocalCluster(n_workers=max(1, os.cpu_count() or 1), threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    try:
        n_workers = max(1, len(client.scheduler_info().get("workers", {})))
        if chunk_size is not None:
            chunks = [(i, min(i + chunk_size, len(jobs))) for i in range(0, len(jobs), chunk_size)]
        else:  # pilots: each worker's first job alone, timed
            chunks = [(i, i + 1) for i in range(min(n_workers, len(jobs)))]
        pending = len(jobs) - chunks[-1][1] if chunks else 0

        def submit(spans: List[Tuple[int, int]]) -> "List[Future[Tuple[float, List[BatchResult]]]]":
            return list(client.map(_run_chunk, [list(jobs[a:b]) for a, b in spans], metrics=metrics,
                                   threads=threads_per_task, pure=False))

        futures = submit(chunks)
        index = {f.key: k for k, f in enumerate(futures)}
        done: Dict[int, List[BatchResult]] = {}
        bar = None
        if show_progress(progress):
            from tqdm.auto import tqdm

            bar = tqdm(total=len(jobs), desc="runs (dask)", unit="run", leave=False)
        ready = as_completed(futures)
        for fut in ready:
            k = index[fut.key]
            elapsed, done[k] = fut.result()
            if bar is not None:
                bar.update(chunks[k][1] - chunks[k][0])
            if pending:  # the first pilot is back: plan the rest from its cost
                a, b = chunks[k]
                rate = elapsed / sum(_duration(prepared[i][1]) for i in range(a, b))
                first = len(jobs) - pending
                rest = [(first + s, first + e) for s, e in
                        plan_chunks([rate * _duration(p[1]) for p in prepared[first:]], n_workers)]
                more = submit(rest)
                index.update({f.key: len(chunks) + j for j, f in enumerate(more)})
                chunks += rest
                ready.update(more)
                pending = 0
        if bar is not None:
            bar.close()
        results = [r for k in range(len(chunks)) for r in done[k]]
        # indices inside a chunk are local: renumber the errors to the whole batch
        results = [JobError(i, r.kind, r.message, r.t, r.flag) if isinstance(r, JobError) else r
                   for i, r in enumerate(results)]
        return table(results, columns)
    finally:
        if own:
            client.close()
            if cluster is not None:
                cluster.close()
