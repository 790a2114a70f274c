"""Batches of runs in C++ threads (GIL released), for design studies of thousands to
millions of simulations. A job is a dict of hl.simulate's keyword arguments with the
configuration under "config"; jobs may be any iterable (a list, or a generator that builds
them as they are needed).

A batch runs its jobs in chunks of ``chunk_size`` (one C++ batch each, the next chunk running
while the last one's results are reduced) and reduces each job as its chunk finishes: to the
``metrics`` dict asked for, or to its Result. So its memory does not grow with the number of
jobs: :func:`stream` yields the outcomes in job order, ``run_batch`` returns them as a list or,
with ``out=``, writes them as rows to a Parquet dataset that a rerun resumes
(hydrolink.output.study_file; read it with :func:`read`).

Every job is checked before any runs, all of them (:class:`InvalidJobs` names every bad job,
with ``on_error="skip"`` the others run); a job that fails while running reports its error
in its place (:class:`JobError`) and the batch goes on.

Tables (:func:`table`, :func:`read`) need pandas: ``pip install "hydrolink[dask]"``."""

from __future__ import annotations

import difflib
import inspect
import itertools
import os
from dataclasses import dataclass
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence, Sized
from typing import TYPE_CHECKING, Any, overload, Dict, List, Optional, Tuple, Union, cast

import numpy as np

from . import _core, validity
from ._worker import Background, show_progress
from .config import Config
from .full_vehicle import FullResult, FullVehicle
from .simulation import Result, RunArgs, _prepare, result_of, simulate
from .solver import default_method

if TYPE_CHECKING:
    import pandas as pd

    from .output.study_file import Done

#: One job: hl.simulate's keyword arguments by name, the configuration under "config".
Job = Mapping[str, object]
#: What a metrics function returns for one run: name -> value.
Metrics = Dict[str, float]
#: A run's result: a roll plane's Result or a full vehicle's FullResult.
AnyResult = Union[Result, FullResult]
#: A metrics function: of the result, or of the result and its job (a Result or a FullResult
#: as the job's vehicle: typed Any so that a function of either type is one).
MetricsFunction = Union[Callable[[Any], Metrics], Callable[[Any, Job], Metrics]]
#: One job's place in run_batch's answer.
BatchResult = Union[Result, FullResult, "JobError", Metrics]
#: A prepared job: (vehicle, the core's arguments, method, fidelity).
Prepared = Tuple[Union[Config, FullVehicle], RunArgs, str, str]

#: What a batch does with jobs that fail the check: refuse the batch ("raise", naming every
#: bad job) or run the others ("skip", each bad job a JobError of kind "ValueError").
ON_ERROR = ("raise", "skip")
#: Jobs a chunk: one C++ batch. Its full results (about 180 kB a half-second run at 1 ms
#: output) are alive until it is reduced, two chunks at a time; a few hundred keep both
#: cores busy (a chunk's last job alone on one core is a small share of it).
CHUNK_SIZE = 256
#: The largest chunk_size accepted.
MAX_CHUNK_SIZE = 1_000_000


@dataclass(frozen=True)
class JobError:
    """The failure of one job: kind "SimulationError" (with t, flag and the message) or
    "cancelled" while running, or "ValueError" for a job refused by the check with
    ``on_error="skip"``."""

    index: int  #: -, the job's place in the batch, from 0
    kind: str  #: -, "SimulationError", "cancelled" or "ValueError"
    message: str  #: -, what went wrong
    t: float = float("nan")  #: s, the time the run reached (NaN: none)
    flag: str = ""  #: -, the solver's flag (e.g. "CV_TOO_MUCH_WORK"), "" when cancelled

    def __bool__(self) -> bool:  # a failed job is falsy: [r for r in results if r]
        return False


