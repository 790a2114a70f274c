"""hl.distributed's chunking (issue 17, item 4): the old default (about four chunks per
worker, ceil(n / 4 workers)), fixed chunk sizes, and the default that follows the measured
cost of a job (hl.distributed.plan_chunks), on one LocalCluster of single-threaded
workers (one per core) started once, so its start-up is not in any figure. The variants
are interleaved and repeated; each figure is the median, each ratio against the old
default measured in the same run.

    python benchmarks/dask_chunking.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import time

import hydrolink as hl
from hydrolink._machine import describe


def peak_roll(res):  # a module-level metrics function: pickled to the workers
    return {"roll": float(abs(res.roll).max())}


def road_jobs(n: int, t_end: float):
    cfg = hl.preset("IC-3")
    jobs = []
    for k in range(n):
        t, left, right = hl.roads.two_track_profile("paved", speed=20.0, duration=t_end, seed=k)
        jobs.append(dict(config=cfg, road=hl.excitation.sampled_road(t, left, right), t_end=t_end))
    return jobs


def bump_jobs(n: int):
    cfg = hl.preset("IC-3")
    road = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")
    return [dict(config=cfg.replace(orifice_area=2e-4 + 2e-6 * k), road=road, t_end=0.5) for k in range(n)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    from dask.distributed import Client, LocalCluster

    workers = max(1, os.cpu_count() or 1)
    cases = {"10 road jobs (paved, 6 s, IC-3)": road_jobs(10, 6.0), "100 short jobs (0.5 s bump)": bump_jobs(100)}
    print(f"# hl.distributed chunking — {describe()}")
    print(f"# command: python benchmarks/dask_chunking.py --repeats {args.repeats}; median of {args.repeats}, "
          f"LocalCluster of {workers} single-threaded workers (started once)\n")
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster, \
            Client(cluster) as client:
        hl.distributed.run_batch(bump_jobs(workers), metrics=peak_roll, client=client, progress=False)  # warm workers
        for name, jobs in cases.items():
            old = math.ceil(len(jobs) / (4 * workers))
            variants = {f"old default (chunk_size={old})": old, "chunk_size=1": 1,
                        f"chunk_size={math.ceil(len(jobs) / workers)}": math.ceil(len(jobs) / workers),
                        "cost-based default (chunk_size=None)": None}
            times = {v: [] for v in variants}
            reference = None
            for _ in range(args.repeats):
                for v, size in variants.items():
                    t0 = time.perf_counter()
                    df = hl.distributed.run_batch(jobs, metrics=peak_roll, client=client, chunk_size=size,
                                                  progress=False)
                    times[v].append(time.perf_counter() - t0)
                    if reference is None:
                        reference = df
                    assert df.equals(reference), v  # every chunking gives the same table
            base = statistics.median(times[next(iter(variants))])
            print(f"## {name}\n")
            print("| chunking | time [s] | time / old default | runs (s) |")
            print("|---|---:|---:|---|")
            for v, ts in times.items():
                med = statistics.median(ts)
                print(f"| {v} | {med:.2f} | {med / base:.2f}x | {', '.join(f'{t:.2f}' for t in ts)} |")
            print()


if __name__ == "__main__":
    main()
