#!/usr/bin/env python3
"""What method=None runs, measured (docs/performance.md, "The default method"): every method
on each model and fidelity at the default tolerances (rtol 1e-8, atol 1e-10 x the state
scales), its wall time (best of N) and its difference from a tight reference (CVODE BDF at
rtol 1e-11, atol 1e-13): max over the coordinates q of max |q - ref| / max |ref|.

Cases: the roll plane IC-3, 10 s out-of-phase 0.02 m bump at 1 s (incompressible) and
the same with a 0.3 g lane change (compressible); the full vehicle (IC-3, "pitch" layout),
the 8 s combined manoeuvre of docs/layouts.md (braking in a turn), both fidelities.

    python benchmarks/default_method.py [--repeat N]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import hydrolink as hl
from hydrolink._machine import describe
from hydrolink.thesis import layouts

METHODS = ("adams", "bdf", "dopri5", "tsit5", "rodas5p", "arkode_dirk")


def cases():
    cfg = hl.preset("IC-3")
    bump = hl.excitation.half_sine(0.02, 0.2, 1.0, "out-of-phase")
    lat = hl.excitation.lane_change()
    yield ("roll plane IC-3, 10 s bump", "incompressible",
           lambda fid, **kw: hl.simulate(cfg, road=bump, t_end=10.0, dt=1e-3, fidelity=fid, **kw))
    yield ("roll plane IC-3, 10 s lane change + bump", "compressible",
           lambda fid, **kw: hl.simulate(cfg, road=bump, lateral=lat, t_end=10.0, dt=1e-3, fidelity=fid, **kw))
    bus = layouts.vehicle("pitch")
    inputs, t_end = layouts.manoeuvre("combined")
    for fid in ("incompressible", "compressible"):
        yield (f"full vehicle IC-3 pitch, {t_end:g} s combined", fid,
               lambda fid, **kw: hl.simulate(bus, t_end=t_end, dt=2e-3, fidelity=fid, **inputs, **kw))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    print(f"# hydrolink benchmarks — {describe()}")
    print(f"# command: python benchmarks/default_method.py; best of {args.repeat}\n")
    print("| case | fidelity | method | time [ms] | steps | RHS evals | difference from reference | method=None |")
    print("|---|---|---|---:|---:|---:|---:|---|")
    for label, fid, run in cases():
        ref = run(fid, rtol=1e-11, atol=1e-13, method="bdf").q
        scale = np.abs(ref).max(axis=0)
        scale[scale == 0] = 1.0
        default = hl.solver.default_method(fid)
        for m in METHODS:
            if fid == "compressible" and m in ("dopri5", "tsit5", "adams"):
                continue  # dopri5 and tsit5 are refused; Adams took 15.8 s (871 385 steps) on the roll plane, once
            best, res = np.inf, None
            for _ in range(max(1, args.repeat)):
                t0 = time.perf_counter()
                res = run(fid, method=m)
                best = min(best, time.perf_counter() - t0)
            assert res is not None
            e = float((np.abs(res.q - ref).max(axis=0) / scale).max())
            print(f"| {label} | {fid} | {m} | {1e3 * best:.1f} | {res.stats['steps']} | {res.stats['rhs_evals']} | "
                  f"{e:.1e} | {'**default**' if m == default else ''} |")


if __name__ == "__main__":
    main()