class InvalidJobs(ValueError):
    """The jobs of a batch that failed its check, all of them: ``errors`` is
    ((index, reason), ...); the message one line "jobs[i]: reason" each."""

    def __init__(self, errors: Sequence[Tuple[int, str]], total: Optional[int] = None,
                 what: str = "none ran: fix them, or run the others with on_error='skip'") -> None:
        self.errors: Tuple[Tuple[int, str], ...] = tuple(errors)
        lines = [f"jobs[{i}]: {reason}" for i, reason in self.errors]
        n = len(self.errors)
        of = f" of {total}" if total is not None else ""
        super().__init__("\n".join(lines + [f"({n} invalid job{'s' if n != 1 else ''}{of}; {what})"]))


#: Why a job is refused whose index is in the output folder with another job's digest.
DIFFERS = ("differs from the job of this index already in the output folder (another study there? give another out=, "
           "or delete the folder to start again)")

#: A job's keys: simulate()'s arguments, its vehicle (roll plane or full) under "config".
JOB_KEYS = ("config",) + tuple(p for p in inspect.signature(simulate).parameters if p != "vehicle")


def _check_keys(job: object) -> None:
    """ValueError (the reason alone) unless ``job`` is a dict with "config" and known keys
    only (an unknown key is named with the nearest known one)."""
    if not isinstance(job, dict):
        raise ValueError(f"expected a dict of hl.simulate arguments with 'config', got {type(job).__name__}")
    for key in job:
        if key not in JOB_KEYS:
            near = difflib.get_close_matches(str(key), JOB_KEYS, n=1)
            hint = f"; did you mean {near[0]!r}?" if near else ""
            raise ValueError(f"unknown key {key!r}{hint} (known keys: {', '.join(JOB_KEYS)})")
    if "config" not in job:
        raise ValueError(f"expected the key 'config' (the vehicle: hl.preset(...), hl.load_vehicle(...)), got keys {sorted(map(str, job))}")
    if "on_error" in job:
        raise ValueError("on_error: a batch reports failed jobs as hl.JobError; drop the key")


def check_job(index: int, job: object) -> None:
    """ValueError "jobs[i]: ..." unless ``job`` is a dict with "config" and known keys only
    (an unknown key is named with the nearest known one)."""
    try:
        _check_keys(job)
    except ValueError as e:
        raise ValueError(f"jobs[{index}]: {e}") from None


def prepare_job(job: object) -> Prepared:
    """Check one job and build its C++ arguments: (config, arguments, method, fidelity);
    ValueError "<key>: ..." (without the job's index) if it is bad."""
    _check_keys(job)
    kw = dict(cast(Job, job))
    cfg = kw.pop("config")
    # The keys are checked above and every value by _prepare, at run time: a job's values
    # are not known statically.
    if not isinstance(cfg, (Config, FullVehicle)):
        raise ValueError(f"config: expected a hydrolink vehicle (hl.preset(...), hl.load_vehicle(...)), got "
                         f"{type(cfg).__name__}")
    args = _prepare(cfg, **kw)[0]  # type: ignore[arg-type]
    fidelity = str(kw.get("fidelity", "incompressible"))
    return cfg, args, str(kw.get("method") or default_method(fidelity)), fidelity


def _check_jobs_argument(jobs: object) -> None:
    if isinstance(jobs, (dict, str, bytes)) or not isinstance(jobs, Iterable):
        raise ValueError(f"jobs: expected an iterable of job dicts (a list, a generator), got {type(jobs).__name__}")


def check_jobs(jobs: Iterable[Job]) -> None:
    """Check every job (nothing kept): InvalidJobs naming every bad one."""
    _check_jobs_argument(jobs)
    errors: List[Tuple[int, str]] = []
    n = 0
    for n, job in enumerate(jobs, 1):
        try:
            prepare_job(job)
        except ValueError as e:
            errors.append((n - 1, str(e)))
    if errors:
        raise InvalidJobs(errors, n)


