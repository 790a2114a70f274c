#!/usr/bin/env python3
"""Lane change: one sine cycle of lateral acceleration, 0.3 g at 0.3 Hz (thesis Figs
4.9-4.11; the measured record of Fig 4.2 is lost, the thesis states its peak and
frequency). Writes out/lane_change.rrd and .png."""

import sys
from pathlib import Path

from hydrolink import studies

OUT = Path(__file__).resolve().parent.parent / "out"

PANELS = [
    (r"$\theta_s$ [rad]", "Roll angle of the sprung mass (Fig 4.9)", lambda r: r.theta_s),
    (r"$\dot{\theta}_s$ [rad/s]", "Roll velocity of the sprung mass (Fig 4.10)", lambda r: r.qd[:, 1]),
    (r"$\theta_u$ [rad]", "Roll angle of the unsprung mass (Fig 4.11)", lambda r: r.theta_u),
    (r"$a_y$ [m/s$^2$]", "Lateral acceleration (model of Fig 4.2)", lambda r: r.lateral),
]
COLUMNS = [
    ("peak_roll", "peak roll", "rad", ".4f"),
    ("peak_roll_rate", "peak roll rate", "rad/s", ".4f"),
    ("peak_axle_roll", "peak axle roll", "rad", ".5f"),
]


def main(argv=None):
    studies.scenario_main("lane_change", argv, description=__doc__, panels=PANELS, columns=COLUMNS,
                          title="Lane change, 0.3 g at 0.3 Hz (Figs 4.9-4.11)", out_dir=OUT)
    return 0


if __name__ == "__main__":
    sys.exit(main())
