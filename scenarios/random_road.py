#!/usr/bin/env python3
"""Ride on a random road (thesis Sec. 5.5, Figs 5.23-5.26): a seeded profile from the
shaping filter of eqs (5.10)-(5.13) (default: asphalt at 20 m/s, 60 s), the unconnected
and IC-3 suspensions each with the fixed orifice a_1 and the multi-stage damper. Prints
comfort (ISO 2631-1 weighted RMS, VDV), road holding (RMS dynamic tyre load) and working
space; writes out/random_road.rrd (road, body, pressures, damper stages) and the PSD plot
out/random_road.png.

  --road asphalt|paved|dirt|A..H   --speed 20   --duration 60   --seed 1
  --tracks identical|correlated    (correlated: isotropic two-track coherence; excites roll)
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from hydrolink.thesis import chapter5, figures, studies
from hydrolink.output import plotting, recording
from hydrolink.analysis import metrics, roads

OUT = Path(__file__).resolve().parent.parent / "out"
#: (hl.metrics.ride_metrics key, header, format); the units are the documented ones.
COLUMNS = [("weighted_rms_vertical", "a_wz Wk", ".4f"), ("weighted_rms_roll", "a_wroll We", ".4f"),
           ("vdv_vertical", "VDV", ".4f"), ("crest_factor_vertical", "crest", ".2f"),
           ("rms_dynamic_tyre_load", "tyre load", ".4f"), ("rms_working_space", "working sp.", ".5f"),
           ("peak_working_space", "peak space", ".4f")]


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--road", default="asphalt", choices=list(roads.TABLE_5_1) + list(roads.ISO_8608))
    ap.add_argument("--speed", type=float, default=20.0)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--tracks", default="identical", choices=("identical", "correlated"))
    ap.add_argument("--save", type=Path, default=OUT / "random_road.rrd")
    ap.add_argument("--png", type=Path, default=None)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    (t, left, right), runs = chapter5.random_road(args.road, args.speed, args.duration, args.seed, tracks=args.tracks)
    table = chapter5.ride_table(runs)
    studies.print_configs(runs.values())
    print(f"Random road: {args.road} at {args.speed:g} m/s, {args.duration:g} s, seed {args.seed}, {args.tracks} tracks "
          f"(road RMS {left.std() * 1e3:.2f} mm); first 5 s skipped")
    print(f"{'run':<26}" + "".join(f" {h:>12}" for _, h, _ in COLUMNS))
    print(f"{'':<26}" + "".join(f" {'[' + metrics.RIDE_METRICS[k][0] + ']':>12}" for k, _, _ in COLUMNS))
    identical = args.tracks == "identical"
    for label, row in table.items():
        # Identical tracks excite no roll: its metric is round-off, not a result.
        print(f"{label:<26}" + "".join(f" {'n/a' if identical and k == 'weighted_rms_roll' else format(row[k], fmt):>12}"
                                       for k, _, fmt in COLUMNS))
    if identical:
        print("a_wroll n/a: identical tracks excite no roll (--tracks correlated does)")
    road_curves = chapter5.road_psd_curves(args.road, args.speed, t, left)
    psds = {label: chapter5.acceleration_psd(r) for label, r in runs.items()}
    rrd = recording.record_runs(args.save, {k.replace(" ", "_"): r for k, r in runs.items()}, "hydrolink_random_road")
    png = plotting.save(figures.random_road_figure(road_curves, psds, f"{args.road} road at {args.speed:g} m/s, "
                                                   f"{args.tracks} tracks", table, identical),
                        args.png or args.save.with_suffix(".png"))
    k = recording.display_stride(len(t))
    print(f"wrote {rrd} ({rrd.stat().st_size / 1e6:.1f} MB: {'every sample' if k == 1 else f'every {recording.ordinal(k)} sample'} "
          f"shown) and {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
