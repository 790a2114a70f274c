#!/usr/bin/env python3
"""Rounded step displacement under the right tyre only (thesis Figs 4.16, 4.17): coupled
bounce and roll shock response. Writes out/right_wheel_step.rrd and .png. The step's size
and rise are lost with Fig 4.5: 0.05 m, rate 30 1/s (90 % in 0.13 s) are our choice."""

from __future__ import annotations

import sys
from pathlib import Path

from hydrolink.thesis import studies

OUT = Path(__file__).resolve().parent.parent / "out"


def main(argv: list[str] | None = None) -> int:
    studies.scenario_main("right_wheel_step", argv, description=__doc__, out_dir=OUT)
    return 0


if __name__ == "__main__":
    sys.exit(main())