def prepare_jobs(jobs: Sequence[Job]) -> List[Prepared]:
    """Check every job and build its C++ arguments: [(config, arguments, method, fidelity)];
    bad jobs raise InvalidJobs (a ValueError) naming every one, before anything runs."""
    if isinstance(jobs, (dict, str)) or not hasattr(jobs, "__len__"):
        raise ValueError(f"jobs: expected a sequence of job dicts, got {type(jobs).__name__}")
    prepared: List[Prepared] = []
    errors: List[Tuple[int, str]] = []
    for i, job in enumerate(jobs):
        try:
            prepared.append(prepare_job(job))
        except ValueError as e:
            errors.append((i, str(e)))
    if errors:
        raise InvalidJobs(errors, len(jobs))
    return prepared


def _metrics_caller(metrics: Optional[MetricsFunction]) -> Optional[Callable[[AnyResult, Job], Metrics]]:
    """metrics(result) or metrics(result, job), by how many arguments it takes."""
    if metrics is None:
        return None
    if not callable(metrics):
        raise ValueError(f"metrics: expected a function of (result) or (result, job), got {metrics!r}")
    try:
        params = [p for p in inspect.signature(metrics).parameters.values()
                  if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD) and p.default is p.empty]
        varargs = any(p.kind == p.VAR_POSITIONAL for p in inspect.signature(metrics).parameters.values())
    except (TypeError, ValueError):  # a builtin without a signature: one argument
        return lambda result, job: cast(Callable[[AnyResult], Metrics], metrics)(result)
    # Which of the two kinds it is shows only at run time, in its signature.
    if len(params) >= 2 or varargs:
        return cast(Callable[[AnyResult, Job], Metrics], metrics)
    return lambda result, job: cast(Callable[[AnyResult], Metrics], metrics)(result)


def _check_options(threads: object, on_error: object, chunk_size: object) -> None:
    if threads is not None and (isinstance(threads, bool) or not isinstance(threads, int) or not 0 <= threads <= 4096):
        raise ValueError(f"threads: expected None or 0 (all cores) or an integer in [1, 4096], got {threads!r}")
    if not isinstance(on_error, str) or on_error not in ON_ERROR:
        raise ValueError(f"on_error: expected 'raise' (refuse the batch if a job is bad, naming every bad job) or "
                         f"'skip' (run the others), got {on_error!r}")
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or not 1 <= chunk_size <= MAX_CHUNK_SIZE:
        raise ValueError(f"chunk_size: expected an integer in [1, {MAX_CHUNK_SIZE}] (jobs per C++ batch), "
                         f"got {chunk_size!r}")


@dataclass
class _Chunk:
    """One chunk: its jobs (index, key, job, prepared or the reason it was refused), the
    C++ call running the prepared ones and where its reduction has got to."""

    jobs: List[Tuple[int, str, Job, Optional[Prepared], str]]
    control: _core.SweepControl
    call: Optional[Background[List[_core.BatchOutcome]]]
    reduced: int = 0  # jobs already yielded


