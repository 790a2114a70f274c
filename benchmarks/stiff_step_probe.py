#!/usr/bin/env python3
"""What bounds CVODE BDF's step on the compressible IC-3 run (docs/performance.md, "What
bounds the stiff step"): runs the C++ probe (benchmarks/probes/stiff_step_probe.cpp, built
with the ctest build as build/cpp/stiff_step_probe) for several tolerances, order caps,
stability-limit detection and orifice blend widths, and prints per run the steps (all,
and after t = 4 s, when the manoeuvre is over), the orders used after 4 s, and which
states' weighted local error estimates bound the steps (the component with the largest
|ele_i w_i| per step); then the Jacobian's eigenvalues at rest.

    python benchmarks/stiff_step_probe.py [--probe build/cpp/stiff_step_probe]
"""

from __future__ import annotations

import argparse
import io
import subprocess
from pathlib import Path

import numpy as np

import hydrolink as hl

ROOT = Path(__file__).resolve().parents[1]
RUNS = [  # rtol, orifice blend width (0: the preset's 1 kPa), max order, stability-limit detection
    (1e-8, 0, 5, 0), (1e-6, 0, 5, 0), (1e-4, 0, 5, 0), (1e-4, 0, 5, 1), (1e-8, 0, 5, 1),
    (1e-8, 0, 2, 0), (1e-6, 0, 2, 0), (1e-4, 0, 2, 0),
    (1e-8, 100, 5, 0), (1e-8, 1e4, 5, 0), (1e-8, 1e5, 5, 0)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--probe", default=str(ROOT / "build/cpp/stiff_step_probe"))
    args = ap.parse_args()
    cfg = hl.preset("IC-3")
    names = (["x_s", "theta_s", "x_u", "theta_u", "xd_s", "thetad_s", "xd_u", "thetad_u"]
             + list(cfg.model.hydraulic_state_names))
    print("| rtol | blend dp_t | max order | STALD | steps | after 4 s | orders after 4 s (1-5) | "
          "bounding states (share of steps) | Newton iters/step | Jacobians |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for rtol, dpt, q, stald in RUNS:
        out = subprocess.run([args.probe, repr(rtol), repr(float(dpt)), "10", str(q), str(stald)], check=True,
                             capture_output=True, text=True).stdout
        d = np.genfromtxt(io.StringIO(out), delimiter=",", names=True)
        late = d["t"] > 4.0
        arg = d["argmax"].astype(int)
        counts = np.bincount(arg, minlength=16)
        top = np.argsort(-counts)[:3]
        bound = ", ".join(f"{names[i]} {counts[i] / len(d):.0%}" for i in top)
        orders = np.bincount(d["order"][late].astype(int), minlength=6)[1:]
        print(f"| {rtol:g} | {'1 kPa' if dpt == 0 else f'{dpt:g} Pa'} | {q} | {'on' if stald else 'off'} | {len(d)} | "
              f"{late.sum()} | {' '.join(map(str, orders))} | {bound} | {d['nni'][-1] / len(d):.2f} | "
              f"{int(d['nje'][-1])} |")
    y = np.asarray(cfg.model.rest_state(hl._core.Fidelity.compressible))
    ev = np.linalg.eigvals(np.asarray(cfg.model.jacobian(hl._core.Fidelity.compressible, y.tolist())))
    osc = sorted((e for e in ev if e.imag > 1.0), key=lambda e: -e.imag)
    print("\nJacobian at rest, oscillatory eigenvalues (1/s): " + ", ".join(
        f"{e.real:.3g} ± {e.imag:.3g}j ({e.imag / 2 / np.pi:.0f} Hz, zeta {-e.real / abs(e):.3f})" for e in osc))
    print("real eigenvalues (1/s): " + ", ".join(f"{e.real:.3g}" for e in ev if abs(e.imag) <= 1.0 and abs(e) > 1e-3))


if __name__ == "__main__":
    main()
