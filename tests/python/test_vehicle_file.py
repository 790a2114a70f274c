"""Vehicle files (python/hydrolink/vehicle_file.py, docs/vehicles.md): the presets are the
shipped files, and the C++ core's presets (which the C++ tests use) are generated from them
at build time; load(save(v)) == v; bad files give a ValueError naming the file, the key
path, the value and the line."""

from __future__ import annotations

from pathlib import Path

import pytest

import hydrolink as hl
from hydrolink import _core
from hydrolink import vehicle_file as vf


def as_data(obj: object) -> object:
    """A bound C++ struct as plain nested data: every field the binding exposes, by name."""
    if isinstance(obj, (bool, int, float, str)) or obj is None:
        return obj
    if isinstance(obj, (list, tuple)):
        return [as_data(x) for x in obj]
    if hasattr(obj, "__members__"):  # a bound enum
        return repr(obj)
    names = [a for a in dir(obj) if not a.startswith("_") and not callable(getattr(obj, a))]
    assert names, f"{type(obj).__name__}: no fields bound"
    return {a: as_data(getattr(obj, a)) for a in names}


@pytest.mark.parametrize("name", hl.PRESETS)
def test_core_preset_is_the_file(name: str) -> None:
    """The C++ preset(name) (which the C++ tests run) is generated at build time from the
    same file hl.preset(name) reads (cpp/tools/generate_presets.py): one source, so this is
    no longer a check that two copies agree but a check of the generator, which maps the
    file's tables to the C++ fields and resolves layout "auto", the damper and gas_model
    strings on its own, apart from the Python loader. Every bound field of the Design,
    compressible parameters, dampers and layout included, must be what Config.to_design()
    builds from the file: bit for bit (the shortest round-trip decimals it writes)."""
    cfg = hl.preset(name)
    assert cfg.preset_name == name
    assert as_data(_core.preset(name)) == as_data(cfg.to_design())


def test_preset_names_are_the_core_and_the_files() -> None:
    assert hl.PRESETS == tuple(_core.preset_names())
    assert set(hl.PRESETS) <= set(vf.vehicle_names())


def test_shipped_files_are_package_data() -> None:
    # scikit-build-core installs python/hydrolink whole (wheel.packages): the .toml files go with it
    assert vf.VEHICLE_DIR == Path(hl.__file__).parent / "vehicles"
    assert all((vf.VEHICLE_DIR / f"{n}.toml").is_file() for n in hl.PRESETS)


def test_roll_plane_round_trip(tmp_path: Path) -> None:
    cfg = hl.preset("IC-2").replace(damper=(hl.MultiStageDamper(rebound_crack_pressure=1e5), "fixed"),
                                     tyre_stiffness=(3.5e6, 3.6e6),
                                     compressible=hl.CompressibleHydraulics(gas_model=("thermal", "polytropic")))
    assert vf.load_vehicle(vf.save_vehicle(cfg, tmp_path / "v.toml")) == cfg


@pytest.mark.parametrize("name", ["truck", "offroad-x"])
def test_full_round_trip(name: str, tmp_path: Path) -> None:
    v = hl.load_vehicle(name)
    assert isinstance(v, hl.FullVehicle)
    assert hl.load_vehicle(hl.save_vehicle(v, tmp_path / "v.toml")) == v


def test_split_vehicle_saves_with_explicit_axles(tmp_path: Path) -> None:
    bus = hl.FullVehicle.from_roll_plane(hl.preset("IC-3"), layout="x", cg_to_front=2.8)
    back = hl.load_vehicle(hl.save_vehicle(bus, tmp_path / "bus.toml"))
    assert isinstance(back, hl.FullVehicle) and back.axles is not None
    a, b = bus.model.equilibrium, back.model.equilibrium
    assert a.deflection == b.deflection and a.p2 == b.p2 and a.tyre_load == b.tyre_load


def test_units_are_converted_and_checked() -> None:
    text = (vf.VEHICLE_DIR / "IC-3.toml").read_text()
    text = text.replace("gas_volume = 0.00672", 'gas_volume = "6.72 L"').replace(
        "static_pressure = 1000000.0", 'static_pressure = "10 bar"')
    assert 'gas_volume = "6.72 L"' in text and 'static_pressure = "10 bar"' in text
    cfg = vf.loads_vehicle(text, "ic3.toml")
    assert isinstance(cfg, hl.Config)
    assert cfg.gas_volume == pytest.approx(0.00672, rel=1e-15) and cfg.static_pressure == pytest.approx(1e6, rel=1e-15)
    bad = text.replace('gas_volume = "6.72 L"', 'gas_volume = "6.72 kg"')
    with pytest.raises(ValueError, match=r"ic3\.toml:\d+: strut\.gas_volume: .*'6\.72 kg'.*m\^3") as e:
        vf.loads_vehicle(bad, "ic3.toml")
    assert e.value.line == bad.splitlines().index('gas_volume = "6.72 kg"') + 1  # type: ignore[attr-defined]


