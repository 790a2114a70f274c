"""The same batches on dask.distributed: jobs go to the workers in chunks (each chunk one
C++ batch on the worker, so a task is worth its scheduling overhead) and come back as a
pandas DataFrame of metrics with the design parameters as columns.

    from dask.distributed import Client
    client = Client("tcp://scheduler:8786")            # a real cluster
    df = hl.distributed.run_batch(jobs, metrics=fn, client=client, columns={"a": areas})

Without a client, a LocalCluster with one single-threaded worker per core is started and
closed again. Every worker needs hydrolink installed (the same version). On one 2-core
machine the local cluster beats hl.run_batch from about 5 000 designs on (1.4-1.5x from
20 000: each worker's Python runs in a process of its own) and loses below about 2 000
(its start, ~1 s): docs/performance.md, "run_batch or hl.distributed".

Chunks by default follow the measured cost of a job (:func:`plan_chunks`): the first job
of each worker goes alone, timed on the worker; the rest are cut into runs of consecutive
jobs of about ``TARGET_CHUNK`` seconds each (a job's cost estimated as the pilots' seconds
per simulated second times its simulated duration), at least two chunks per worker and
their number a multiple of the workers, so the workers finish together. ``chunk_size=k``
gives fixed chunks of k jobs instead.

With ``out=`` (a folder) the rows are not sent back: each task is a partition of jobs that
its worker runs (in chunks, as hl.run_batch) and writes as one Parquet file of the dataset
``out`` (one file per partition, renamed into place when complete; the folder must be one
the workers can write: local, or shared by a cluster), and a rerun skips the jobs already
there, as hl.run_batch(..., out=...). Jobs may then be any iterable: a list or a generator,
read by the client as the partitions are sent (at most two per worker in flight), or a
lazy Sequence (any other class with ``__len__`` and ``__getitem__``, picklable, e.g.
:class:`hydrolink.batch.Designs`), sent to the workers once and indexed there, so the
client builds no job. Partitions aim at ``TARGET_PARTITION`` s of work each (measured on a
first pilot partition per worker), or ``chunk_size`` jobs."""

from __future__ import annotations

import itertools
import math
import os
import resource
import time
import uuid
from collections.abc import Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any, Dict, List, Optional, Tuple, Union, cast, overload

import numpy as np

from . import batch as _batch
from ._worker import show_progress
from .batch import (BatchResult, InvalidJobs, Job, JobError, Metrics, MetricsFunction, StudyFile, prepare_job,
                    run_batch as _local_batch, table)
from .simulation import RunArgs

if TYPE_CHECKING:
    import pandas as pd
    from dask.distributed import Client, Future


#: s of work a chunk aims at: Dask's cost per task (scheduling, pickling the jobs and the
#: metrics) is a few ms, so it stays around 1 % of a chunk (benchmarks/dask_chunking.py).
TARGET_CHUNK = 0.5
#: s of work a partition written to ``out=`` aims at: one file of the dataset each; while it
#: runs its worker holds its jobs (about 10 kB each with their Config) and rows.
TARGET_PARTITION = 10.0
#: jobs of each worker's first (pilot) partition, timed to size the others.
PILOT = 32
#: the most jobs a partition is given by default.
MAX_PARTITION = 100_000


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


def _check_chunk_size(chunk_size: object) -> None:
    if chunk_size is not None and (isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1):
        raise ValueError(f"chunk_size: expected an int >= 1 or None, got {chunk_size!r}")


def _durations(jobs: Sequence[Job], on_error: str) -> Tuple[List[float], List[Tuple[int, str]]]:
    """Every job checked (nothing kept but its simulated duration, what its cost is taken
    proportional to): the durations (0 for a refused job) and the refused (index, reason);
    with on_error="raise" InvalidJobs names every bad job."""
    durations: List[float] = []
    errors: List[Tuple[int, str]] = []
    for i, job in enumerate(jobs):
        try:
            durations.append(_duration(prepare_job(job)[1]))
        except ValueError as e:
            errors.append((i, str(e)))
            durations.append(0.0)
    if errors and on_error == "raise":
        raise InvalidJobs(errors, len(jobs))
    return durations, errors


def _own_cluster() -> Tuple[Any, Client]:
    from dask.distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=max(1, os.cpu_count() or 1), threads_per_worker=1, processes=True,
                           dashboard_address=None)
    return cluster, Client(cluster)


@overload
def run_batch(jobs: Iterable[Job], metrics: MetricsFunction, client: Optional[Client] = None,
              chunk_size: Optional[int] = None, columns: Optional[Mapping[str, Sequence[object]]] = None,
              progress: Optional[bool] = None, threads_per_task: int = 1, *, out: None = None,
              on_error: str = "raise") -> pd.DataFrame: ...


