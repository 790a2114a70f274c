#!/usr/bin/env python3
"""Steady turn: a rounded-step lateral acceleration to 2.5 m/s^2 (thesis Figs 4.6-4.8).
Roll angle and rate of the body, roll of the axle. Writes out/steady_turn.rrd and .png.
The rise of Fig 4.1 is lost: rate 4 1/s (90 % in 0.97 s) is our choice."""

from __future__ import annotations

import sys
from pathlib import Path

from hydrolink.thesis import studies

OUT = Path(__file__).resolve().parent.parent / "out"


def main(argv: list[str] | None = None) -> int:
    studies.scenario_main("steady_turn", argv, description=__doc__, out_dir=OUT)
    return 0


if __name__ == "__main__":
    sys.exit(main())
