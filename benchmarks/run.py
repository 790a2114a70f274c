#!/usr/bin/env python3
"""hydrolink against what a Python user could use instead, measured in one run.

One 10 s out-of-phase-bump run of IC-3 (0.05 m over 0.2 s, rtol 1e-8, output every 1 ms):
hydrolink (C++/CVODE, Adams and BDF) vs scipy.integrate.solve_ivp (LSODA, BDF, Radau) on the
same equations in numpy, scikit-sundae (CVODE, Python right-hand side) and numbalsoda
(LSODA with a numba-compiled right-hand side); each with its time, its ratio to hydrolink,
and its largest difference from a reference (hydrolink at rtol 1e-12). Then the
right-hand-side floor, sweep throughput, batch scaling and memory per run.

    python benchmarks/run.py [--quick]        # needs: pip install ".[bench]"
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import hydrolink as hl  # noqa: E402
from model_numpy import make_numba, parameters, rhs  # noqa: E402
from hydrolink._machine import describe  # noqa: E402

T_END, DT, RTOL, ATOL = 10.0, 1e-3, 1e-8, 1e-10


def best(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="fewer repeats, skip the slowest alternatives")
    args = ap.parse_args()
    rep = 3 if args.quick else 7
    cfg = hl.preset("IC-3")
    road = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")
    t_eval = np.linspace(0.0, T_END, int(round(T_END / DT)) + 1)
    ref = hl.simulate(cfg, road=road, t_end=T_END, dt=DT, rtol=1e-12, atol=1e-14, method="bdf").q
    scale = np.abs(ref).max(axis=0)

    def err(q):
        return float((np.abs(np.asarray(q) - ref).max(axis=0) / scale).max())

    print(f"# hydrolink benchmarks — {describe()}")
    print(f"# command: python benchmarks/run.py{' --quick' if args.quick else ''}; best of {rep}")
    print("\n## One run: IC-3, 10 s out-of-phase bump, rtol 1e-8, output every 1 ms\n")
    rows = []
    for method in ("adams", "bdf"):
        wall, res = best(lambda: hl.simulate(cfg, road=road, t_end=T_END, dt=DT, rtol=RTOL, atol=ATOL, method=method), rep)
        rows.append((f"hydrolink ({method})", wall, err(res.q), res.stats["rhs_evals"]))
    base = rows[0][1]
    p = parameters(cfg)
    y0 = np.zeros(8)

    def f_scipy(t, y):
        out = np.empty(8)
        rhs(t, y, p, out)
        return out

    from scipy.integrate import solve_ivp

    for method in ("LSODA", "BDF", "Radau"):
        if args.quick and method in ("BDF", "Radau"):
            continue
        # max_step as hydrolink sets itself from the bump (duration / 8): else a solver may
        # step over the whole bump from rest.
        wall, sol = best(lambda: solve_ivp(f_scipy, (0, T_END), y0, method=method, t_eval=t_eval, rtol=RTOL, atol=ATOL,
                                           max_step=0.025),
                         1 if method != "LSODA" else min(rep, 3))
        rows.append((f"scipy solve_ivp {method}", wall, err(sol.y[:4].T), sol.nfev))
    try:
        from sksundae.cvode import CVODE

        def f_sk(t, y, yp):
            rhs(t, y, p, yp)

        for method in ("Adams", "BDF"):
            solver = CVODE(f_sk, rtol=RTOL, atol=ATOL, method=method, max_step=0.025)
            wall, sol = best(lambda: solver.solve(t_eval, y0), min(rep, 3))
            rows.append((f"scikit-sundae CVODE {method} (Python RHS)", wall, err(sol.y[:, :4]), 0))
    except ImportError:
        print("(scikit-sundae not installed: pip install '.[bench]')")
    try:
        from numbalsoda import lsoda

        _, address = make_numba()
        lsoda(address, y0, t_eval[:10], data=p, rtol=RTOL, atol=ATOL)  # compile outside the timing
        wall, (usol, ok) = best(lambda: lsoda(address, y0, t_eval, data=p, rtol=RTOL, atol=ATOL), rep)
        rows.append(("numbalsoda LSODA (numba RHS)", wall, err(usol[:, :4]), 0))
    except ImportError:
        print("(numba/numbalsoda not installed: pip install '.[bench]')")
    print(f"| solver | time [ms] | time / hydrolink (adams) | max rel. difference from reference |")
    print("|---|---:|---:|---:|")
    for name, wall, e, _ in rows:
        print(f"| {name} | {1e3 * wall:.2f} | {wall / base:.1f}x | {e:.1e} |")

    print("\n## The right-hand-side floor\n")
    cost, _ = hl._core.rhs_cost(cfg.model, road, None, 2_000_000)
    res = hl.simulate(cfg, road=road, t_end=T_END, dt=DT, rtol=RTOL, atol=ATOL)
    floor = res.stats["rhs_evals"] * cost
    print(f"one RHS evaluation: {1e9 * cost:.0f} ns; the Adams run made {res.stats['rhs_evals']} "
          f"(+ {len(res.t)} for the outputs): floor {1e3 * (res.stats['rhs_evals'] + len(res.t)) * cost:.2f} ms; "
          f"run {1e3 * base:.2f} ms = {base / ((res.stats['rhs_evals'] + len(res.t)) * cost):.1f}x the floor")
    wall_nogrid, res2 = best(lambda: hl.simulate(cfg, road=road, t=[0.0, T_END], rtol=RTOL, atol=ATOL), rep)
    print(f"without the 10001-sample output: {1e3 * wall_nogrid:.2f} ms for {res2.stats['rhs_evals']} RHS = "
          f"{wall_nogrid / (res2.stats['rhs_evals'] * cost):.1f}x the floor")

    print("\n## Sweep throughput: 5 presets x 200 frequencies (0.2-12 Hz), bounce, all cores\n")
    freqs = np.linspace(0.2, 12.0, 200 if not args.quick else 60)
    t0 = time.perf_counter()
    for name in hl.PRESETS:
        hl.transmissibility(hl.preset(name), freqs, "bounce", progress=False)
    sweep = time.perf_counter() - t0
    print(f"{5 * len(freqs)} frequencies in {sweep:.2f} s = {5 * len(freqs) / sweep:.0f} frequencies/s")

    print("\n## Batch scaling: 40 runs of the out-of-phase bump\n")
    jobs = [dict(config=cfg.replace(orifice_area=a), road=road, t_end=T_END, dt=DT)
            for a in np.linspace(2e-4, 5e-4, 40)]
    w1, _ = best(lambda: hl.run_batch(jobs, threads=1, progress=False), 2)
    w2, _ = best(lambda: hl.run_batch(jobs, threads=2, progress=False), 2)
    print(f"1 thread {w1:.2f} s, 2 threads {w2:.2f} s: {w1 / w2:.2f}x")

    print("\n## Memory per run\n")
    import tracemalloc

    tracemalloc.start()
    res = hl.simulate(cfg, road=road, t_end=T_END, dt=DT)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    arrays = sum(getattr(res, n).nbytes for n in hl.Result._ARRAYS)
    print(f"one 10001-sample run: result arrays {arrays / 1e6:.2f} MB; peak Python-heap use during the call "
          f"{peak / 1e6:.2f} MB (the C++ result, converted once, then freed)")


if __name__ == "__main__":
    main()
