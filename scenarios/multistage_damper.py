#!/usr/bin/env python3
"""The multi-stage damper of Sec. 5.2 (thesis Figs 5.1-5.8): force, damping parameter,
orifice area and pressure differential against strut velocity for several tuning factors,
the strut-velocity amplitude under 0.01 m out-of-phase input (where the valve cracks and
opens), and the peak strut velocity under rounded-step lateral accelerations. Prints the
transition velocities and frequencies beside the thesis' and writes
out/multistage_damper.rrd and .png."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from hydrolink.thesis import chapter5, figures, studies
from hydrolink.output import plotting, recording

OUT = Path(__file__).resolve().parent.parent / "out"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--save", type=Path, default=OUT / "multistage_damper.rrd")
    ap.add_argument("--png", type=Path, default=None)
    args = ap.parse_args(argv)
    studies.print_configs(chapter5.configs().values())
    chars = chapter5.characteristics()
    f, amp = chapter5.strut_velocity_vs_frequency()
    lat = chapter5.peak_strut_velocity_vs_lateral()
    ms = chars[1.0]
    v1 = chapter5.crossing(ms.velocity, ms.stage.astype(float), 1.5)
    v2 = chapter5.crossing(ms.velocity, ms.stage.astype(float), 2.5)
    print("Multi-stage damper on IC-3 (Sec. 5.2, defaults of the thesis reading notes), thesis in brackets")
    print(f"  stage II from {v1:.3f} m/s [0.09], stage III from {v2:.3f} m/s [0.28] (roll mode)")
    print(f"  0.09 m/s reached at {chapter5.crossing(f, amp, 0.09):.2f} Hz [1.9], "
          f"0.28 m/s at {chapter5.crossing(f, amp, 0.28):.2f} Hz [4.7] (0.01 m out-of-phase)")
    print(f"  peak strut velocity under a 0.3 g rounded step: {lat[1][-1]:.3f} m/s [below 0.09]")
    print(f"  critical damping of one strut c_c = {ms.critical_damping:.0f} N s/m")
    # The characteristics against strut velocity (Figs 5.2-5.6) on the timeline velocity_mm_s;
    # strut velocity against frequency and against lateral acceleration are in the PNG (the
    # viewer plots against one timeline at a time).
    curves: dict[str, recording.Curve] = {}
    for i, (key, c) in enumerate(chars.items()):
        name = "fixed" if key == "fixed" else f"delta_{key:g}".replace(".", "_")
        col = (200, 200, 200) if key == "fixed" else recording.colour("", i)
        what = "fixed orifice" if key == "fixed" else f"multi-stage, delta {key:g}"
        curves[f"force/{name}"] = (c.velocity, c.force / 1e3, f"{what}: damping force [kN]", col)
        curves[f"alpha/{name}"] = (c.velocity, c.alpha, f"{what}: alpha [-]", col)
        curves[f"area/{name}"] = (c.velocity, 1e6 * c.area, f"{what}: orifice area [mm²]", col)
        curves[f"pressure/{name}"] = (c.velocity, c.pressure / 1e3, f"{what}: |p23| [kPa]", col)
        curves[f"stage/{name}"] = (c.velocity, c.stage, f"{what}: stage [1 fixed orifice, 2 opening, 3 open]", col)
    views = [(f"{title} against strut velocity [mm/s]", [fam]) for fam, title in (
        ("force", "Damping force [kN]"), ("alpha", "Alpha [-]"), ("area", "Orifice area [mm²]"),
        ("pressure", "Pressure drop |p23| [kPa]"), ("stage", "Stage [1 fixed orifice, 2 opening, 3 open]"))]
    rrd = recording.record_curves(args.save, curves, "hydrolink_multistage_damper", "velocity_mm_s", 1e3, views=views,
                                  note="Strut velocity against frequency and against lateral acceleration are in "
                                       "out/multistage_damper.png.")
    png = plotting.save(figures.damper_characteristics_figure(chars, (f, amp), lat), args.png or args.save.with_suffix(".png"))
    print(f"wrote {rrd} and {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
