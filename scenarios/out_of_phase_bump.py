#!/usr/bin/env python3
"""Out-of-phase half-sine bump (thesis Figs 4.14, 4.15): the left tyre rises over a
half-sine bump while the right one drops into a half-sine dip of the same size.

Runs the five suspensions of Table 3.2, prints the peak responses, and writes
out/out_of_phase_bump.rrd (open it with `rerun out/out_of_phase_bump.rrd`) and
out/out_of_phase_bump.png. The bump's size is lost with Fig 4.4; 0.05 m over 0.2 s is
our choice (hydrolink.studies.INPUTS).
"""

import sys
from pathlib import Path

from hydrolink import studies

OUT = Path(__file__).resolve().parent.parent / "out"

PANELS = [
    (r"$\theta_s$ [rad]", "Roll angle of the sprung mass (Fig 4.14)", lambda r: r.theta_s),
    (r"$\ddot{\theta}_s$ [rad/s$^2$]", "Roll acceleration of the sprung mass (Fig 4.15)", lambda r: r.qdd[:, 1]),
    (r"$p_2$ left [kPa abs]", "Chamber II pressure, left strut", lambda r: r.p2[:, 0] / 1e3),
]
COLUMNS = [
    ("peak_roll", "peak roll", "rad", ".4f"),
    ("peak_roll_acceleration", "peak roll acc", "rad/s^2", ".3f"),
    ("peak_vertical_acceleration", "peak vert acc", "m/s^2", ".3f"),
    ("peak_pressure", "peak strut p", "Pa abs", ".4g"),
    ("min_pressure", "min strut p", "Pa abs", ".4g"),
]


def main(argv=None):
    studies.scenario_main("out_of_phase_bump", argv, description=__doc__, panels=PANELS, columns=COLUMNS,
                          title="Out-of-phase half-sine bump, ±0.05 m over 0.2 s (Figs 4.14, 4.15)", out_dir=OUT)
    return 0


if __name__ == "__main__":
    sys.exit(main())
