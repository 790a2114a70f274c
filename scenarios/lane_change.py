#!/usr/bin/env python3
"""Lane change: one sine cycle of lateral acceleration, 0.3 g at 0.3 Hz (thesis Figs
4.9-4.11; the measured record of Fig 4.2 is lost, the thesis states its peak and
frequency). Writes out/lane_change.rrd and .png."""

from __future__ import annotations

import sys
from pathlib import Path

from hydrolink.thesis import studies

OUT = Path(__file__).resolve().parent.parent / "out"


def main(argv: list[str] | None = None) -> int:
    studies.scenario_main("lane_change", argv, description=__doc__, out_dir=OUT)
    return 0


if __name__ == "__main__":
    sys.exit(main())
