#!/usr/bin/env python3
"""The compressible hydraulic model against the thesis' incompressible one (issue: compressible
hydraulics). Runs IC-3 over the out-of-phase bump of Figs 4.14-4.15 (0.05 m over 0.2 s) at both
fidelities - the thesis model drives chamber pressures below zero absolute there, the
compressible oil cavitates instead and says so - prints the modes of both models linearised
at rest and the convergence of the compressible model to the incompressible one as the bulk
modulus grows, and writes out/compressible_hydraulics.rrd and .png.

    python scenarios/compressible_hydraulics.py [--preset IC-3] [--bulk-modulus 1.5e9] [--pipe-segments 1]
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

import numpy as np

import hydrolink as hl
from hydrolink.thesis import fidelity, figures, studies
from hydrolink.output import plotting, recording

OUT = Path(__file__).resolve().parent.parent / "out"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--preset", default="IC-3", choices=hl.PRESETS)
    ap.add_argument("--bulk-modulus", type=float, default=hl.CompressibleHydraulics().bulk_modulus, help="Pa")
    ap.add_argument("--pipe-segments", type=int, default=1)
    ap.add_argument("--height", type=float, default=0.05, help="bump height [m] (default 0.05)")
    ap.add_argument("--save", type=Path, default=OUT / "compressible_hydraulics.rrd")
    ap.add_argument("--png", type=Path, default=None)
    args = ap.parse_args(argv)
    comp = dataclasses.replace(hl.CompressibleHydraulics(), bulk_modulus=args.bulk_modulus,
                               pipe_segments=args.pipe_segments)
    cfg = hl.preset(args.preset).replace(compressible=comp)
    road = hl.excitation.half_sine(args.height, 0.2, 0.1, "out-of-phase")
    runs = fidelity.both(cfg, road=road, t_end=2.0, dt=1e-3)

    studies.print_configs([cfg])
    print(f"{cfg.name}, out-of-phase bump {args.height} m over 0.2 s")
    print("chamber pressures I and II of each strut, min and max [kPa abs]")
    print(f"{'fidelity':>16} {'peak roll [rad]':>16} {'min left':>9} {'max left':>9} {'min right':>9} {'max right':>9} "
          f"{'cavitating [s]':>15} {'max pipe Re':>12} {'steps':>7} {'wall [ms]':>10}")
    for label, r in runs.items():
        cav = r.cavitating.any(axis=1).sum() * (r.t[1] - r.t[0])
        e = figures.strut_extremes(r)
        print(f"{r.fidelity:>16} {np.abs(r.roll).max():16.5f} "
              + " ".join(f"{e[k] / 1e3:9.0f}" for k in ("min_left", "max_left", "min_right", "max_right"))
              + f" {cav:15.3f} {r.pipe_reynolds.max() if r.pipe_reynolds.size else 0:12.1f} {r.stats['steps']:7d} "
              f"{1e3 * r.stats['wall_time']:10.1f}")

    print("\nModes linearised at rest (without the gravity roll moment):")
    print(f"{'preset':>12} {'fidelity':>15} {'roll [Hz]':>10} {'ζ roll':>8} {'bounce [Hz]':>12} {'ζ bounce':>9} "
          f"{'hydraulic modes [Hz]':>22} {'fastest real mode [s]':>22}")
    for row in fidelity.mode_table(sorted({"unconnected", args.preset})):
        hyd = ", ".join(f"{f:.0f}" for f in row["hydraulic_hz"]) or "-"
        print(f"{row['preset']:>12} {row['fidelity']:>15} {row['roll_hz']:10.3f} {row['roll_zeta']:8.4f} "
              f"{row['bounce_hz']:12.3f} {row['bounce_zeta']:9.4f} {hyd:>22} {row['fastest_s']:22.3g}")

    print("\nConvergence to the incompressible model (laminar pipes, no minor losses, 10 Pa orifice blend):")
    conv = fidelity.convergence(cfg)
    for name, pts in conv.items():
        print(f"  {name:12s} " + "  ".join(f"x{f:g}: {d:.2e}" for f, d in pts))

    rrd = recording.record_runs(args.save, runs, "hydrolink_compressible_hydraulics")
    png = plotting.save(figures.fidelity_figure(runs, conv, title=f"{cfg.name}: incompressible vs compressible"),
                        args.png or args.save.with_suffix(".png"))
    print(f"wrote {rrd} and {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
