#!/usr/bin/env python3
"""In-phase half-sine bump under both tyres (thesis Figs 4.12, 4.13): vertical shock
attenuation. Writes out/in_phase_bump.rrd and .png. Bump size lost with Fig 4.4: 0.05 m
over 0.2 s is our choice."""

from __future__ import annotations

import sys
from pathlib import Path

from hydrolink.thesis import studies

OUT = Path(__file__).resolve().parent.parent / "out"


def main(argv: list[str] | None = None) -> int:
    studies.scenario_main("in_phase_bump", argv, description=__doc__, out_dir=OUT)
    return 0


if __name__ == "__main__":
    sys.exit(main())