@overload
def run_batch(jobs: Iterable[Job], metrics: MetricsFunction, client: Optional[Client] = None,
              chunk_size: Optional[int] = None, columns: Optional[Mapping[str, Sequence[object]]] = None,
              progress: Optional[bool] = None, threads_per_task: int = 1, *, out: Union[str, os.PathLike[str]],
              on_error: str = "raise") -> StudyFile: ...


def run_batch(jobs: Iterable[Job], metrics: MetricsFunction, client: Optional[Client] = None,
              chunk_size: Optional[int] = None, columns: Optional[Mapping[str, Sequence[object]]] = None,
              progress: Optional[bool] = None, threads_per_task: int = 1, *,
              out: Optional[Union[str, os.PathLike[str]]] = None,
              on_error: str = "raise") -> Union[pd.DataFrame, StudyFile]:
    """Run ``jobs`` (as hl.run_batch) on Dask and return hl.batch.table(...) of their
    metrics, or with ``out`` write them to the Parquet dataset ``out`` (one file per
    partition, resumable: module docstring) and return a StudyFile (with each worker's peak
    memory). Every job is checked first, all of them: ``on_error="raise"`` (default) refuses
    the batch with an InvalidJobs naming every bad job, "skip" runs the others (a bad job's
    row has the error; with ``out`` it is not written and is listed in ``.invalid``).
    ``metrics`` (of ``(result)`` or ``(result, job)``) must be picklable (a module-level
    function); ``chunk_size`` jobs per task, by default chosen from the measured cost of the
    first jobs (module docstring); ``progress``: as for hl.run_batch.
    Needs ``pip install "hydrolink[dask]"``."""
    _batch._check_options(None, on_error, _batch.CHUNK_SIZE)
    _check_chunk_size(chunk_size)
    if out is not None:
        if columns is not None:
            raise ValueError("columns: not with out= (rows on disk carry the job index 'job'; put design parameters "
                             "in the rows with metrics(result, job))")
        return _run_to_files(jobs, metrics, client, chunk_size, progress, threads_per_task, out, on_error)
    if isinstance(jobs, (dict, str)) or not isinstance(jobs, Sequence):
        raise ValueError(f"jobs: expected a sequence of job dicts (or give out= to stream any iterable to files), "
                         f"got {type(jobs).__name__}")
    durations, invalid = _durations(jobs, on_error)
    refused = {i: why for i, why in invalid}
    runnable = [i for i in range(len(jobs)) if i not in refused]
    try:
        from dask.distributed import as_completed
    except ImportError as e:
        raise ImportError('hl.distributed needs dask.distributed: pip install "hydrolink[dask]"') from e

    own = client is None
    cluster = None
    if client is None:
        cluster, client = _own_cluster()
    try:
        n_workers = max(1, len(client.scheduler_info().get("workers", {})))
        n = len(runnable)
        if chunk_size is not None:
            chunks = [(i, min(i + chunk_size, n)) for i in range(0, n, chunk_size)]
        else:  # pilots: each worker's first job alone, timed
            chunks = [(i, i + 1) for i in range(min(n_workers, n))]
        pending = n - chunks[-1][1] if chunks else 0

        def submit(spans: List[Tuple[int, int]]) -> "List[Future[Tuple[float, List[BatchResult]]]]":
            return list(client.map(_run_chunk, [[jobs[runnable[k]] for k in range(a, b)] for a, b in spans],
                                   metrics=metrics, threads=threads_per_task, pure=False))

        futures = submit(chunks)
        index = {f.key: k for k, f in enumerate(futures)}
        done: Dict[int, List[BatchResult]] = {}
        bar = None
        if show_progress(progress):
            from tqdm.auto import tqdm

            bar = tqdm(total=n, desc="runs (dask)", unit="run", leave=False)
        ready = as_completed(futures)
        for fut in ready:
            k = index[fut.key]
            elapsed, done[k] = fut.result()
            if bar is not None:
                bar.update(chunks[k][1] - chunks[k][0])
            if pending:  # the first pilot is back: plan the rest from its cost
                a, b = chunks[k]
                rate = elapsed / max(sum(durations[runnable[i]] for i in range(a, b)), 1e-9)
                first = n - pending
                rest = [(first + s, first + e) for s, e in
                        plan_chunks([rate * durations[runnable[i]] for i in range(first, n)], n_workers)]
                more = submit(rest)
                index.update({f.key: len(chunks) + j for j, f in enumerate(more)})
                chunks += rest
                ready.update(more)
                pending = 0
        if bar is not None:
            bar.close()
        ran = iter(r for k in range(len(chunks)) for r in done[k])
        # indices inside a chunk are local: renumber the errors to the whole batch
        results: List[BatchResult] = []
        for i in range(len(jobs)):
            if i in refused:
                results.append(JobError(i, "ValueError", refused[i]))
                continue
            r = next(ran)
            results.append(JobError(i, r.kind, r.message, r.t, r.flag) if isinstance(r, JobError) else r)
        return table(results, columns)
    finally:
        if own:
            client.close()
            if cluster is not None:
                cluster.close()


