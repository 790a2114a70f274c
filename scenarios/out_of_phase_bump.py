#!/usr/bin/env python3
"""Out-of-phase half-sine bump (thesis Figs 4.14, 4.15): the left tyre rises over a
half-sine bump while the right one drops into a half-sine dip of the same size.

Runs the five suspensions of Table 3.2, prints the peak responses, and writes
out/out_of_phase_bump.rrd (open it with `rerun out/out_of_phase_bump.rrd`) and
out/out_of_phase_bump.png.

The bump's size is lost with Fig 4.4; the defaults (0.05 m over 0.2 s) are our choice.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

import hydrolink as hl
from hydrolink import plotting, recording

OUT = Path(__file__).resolve().parent.parent / "out"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--preset", action="append", choices=hl.PRESETS,
                    help="suspension to run (repeatable; default: all five)")
    ap.add_argument("--save", type=Path, default=OUT / "out_of_phase_bump.rrd", help="Rerun recording to write")
    ap.add_argument("--png", type=Path, default=None, help="figure to write (default: beside the recording)")
    ap.add_argument("--height", type=float, default=0.05, help="bump height [m] (default 0.05)")
    ap.add_argument("--duration", type=float, default=0.2, help="bump duration [s] (default 0.2)")
    ap.add_argument("--t-end", type=float, default=4.0, help="simulated time [s] (default 4)")
    ap.add_argument("--dt", type=float, default=2e-3, help="output step [s] (default 0.002)")
    args = ap.parse_args(argv)

    presets = args.preset or list(hl.PRESETS)
    road = hl.excitation.half_sine(height=args.height, duration=args.duration, start=0.1, wheels="out-of-phase")
    runs = {}
    for name in presets:
        runs[name] = hl.simulate(hl.preset(name), road=road, t_end=args.t_end, dt=args.dt, rtol=1e-8, atol=1e-10)

    print(f"Out-of-phase half-sine bump: +-{args.height:g} m over {args.duration:g} s (thesis Figs 4.14, 4.15)")
    head = (f"{'suspension':<32} {'peak roll':>10} {'peak roll acc':>14} {'peak vert acc':>14} "
            f"{'peak strut p':>13} {'min strut p':>12} {'steps':>6} {'run':>7}")
    print(head)
    print(f"{'':<32} {'[rad]':>10} {'[rad/s^2]':>14} {'[m/s^2]':>14} {'[kPa abs]':>13} {'[kPa abs]':>12} {'':>6} {'[ms]':>7}")
    cavitating = []
    for name, r in runs.items():
        p = max(r.p1.max(), r.p2.max(), r.p3.max())
        p_min = min(r.p1.min(), r.p2.min())
        if p_min < 0.0:
            cavitating.append(hl.DISPLAY_NAMES[name])
        print(f"{hl.DISPLAY_NAMES[name]:<32} {np.abs(r.theta_s).max():>10.4f} {np.abs(r.qdd[:, 1]).max():>14.3f} "
              f"{np.abs(r.qdd[:, 0]).max():>14.3f} {p / 1e3:>13.0f} {p_min / 1e3:>12.0f} {r.stats['steps']:>6d} "
              f"{1e3 * r.stats['wall_time']:>7.1f}")
    if cavitating:
        print("note: the thesis' incompressible model gives negative absolute pressure during fast rebound in "
              f"{', '.join(cavitating)}; real oil would cavitate there (a compressible model with cavitation comes later)")

    rrd = recording.record_runs(args.save, runs, "hydrolink_out_of_phase_bump")
    fig = plotting.time_histories(runs, [
        (r"$\theta_s$ [rad]", "Roll angle of the sprung mass (Fig 4.14)", lambda r: r.theta_s),
        (r"$\ddot{\theta}_s$ [rad/s$^2$]", "Roll acceleration of the sprung mass (Fig 4.15)", lambda r: r.qdd[:, 1]),
        (r"$p_2$ left [kPa abs]", "Chamber II pressure, left strut", lambda r: r.p2[:, 0] / 1e3),
    ], f"Out-of-phase half-sine bump, ±{args.height:g} m over {args.duration:g} s")
    png = plotting.save(fig, args.png or args.save.with_suffix(".png"))
    print(f"wrote {rrd} and {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
