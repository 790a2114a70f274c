#!/usr/bin/env python3
"""Transmissibility of the five suspensions under 0.01 m harmonic road inputs, in phase
(bounce, Figs 4.18, 4.19, Table 4.1) and out of phase (roll, Figs 4.20, 4.21, Table 4.2),
by time integration to steady state. Prints the resonances beside the thesis' tables and
writes out/transmissibility.rrd and .png.

  --no-gravity   leave the gravity roll moment m_s g h_2 theta_s out (eq 4.3)
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

import hydrolink as hl
from hydrolink.thesis import figures, studies
from hydrolink.output import plotting, recording

OUT = Path(__file__).resolve().parent.parent / "out"

# Tables 4.1, 4.2: damped resonant frequencies [Hz] (sprung, unsprung).
TABLE_4_1 = {"unconnected": (0.95, 3.34), "anti-roll-bar": (0.95, 3.34), "IC-1": (0.95, 3.34), "IC-2": (1.1, 4.5),
             "IC-3": (0.86, 4.3)}
TABLE_4_2 = {"unconnected": (0.67, 4.2), "anti-roll-bar": (0.86, 4.3), "IC-1": (0.81, 3.34), "IC-2": (0.88, 5.1),
             "IC-3": (0.84, 4.1)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--preset", action="append", choices=hl.PRESETS)
    ap.add_argument("--save", type=Path, default=OUT / "transmissibility.rrd")
    ap.add_argument("--png", type=Path, default=None)
    ap.add_argument("--no-gravity", action="store_true", help="leave out the gravity roll moment")
    ap.add_argument("--points", type=int, default=None, help="frequencies on 0.2-12 Hz (default: 77, denser below 2 Hz)")
    args = ap.parse_args(argv)
    freqs = None if args.points is None else np.linspace(0.2, 12.0, args.points)
    studies.print_configs(studies.sweep_configs(args.preset, gravity_roll_moment=not args.no_gravity).values())
    sweeps = studies.transmissibility_sweeps(args.preset, freqs, gravity_roll_moment=not args.no_gravity)
    grav = "without" if args.no_gravity else "with"
    print(f"Resonances under 0.01 m harmonic inputs ({grav} the gravity roll moment), thesis in brackets [Hz]")
    print(f"{'suspension':<32} {'bounce sprung':>15} {'bounce unsprung':>16} {'roll sprung':>15} {'roll unsprung':>15} {'cycles':>7}")
    for name in args.preset or hl.PRESETS:
        b = hl.resonances(sweeps[(name, "bounce")])
        r = hl.resonances(sweeps[(name, "roll")])
        t1, t2 = TABLE_4_1[name], TABLE_4_2[name]
        cyc = max(sweeps[(name, m)].cycles.max() for m in ("bounce", "roll"))
        print(f"{hl.DISPLAY_NAMES[name]:<32} {b.sprung.frequency:>8.3f} [{t1[0]:4}] {b.unsprung.frequency:>8.3f} [{t1[1]:5}]"
              f" {r.sprung.frequency:>8.3f} [{t2[0]:4}] {r.unsprung.frequency:>8.3f} [{t2[1]:4}] {cyc:>7d}")
    wall = sum(tr.wall_time for tr in sweeps.values())
    print(f"{len(sweeps)} sweeps of {len(next(iter(sweeps.values())).freq)} frequencies in {wall:.1f} s")
    curves = {}
    for (name, mode), tr in sweeps.items():
        col = recording.colour(name)
        for which in ("sprung", "unsprung"):
            curves[f"{mode}_{which}/{name}"] = (tr.freq, getattr(tr, which),
                                                f"{name} {mode} transmissibility, {which} [-]", col)
    views = [(f"{mode.capitalize()}: {which} mass transmissibility [-] against frequency [mHz]", [f"{mode}_{which}"])
             for mode in ("bounce", "roll") for which in ("sprung", "unsprung")]
    rrd = recording.record_curves(args.save, curves, "hydrolink_transmissibility", "frequency_mHz", 1000.0, views=views)
    png = plotting.save(figures.transmissibility_figure(sweeps, f"Transmissibility, 0.01 m harmonic inputs ({grav} gravity roll moment)"),
                        args.png or args.save.with_suffix(".png"))
    print(f"wrote {rrd} and {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
