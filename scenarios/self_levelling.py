#!/usr/bin/env python3
"""Self-levelling (issue: full vehicle, Sec. 6.4): 30 % of the body mass is added 1.5 m behind
the c.g. of the full vehicle at rest; without levelling the rear sags and the body pitches
nose-up; with a levelling valve per circuit (dV/dt = -A_2 z / tau) the ride height, pitch and
pressures settle back. Writes out/self_levelling.rrd and .png.

    python scenarios/self_levelling.py [--layout roll] [--tau 2.0] [--payload 0.3]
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
    ap.add_argument("--layout", default="roll", choices=list(layouts.LAYOUT_VEHICLES))
    ap.add_argument("--tau", type=float, default=2.0, help="levelling time constant [s]")
    ap.add_argument("--payload", type=float, default=0.3, help="payload as a fraction of the body mass")
    ap.add_argument("--t-end", type=float, default=20.0)
    ap.add_argument("--save", type=Path, default=OUT / "self_levelling.rrd")
    ap.add_argument("--png", type=Path, default=None)
    args = ap.parse_args(argv)
    runs = layouts.payload_step(args.layout, args.payload, levelling=args.tau, t_end=args.t_end)
    studies.print_configs(runs.values())
    print(f"{args.payload:.0%} payload 1.5 m behind the c.g., layout {args.layout}")
    print(f"{'run':>24} {'rear sag max [m]':>17} {'final pitch [rad]':>18} {'final height error RL [m]':>26} "
          f"{'final p2 RL [kPa]':>18} {'pumped [L]':>11}")
    by_label = {}
    for tag, r in runs.items():
        err = layouts.height_error(r)
        tail = r.t >= r.t[-1] - 5.0  # the mean of the last 5 s: the body still rings a little
        pitch_end = float(r.pitch[tail].mean() + r.vehicle.model.equilibrium.q[1])
        pumped = float(r.levelled_volume[-1].sum() * 1e3) if r.levelled_volume.shape[1] else 0.0
        print(f"{tag:>24} {-err[:, 2].min():17.4f} {pitch_end:18.5f} {err[tail, 2].mean():26.5f} "
              f"{r.p2[tail, 2].mean() / 1e3:18.1f} {pumped:11.2f}")
        by_label[r.vehicle.label] = r
    rrd = recording.record_runs(args.save, by_label, "hydrolink_self_levelling")
    png = plotting.save(figures.self_levelling_figure(runs, f"{args.payload:.0%} rear payload, {args.layout} layout"),
                        args.png or args.save.with_suffix(".png"))
    print(f"wrote {rrd} and {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
