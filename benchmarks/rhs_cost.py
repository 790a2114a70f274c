"""The cost of one right-hand-side evaluation (issue 17's default path: a states-only run
costs its RHS evaluations times this, plus the stepper).

For every roll-plane preset and the full vehicle built on it (the incompressible fidelity,
the model's RHS as `hl._core.rhs_cost` calls it: `VehicleModel::derivatives` at a state off
equilibrium, inside a 0.05 m bump), prints the nanoseconds per call (best of --repeat) and,
with --instructions, the instructions per call counted by valgrind (load-independent: one
process with n calls against one with none, the difference over n). The baseline beside
them, measured in the same run: the numba-compiled RHS numbalsoda integrates
(benchmarks/model_numpy.py, the roll plane's thesis equations with the linear tyre), called
from a numba loop.

    python benchmarks/rhs_cost.py [--repeat 5] [--instructions] [--presets IC-3 unconnected]
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import hydrolink as hl

sys.path.insert(0, str(Path(__file__).resolve().parent))

N_CALLS = 300_000
N_COUNTED = 200_000  # calls under valgrind (about 50x slower: a few seconds)


def models(presets):
    for name in presets:
        cfg = hl.preset(name)
        yield f"{name} roll plane", cfg.model, f"hl.preset({name!r}).model"
        yield (f"{name} full vehicle", hl.FullVehicle.from_roll_plane(cfg).model,
               f"hl.FullVehicle.from_roll_plane(hl.preset({name!r})).model")


def road():
    return hl.excitation.half_sine(0.05, 0.2, 0.1)


def ns_per_call(model, repeat: int) -> float:
    r = road()
    return 1e9 * min(hl._core.rhs_cost(model, r, None, N_CALLS)[0] for _ in range(repeat))


def instructions_per_call(build: str) -> float:
    """valgrind's instruction count of a process making N_COUNTED calls minus one making none."""
    def count(n: int) -> int:
        code = ("import hydrolink as hl\n"
                f"m = {build}\n"
                "r = hl.excitation.half_sine(0.05, 0.2, 0.1)\n"
                f"hl._core.rhs_cost(m, r, None, {n})\n")
        # One BLAS thread (numpy's idle OpenBLAS threads spin and would be counted too) and one string
        # hash seed (the import's count moves with it): the two processes differ by the calls only.
        env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", PYTHONHASHSEED="0")
        out = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", sys.executable,
                              "-c", code], capture_output=True, text=True, check=True, env=env).stderr
        return int(re.search(r"Collected : (\d+)", out).group(1))
    return (count(N_COUNTED) - count(0)) / N_COUNTED


def numba_baseline(repeat: int):
    """ns per call of numbalsoda's numba RHS (the same IC-3 equations, linear tyre), or None."""
    try:
        import numba
        from model_numpy import make_numba, parameters
    except ImportError:
        return None
    jrhs, _ = make_numba()
    p = parameters(hl.preset("IC-3").replace(tyre_lift_off=False))

    @numba.njit
    def loop(n, p):
        y = np.array([0.01, 0.005, 0.002, 0.001, 0.05, 0.02, 0.1, 0.05])
        out = np.zeros(8)
        sink = 0.0
        for i in range(n):
            y[0] = 0.01 + 1e-9 * (i % 7)
            jrhs(0.15 + 1e-7 * (i % 13), y, p, out)
            sink += out[5]
        return sink

    loop(10, p)
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        loop(N_CALLS, p)
        best = min(best, time.perf_counter() - t0)
    return 1e9 * best / N_CALLS


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--instructions", action="store_true", help="count instructions per call with valgrind")
    ap.add_argument("--presets", nargs="+", default=list(hl.PRESETS), choices=hl.PRESETS, metavar="NAME",
                    help="the presets to measure (default: all)")
    args = ap.parse_args()
    counted = args.instructions and shutil.which("valgrind") is not None
    if args.instructions and not counted:
        print("(valgrind not found: instructions not counted)")
    base = numba_baseline(args.repeat)
    print("| model (incompressible) | ns per RHS call | " + ("instructions per call |" if counted else ""))
    print("|---|---:|" + ("---:|" if counted else ""))
    if base is not None:
        print(f"| numbalsoda's numba RHS (IC-3 roll plane, linear tyre; baseline) | {base:.0f} |"
              + (" — |" if counted else ""))
    for label, model, build in models(args.presets):
        row = f"| {label} | {ns_per_call(model, args.repeat):.0f} |"
        if counted:
            row += f" {instructions_per_call(build):.0f} |"
        print(row)


if __name__ == "__main__":
    main()
