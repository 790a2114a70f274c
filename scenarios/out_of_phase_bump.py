#!/usr/bin/env python3
"""Out-of-phase half-sine bump (thesis Figs 4.14, 4.15): the left tyre rises over a
half-sine bump while the right one drops into a half-sine dip of the same size.

Runs the five suspensions of Table 3.2, prints the peak responses, and writes
out/out_of_phase_bump.rrd (open it with `rerun out/out_of_phase_bump.rrd`) and
out/out_of_phase_bump.png. The bump's size is lost with Fig 4.4; 0.05 m over 0.2 s is
our choice (hydrolink.thesis.studies.INPUTS)."""

from __future__ import annotations

import sys
from pathlib import Path

from hydrolink.thesis import studies

OUT = Path(__file__).resolve().parent.parent / "out"


def main(argv: list[str] | None = None) -> int:
    studies.scenario_main("out_of_phase_bump", argv, description=__doc__, out_dir=OUT)
    return 0


if __name__ == "__main__":
    sys.exit(main())