# --- streaming to a Parquet dataset ------------------------------------------------------

#: A partition's jobs as a task gets them: a list of the jobs themselves, or (the lazy
#: sequence, sent once, and the span [start, stop) of its indices).
Source = Union[List[Job], Tuple[Sequence[Job], int, int]]


def _partition_jobs(source: Source, indices: "np.ndarray[Any, np.dtype[np.int64]]") -> Iterable[Job]:
    if isinstance(source, list):
        return source
    seq, _, _ = source
    return (seq[i] for i in indices)


def _run_partition(source: Source, indices: "np.ndarray[Any, np.dtype[np.int64]]", on_disk: Dict[int, str],
                   metrics: MetricsFunction, threads: int, out: str, name: str, check_only: bool = False,
                   chunk_size: int = _batch.CHUNK_SIZE) -> Dict[str, object]:
    """On a worker: the partition's jobs (global ``indices``) run as hl.run_batch does and
    written as the file ``name`` of the dataset ``out`` (jobs ``on_disk`` with the same key
    skipped); returns counts, the refused jobs, seconds, and this worker's peak RSS.
    ``check_only``: only check the jobs (the first pass of on_error="raise")."""
    from .output import study_file

    start = time.perf_counter()
    local_done = study_file.Done(np.array([k for k, i in enumerate(indices) if int(i) in on_disk], np.int64),
                                 study_file.keys_array([on_disk[int(i)] for i in indices if int(i) in on_disk]))
    jobs = _partition_jobs(source, indices)
    report: Dict[str, object] = {"ran": 0, "failed": 0, "skipped": 0}
    invalid: List[Tuple[int, str]] = []
    if check_only:
        for k, job in enumerate(jobs):
            i = int(indices[k])
            try:
                prepare_job(job)
                if i in on_disk and study_file.job_key(job) != on_disk[i]:
                    raise ValueError(_batch.DIFFERS)
            except ValueError as e:
                invalid.append((i, str(e)))
    else:
        writer = study_file.Writer(out, name=name, commit_seconds=math.inf)
        counts: Dict[str, int] = {"skipped": 0}
        rows = 0
        try:
            for k, key, outcome in _batch._outcomes(jobs, threads=threads, progress=False, metrics=metrics,
                                                    on_error="skip", chunk_size=chunk_size, keyed=True,
                                                    done=local_done, counts=counts):
                i = int(indices[k])
                if isinstance(outcome, JobError):
                    if outcome.kind == "ValueError":
                        invalid.append((i, outcome.message))
                        continue
                    writer.add(i, key, None, f"{outcome.kind}: {outcome.message}")
                    report["failed"] = cast(int, report["failed"]) + 1
                else:
                    writer.add(i, key, cast(Metrics, outcome))
                report["ran"] = cast(int, report["ran"]) + 1
                rows += 1
                if rows % chunk_size == 0:
                    writer.flush()
        finally:
            writer.close()
        report["skipped"] = counts["skipped"]
    report.update(invalid=invalid, seconds=time.perf_counter() - start, pid=os.getpid(),
                  peak_rss_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0)
    return report


