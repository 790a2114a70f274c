"""The build-time generator of the C++ presets (cpp/tools/generate_presets.py, run by CMake):
a preset file it cannot map stops the build with a message naming the file and the key, and
writes nothing. (That the table it writes equals the files: test_vehicle_file.py.)"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import hydrolink as hl
from hydrolink import vehicle_file as vf

ROOT = Path(__file__).resolve().parents[2]
GENERATOR = ROOT / "cpp" / "tools" / "generate_presets.py"
HEADERS = [ROOT / "cpp" / "include" / "hydrolink" / "core" / "params.hpp",
           ROOT / "cpp" / "include" / "hydrolink" / "hydraulics" / "compressible_params.hpp"]


def generate(files: list[Path], out: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, str(GENERATOR), str(out), *map(str, HEADERS), "--", *map(str, files)],
                          capture_output=True, text=True, timeout=60)


def test_generates_every_preset(tmp_path: Path) -> None:
    run = generate([vf.VEHICLE_DIR / f"{n}.toml" for n in hl.PRESETS], tmp_path / "preset_table.cpp")
    assert run.returncode == 0, run.stderr
    text = (tmp_path / "preset_table.cpp").read_text()
    for n in hl.PRESETS:
        assert f'd.name = "{n}";' in text
    assert "d.struts[1].rod_side_area = 0.00361;" in text  # IC-1's A_1 (reading notes item 2)
    assert text.count('d.layout = "roll-interconnected";') == 3  # "auto": IC-1..3 have an annulus


@pytest.mark.parametrize("old, new, key, expected", [
    ("head_area = 0.02473", "head_area = 0.02473\nhead_aera = 0.02", "strut.head_aera", "did you mean 'head_area'?"),
    ("[pipe]", "[pipe]\nlength = 1.5", "pipe.length", "did you mean 'pipe_length'?"),
    ("bulk_modulus = 1500000000.0", "bulk_modulus = 1500000000.0\nwall_stiffness = 1.0", "compressible.wall_stiffness",
     "unknown key"),
    ('static_pressure = 1000000.0', 'static_pressure = "10 bar"', "strut.static_pressure[left]", "give the SI number"),
    ("struts_per_side = 4", "struts_per_side = 4.0", "vehicle.struts_per_side", "expected an integer"),
    ('layout = "auto"', 'layout = "pitch"', "layout", "expected 'auto', 'unconnected' or 'roll'"),
    ('damper = "fixed"', 'damper = "multistage"', "damper[left]", "fixed orifice only"),
    ('gas_model = "polytropic"', 'gas_model = "adiabatic"', "compressible.gas_model", "'polytropic', 'thermal'"),
    ('name = "IC-3"', 'name = "IC-4"', "name", "expected 'IC-3'"),
    ("[fluid]", "[fluids]", "fluids", "did you mean 'fluid'?"),
])
def test_a_file_it_cannot_map_fails_the_build(tmp_path: Path, old: str, new: str, key: str, expected: str) -> None:
    text = (vf.VEHICLE_DIR / "IC-3.toml").read_text()
    assert old in text
    bad = tmp_path / "IC-3.toml"
    bad.write_text(text.replace(old, new, 1))
    out = tmp_path / "preset_table.cpp"
    run = generate([bad], out)
    assert run.returncode == 1
    assert f"{bad}: {key}: " in run.stderr and expected in run.stderr, run.stderr
    assert not out.exists()
