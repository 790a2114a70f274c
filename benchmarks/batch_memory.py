"""Peak memory and throughput of a metrics study of N designs (issue 29, section 1), each
measurement in a fresh process (its peak RSS, ``ru_maxrss``, is then the study's alone):

- ``old``: what hl.run_batch did before it streamed: every job prepared, one C++ batch of
  all of them, every full Result kept until the batch ends, then reduced to metrics;
- ``list``: hl.run_batch(jobs, metrics=...) now: chunks reduced as they finish, the rows
  returned as a list;
- ``stream``: hl.run_batch(jobs, metrics=..., out=folder): the rows written to a Parquet
  dataset as the chunks finish;
- ``dask``: hl.distributed.run_batch(jobs, metrics=..., out=folder) on a LocalCluster of
  ``--workers`` single-threaded worker processes (started once, before the clock), the
  jobs a lazy hl.batch.Designs sent to the workers once; the peak RSS of each worker
  process is reported by its tasks.

The jobs: IC-3's 0.05 m out-of-phase half-sine bump, 0.5 s at 1 ms output (the issue's
half-second runs, ~180 kB of full result each), one orifice area per design; the metrics
peak roll, peak p2 and the step count (cheap: the batch's own cost is measured, not a
metric's). "runs/s/core" is runs per second of wall time over the cores used (the threads
for run_batch, the workers for Dask); "CPU/run" the process's (and workers') CPU time per
run, which the machine's other load does not stretch.

    python benchmarks/batch_memory.py --mode old list stream --n 2000 10000
    python benchmarks/batch_memory.py --mode stream --n 100000
    python benchmarks/batch_memory.py --mode dask --n 50000 200000 --workers 2
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np


def metrics(res):  # module level: pickled to the Dask workers
    return {"peak_roll": float(np.abs(res.roll).max()), "peak_p2": float(res.p2.max()), "steps": res.stats["steps"]}


def designs(n: int):
    import hydrolink as hl

    road = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")
    return hl.batch.Designs(hl.preset("IC-3"), {"orifice_area": np.linspace(2e-4, 5e-4, n)}, road=road, t_end=0.5)


def _cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def child(mode: str, n: int, threads: int, workers: int) -> dict:
    import hydrolink as hl
    from hydrolink import _core, batch, validity
    from hydrolink.simulation import Result

    jobs = designs(n)
    out = tempfile.mkdtemp(prefix="hl-batch-memory-")
    shutil.rmtree(out)
    report: dict = {"mode": mode, "n": n}
    try:
        if mode == "dask":
            from dask.distributed import Client, LocalCluster

            t0 = time.perf_counter()
            with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cl, \
                    Client(cl) as client:
                client.run(lambda: __import__("hydrolink"))  # imported on the workers before the clock
                report["cluster_start"] = time.perf_counter() - t0
                cpu0 = sum(client.run(_cpu).values())
                t0, c0 = time.perf_counter(), _cpu()
                st = hl.distributed.run_batch(jobs, metrics=metrics, client=client, out=out, on_error="skip",
                                              progress=False)
                wall = time.perf_counter() - t0
                cpu = _cpu() - c0 + sum(client.run(_cpu).values()) - cpu0
            report.update(cores=workers, ran=st.ran, worker_peak_mb=list(st.worker_peak_mb))
        else:
            t0, c0 = time.perf_counter(), _cpu()
            if mode == "old":  # the batch before it streamed: all results kept, then reduced
                prepared = batch.prepare_jobs(jobs)
                outcomes = _core.simulate_batch([p[1] for p in prepared], threads)
                rows = []
                for (cfg, args, method, fidelity), o in zip(prepared, outcomes):
                    r = Result(o.result, cfg, method, fidelity, (args[0], args[1], args[2], None, None, 0.0))
                    rows.append({**metrics(r), **validity.flags(r.warnings)})
                ran = len(rows)
            elif mode == "list":
                ran = len(hl.run_batch(jobs, threads=threads, metrics=metrics, progress=False))
            elif mode == "stream":
                ran = hl.run_batch(jobs, threads=threads, metrics=metrics, out=out, progress=False).ran
            else:
                raise ValueError(f"--mode: expected old, list, stream or dask, got {mode!r}")
            wall, cpu = time.perf_counter() - t0, _cpu() - c0
            report.update(cores=threads, ran=ran)
        report.update(wall=wall, cpu=cpu, peak_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0)
        if os.path.isdir(out):
            report["rows_on_disk"] = len(hl.batch.read(out))
    finally:
        shutil.rmtree(out, ignore_errors=True)
    return report


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--mode", nargs="+", default=["old", "list", "stream"], choices=["old", "list", "stream", "dask"])
    ap.add_argument("--n", nargs="+", type=int, default=[2000, 8000])
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1, help="C++ threads of run_batch")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="Dask worker processes")
    ap.add_argument("--child", nargs=2, metavar=("MODE", "N"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        print(json.dumps(child(args.child[0], int(args.child[1]), args.threads, args.workers)))
        return
    from hydrolink._machine import describe

    print(f"# hl.run_batch memory and throughput — {describe()}")
    print(f"# command: python benchmarks/batch_memory.py {' '.join(sys.argv[1:])}; load average before: "
          f"{os.getloadavg()[0]:.1f}")
    print("| mode | designs | cores | wall [s] | runs/s | runs/s/core | CPU/run [ms] | peak RSS [MB] | worker peak RSS [MB] |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---|")
    for n in args.n:
        for mode in args.mode:
            cmd = [sys.executable, __file__, "--child", mode, str(n), "--threads", str(args.threads),
                   "--workers", str(args.workers)]
            r = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.splitlines()[-1])
            rate = r["ran"] / r["wall"]
            workers = ", ".join(f"{m:.0f}" for m in r.get("worker_peak_mb", [])) or "-"
            if "cluster_start" in r:
                workers += f" (cluster start {r['cluster_start']:.1f} s, not in the wall time)"
            print(f"| {mode} | {n} | {r['cores']} | {r['wall']:.1f} | {rate:.0f} | {rate / r['cores']:.0f} | "
                  f"{1e3 * r['cpu'] / r['ran']:.2f} | {r['peak_mb']:.0f} | {workers} |", flush=True)


if __name__ == "__main__":
    main()