class _Progress:
    """The bar of a streamed batch: runs done (of those left to run), runs per second and
    the time left; updated from the running chunk's counter."""

    def __init__(self, progress: Optional[bool], total: Optional[int]) -> None:
        self.bar = None
        self.base = 0  # jobs accounted for before the running chunk
        if show_progress(progress):
            from tqdm.auto import tqdm

            self.bar = tqdm(total=total, desc="runs", unit="run", leave=False, dynamic_ncols=True)

    def show(self, running: int) -> None:
        if self.bar is not None and self.base + running > self.bar.n:
            self.bar.update(self.base + running - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _outcomes(jobs: Iterable[Job], *, threads: Optional[int] = None, progress: Optional[bool] = None,
              metrics: Optional[MetricsFunction] = None, on_error: str = "raise", chunk_size: int = CHUNK_SIZE,
              keyed: bool = False, done: Optional[Done] = None,
              counts: Optional[Dict[str, int]] = None) -> Iterator[Tuple[int, str, BatchResult]]:
    """(index, key, outcome) of every job in order, chunk by chunk; ``keyed``: with each
    job's digest (study_file.job_key, else ""); ``done``: the jobs on disk, skipped (a job
    whose index is there with another key is refused), counted in ``counts["skipped"]``.
    Options as run_batch's."""
    _check_jobs_argument(jobs)
    _check_options(threads, on_error, chunk_size)
    call_metrics = _metrics_caller(metrics)
    total = len(jobs) if isinstance(jobs, Sized) else None
    one_shot = iter(jobs) is jobs  # a generator or another iterator: it can be read once only
    memo: Dict[int, Tuple[object, object]] = {}

    def check(i: int, job: object, key: str) -> Union[Prepared, str]:
        """The prepared job, or why it is refused."""
        if key and done is not None:
            on_disk = done.lookup(i)
            if on_disk is not None and on_disk != key:
                return DIFFERS
        try:
            return prepare_job(job)
        except ValueError as e:
            return str(e)

    def key_of(i: int, job: object) -> str:
        if not keyed or not isinstance(job, Mapping):
            return ""
        from .output import study_file

        try:
            return study_file.job_key(job, memo)
        except ValueError as e:
            raise ValueError(f"jobs[{i}]: {e}") from None

    if on_error == "raise" and not one_shot:  # a first pass, nothing kept: every bad job named before any runs
        errors = []
        checking = jobs
        if show_progress(progress):
            from tqdm.auto import tqdm

            checking = tqdm(jobs, total=total, desc="checking jobs", unit="job", leave=False, dynamic_ncols=True)
        for i, job in enumerate(checking):
            why = check(i, job, key_of(i, job) if done is not None and done.lookup(i) is not None else "")
            memo.clear()
            if isinstance(why, str):
                errors.append((i, why))
        if errors:
            raise InvalidJobs(errors, total)

    on_disk = 0 if done is None or total is None else int(np.searchsorted(done.index, total))  # of these jobs
    bar = _Progress(progress, None if total is None else total - on_disk)
    pending: List[_Chunk] = []  # started and not yet wholly reduced: at most two
    errors = []
    ran = 0
    try:
        try:
            numbered = enumerate(jobs)
            while True:
                batch = list(itertools.islice(numbered, chunk_size))
                if not batch:
                    break
                memo.clear()
                entries: List[Tuple[int, str, Job, Optional[Prepared], str]] = []
                for i, job in batch:
                    key = key_of(i, job)
                    if key and done is not None and done.lookup(i) == key:
                        if counts is not None:
                            counts["skipped"] = counts.get("skipped", 0) + 1
                        continue  # on disk already
                    why = check(i, job, key)
                    if isinstance(why, str):
                        errors.append((i, why))
                        entries.append((i, key, job, None, why))
                    else:
                        entries.append((i, key, job, why, ""))
                if errors and on_error == "raise":  # read once (a generator): read the rest, name every bad job
                    for i, job in numbered:
                        why = check(i, job, "")
                        if isinstance(why, str):
                            errors.append((i, why))
                    break
                # the previous chunk's C++ call ends, this one's starts, and the previous one
                # is reduced meanwhile
                if pending:
                    _wait(pending[-1], bar)
                pending.append(_start(entries, threads))
                if len(pending) == 2:
                    for item in _reduce(pending[0], call_metrics):
                        ran += 1
                        yield item
                    pending.pop(0)
            if pending:
                _wait(pending[-1], bar)
                for item in _reduce(pending[0], call_metrics):
                    ran += 1
                    yield item
                pending.pop(0)
        except KeyboardInterrupt:
            # Stop cleanly: the running chunk cancelled; what finished of it and of the one
            # being reduced is still yielded (so written), then the interrupt goes on.
            for c in pending:
                if c.call is not None:
                    c.call.stop(c.control)
            stopped, pending = pending, []
            for c in stopped:
                yield from _reduce(c, call_metrics, finished_only=True)
            raise
    finally:
        for c in pending:  # closed early (an exception, the caller's break): the running call cancelled
            if c.call is not None:
                c.call.stop(c.control)
        bar.close()
    if errors and on_error == "raise":
        raise InvalidJobs(errors, total, what=(
            f"the jobs were read once, as they came (an iterator): {ran} ran before the first bad job was read, "
            f"none after; give a list or another sequence to have every job checked before any runs"))


def _start(entries: List[Tuple[int, str, Job, Optional[Prepared], str]], threads: Optional[int]) -> _Chunk:
    control = _core.SweepControl()
    args = [e[3][1] for e in entries if e[3] is not None]
    call = (Background(lambda: _core.simulate_batch(args, int(threads or 0), control), "hydrolink-batch")
            if args else None)
    return _Chunk(entries, control, call)


def _wait(chunk: _Chunk, bar: _Progress) -> None:
    """Until the chunk's C++ call has returned, the bar following it."""
    if chunk.call is not None:
        while not chunk.call.wait(0.05):
            bar.show(chunk.control.done)
    bar.base += len(chunk.jobs)
    bar.show(0)


def _reduce(chunk: _Chunk, call_metrics: Optional[Callable[[AnyResult, Job], Metrics]],
            finished_only: bool = False) -> Iterator[Tuple[int, str, BatchResult]]:
    """The chunk's outcomes from where its reduction got to: each run's Result, or its
    metrics and flags; a JobError for each failed or refused job (``finished_only``: none
    for the jobs a cancel stopped)."""
    outcomes = chunk.call.result() if chunk.call is not None else []
    ran = iter(outcomes)
    for k, (i, key, job, prepared, why) in enumerate(chunk.jobs):
        outcome = next(ran) if prepared is not None else None
        if k < chunk.reduced:
            continue
        chunk.reduced = k + 1
        if prepared is None:
            yield i, key, JobError(i, "ValueError", why)
            continue
        assert outcome is not None
        if outcome.ok:
            cfg, args, method, fidelity = prepared
            r = result_of(outcome.result, cfg, method, fidelity, args)
            yield i, key, ({**call_metrics(r, job), **validity.flags(r.warnings)} if call_metrics else r)
        elif outcome.kind == "cancelled" and finished_only:
            continue
        else:
            yield i, key, JobError(i, outcome.kind, outcome.error, outcome.t, outcome.flag)


class Designs(Sequence[Job]):
    """A lazy sequence of jobs, one per design: job i is ``dict(job, config=config.replace(
    **{name: values[i] for name, values in columns.items()}))``, built when it is read, so a
    study of a million designs holds its columns, not a million Configs; picklable
    (hl.distributed sends it to each worker once and the workers build the jobs)::

        designs = hl.batch.Designs(hl.preset("IC-3"), {"orifice_area": np.linspace(2e-4, 5e-4, 100_000)},
                                   road=road, t_end=0.5)
        hl.run_batch(designs, metrics=fn, out="study.parquet")
    """

    def __init__(self, config: Config, columns: Mapping[str, Sequence[object]], **job: object) -> None:
        if not isinstance(config, Config):
            raise ValueError(f"config: expected a hydrolink Config (hl.preset(...)), got {type(config).__name__}")
        if not isinstance(columns, Mapping) or not columns:
            raise ValueError(f"columns: expected a dict of Config field name -> one value per design, got {columns!r}")
        lengths = {name: len(values) for name, values in columns.items()}
        if len(set(lengths.values())) != 1:
            raise ValueError(f"columns: expected the same number of values in every column, got {lengths}")
        for name in columns:
            if name not in config.as_dict():
                near = difflib.get_close_matches(str(name), list(config.as_dict()), n=1)
                raise ValueError(f"columns: {name!r} is not a Config field" + (f"; did you mean {near[0]!r}?" if near else ""))
        if "config" in job:
            raise ValueError("config: give it as the first argument, not in the job's keys")
        self.config, self.columns, self.job = config, dict(columns), job
        self._n = next(iter(lengths.values()))

    def __len__(self) -> int:
        return self._n

    def _one(self, i: int) -> Job:
        fields: Dict[str, object] = {}
        for name, values in self.columns.items():
            v: Any = values[i]
            if isinstance(v, np.ndarray):  # a row of per-side values
                v = tuple(v.tolist())
            elif isinstance(v, np.generic):  # a numpy scalar as the Python number
                v = v.item()
            fields[name] = v
        return {**self.job, "config": self.config.replace(**fields)}

    def __getitem__(self, i: Union[int, slice]) -> Any:
        if isinstance(i, slice):
            return [self._one(k) for k in range(*i.indices(self._n))]
        if not -self._n <= i < self._n:
            raise IndexError(f"design {i} of {self._n}")
        return self._one(i % self._n)


def stream(jobs: Iterable[Job], threads: Optional[int] = None, progress: Optional[bool] = None,
           metrics: Optional[MetricsFunction] = None, on_error: str = "raise",
           chunk_size: int = CHUNK_SIZE) -> Iterator[BatchResult]:
    """run_batch's outcomes one at a time, in job order, as their chunks finish (the same
    values; see run_batch): memory stays that of two chunks however many jobs there are.
    Bad jobs are refused when the iteration starts (``on_error``, as run_batch; the options
    are checked at once). Stopping the iteration early (break, an exception) cancels the
    running chunk."""
    _check_jobs_argument(jobs)
    _check_options(threads, on_error, chunk_size)
    _metrics_caller(metrics)
    return (outcome for _, _, outcome in _outcomes(jobs, threads=threads, progress=progress, metrics=metrics,
                                                   on_error=on_error, chunk_size=chunk_size))


@dataclass(frozen=True)
class StudyFile:
    """What run_batch(..., out=...) did: the dataset's folder, the jobs run now (``ran``;
    ``failed`` of them a JobError row), skipped as already on disk (``skipped``), and the
    jobs refused by the check with on_error="skip" (``invalid``: (index, reason), not
    written, so a rerun with them mended runs them). :meth:`table` reads the folder."""

    path: str  #: -, the dataset's folder
    ran: int  #: -, jobs run by this call (failures included)
    failed: int  #: -, of them failed while running (their rows have an error)
    skipped: int  #: -, jobs already on disk, not run again
    invalid: Tuple[Tuple[int, str], ...]  #: -, (index, reason) of each job refused by the check
    #: MB, the peak resident memory of each Dask worker process (hl.distributed; () here)
    worker_peak_mb: Tuple[float, ...] = ()

    def table(self) -> pd.DataFrame:
        """The folder's rows, one per job, as :func:`read`."""
        return read(self.path)


def read(out: Union[str, os.PathLike[str]]) -> pd.DataFrame:
    """The rows run_batch(..., out=out) or hl.distributed.run_batch(..., out=out) wrote, as
    a pandas DataFrame sorted by job index: ``job``, ``job_key``, the metrics and flags, and
    only if a job failed an ``error`` column ("" for those that ran), as :func:`table`."""
    from .output import study_file

    return study_file.read(out)


@overload
def run_batch(jobs: Iterable[Job], threads: Optional[int] = None, progress: Optional[bool] = None,
              metrics: Optional[MetricsFunction] = None, *, out: None = None, on_error: str = "raise",
              chunk_size: int = CHUNK_SIZE) -> List[BatchResult]: ...


@overload
def run_batch(jobs: Iterable[Job], threads: Optional[int] = None, progress: Optional[bool] = None,
              metrics: Optional[MetricsFunction] = None, *, out: Union[str, os.PathLike[str]], on_error: str = "raise",
              chunk_size: int = CHUNK_SIZE) -> StudyFile: ...


def run_batch(jobs: Iterable[Job], threads: Optional[int] = None, progress: Optional[bool] = None,
              metrics: Optional[MetricsFunction] = None, *, out: Optional[Union[str, os.PathLike[str]]] = None,
              on_error: str = "raise", chunk_size: int = CHUNK_SIZE) -> Union[List[BatchResult], StudyFile]:
    """Run every job of ``jobs`` (a list or any iterable, a generator too). Without ``out``
    returns, in job order, a Result (or, with ``metrics``, the dict ``metrics(result)`` or
    ``metrics(result, job)``, with the run's ``flag_<condition>`` columns of
    hl.validity.flags added) or a JobError for each job that failed.

    Jobs are run ``chunk_size`` at a time and each is reduced as its chunk ends, so only two
    chunks' full results are in memory at once. ``out``: a folder, a Parquet dataset the
    metrics rows are written to as the chunks finish (``metrics`` is needed), a row per job
    with its index ``job`` and digest ``job_key``; a rerun with the same ``out`` skips the
    jobs already there and runs the rest; the folder only ever holds complete part files
    (hydrolink.output.study_file). Returns a StudyFile (counts; ``.table()`` reads it, as
    does hl.batch.read(out)).

    Every job is checked first, all of them: ``on_error="raise"`` (default) refuses the
    batch with an InvalidJobs (a ValueError) naming every bad job and why; ``"skip"`` runs
    the others and gives each bad job a JobError of kind "ValueError" (not written to
    ``out``). A generator can be read only once: its jobs are checked chunk by chunk as
    they are read, so with "raise" the chunks before the first bad job have run (and are
    in ``out``). ``threads``: C++ threads (default all cores); ``progress``: a bar of runs
    per second and the time left (True), none (False) or, by default, one only on a
    terminal. Ctrl-C cancels the running chunk, keeps (writes) what finished, and raises
    KeyboardInterrupt."""
    if out is None:
        return [o for _, _, o in _outcomes(jobs, threads=threads, progress=progress, metrics=metrics,
                                           on_error=on_error, chunk_size=chunk_size)]
    from .output import study_file

    if metrics is None:
        raise ValueError("out: writes metrics rows; give metrics= (a function of the result, e.g. "
                         "hl.metrics.ride_metrics), or drop out= to get the Results")
    study_file.Writer.remove_stale(out)
    done = study_file.read_done(out)
    writer = study_file.Writer(out)
    counts = {"ran": 0, "failed": 0, "skipped": 0}
    invalid: List[Tuple[int, str]] = []
    chunk_rows = 0
    try:
        for i, key, outcome in _outcomes(jobs, threads=threads, progress=progress, metrics=metrics,
                                         on_error=on_error, chunk_size=chunk_size, keyed=True, done=done,
                                         counts=counts):
            if isinstance(outcome, JobError):
                if outcome.kind == "ValueError":
                    invalid.append((i, outcome.message))
                    continue
                writer.add(i, key, None, f"{outcome.kind}: {outcome.message}")
                counts["failed"] += 1
            else:
                writer.add(i, key, cast(Metrics, outcome))
            counts["ran"] += 1
            chunk_rows += 1
            if chunk_rows >= chunk_size:  # one row group a chunk
                writer.flush()
                chunk_rows = 0
    finally:
        writer.close()
    return StudyFile(str(writer.path), counts["ran"], counts["failed"], counts["skipped"], tuple(invalid))


def table(results: Sequence[BatchResult], columns: Optional[Mapping[str, Sequence[object]]] = None) -> pd.DataFrame:
    """A pandas DataFrame of metric dicts, one row per job, with optional design-parameter
    columns (name -> one value per job) first. Only if a job failed is there an ``error``
    column: "" for the jobs that ran, "<kind>: <message>" for those that failed (their
    metric columns NaN). Needs pandas (``pip install "hydrolink[dask]"``)."""
    try:
        import pandas as pd
    except ImportError as e:
        raise ImportError('hl.batch.table needs pandas: pip install "hydrolink[dask]" (or pandas)') from e

    rows: List[Dict[str, object]] = []
    failed = False
    for i, r in enumerate(results):
        row = {k: v[i] for k, v in (columns or {}).items()}
        if isinstance(r, JobError):
            row["error"] = f"{r.kind}: {r.message}"
            failed = True
        elif isinstance(r, dict):
            row.update(r)
        else:
            raise ValueError(f"results[{i}]: expected run_batch(..., metrics=...) results (dicts) or JobErrors, "
                             f"got {type(r).__name__}")
        rows.append(row)
    df = pd.DataFrame(rows)
    if failed:
        df["error"] = df["error"].fillna("")
        df = df[[c for c in df.columns if c != "error"] + ["error"]]
    return df
