"""Batches of runs in C++ threads (GIL released), for design studies with thousands of
simulations. A job is a dict of hl.simulate's keyword arguments with the configuration
under "config". Every job is checked before any runs (a ValueError naming the job and the
key); a job that fails while running reports its error in its place and the batch goes on.

Tables (:func:`table`) need pandas: ``pip install "hydrolink[dask]"``."""

from __future__ import annotations

import difflib
import inspect
from dataclasses import dataclass
from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, Dict, List, Optional, Tuple, Union, cast

from . import _core, validity
from ._worker import run_cancellable
from .config import Config
from .simulation import Result, RunArgs, _prepare, default_method, simulate

if TYPE_CHECKING:
    import pandas as pd

#: One job: hl.simulate's keyword arguments by name, the configuration under "config".
Job = Mapping[str, object]
#: What a metrics function returns for one run: name -> value.
Metrics = Dict[str, float]
#: A metrics function: of the result, or of the result and its job.
MetricsFunction = Union[Callable[[Result], Metrics], Callable[[Result, Job], Metrics]]
#: One job's place in run_batch's answer.
BatchResult = Union[Result, "JobError", Metrics]


@dataclass(frozen=True)
class JobError:
    """The failure of one job while running: kind "SimulationError" (with t, flag and the
    message) or "cancelled". (A job with bad arguments is refused before any job runs.)"""

    index: int  #: -, the job's place in the batch, from 0
    kind: str  #: -, "SimulationError" or "cancelled"
    message: str  #: -, what went wrong
    t: float = float("nan")  #: s, the time the run reached (NaN: none)
    flag: str = ""  #: -, the solver's flag (e.g. "CV_TOO_MUCH_WORK"), "" when cancelled

    def __bool__(self) -> bool:  # a failed job is falsy: [r for r in results if r]
        return False


#: The keys a job may have: "config" and hl.simulate's keyword arguments.
JOB_KEYS = ("config",) + tuple(p for p in inspect.signature(simulate).parameters if p != "config")


def check_job(index: int, job: object) -> None:
    """ValueError "jobs[i]: ..." unless ``job`` is a dict with "config" and known keys only
    (an unknown key is named with the nearest known one)."""
    if not isinstance(job, dict):
        raise ValueError(f"jobs[{index}]: expected a dict of hl.simulate arguments with 'config', "
                         f"got {type(job).__name__}")
    for key in job:
        if key not in JOB_KEYS:
            near = difflib.get_close_matches(str(key), JOB_KEYS, n=1)
            hint = f"; did you mean {near[0]!r}?" if near else ""
            raise ValueError(f"jobs[{index}]: unknown key {key!r}{hint} (known keys: {', '.join(JOB_KEYS)})")
    if "config" not in job:
        raise ValueError(f"jobs[{index}]: expected the key 'config' (a hl.Config), got keys {sorted(map(str, job))}")
    if "on_error" in job:
        raise ValueError(f"jobs[{index}]: on_error: a batch reports failed jobs as hl.JobError; drop the key")


def prepare_jobs(jobs: Sequence[Job]) -> List[Tuple[Config, RunArgs, str, str]]:
    """Check every job and build its C++ arguments: [(config, arguments, method, fidelity)];
    the first bad job raises ValueError "jobs[i]: <key>: ..." before anything runs."""
    if isinstance(jobs, (dict, str)) or not hasattr(jobs, "__len__"):
        raise ValueError(f"jobs: expected a sequence of job dicts, got {type(jobs).__name__}")
    prepared: List[Tuple[Config, RunArgs, str, str]] = []
    for i, job in enumerate(jobs):
        check_job(i, job)
        kw = dict(job)
        cfg = kw.pop("config")
        try:
            # The keys are checked above (check_job) and every value by _prepare, at run
            # time: a job's values are not known statically.
            args = _prepare(cfg, **kw)[0]  # type: ignore[arg-type]
        except ValueError as e:
            raise ValueError(f"jobs[{i}]: {e}") from None
        assert isinstance(cfg, Config)  # _prepare refused anything else
        fidelity = str(kw.get("fidelity", "incompressible"))
        prepared.append((cfg, args, str(kw.get("method") or default_method(fidelity)), fidelity))
    return prepared


def _metrics_caller(metrics: Optional[MetricsFunction]) -> Optional[Callable[[Result, Job], Metrics]]:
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
        return lambda result, job: cast(Callable[[Result], Metrics], metrics)(result)
    # Which of the two kinds it is shows only at run time, in its signature.
    if len(params) >= 2 or varargs:
        return cast(Callable[[Result, Job], Metrics], metrics)
    return lambda result, job: cast(Callable[[Result], Metrics], metrics)(result)


def run_batch(jobs: Sequence[Job], threads: Optional[int] = None, progress: Optional[bool] = None,
              metrics: Optional[MetricsFunction] = None) -> List[BatchResult]:
    """Run every job; returns, in order, a Result (or, with ``metrics``, the dict
    ``metrics(result)`` or ``metrics(result, job)``, with the run's ``flag_<condition>``
    columns of hl.validity.flags added) or a JobError for each job that failed
    while running. Every job is checked first: a bad one raises ValueError naming its index
    and key before any job runs. ``threads``: C++ threads (default all cores);
    ``progress``: a bar (True), none (False) or, by default, one only on a terminal.
    Ctrl-C cancels the jobs not yet started and raises KeyboardInterrupt."""
    prepared = prepare_jobs(jobs)
    call_metrics = _metrics_caller(metrics)
    control = _core.SweepControl()
    outcomes = run_cancellable(lambda: _core.simulate_batch([p[1] for p in prepared], int(threads or 0), control),
                               control, total=len(prepared), desc="runs", unit="run", progress=progress,
                               name="hydrolink-batch")
    results: List[BatchResult] = []
    for i, ((cfg, _, method, fidelity), outcome) in enumerate(zip(prepared, outcomes)):
        if outcome.ok:
            args = prepared[i][1]
            r = Result(outcome.result, cfg, method, fidelity, (args[0], args[1], args[2], None, None, 0.0))
            results.append({**call_metrics(r, jobs[i]), **validity.flags(r.warnings)} if call_metrics else r)
        else:
            results.append(JobError(i, outcome.kind, outcome.error, outcome.t, outcome.flag))
    return results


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
