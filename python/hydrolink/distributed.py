"""The same batches on dask.distributed: jobs go to the workers in chunks (each chunk one
C++ batch on the worker, so a task is worth its scheduling overhead) and come back as a
pandas DataFrame of metrics with the design parameters as columns.

    from dask.distributed import Client
    client = Client("tcp://scheduler:8786")            # a real cluster
    df = hl.distributed.run_batch(jobs, metrics=fn, client=client, columns={"a": areas})

Without a client, a LocalCluster with one single-threaded worker per core is started and
closed again. Every worker needs hydrolink installed (the same version)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Dict, List, Optional

from ._worker import show_progress
from .batch import BatchResult, Job, JobError, MetricsFunction, prepare_jobs, run_batch as _local_batch, table

if TYPE_CHECKING:
    import pandas as pd
    from dask.distributed import Client


def _run_chunk(jobs: List[Job], metrics: MetricsFunction, threads: int) -> List[BatchResult]:
    return _local_batch(jobs, threads=threads, progress=False, metrics=metrics)


def run_batch(jobs: Sequence[Job], metrics: MetricsFunction, client: Optional[Client] = None,
              chunk_size: Optional[int] = None, columns: Optional[Mapping[str, Sequence[object]]] = None,
              progress: Optional[bool] = None, threads_per_task: int = 1) -> pd.DataFrame:
    """Run ``jobs`` (as hl.run_batch) on Dask and return hl.batch.table(...) of their
    metrics. Every job is checked here first (ValueError naming the job and key, before
    anything is sent). ``metrics`` (of ``(result)`` or ``(result, job)``) must be picklable (a
    module-level function); chunk_size defaults to about four chunks per worker;
    ``progress``: as for hl.run_batch. Needs ``pip install "hydrolink[dask]"``."""
    prepare_jobs(jobs)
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
        size = chunk_size or max(1, math.ceil(len(jobs) / (4 * n_workers)))
        chunks = [list(jobs[i:i + size]) for i in range(0, len(jobs), size)]
        futures = client.map(_run_chunk, chunks, metrics=metrics, threads=threads_per_task, pure=False)
        index = {f.key: k for k, f in enumerate(futures)}
        done: Dict[int, List[BatchResult]] = {}
        bar = None
        if show_progress(progress):
            from tqdm.auto import tqdm

            bar = tqdm(total=len(jobs), desc="runs (dask)", unit="run", leave=False)
        for fut in as_completed(futures):
            k = index[fut.key]
            done[k] = fut.result()
            if bar is not None:
                bar.update(len(chunks[k]))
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
