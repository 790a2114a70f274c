#!/usr/bin/env python3
"""In-phase half-sine bump under both tyres (thesis Figs 4.12, 4.13): vertical shock
attenuation. Writes out/in_phase_bump.rrd and .png. Bump size lost with Fig 4.4: 0.05 m
over 0.2 s is our choice."""

import sys
from pathlib import Path

from hydrolink import studies

OUT = Path(__file__).resolve().parent.parent / "out"

PANELS = [
    (r"$x_s$ [m]", "Displacement of the sprung mass (Fig 4.12)", lambda r: r.x_s),
    (r"$\ddot{x}_s$ [m/s$^2$]", "Vertical acceleration of the sprung mass (Fig 4.13)", lambda r: r.qdd[:, 0]),
]
COLUMNS = [
    ("peak_bounce", "peak bounce", "m", ".4f"),
    ("peak_vertical_acceleration", "peak vert acc", "m/s^2", ".3f"),
    ("peak_pressure", "peak strut p", "Pa abs", ".4g"),
]


def main(argv=None):
    studies.scenario_main("in_phase_bump", argv, description=__doc__, panels=PANELS, columns=COLUMNS,
                          title="In-phase half-sine bump, 0.05 m over 0.2 s (Figs 4.12, 4.13)", out_dir=OUT)
    return 0


if __name__ == "__main__":
    sys.exit(main())
