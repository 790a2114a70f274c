#!/usr/bin/env python3
"""Rounded step displacement under the right tyre only (thesis Figs 4.16, 4.17): coupled
bounce and roll shock response. Writes out/right_wheel_step.rrd and .png. The step's size
and rise are lost with Fig 4.5: 0.05 m, rate 30 1/s (90 % in 0.13 s) are our choice."""

import sys
from pathlib import Path

from hydrolink import studies

OUT = Path(__file__).resolve().parent.parent / "out"

PANELS = [
    (r"$\ddot{x}_s$ [m/s$^2$]", "Vertical acceleration of the sprung mass (Fig 4.16)", lambda r: r.qdd[:, 0]),
    (r"$\ddot{\theta}_s$ [rad/s$^2$]", "Roll acceleration of the sprung mass (Fig 4.17)", lambda r: r.qdd[:, 1]),
]
COLUMNS = [
    ("peak_vertical_acceleration", "peak vert acc", "m/s^2", ".3f"),
    ("peak_roll_acceleration", "peak roll acc", "rad/s^2", ".3f"),
    ("peak_roll", "peak roll", "rad", ".4f"),
]


def main(argv=None):
    studies.scenario_main("right_wheel_step", argv, description=__doc__, panels=PANELS, columns=COLUMNS,
                          title="Rounded step of 0.05 m under the right tyre (Figs 4.16, 4.17)", out_dir=OUT)
    return 0


if __name__ == "__main__":
    sys.exit(main())