def _run_to_files(jobs: Iterable[Job], metrics: MetricsFunction, client: Optional[Client],
                  chunk_size: Optional[int], progress: Optional[bool], threads: int,
                  out: Union[str, os.PathLike[str]], on_error: str) -> StudyFile:
    """run_batch(..., out=...): partitions streamed to the workers, each written as a file."""
    from .output import study_file

    _batch._check_jobs_argument(jobs)
    try:
        from dask.distributed import as_completed
    except ImportError as e:
        raise ImportError('hl.distributed needs dask.distributed: pip install "hydrolink[dask]"') from e
    path = str(study_file._check_path(out))
    study_file.Writer.remove_stale(path)
    done = study_file.read_done(path)
    lazy = isinstance(jobs, Sequence) and not isinstance(jobs, (list, tuple))
    one_shot = iter(jobs) is jobs
    total = len(jobs) if isinstance(jobs, Sequence) else None
    # Unique per call: two runs into one folder within a second (a resume) must not overwrite
    # each other's part files, which are named by session and first job.
    session = f"{time.strftime('%Y%m%dT%H%M%S')}-{uuid.uuid4().hex[:12]}"

    own = client is None
    cluster = None
    if client is None:
        cluster, client = _own_cluster()
    bar = None
    try:
        n_workers = max(1, len(client.scheduler_info().get("workers", {})))
        shared = client.scatter(jobs, broadcast=True) if lazy else None  # the lazy sequence, once per worker

        read = [0]  # jobs read so far (an iterator's next index)

        def partitions(sizes: Iterable[int]) -> Iterable[Tuple[Source, "np.ndarray[Any, np.dtype[np.int64]]"]]:
            """(source, indices) of consecutive partitions of the given sizes."""
            numbered = enumerate(jobs)
            for size in sizes:
                if lazy:
                    assert total is not None
                    start, stop = read[0], min(total, read[0] + size)
                    if start >= stop:
                        return
                    read[0] = stop
                    yield (cast(Sequence[Job], shared), start, stop), np.arange(start, stop, dtype=np.int64)
                else:
                    part = list(itertools.islice(numbered, size))
                    if not part:
                        return
                    read[0] += len(part)
                    yield [j for _, j in part], np.array([i for i, _ in part], dtype=np.int64)

        def on_disk(indices: "np.ndarray[Any, np.dtype[np.int64]]") -> Dict[int, str]:
            lo, hi = np.searchsorted(done.index, [indices[0], indices[-1] + 1]) if indices.size else (0, 0)
            return {int(done.index[k]): bytes(done.key[k]).hex() for k in range(int(lo), int(hi))}

        def submit(source: Source, indices: "np.ndarray[Any, np.dtype[np.int64]]", check_only: bool = False) -> Any:
            return client.submit(_run_partition, source, indices, on_disk(indices), metrics, threads, path,
                                 f"part-{session}-{int(indices[0]):09d}.parquet", check_only, pure=False)

        if on_error == "raise" and not one_shot:  # the first pass, on the workers: every bad job named before any runs
            errors: List[Tuple[int, str]] = []
            check = chunk_size or max(PILOT, math.ceil((total or 0) / (4 * n_workers)))
            for fut in as_completed([submit(src, idx, True) for src, idx in partitions(itertools.repeat(check))]):
                errors += cast(List[Tuple[int, str]], fut.result()["invalid"])
            read[0] = 0
            if errors:
                raise InvalidJobs(sorted(errors), total)

        if show_progress(progress):
            from tqdm.auto import tqdm

            bar = tqdm(total=None if total is None else total - len(done), desc="runs (dask)", unit="run",
                       leave=False, dynamic_ncols=True)
        size = [chunk_size or PILOT]  # jobs a partition: the pilots', then from their cost
        planned = chunk_size is not None

        def sizes() -> Iterable[int]:
            yield from [size[0]] * n_workers
            while True:
                yield size[0]

        source = partitions(sizes())
        ready = as_completed()
        in_flight = 0
        for src, idx in itertools.islice(source, n_workers):
            ready.add(submit(src, idx))
            in_flight += 1
        totals: Dict[str, int] = {"ran": 0, "failed": 0, "skipped": 0}
        invalid: List[Tuple[int, str]] = []
        peaks: Dict[int, float] = {}
        stopped = False
        for fut in ready:
            report = fut.result()
            in_flight -= 1
            for k in totals:
                totals[k] += cast(int, report[k])
            invalid += cast(List[Tuple[int, str]], report["invalid"])
            pid = cast(int, report["pid"])
            peaks[pid] = max(peaks.get(pid, 0.0), cast(float, report["peak_rss_mb"]))
            if bar is not None:
                bar.update(cast(int, report["ran"]) + len(cast(List[object], report["invalid"])))
            if not planned and cast(int, report["ran"]):  # the next partitions of about TARGET_PARTITION s, at the
                per_job = cast(float, report["seconds"]) / cast(int, report["ran"])  # cost the last one measured
                size[0] = int(min(MAX_PARTITION, max(PILOT, TARGET_PARTITION / max(per_job, 1e-6))))
            if invalid and on_error == "raise":  # read once (an iterator): the rest only checked
                stopped = True
            if not stopped:
                for src, idx in itertools.islice(source, 2 * n_workers - in_flight):
                    ready.add(submit(src, idx))
                    in_flight += 1
        if stopped:
            for i, job in enumerate(jobs, read[0]):  # the jobs not yet read
                try:
                    prepare_job(job)
                except ValueError as e:
                    invalid.append((i, str(e)))
            raise InvalidJobs(sorted(invalid), total, what=(
                f"the jobs were read once, as they came (an iterator): {totals['ran']} ran in the partitions sent "
                f"before the first bad job was found; give a list or another sequence to have every job checked "
                f"before any runs"))
        return StudyFile(path, totals["ran"], totals["failed"], totals["skipped"], tuple(sorted(invalid)),
                         tuple(sorted(peaks.values())))
    finally:
        if bar is not None:
            bar.close()
        if own:
            client.close()
            if cluster is not None:
                cluster.close()
