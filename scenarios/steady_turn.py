#!/usr/bin/env python3
"""Steady turn: a rounded-step lateral acceleration to 2.5 m/s^2 (thesis Figs 4.6-4.8).
Roll angle and rate of the body, roll of the axle. Writes out/steady_turn.rrd and .png.
The rise of Fig 4.1 is lost: rate 4 1/s (90 % in 0.97 s) is our choice."""

import sys
from pathlib import Path

from hydrolink import studies

OUT = Path(__file__).resolve().parent.parent / "out"

PANELS = [
    (r"$\theta_s$ [rad]", "Roll angle of the sprung mass (Fig 4.6)", lambda r: r.theta_s),
    (r"$\dot{\theta}_s$ [rad/s]", "Roll velocity of the sprung mass (Fig 4.7)", lambda r: r.qd[:, 1]),
    (r"$\theta_u$ [rad]", "Roll angle of the unsprung mass (Fig 4.8)", lambda r: r.theta_u),
    (r"$a_y$ [m/s$^2$]", "Lateral acceleration (Fig 4.1)", lambda r: r.lateral),
]
COLUMNS = [
    ("final_roll", "steady roll", "rad", ".4f"),
    ("peak_roll", "peak roll", "rad", ".4f"),
    ("roll_frequency", "roll osc.", "Hz", ".3f"),
    ("peak_roll_rate", "peak roll rate", "rad/s", ".4f"),
    ("peak_axle_roll", "peak axle roll", "rad", ".5f"),
]


def main(argv=None):
    studies.scenario_main("steady_turn", argv, description=__doc__, panels=PANELS, columns=COLUMNS,
                          title="Steady turn, rounded step to 2.5 m/s² (Figs 4.6-4.8)", out_dir=OUT)
    return 0


if __name__ == "__main__":
    sys.exit(main())
