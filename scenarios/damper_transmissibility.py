#!/usr/bin/env python3
"""Transmissibility of IC-3 with the fixed orifice a_1 and with the multi-stage damper under
0.01 m harmonic inputs (thesis Figs 5.16-5.19; the Chapter 4 reading without the gravity
roll moment). Prints the numbers the thesis states and writes
out/damper_transmissibility.rrd and .png."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

import hydrolink as hl
from hydrolink.thesis import chapter5, figures, studies
from hydrolink.output import plotting, recording

OUT = Path(__file__).resolve().parent.parent / "out"


def divergence(tr_a: hl.Transmissibility, tr_b: hl.Transmissibility, rel: float = 0.02) -> float:
    """Lowest frequency [Hz] from which the sprung curves differ by more than ``rel``."""
    d = np.abs(tr_a.sprung / tr_b.sprung - 1) > rel
    return float(tr_a.freq[np.argmax(d)]) if d.any() else float("nan")


def summary(sweeps: dict[tuple[str, str], hl.Transmissibility]) -> dict[str, dict[str, float]]:
    out: dict[str, dict[str, float]] = {}
    for mode in ("bounce", "roll"):
        fx, ms = sweeps[("fixed", mode)], sweeps[("multistage", mode)]
        out[mode] = {"identical_below": divergence(fx, ms),
                     "fixed_unsprung_peak": hl.resonances(fx).unsprung.frequency,
                     "multistage_unsprung_peak": hl.resonances(ms).unsprung.frequency}
        if mode == "bounce":
            f_hop = hl.resonances(fx).unsprung.frequency
            out[mode]["fixed_sprung_at_hop"] = float(np.interp(f_hop, fx.freq, fx.sprung))
            out[mode]["multistage_sprung_at_hop"] = float(np.interp(hl.resonances(ms).unsprung.frequency, ms.freq, ms.sprung))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--save", type=Path, default=OUT / "damper_transmissibility.rrd")
    ap.add_argument("--png", type=Path, default=None)
    ap.add_argument("--points", type=int, default=None, help="frequencies on 0.2-12 Hz (default: the Chapter 4 grid)")
    args = ap.parse_args(argv)
    freqs = None if args.points is None else np.linspace(0.2, 12.0, args.points)
    studies.print_configs(chapter5.configs(gravity_roll_moment=False).values())
    sweeps = chapter5.damper_sweeps(freqs, progress=True)
    s = summary(sweeps)
    b, r = s["bounce"], s["roll"]
    print("IC-3, fixed orifice a_1 vs multi-stage, 0.01 m harmonic inputs; thesis in brackets")
    print(f"  bounce: identical below {b['identical_below']:.2f} Hz [2.2]; sprung T_xs near wheel hop "
          f"{b['fixed_sprung_at_hop']:.2f} [1.05] vs {b['multistage_sprung_at_hop']:.2f} [0.27]; "
          f"unsprung resonance {b['fixed_unsprung_peak']:.2f} Hz [3.5] vs {b['multistage_unsprung_peak']:.2f} Hz [6.3]")
    print(f"  roll: identical below {r['identical_below']:.2f} Hz [1.9]; unsprung resonance "
          f"{r['fixed_unsprung_peak']:.2f} Hz [3.2] vs {r['multistage_unsprung_peak']:.2f} Hz [6.1]")
    curves = {}
    for (kind, mode), tr in sweeps.items():
        for which in ("sprung", "unsprung"):
            curves[f"{mode}_{which}/{kind}"] = (tr.freq, getattr(tr, which),
                                                f"IC-3 {kind} {mode} transmissibility, {which} [-]",
                                                (31, 119, 180) if kind == "fixed" else (214, 39, 40))
    views = [(f"{mode.capitalize()}: {which} mass transmissibility [-] against frequency [mHz]", [f"{mode}_{which}"])
             for mode in ("bounce", "roll") for which in ("sprung", "unsprung")]
    rrd = recording.record_curves(args.save, curves, "hydrolink_damper_transmissibility", "frequency_mHz", 1000.0,
                                  views=views)
    png = plotting.save(figures.damper_sweeps_figure(sweeps, "IC-3 transmissibility: fixed orifice vs multi-stage damper"),
                        args.png or args.save.with_suffix(".png"))
    print(f"wrote {rrd} and {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
