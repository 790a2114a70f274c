#!/usr/bin/env python3
"""Static properties of the five suspensions (thesis Table 3.3, Figs 3.5-3.8): load
capacity, suspension rate, effective static deflection, roll stiffness and its
amplification at design height; rate vs deflection, roll stiffness vs roll angle (heave
from static equilibrium), single-strut damping force vs velocity in bounce and roll.
Writes out/static_properties.rrd and .png."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

import hydrolink as hl
from hydrolink.thesis import figures, studies
from hydrolink.output import plotting, recording

OUT = Path(__file__).resolve().parent.parent / "out"
TABLE_3_3 = {  # load [kg], rate [kN/m], deflection [m], roll stiffness [kN m/rad], amplification
    "unconnected": (14110, 960, 0.144, 470.4, 1.0), "anti-roll-bar": (14110, 960, 0.144, 735, 1.56),
    "IC-1": (14110, 960, 0.144, 735, 1.56), "IC-2": (14110, 960, 0.144, 735, 1.56),
    "IC-3": (14110, 610, 0.227, 735, 2.46)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--preset", action="append", choices=hl.PRESETS)
    ap.add_argument("--save", type=Path, default=OUT / "static_properties.rrd")
    ap.add_argument("--png", type=Path, default=None)
    args = ap.parse_args(argv)
    names = args.preset or list(hl.PRESETS)
    studies.print_configs(hl.preset(n) for n in names)
    print("Static properties at design height (Table 3.3), thesis in brackets")
    print(f"{'suspension':<32} {'load [kg]':>17} {'rate [kN/m]':>15} {'x0* [m]':>15} {'roll [kNm/rad]':>17} {'A_m':>12}")
    for name in names:
        sp = hl.static_properties(hl.preset(name))
        t = TABLE_3_3[name]
        print(f"{hl.DISPLAY_NAMES[name]:<32} {sp.load_capacity_mass:>9.0f} [{t[0]:5}] {sp.suspension_rate / 1e3:>8.1f} [{t[1]:4}]"
              f" {sp.static_deflection:>7.4f} [{t[2]:5}] {sp.roll_stiffness / 1e3:>8.1f} [{t[3]:5}]"
              f" {sp.roll_stiffness_amplification:>5.3f} [{t[4]:4}]")
    data = studies.static_curves(names)
    # The viewer plots against one timeline at a time: the recording holds the rate against
    # deflection (Fig 3.5); roll stiffness against roll angle and damping against velocity
    # (Figs 3.6-3.8) are in the PNG.
    ent = {f"suspension_rate/{name}": (studies.DEFLECTION, d["rate"] / 1e3, f"{name} suspension rate [kN/m]",
                                       recording.colour(name)) for name, d in data.items()}
    rrd = recording.record_curves(args.save, ent, "hydrolink_static_properties", "deflection_mm", 1e3,
                                  views=[("Suspension rate [kN/m] against strut deflection [mm] (Fig 3.5)",
                                          ["suspension_rate"])],
                                  note="Roll stiffness against roll angle and damping force against velocity "
                                       "(Figs 3.6-3.8) are in out/static_properties.png.")
    png = plotting.save(figures.static_properties_figure(data), args.png or args.save.with_suffix(".png"))
    print(f"wrote {rrd} and {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
