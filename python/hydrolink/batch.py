"""Batches of runs in C++ threads (GIL released), for design studies with thousands of
simulations. A job is a dict of hl.simulate's keyword arguments with the configuration
under "config"; a failed job reports its error in its place and the batch goes on."""

from __future__ import annotations

import threading
from dataclasses import dataclass
from typing import Callable, Dict, List, Optional, Sequence, Union

import numpy as np

from . import _core
from .simulation import Result, _prepare, default_method


@dataclass(frozen=True)
class JobError:
    """The failure of one job: kind "ValueError" (its arguments), "SimulationError" (the
    run, with t, flag and the last good state) or "cancelled"."""

    index: int
    kind: str
    message: str
    t: float = float("nan")
    flag: str = ""

    def __bool__(self) -> bool:  # a failed job is falsy: [r for r in results if r]
        return False


def run_batch(jobs: Sequence[Dict], threads: Optional[int] = None, progress: bool = True,
              metrics: Optional[Callable[[Result], Dict[str, float]]] = None) -> List[Union[Result, JobError, Dict]]:
    """Run every job; returns, in order, a Result (or, with ``metrics``, the dict
    metrics(result)) or a JobError for each. ``threads``: C++ threads (default all cores).
    Ctrl-C cancels the jobs not yet started and raises KeyboardInterrupt."""
    prepared, errors, methods = [], {}, []
    for i, job in enumerate(jobs):
        if not isinstance(job, dict) or "config" not in job:
            errors[i] = JobError(i, "ValueError", f"jobs[{i}]: expected a dict of hl.simulate arguments with 'config'")
            continue
        kw = dict(job)
        cfg = kw.pop("config")
        try:
            if "on_error" in kw:
                raise ValueError("on_error: a batch reports failed jobs as hl.JobError; drop the argument")
            prepared.append((i, cfg, _prepare(cfg, **kw)[0]))
            methods.append((kw.get("method") or default_method(kw.get("fidelity", "incompressible")),
                            kw.get("fidelity", "incompressible")))
        except (ValueError, TypeError) as e:
            errors[i] = JobError(i, "ValueError", f"jobs[{i}]: {e}")
    control = _core.SweepControl()
    out, err = [], []

    def run():
        try:
            out.append(_core.simulate_batch([tuple(p[2]) for p in prepared], int(threads or 0), control))
        except BaseException as e:
            err.append(e)

    worker = threading.Thread(target=run, name="hydrolink-batch", daemon=True)
    worker.start()
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(prepared), desc="runs", unit="run", leave=False)
    try:
        while worker.is_alive():
            worker.join(0.05)
            if bar is not None:
                bar.n = control.done
                bar.refresh()
    except KeyboardInterrupt:
        control.cancel()
        worker.join()
        raise
    finally:
        if bar is not None:
            bar.n = control.done
            bar.close()
    if err:
        raise err[0]
    results: List = [None] * len(jobs)
    for i, e in errors.items():
        results[i] = e
    for (i, cfg, _), (method, fidelity), outcome in zip(prepared, methods, out[0]):
        if outcome.ok:
            r = Result(outcome.result, cfg, method, fidelity)
            results[i] = metrics(r) if metrics else r
        else:
            results[i] = JobError(i, outcome.kind, outcome.error, outcome.t, outcome.flag)
    return results


def table(results, columns: Optional[Dict[str, Sequence]] = None):
    """A pandas DataFrame of metric dicts (failed jobs as a row with their error), with
    optional design-parameter columns (name -> one value per job) first."""
    import pandas as pd

    rows = []
    for i, r in enumerate(results):
        row = {k: v[i] for k, v in (columns or {}).items()}
        if isinstance(r, JobError):
            row.update(error=f"{r.kind}: {r.message}")
        elif isinstance(r, dict):
            row.update(r)
            row["error"] = ""
        else:
            raise ValueError("table: expected run_batch(..., metrics=...) results (dicts) or JobErrors")
        rows.append(row)
    return pd.DataFrame(rows)
