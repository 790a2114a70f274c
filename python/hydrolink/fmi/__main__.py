"""``python -m hydrolink.fmi OUT``: the FMUs of the five thesis presets and of the full
vehicle (the IC-3 bus on two axles, layout "x") (``make fmu``), FMI 3.0 and 2.0,
co-simulation and model exchange, into the folder OUT (default out/fmu)."""

from __future__ import annotations

import sys
from pathlib import Path

from ..config import PRESETS, Config, preset
from ..full_vehicle import FullVehicle
from . import FMI_VERSIONS, KINDS, export_fmu


def export_presets(folder: Path) -> list[Path]:
    """Every preset and the full vehicle (the IC-3 bus, X-coupled) at the thesis' fidelity in
    every FMI version and kind: the paths written."""
    models: dict[str, Config | FullVehicle] = {name: preset(name) for name in PRESETS}
    models["IC-3-bus-x"] = FullVehicle.from_roll_plane(preset("IC-3"), layout="x")
    written = []
    for name, model in models.items():
        for version in FMI_VERSIONS:
            for kind in KINDS:
                suffix = "cs" if kind == "co-simulation" else "me"
                written.append(export_fmu(model, folder / f"{name}_fmi{version[0]}_{suffix}.fmu",
                                          fmi_version=version, kind=kind))
    return written


def main(argv: list[str]) -> int:
    folder = Path(argv[0]) if argv else Path("out/fmu")
    for path in export_presets(folder):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
