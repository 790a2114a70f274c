#!/usr/bin/env python3
"""Method choice on the thesis model: CVODE's Adams (fixed-point) and BDF (Newton, dense,
analytic or difference-quotient Jacobian) and the explicit Dormand-Prince 5(4) stepper
(dopri5), timed in one run. The baseline is BDF with the
analytic Jacobian, measured here; each row prints its time ratio against it and its error
against a reference at rtol 1e-12.

    python benchmarks/solver_methods.py [--repeat 20]
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np

import hydrolink as hl

CASES = {
    "out-of-phase bump, IC-3, 10 s": (
        "IC-3", dict(road=hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase"), t_end=10.0)),
    "in-phase bump, unconnected, 10 s": (
        "unconnected", dict(road=hl.excitation.half_sine(0.05, 0.2, 0.1, "both"), t_end=10.0)),
    "lateral 0.3 g at 0.3 Hz, IC-1, 10 s": (
        "IC-1", dict(lateral=hl.excitation.sampled_acceleration(
            np.linspace(0, 10, 1001), 2.94 * np.sin(2 * np.pi * 0.3 * np.linspace(0, 10, 1001))), t_end=10.0)),
}
# Adams and dopri5 ignore the Jacobian.
VARIANTS = [("bdf", "analytic"), ("bdf", "finite-difference"), ("adams", "analytic"), ("dopri5", "analytic")]


def best_time(fn, repeat):
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=20)
    args = ap.parse_args()
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}")
    print(f"best of {args.repeat} runs; output every 1 ms")
    for rtol in (1e-6, 1e-8):
        print(f"\nrtol = {rtol:g}, atol = {rtol * 1e-2:g}")
        print(f"{'case':<38} {'method':<26} {'time [ms]':>10} {'ratio':>7} {'steps':>7} {'rhs':>7} {'max rel err':>12}")
        for case, (preset, kw) in CASES.items():
            cfg = hl.preset(preset)
            ref = hl.simulate(cfg, dt=1e-3, rtol=1e-12, atol=1e-14, method="bdf", **kw)
            base = None
            for method, jac in VARIANTS:
                wall, res = best_time(lambda: hl.simulate(cfg, dt=1e-3, rtol=rtol, atol=rtol * 1e-2, method=method,
                                                          jacobian=jac, **kw), args.repeat)
                base = base or wall
                scale = np.abs(ref.q).max(axis=0)
                moved = scale > 0  # an in-phase bump leaves the roll angles at zero: no scale
                err = (np.abs(res.q - ref.q).max(axis=0)[moved] / scale[moved]).max()
                label = {"adams": "adams (fixed point)", "dopri5": "dopri5 (explicit RK)"}.get(
                    method, f"bdf / {jac} Jacobian")
                print(f"{case:<38} {label:<26} {1e3 * wall:>10.2f} {wall / base:>7.2f} "
                      f"{res.stats['steps']:>7d} {res.stats['rhs_evals']:>7d} {err:>12.2e}")


if __name__ == "__main__":
    main()