def _truck_text() -> str:
    return (vf.VEHICLE_DIR / "truck.toml").read_text()


@pytest.mark.parametrize("old, new, pattern", [
    ("gas_volume = ", "gas_volme = ", r"strut\.\w+\.gas_volme: unknown key; did you mean 'gas_volume'\?"),
    ('[axle.rear]', '[axle.front2]', r"axle_names: 'front' and 'front2' name the same stations \(FL, FR\)"),
    ("format = ", "formt = ", r"formt: unknown key; did you mean 'format'\?"),
    ("version = 1", "version = 2", r"version: got 2: expected 1"),
    ('type = "full"', 'type = "half"', r"type: got 'half'"),
    ("wheelbase = ", "wheelbase_ = ", r"body\.wheelbase_: unknown key; did you mean 'wheelbase'\?"),
])
def test_bad_keys_are_named(old: str, new: str, pattern: str) -> None:
    text = _truck_text()
    assert old in text
    with pytest.raises(ValueError, match=r"truck\.toml(:\d+)?: " + pattern):
        vf.loads_vehicle(text.replace(old, new, 1), "truck.toml")


def test_missing_key_names_itself() -> None:
    lines = [ln for ln in _truck_text().splitlines() if not ln.startswith("wheelbase")]
    with pytest.raises(ValueError, match=r"truck\.toml:\d+: body\.wheelbase: missing"):
        vf.loads_vehicle("\n".join(lines), "truck.toml")


def test_out_of_range_value_names_key_value_and_line() -> None:
    text = _truck_text()
    i = text.index("[axle.rear]")
    j = text.index("mass = ", i)
    end = text.index("\n", j)
    bad = text[:j] + "mass = -5.0" + text[end:]
    # the key as the user wrote it, with its value, unit and the parameter's own range
    with pytest.raises(ValueError, match=r"truck\.toml:\d+: axle\.rear\.mass = -5 kg: expected > 0 kg") as e:
        vf.loads_vehicle(bad, "truck.toml")
    assert e.value.line == bad[:j].count("\n") + 1  # type: ignore[attr-defined]


def test_invalid_netlist_is_rejected_with_reason() -> None:
    text = _truck_text()
    bad = text.replace('chamber = "RR.head"', 'chamber = "RL.head"', 1)
    with pytest.raises(ValueError, match=r"truck\.toml(:\d+)?: circuit.*in two places"):
        vf.loads_vehicle(bad, "truck.toml")


def test_not_toml_gives_the_line() -> None:
    with pytest.raises(ValueError, match=r"x\.toml:3: not valid TOML"):
        vf.loads_vehicle('format = "hydrolink-vehicle"\nversion = 1\nname = \n', "x.toml")


def test_unknown_shipped_name() -> None:
    with pytest.raises(ValueError, match="not a shipped vehicle.*truck"):
        hl.load_vehicle("lorry")


def test_docs_list_every_key() -> None:
    doc = (Path(__file__).resolve().parents[2] / "docs" / "vehicles.md").read_text()
    assert vf.schema_tables() in doc  # regenerate: python -c "import hydrolink.vehicle_file as v; print(v.schema_tables())"
    assert (vf.VEHICLE_DIR / "truck.toml").read_text() in doc  # the annotated example is the shipped file


def test_end_stops_reach_the_core() -> None:
    truck = hl.load_vehicle("truck")
    assert isinstance(truck, hl.FullVehicle) and truck.axles is not None
    rear = truck.axles[1].struts()[0]
    assert (rear.bump_travel, rear.rebound_travel) == pytest.approx((0.09, 0.11), rel=1e-15)
    core = truck.to_design().vehicle.struts
    assert core[2].bump_travel == rear.bump_travel and core[0].bump_travel == hl.Strut().bump_travel
    text = (vf.VEHICLE_DIR / "truck.toml").read_text().replace('bump_travel = "90 mm"', 'bump_travel = "-90 mm"')
    with pytest.raises(ValueError, match=r"strut\.rear\.bump_travel.*-0\.09"):
        vf.loads_vehicle(text, "truck.toml")
