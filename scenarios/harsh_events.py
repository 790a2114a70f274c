#!/usr/bin/env python3
"""Harsh events beyond the thesis' small motions (issue 15, part 5): a kerb strike (0.15 m
step under the right tyre), a 0.3 m deep pothole under the left tyre and a washboard road,
at speed, for IC-3 and the unconnected bus at both fidelities, with tyre lift-off and the
struts' end stops (the presets' defaults). Prints the peaks, the time each run spends off
the ground and on the stops, the strut travel and the cavitation; writes out/harsh_events.png (all three events) and
out/harsh_events.rrd (the runs of one event, --record: the pothole by default).

    python scenarios/harsh_events.py [--preset IC-3 --preset unconnected] [--speed 10] [--t-end 2] [--record pothole]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import hydrolink as hl
from hydrolink.output import plotting, recording
from hydrolink.thesis import harsh_events, studies

OUT = Path(__file__).resolve().parent.parent / "out"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--preset", action="append", choices=hl.PRESETS, help="repeatable (default IC-3, unconnected)")
    ap.add_argument("--speed", type=float, default=10.0, help="m/s (default 10)")
    ap.add_argument("--kerb-height", type=float, default=0.15, help="m (default 0.15)")
    ap.add_argument("--pothole-depth", type=float, default=0.3, help="m (default 0.3)")
    ap.add_argument("--pothole-length", type=float, default=1.0, help="m (default 1)")
    ap.add_argument("--washboard-amplitude", type=float, default=0.02, help="m (default 0.02)")
    ap.add_argument("--washboard-wavelength", type=float, default=1.4, help="m (default 1.4: 7 Hz at 10 m/s, near wheel hop)")
    ap.add_argument("--t-end", type=float, default=2.0, help="s (default 2)")
    ap.add_argument("--record", default="pothole", choices=("kerb", "pothole", "washboard"),
                    help="the event whose runs the recording holds (default pothole; the PNG shows all three)")
    ap.add_argument("--save", type=Path, default=OUT / "harsh_events.rrd")
    ap.add_argument("--png", type=Path, default=None)
    args = ap.parse_args(argv)
    configs = harsh_events.default_configs(args.preset or harsh_events.PRESETS)
    evs = harsh_events.events(args.speed, args.kerb_height, args.pothole_depth, args.pothole_length,
                              args.washboard_amplitude, args.washboard_wavelength, args.t_end)
    studies.print_configs(configs)
    print("suspensions: " + ", ".join(hl.DISPLAY_NAMES.get(c.name, c.name) for c in configs))
    for ev in evs:
        print(f"{ev.name}: {ev.description}")
    runs = harsh_events.run(configs, evs)
    print(harsh_events.format_table(harsh_events.table(runs)))
    for label, res in runs.items():
        if not res.complete:
            print(f"{label}: stopped at t = {res.error.t:.4f} s ({res.error.flag})" if res.error else label)
    # One event per recording: the viewer tells runs apart by colour, and 12 are more than
    # its palette (and the scene) holds.
    rrd = recording.record_runs(args.save, {k.split("/", 1)[1].replace("/", "-"): r for k, r in runs.items()
                                            if k.split("/")[0] == args.record}, f"hydrolink_harsh_events_{args.record}")
    png = plotting.save(harsh_events.figure(runs, evs, f"Harsh events at {args.speed:g} m/s: "
                                            + ", ".join(c.name for c in configs) + " at both fidelities"),
                        args.png or args.save.with_suffix(".png"))
    print(f"wrote {rrd} and {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
