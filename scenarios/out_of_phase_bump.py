#!/usr/bin/env python3
"""Out-of-phase half-sine bump (thesis Figs 4.14, 4.15): the left tyre rises over a
half-sine bump while the right one drops into a half-sine dip of the same size.

Runs the five suspensions of Table 3.2, prints the peak responses, and writes
out/out_of_phase_bump.rrd (open it with `rerun out/out_of_phase_bump.rrd`) and
out/out_of_phase_bump.png. The bump's size is lost with Fig 4.4; 0.05 m over 0.2 s is
our choice (hydrolink.thesis.studies.INPUTS). With IC-3 among the presets, IC-3 with the
multi-stage damper of Sec. 5.2 runs beside it ("IC-3 multistage"): the fixed orifices stay
in one stage, the multi-stage valve opens over the bump (the recording's damper-stage view)."""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

import hydrolink as hl
from hydrolink.thesis import studies

OUT = Path(__file__).resolve().parent.parent / "out"


def multistage_beside(presets: Sequence[str]) -> dict[str, hl.Config]:
    """IC-3 with the multi-stage damper beside the fixed-orifice IC-3."""
    return {"IC-3 multistage": hl.preset("IC-3").replace(damper="multistage")} if "IC-3" in presets else {}


def main(argv: list[str] | None = None) -> int:
    studies.scenario_main("out_of_phase_bump", argv, description=__doc__, out_dir=OUT, extra=multistage_beside)
    return 0


if __name__ == "__main__":
    sys.exit(main())
