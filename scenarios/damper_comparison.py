#!/usr/bin/env python3
"""IC-3 with the fixed orifice a_1 against the multi-stage damper (thesis Figs 5.9-5.15):
a rounded step under the right tyre (velocities, accelerations), the steady roll
acceleration under 0.01 m out-of-phase input near 6 Hz (Fig 5.13), and the lane change.
Prints the peaks beside the thesis' and writes out/damper_comparison.rrd and .png."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

import hydrolink as hl
from hydrolink.thesis import chapter5, figures, studies
from hydrolink.output import plotting, recording

OUT = Path(__file__).resolve().parent.parent / "out"
THESIS = {"peak vertical velocity [m/s]": (0.14, 0.12), "peak roll velocity [rad/s]": (0.12, 0.1),
          "peak vertical acceleration [m/s^2]": (1.5, 1.25), "peak roll acceleration [rad/s^2]": (1.24, 1.0)}


def step_peaks(runs: dict[str, hl.Result]) -> dict[str, dict[str, float]]:
    return {k: {"peak vertical velocity [m/s]": float(np.abs(r.qd[:, 0]).max()),
                "peak roll velocity [rad/s]": float(np.abs(r.qd[:, 1]).max()),
                "peak vertical acceleration [m/s^2]": float(np.abs(r.qdd[:, 0]).max()),
                "peak roll acceleration [rad/s^2]": float(np.abs(r.qdd[:, 1]).max())} for k, r in runs.items()}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--save", type=Path, default=OUT / "damper_comparison.rrd")
    ap.add_argument("--png", type=Path, default=None)
    args = ap.parse_args(argv)
    step = chapter5.compare("right_wheel_step")
    harmonic = chapter5.steady_harmonic()
    lane = chapter5.compare("lane_change")
    peaks = step_peaks(step)
    studies.print_configs(step.values())
    print("Right-wheel rounded step (0.05 m, rate 30 1/s: Fig 4.5 is lost), thesis in brackets")
    print(f"{'':<36} {'fixed':>16} {'multi-stage':>16}")
    for q, (tf, tm) in THESIS.items():
        print(f"{q:<36} {peaks['fixed'][q]:>9.3f} [{tf:4}] {peaks['multistage'][q]:>9.3f} [{tm:4}]")
    lane_peaks = {k: float(np.abs(r.roll).max()) for k, r in lane.items()}
    print(f"lane change peak roll: fixed {lane_peaks['fixed']:.4f} rad, multi-stage {lane_peaks['multistage']:.4f} rad "
          "[identical: the struts stay in stage I]")
    steady = {k: float(np.abs(r.qdd[r.t >= r.t[-1] - 1.0, 1]).max()) for k, r in harmonic.items()}
    print(f"steady roll acceleration amplitude at 6 Hz: fixed {steady['fixed']:.3f}, multi-stage "
          f"{steady['multistage']:.3f} rad/s^2")
    rrd = recording.record_runs(args.save, {f"step_{k}": r for k, r in step.items()} |
                                {f"lane_change_{k}": r for k, r in lane.items()}, "hydrolink_damper_comparison")
    png = plotting.save(figures.damper_comparison_figure(step, harmonic, lane), args.png or args.save.with_suffix(".png"))
    print(f"wrote {rrd} and {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
