"""hl.distributed's chunking (issue 17, item 4): the old default (about four chunks per
worker, ceil(n / 4 workers)), fixed chunk sizes, and the default that follows the measured
cost of a job (hl.distributed.plan_chunks), on one LocalCluster of single-threaded
workers (one per core) started once, so its start-up is not in any figure. The variants
are interleaved and repeated; the figures are the best and the median of the repeats,
each ratio against the old default's (best to best, median to median) in the same run.
"busiest worker" is the share of all the chunks' compute time (Dask's task stream) that
the busiest worker did, median over the repeats: 1/workers is perfect balance, and it
depends less on the machine's load than the wall time does; "compute" is the sum of the
chunks' compute times (median), what more tasks would add in overhead.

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
    from dask.distributed import Client, LocalCluster, get_task_stream

    workers = max(1, os.cpu_count() or 1)
    cases = {"10 road jobs (paved, 6 s, IC-3)": road_jobs(10, 6.0), "100 short jobs (0.5 s bump)": bump_jobs(100)}
    print(f"# hl.distributed chunking — {describe()}")
    print(f"# command: python benchmarks/dask_chunking.py --repeats {args.repeats}; best and median of "
          f"{args.repeats}, LocalCluster of {workers} single-threaded workers (started once); "
          f"load average before: {os.getloadavg()[0]:.1f}\n")
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster, \
            Client(cluster) as client:
        hl.distributed.run_batch(bump_jobs(workers), metrics=peak_roll, client=client, progress=False)  # warm workers
        for name, jobs in cases.items():
            old = math.ceil(len(jobs) / (4 * workers))
            variants = {f"old default (chunk_size={old})": old, "chunk_size=1": 1,
                        f"chunk_size={math.ceil(len(jobs) / workers)}": math.ceil(len(jobs) / workers),
                        "cost-based default (chunk_size=None)": None}
            times = {v: [] for v in variants}
            shares = {v: [] for v in variants}
            computes = {v: [] for v in variants}
            reference = None
            for _ in range(args.repeats):
                for v, size in variants.items():
                    with get_task_stream(client) as stream:
                        t0 = time.perf_counter()
                        df = hl.distributed.run_batch(jobs, metrics=peak_roll, client=client, chunk_size=size,
                                                      progress=False)
                        times[v].append(time.perf_counter() - t0)
                    busy: dict = {}
                    for task in stream.data:
                        for ss in task["startstops"]:
                            if ss["action"] == "compute":
                                busy[task["worker"]] = busy.get(task["worker"], 0.0) + ss["stop"] - ss["start"]
                    shares[v].append(max(busy.values()) / sum(busy.values()))
                    computes[v].append(sum(busy.values()))
                    if reference is None:
                        reference = df
                    assert df.equals(reference), v  # every chunking gives the same table
            first = times[next(iter(variants))]
            best0, med0 = min(first), statistics.median(first)
            print(f"## {name}\n")
            print("| chunking | best [s] | best / old default | median [s] | median / old default | busiest worker "
                  "| compute [s] | runs [s] |")
            print("|---|---:|---:|---:|---:|---:|---:|---|")
            for v, ts in times.items():
                b, m = min(ts), statistics.median(ts)
                print(f"| {v} | {b:.2f} | {b / best0:.2f}x | {m:.2f} | {m / med0:.2f}x | "
                      f"{statistics.median(shares[v]):.0%} | {statistics.median(computes[v]):.2f} | "
                      f"{', '.join(f'{t:.2f}' for t in ts)} |")
            print(f"\nload average after: {os.getloadavg()[0]:.1f}\n")


if __name__ == "__main__":
    main()
