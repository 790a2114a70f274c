"""``python -m hydrolink.fmi OUT``: the FMUs of the five thesis presets (``make fmu``), FMI
3.0 and 2.0, co-simulation and model exchange, into the folder OUT (default out/fmu)."""

from __future__ import annotations

import sys
from pathlib import Path

from ..config import PRESETS, preset
from . import FMI_VERSIONS, KINDS, export_fmu


def export_presets(folder: Path) -> list[Path]:
    """Every preset at the thesis' fidelity in every FMI version and kind: the paths written."""
    written = []
    for name in PRESETS:
        for version in FMI_VERSIONS:
            for kind in KINDS:
                suffix = "cs" if kind == "co-simulation" else "me"
                written.append(export_fmu(preset(name), folder / f"{name}_fmi{version[0]}_{suffix}.fmu",
                                          fmi_version=version, kind=kind))
    return written


def main(argv: list[str]) -> int:
    folder = Path(argv[0]) if argv else Path("out/fmu")
    for path in export_presets(folder):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
