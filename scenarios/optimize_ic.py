#!/usr/bin/env python3
"""Design search for the interconnected strut: Latin-hypercube samples of A_2, beta = A_2/A_1,
v_0, the multi-stage damper's a_1 and tuning, and the pipe diameter (p_0 always set to carry
the body at design height), each run on a random road (asphalt, 20 m/s, 20 s). Constraints:
steady roll under 2.5 m/s^2 <= --roll-limit and peak working space <= --space-limit.
Objectives: ISO 2631 Wk-weighted RMS vertical acceleration (comfort), steady roll, RMS
dynamic tyre load (holding). Prints the Pareto front beside IC-3, writes
out/optimize_ic.png and out/optimize_ic.rrd; results are cached in out/optimize_ic.jsonl so a
second run (or an interrupted one) resumes. --dask runs the batch on a local Dask cluster.

Default: 48 designs (about a minute here); --designs 400 for a fuller front.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

import hydrolink as hl
from hydrolink.thesis import optimization as opt
from hydrolink.output import plotting, recording

OUT = Path(__file__).resolve().parent.parent / "out"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--designs", type=int, default=48)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--roll-limit", type=float, default=0.045, help="rad under 2.5 m/s^2 (default 0.045)")
    ap.add_argument("--space-limit", type=float, default=0.08, help="m of peak working space (default 0.08)")
    ap.add_argument("--cache", type=Path, default=OUT / "optimize_ic.jsonl")
    ap.add_argument("--save", type=Path, default=OUT / "optimize_ic.rrd")
    ap.add_argument("--png", type=Path, default=None)
    ap.add_argument("--dask", action="store_true", help="evaluate on a local Dask cluster")
    args = ap.parse_args(argv)
    designs = opt.sample(args.designs, args.seed)
    client = None
    if args.dask:
        from dask.distributed import Client, LocalCluster

        client = Client(LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None))
    try:
        rows = opt.evaluate(designs, cache=args.cache, roll_limit=args.roll_limit, space_limit=args.space_limit,
                            client=client)
        # IC-3 itself with the same multi-stage damper defaults, as the reference
        ref_x = {"head_area": 0.02473, "area_ratio": 0.02473 / 0.00547, "gas_volume": 0.00672, "stage1_area": 2e-4,
                 "tuning": 1.0, "pipe_diameter": 0.03}
        ref = opt.evaluate([ref_x], cache=args.cache, roll_limit=args.roll_limit, space_limit=args.space_limit,
                           progress=False, client=client)[0]
    finally:
        if client is not None:
            client.close()
    front = opt.pareto(rows)
    feasible = [r for r in rows if r.get("feasible")]
    print(f"{len(rows)} designs, {len(feasible)} feasible (roll <= {args.roll_limit} rad, space <= {args.space_limit} m), "
          f"{len(front)} on the Pareto front; cache {args.cache}")
    cols = [("head_area", "A2 [m2]", ".5f"), ("area_ratio", "beta", ".2f"), ("gas_volume", "v0 [m3]", ".5f"),
            ("stage1_area", "a1 [m2]", ".2e"), ("tuning", "delta", ".2f"), ("pipe_diameter", "D [m]", ".3f"),
            ("weighted_rms_vertical", "a_wz [m/s2]", ".3f"), ("steady_roll", "roll [rad]", ".4f"),
            ("rms_dynamic_tyre_load", "tyre load", ".3f"), ("peak_working_space", "space [m]", ".4f")]
    print(f"{'':<12}" + "".join(f" {h:>11}" for _, h, _ in cols))
    for label, r in [("IC-3", ref)] + [(f"front {i + 1}", r) for i, r in enumerate(front[:10])]:
        print(f"{label:<12}" + "".join(f" {format(r[k], f):>11}" for k, _, f in cols))
    plt = plotting.pyplot
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    ok = [r for r in rows if "weighted_rms_vertical" in r]
    for ax, (xk, yk, xl, yl) in zip(axes, [("weighted_rms_vertical", "steady_roll", r"$a_{wz}$ (Wk) [m/s$^2$]",
                                            "steady roll at 2.5 m/s$^2$ [rad]"),
                                           ("weighted_rms_vertical", "rms_dynamic_tyre_load", r"$a_{wz}$ (Wk) [m/s$^2$]",
                                            "RMS dynamic tyre load / static")]):
        ax.scatter([r[xk] for r in ok], [r[yk] for r in ok], c=["tab:blue" if r["feasible"] else "lightgrey" for r in ok],
                   s=18, label="designs (grey: infeasible)")
        ax.scatter([r[xk] for r in front], [r[yk] for r in front], c="tab:red", s=30, label="Pareto front")
        ax.scatter([ref[xk]], [ref[yk]], marker="*", s=160, c="k", label="IC-3 (multi-stage)")
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.grid(True, alpha=0.3)
    axes[0].axhline(args.roll_limit, color="grey", ls=":", lw=1)
    axes[0].legend(fontsize=8)
    fig.suptitle("Interconnected strut designs on an asphalt road at 20 m/s")
    fig.tight_layout()
    png = plotting.save(fig, args.png or args.save.with_suffix(".png"))
    # The design front against its comfort axis: a_wz on the timeline a_wz_mm_s2 (mm/s^2,
    # rounded; designs on the same mm/s^2 merge, so the front is logged in that order).
    by_comfort = sorted(front, key=lambda r: opt.number(r, "weighted_rms_vertical"))
    seen, distinct = set(), []
    for r in by_comfort:
        key = round(opt.number(r, "weighted_rms_vertical") * 1e3)
        if key not in seen:
            seen.add(key)
            distinct.append(r)
    x = [opt.number(r, "weighted_rms_vertical") for r in distinct]
    curves: dict[str, recording.Curve] = {"steady_roll/front": (x, [1e3 * opt.number(r, "steady_roll") for r in distinct],
                                    "Pareto front: steady roll at 2.5 m/s² [mrad]", (214, 39, 40)),
              "rms_dynamic_tyre_load/front": (x, [r["rms_dynamic_tyre_load"] for r in distinct],
                                              "Pareto front: RMS dynamic tyre load / static [-]", (31, 119, 180))}
    rrd = recording.record_curves(
        args.save, curves, "hydrolink_optimize_ic", "a_wz_mm_s2", 1e3, points=True,
        views=[("Steady roll at 2.5 m/s² [mrad] against comfort a_wz (Wk) [mm/s²]", ["steady_roll"]),
               ("RMS dynamic tyre load / static [-] against comfort a_wz (Wk) [mm/s²]", ["rms_dynamic_tyre_load"])],
        note=f"The {len(distinct)} Pareto-front designs ({len(front)} before merging equal a_wz to the mm/s²); "
             "every design, feasible or not, is in out/optimize_ic.png.")
    print(f"wrote {rrd} and {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
