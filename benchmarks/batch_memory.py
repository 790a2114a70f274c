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
    python benchmarks/batch_memory.py --mode dask --n 50000 200000 --workers 2 [--sample 60]
    python benchmarks/batch_memory.py --mode parts --n 2000     # each step's cost a run
    python benchmarks/batch_memory.py --mode live --n 8000      # RSS and live memory as jobs run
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
import threading
import time

import numpy as np


def metrics(res):  # module level: pickled to the Dask workers
    return {"peak_roll": float(np.abs(res.roll).max()), "peak_p2": float(res.p2.max()), "steps": res.stats["steps"]}


def designs(n: int):
    import hydrolink as hl

    road = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")
    return hl.batch.Designs(hl.preset("IC-3"), {"orifice_area": np.linspace(2e-4, 5e-4, n)}, road=road, t_end=0.5)


def _rss() -> float:
    """This process's resident memory now [MB] (Linux)."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def _cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def child(mode: str, n: int, threads: int, workers: int, sample_every: float = 30.0,
          on_error: str = "raise") -> dict:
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
                samples: list = []  # (s since the start, each worker's RSS now [MB]), every --sample s
                stop = threading.Event()

                def sample() -> None:
                    while not stop.wait(sample_every):
                        samples.append((time.perf_counter() - t0, sorted(client.run(_rss).values())))

                t0, c0 = time.perf_counter(), _cpu()
                sampler = threading.Thread(target=sample, daemon=True)
                sampler.start()
                st = hl.distributed.run_batch(jobs, metrics=metrics, client=client, out=out, on_error=on_error,
                                              progress=False)
                wall = time.perf_counter() - t0
                stop.set()
                sampler.join()
                report["rss_samples"] = samples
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
                ran = len(hl.run_batch(jobs, threads=threads, metrics=metrics, progress=False, on_error=on_error))
            elif mode == "stream":
                ran = hl.run_batch(jobs, threads=threads, metrics=metrics, out=out, progress=False, on_error=on_error).ran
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


def parts(n: int) -> None:
    """What a run costs in each step of a batch, by itself on one thread [ms a run]: the
    Python steps run one after the other on the caller's thread, the C++ run on the threads."""
    from hydrolink import _core, batch
    from hydrolink.output.study_file import job_key
    from hydrolink.simulation import Result

    d = designs(n)

    def per_run(fn) -> float:
        t0 = time.perf_counter()
        out = fn()
        per_run.last = out
        return 1e3 * (time.perf_counter() - t0) / n

    rows = []
    rows.append(("build the job (hl.batch.Designs: Config.replace)", per_run(lambda: list(d))))
    jobs = per_run.last
    rows.append(("check and prepare it (the first pass does this too)", per_run(lambda: [batch.prepare_job(j) for j in jobs])))
    prepared = per_run.last
    rows.append(("the C++ run, one thread", per_run(lambda: _core.simulate_batch([p[1] for p in prepared], 1))))
    outcomes = per_run.last
    rows.append(("wrap it as a Result", per_run(lambda: [Result(o.result, c, m, f, (a[0], a[1], a[2], None, None, 0.0))
                                                      for (c, a, m, f), o in zip(prepared, outcomes)])))
    results = per_run.last
    rows.append(("its validity findings (the flag_ columns)", per_run(lambda: [r.warnings for r in results])))
    rows.append(("the metrics (peak roll, peak p2, steps)", per_run(lambda: [metrics(r) for r in results])))
    memo: dict = {}
    rows.append(("its digest (out=: job_key)", per_run(lambda: [job_key(j, memo) for j in jobs])))
    print("| step | ms a run |")
    print("|---|---:|")
    for name, ms in rows:
        print(f"| {name} | {ms:.3f} |")


def live(n: int, segments: int = 4) -> None:
    """Does a streamed batch's memory grow with the jobs it has run? n designs in
    ``segments`` consecutive streams in one process; after each, the RSS, then the RSS
    after glibc's malloc_trim(0) returned the freed memory the allocator keeps (the core
    keeps freed result buffers for reuse: cpp/src/runs/batch.cpp): the live memory."""
    import ctypes
    import gc

    import hydrolink as hl

    d = designs(n)
    print("| jobs run | RSS [MB] | RSS after malloc_trim(0) [MB] |")
    print("|---:|---:|---:|")
    step = n // segments
    for k in range(segments):
        jobs = (d[i] for i in range(k * step, (k + 1) * step))
        for _ in hl.batch.stream(jobs, metrics=metrics, on_error="skip"):
            pass
        gc.collect()
        before = _rss()
        ctypes.CDLL("libc.so.6").malloc_trim(0)
        print(f"| {(k + 1) * step} | {before:.1f} | {_rss():.1f} |", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--mode", nargs="+", default=["old", "list", "stream"],
                    choices=["old", "list", "stream", "dask", "parts", "live"])
    ap.add_argument("--n", nargs="+", type=int, default=[2000, 8000])
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1, help="C++ threads of run_batch")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="Dask worker processes")
    ap.add_argument("--on-error", default=None, choices=["raise", "skip"],
                    help="the batches' on_error (default: raise for run_batch, skip for Dask: the first pass on the "
                         "workers costs a job's construction)")
    ap.add_argument("--sample", type=float, default=30.0, help="s between two samples of the Dask workers' RSS")
    ap.add_argument("--child", nargs=2, metavar=("MODE", "N"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        on_error = args.on_error or ("skip" if args.child[0] == "dask" else "raise")
        print(json.dumps(child(args.child[0], int(args.child[1]), args.threads, args.workers, args.sample, on_error)))
        return
    from hydrolink._machine import describe

    print(f"# hl.run_batch memory and throughput — {describe()}")
    print(f"# command: python benchmarks/batch_memory.py {' '.join(sys.argv[1:])}; load average before: "
          f"{os.getloadavg()[0]:.1f}")
    if args.mode == ["parts"]:
        parts(args.n[0])
        return
    if args.mode == ["live"]:
        live(args.n[0])
        return
    print("| mode | designs | cores | wall [s] | runs/s | runs/s/core | CPU/run [ms] | peak RSS [MB] | worker peak RSS [MB] |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---|")
    samples: list = []
    for n in args.n:
        for mode in args.mode:
            cmd = [sys.executable, __file__, "--child", mode, str(n), "--threads", str(args.threads),
                   "--workers", str(args.workers), "--sample", str(args.sample)] + \
                (["--on-error", args.on_error] if args.on_error else [])
            r = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.splitlines()[-1])
            rate = r["ran"] / r["wall"]
            workers = ", ".join(f"{m:.0f}" for m in r.get("worker_peak_mb", [])) or "-"
            if "cluster_start" in r:
                workers += f" (cluster start {r['cluster_start']:.1f} s, not in the wall time)"
            print(f"| {mode} | {n} | {r['cores']} | {r['wall']:.1f} | {rate:.0f} | {rate / r['cores']:.0f} | "
                  f"{1e3 * r['cpu'] / r['ran']:.2f} | {r['peak_mb']:.0f} | {workers} |", flush=True)
            samples.extend((mode, n, r["wall"], t, rss) for t, rss in r.get("rss_samples", []))
    if samples:  # the workers' memory as the study went on: flat if it does not grow with the jobs done
        print("\n| mode | designs | s since the start (of the wall time) | each worker's RSS then [MB] |")
        print("|---|---:|---|---|")
        for mode, n, wall, t, rss in samples:
            print(f"| {mode} | {n} | {t:.0f} ({100 * t / wall:.0f} %) | {', '.join(f'{m:.0f}' for m in rss)} |")


if __name__ == "__main__":
    main()
