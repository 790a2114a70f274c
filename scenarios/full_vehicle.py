#!/usr/bin/env python3
"""The full vehicle (7 DOF, two axles, four struts) in every hydraulic layout through one
manoeuvre: braking, acceleration, turn, lane-change, combined (braking in a turn), twist
(warp: FL and RR up), bump (left wheels, rear after wheelbase / speed) or random (paved road
at 20 m/s, correlated tracks). Writes out/full_vehicle_<manoeuvre>.rrd (3-D body, four
struts, every circuit's pressures) and .png.

    python scenarios/full_vehicle.py --manoeuvre braking [--layout x] [--fidelity compressible]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from hydrolink.thesis import figures, layouts, studies
from hydrolink.output import plotting, recording

OUT = Path(__file__).resolve().parent.parent / "out"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--manoeuvre", default="combined", choices=layouts.MANOEUVRES)
    ap.add_argument("--layout", action="append", choices=list(layouts.LAYOUT_VEHICLES),
                    help="layout to run (repeatable; default: all four)")
    ap.add_argument("--fidelity", default="incompressible", choices=("incompressible", "compressible"))
    ap.add_argument("--duration", type=float, default=None, help="simulated time [s]")
    ap.add_argument("--save", type=Path, default=None)
    ap.add_argument("--png", type=Path, default=None)
    args = ap.parse_args(argv)
    save = args.save or OUT / f"full_vehicle_{args.manoeuvre}.rrd"
    runs = {}
    for lay in args.layout or list(layouts.LAYOUT_VEHICLES):
        res = layouts.run(lay, args.manoeuvre, fidelity=args.fidelity, duration=args.duration)
        runs[res.vehicle.label] = res
    studies.print_configs(runs.values())
    print(f"{args.manoeuvre}, {args.fidelity}")
    print(f"{'layout':>20} {'peak |pitch| [rad]':>19} {'peak |roll| [rad]':>18} {'peak |bounce| [m]':>18} "
          f"{'Wk rms driver':>14} {'Wk rms passenger':>17} {'steps':>7}")
    for label, r in runs.items():
        rms = layouts.seat_rms(r, skip=min(2.0, 0.25 * r.t[-1]))
        print(f"{label:>20} {np.abs(r.pitch).max():19.5f} {np.abs(r.roll).max():18.5f} {np.abs(r.bounce).max():18.5f} "
              f"{rms['driver']:14.4f} {rms['passenger']:17.4f} {r.stats['steps']:7d}")
    rrd = recording.record_runs(save, runs, f"hydrolink_full_vehicle_{args.manoeuvre}")
    png = plotting.save(figures.full_vehicle_figure(runs, f"Full vehicle: {args.manoeuvre} ({args.fidelity})"),
                        args.png or save.with_suffix(".png"))
    print(f"wrote {rrd} and {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
