#!/usr/bin/env python3
"""The example vehicles shipped as files (python/hydrolink/vehicles/truck.toml,
offroad-x.toml and the three-axle tri-axle.toml: plausible examples, not data;
docs/vehicles.md) through one manoeuvre of
scenarios/full_vehicle.py: braking, acceleration, turn, lane-change, combined, twist, bump
or random. Prints the static equilibrium and the peaks; writes
out/example_vehicles_<manoeuvre>.rrd and .png. The same runs from the command line:
``hydrolink run truck --manoeuvre turn``.

    python scenarios/example_vehicles.py --manoeuvre twist [--vehicle truck] [--vehicle my.toml]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

import hydrolink as hl
from hydrolink.manoeuvres import MANOEUVRES, manoeuvre
from hydrolink.output import plotting, recording

OUT = Path(__file__).resolve().parent.parent / "out"
EXAMPLES = ("truck", "offroad-x", "tri-axle")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--manoeuvre", default="combined", choices=MANOEUVRES)
    ap.add_argument("--vehicle", action="append", help="a vehicle file or shipped name (repeatable; default: the examples)")
    ap.add_argument("--duration", type=float, default=None, help="simulated time [s]")
    ap.add_argument("--save", type=Path, default=None)
    args = ap.parse_args(argv)
    save = args.save or OUT / f"example_vehicles_{args.manoeuvre}.rrd"
    inputs, t_end = manoeuvre(args.manoeuvre, duration=args.duration)
    runs: dict[str, hl.FullResult] = {}
    for name in args.vehicle or EXAMPLES:
        v = hl.load_vehicle(name)
        if not isinstance(v, hl.FullVehicle):
            ap.error(f"--vehicle {name}: expected a full vehicle, got a roll-plane one")
        e = v.model.equilibrium
        print(f"{v.label} ({v.hydraulic_layout}): static tyre loads {', '.join(f'{x / 1e3:.1f}' for x in e.tyre_load)} kN, "
              f"deflections {', '.join(f'{1e3 * x:.1f}' for x in e.deflection)} mm ({', '.join(v.stations)})")
        runs[v.label] = hl.simulate(v, t_end=t_end, dt=2e-3 if args.manoeuvre != "random" else 1e-3, **inputs)
    print(f"{args.manoeuvre}:")
    print(f"{'vehicle':>12} {'peak |pitch| [deg]':>19} {'peak |roll| [deg]':>18} {'peak |bounce| [mm]':>19} "
          f"{'peak tyre force [kN]':>21} {'steps':>7}")
    for label, r in runs.items():
        print(f"{label:>12} {np.degrees(np.abs(r.pitch).max()):19.3f} {np.degrees(np.abs(r.roll).max()):18.3f} "
              f"{1e3 * np.abs(r.bounce).max():19.2f} {np.abs(r.tyre_force).max() / 1e3:21.2f} {r.stats['steps']:7d}")
    rrd = recording.record_runs(save, runs, f"hydrolink_example_vehicles_{args.manoeuvre}")
    fig = plotting.time_histories(runs, [("Bounce [mm]", "body bounce", lambda r: 1e3 * r.bounce),
                                         ("Pitch [deg]", "body pitch, + lifts the front", lambda r: np.degrees(r.pitch)),
                                         ("Roll [deg]", "body roll, + lifts the right", lambda r: np.degrees(r.roll))],
                                  f"Example vehicles: {args.manoeuvre}")
    png = plotting.save(fig, save.with_suffix(".png"))
    print(f"wrote {rrd} and {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
