"""The one parameter schema (python/hydrolink/schema.py): every key a vehicle file takes and
every field of the API's parameter classes is declared there once; its hard bounds are the
core's; what an engineer writes in a file is checked where it is written (an error or a
usual-range warning naming file, line and key); a key the vehicle does not use is refused
with the reason; inf travel removes an end stop."""

from __future__ import annotations

import dataclasses
import math
import re
import warnings
from pathlib import Path
from typing import Any, Iterator, List, Tuple

import numpy as np
import pytest

import hydrolink as hl
from hydrolink import cli, plausibility, schema
from hydrolink import vehicle_file as vf

TRUCK = (vf.VEHICLE_DIR / "truck.toml").read_text()


def _load(text: str, file: str = "truck.toml") -> Tuple[Any, List[str]]:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        v = vf.loads_vehicle(text, file)
    return v, [str(w.message) for w in caught if issubclass(w.category, hl.ModelValidityWarning)]


def _line(text: str, needle: str, after: str = "") -> int:
    return text[:text.index(needle, text.index(after) if after else 0)].count("\n") + 1


# -- one declaration -------------------------------------------------------------------------

def test_every_file_key_and_api_field_is_declared_once() -> None:
    for section, keys in vf.ROLL_PLANE.items():
        for k, p in keys.items():
            assert p is not None and p.doc, (section, k)
    for where, fields in schema.API_FIELDS.items():
        for name, path in fields.items():
            assert schema.lookup(path).key == name or where == "Config" or where == "FullVehicle", (where, name)
    # the API classes' fields named in API_FIELDS exist on the classes
    classes = {"Config": hl.Config, "FullVehicle": hl.FullVehicle, "Axle": hl.Axle, "Strut": hl.Strut,
               "Circuit": hl.Circuit, "Node": hl.Node, "MultiStageDamper": hl.MultiStageDamper,
               "CompressibleHydraulics": hl.CompressibleHydraulics}
    for where, fields in schema.API_FIELDS.items():
        names = {f.name for f in dataclasses.fields(classes[where])}
        assert set(fields) <= names, (where, set(fields) - names)
    # every compressible and multi-stage field is a schema parameter with the same default
    for cls, table in ((hl.CompressibleHydraulics, schema.COMPRESSIBLE), (hl.MultiStageDamper, schema.MULTISTAGE)):
        for f in dataclasses.fields(cls):
            assert f.name in table, (cls.__name__, f.name)
            assert table[f.name].default == f.default, (cls.__name__, f.name)


@pytest.mark.parametrize("path, table, unit", [
    ("axle.front.tyre_stiffness", "axle.*", "N/m"), ("strut.rear.orifice_area", "strut.*", "m^2"),
    ("body.mass", "body", "kg"), ("circuit[2].gas_volume", "circuit[]", "m^3"),
    ("circuit[0].nodes[1].pipe_diameter", "circuit[].nodes[]", "m"),
    ("strut.corner.damper.crack_pressure", "strut.*.damper", "Pa"), ("strut.rear.damper.force", "strut.*.damper", "N"),
    ("compressible.bulk_modulus", "compressible", "Pa"),
])
def test_lookup_by_the_path_a_file_spells(path: str, table: str, unit: str) -> None:
    t, key = schema.table_for(path)
    assert t.path == table and key == path.rsplit(".", 1)[1] and schema.lookup(path).unit == unit
    with pytest.raises(KeyError):
        schema.lookup(path + "x")


def _outside(b: schema.Bounds, integer: bool = False) -> Iterator[float]:
    """Values just outside the bounds (that the bounds refuse)."""
    step = (lambda x: 1.0) if integer else (lambda x: max(1e-6, 1e-6 * abs(x)))
    if math.isfinite(b.low):
        yield b.low if b.low_open else b.low - step(b.low)
    if math.isfinite(b.high):
        yield b.high if b.high_open else b.high + step(b.high)


def _config_cases() -> Iterator[Tuple[str, float]]:
    for keys in vf.ROLL_PLANE.values():
        for k, p in keys.items():
            if p.bounds is not None:
                for v in _outside(p.bounds, p.kind == "int"):
                    yield k, v


@pytest.mark.parametrize("field, value", list(_config_cases()))
def test_the_core_refuses_what_the_schema_refuses(field: str, value: float) -> None:
    p = {k: q for keys in vf.ROLL_PLANE.values() for k, q in keys.items()}[field]
    assert not p.bounds.contains(value)  # type: ignore[union-attr]
    if p.kind == "int":
        value = int(value)
    with pytest.raises(ValueError, match=field):
        hl.preset("IC-3").replace(**{field: value})


@pytest.mark.parametrize("field", [f for f in schema.COMPRESSIBLE.params if schema.COMPRESSIBLE[f].bounds is not None])
def test_the_core_refuses_what_the_schema_refuses_compressible(field: str) -> None:
    p = schema.COMPRESSIBLE[field]
    for value in _outside(p.bounds, p.kind == "int"):  # type: ignore[arg-type]
        value = int(value) if p.kind == "int" else value
        with pytest.raises(ValueError, match=field):
            hl.preset("IC-3").replace(compressible=hl.CompressibleHydraulics(**{field: value}))


# -- the new user's truck ------------------------------------------------------------------

def test_the_new_users_unit_mistakes_each_warn_at_file_line_and_key() -> None:
    bad = (TRUCK.replace('pipe_diameter = "16 mm" }', "pipe_diameter = 20 }", 1)  # mm meant
           .replace('bump_travel = "90 mm"', "bump_travel = 80"))                 # mm meant
    v, messages = _load(bad)
    expected = [(f"truck.toml:{_line(bad, 'pipe_diameter = 20')}: circuit[0].nodes[1].pipe_diameter = 20 m", "0.1 m"),
                (f"truck.toml:{_line(bad, 'bump_travel = 80')}: strut.rear.bump_travel = 80 m", "0.5 m")]
    for head, bound in expected:
        hit = [m for m in messages if m.startswith(head)]
        assert len(hit) == 1, (head, messages)
        assert "usual range" in hit[0] and "is the unit right?" in hit[0]
    assert len(messages) == 2, messages  # nothing about a vehicle the user did not write
    assert isinstance(v, hl.FullVehicle)


def test_a_tyre_in_the_wrong_unit_cannot_carry_the_truck_and_is_named_at_its_line() -> None:
    """tyre_stiffness = 950 (kN/m meant): the tyres touch the road unloaded at the design
    position and the solve finds their loads, so a 950 N/m tyre would sink metres under
    the truck; the build refuses it at the user's line, with the usual-range hint."""
    bad = TRUCK.replace('tyre_stiffness = "900 kN/m"', "tyre_stiffness = 950")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", hl.ModelValidityWarning)
        with pytest.raises(vf.VehicleFileError) as e:
            vf.loads_vehicle(bad, "truck.toml")
    message = str(e.value)
    assert message.startswith(f"truck.toml:{_line(bad, 'tyre_stiffness = 950')}: axle.front.tyre_stiffness: "), message
    assert "tyre by" in message and "is the unit N/m?" in message, message
    assert message.endswith("outside their usual range (a wrong unit?): axle.front.tyre_stiffness"), message
    assert any("axle.front.tyre_stiffness = 950 N/m is outside the usual range" in str(w.message) for w in caught)


def test_hard_bounds_are_errors_at_the_users_line() -> None:
    bad = TRUCK.replace('mass = "11000 kg"', 'mass = "-11000 kg"')
    with pytest.raises(vf.VehicleFileError) as e:
        vf.loads_vehicle(bad, "truck.toml")
    assert str(e.value) == (f"truck.toml:{_line(bad, 'mass = ')}: body.mass = -11000 kg ('-11000 kg'): "
                            f"expected > 0 kg")


def test_a_build_error_names_the_value_outside_its_usual_range() -> None:
    bad = TRUCK.replace('static_pressure = "29 bar"', "static_pressure = 29")  # bar meant
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", hl.ModelValidityWarning)
        with pytest.raises(vf.VehicleFileError) as e:
            vf.loads_vehicle(bad, "truck.toml")
    message = str(e.value)
    assert message.startswith(f"truck.toml:{_line(bad, 'static_pressure = 29')}: strut.rear.static_pressure: "), message
    assert message.endswith("outside their usual range (a wrong unit?): strut.rear.static_pressure"), message
    assert "roll-plane equivalent" not in message and "sprung_mass" not in message, message


def test_litres_for_cubic_metres_warn_at_the_key_and_build_the_vehicle_written() -> None:
    bad = TRUCK.replace('gas_volume = "1.5 L"', "gas_volume = 1.2")  # litres meant: a very soft front
    v, messages = _load(bad)
    assert messages == [f"truck.toml:{_line(bad, 'gas_volume = 1.2')}: strut.front.gas_volume = 1.2 m^3 is outside "
                        "the usual range 5e-05 to 0.05 m^3 of road vehicles (a car's 0.4 L sphere to a truck's 20 L "
                        "accumulator (the thesis 6.7 L)): is the unit right? (a hint; the model runs as given)"]
    assert v.station_struts()[0].gas_volume == 1.2


def test_circuit_charge_is_the_struts_live_value() -> None:
    """A circuit without its own charge takes its first chamber's strut's when the vehicle
    is built: the strut's gas_volume and static_pressure change the result, and the round
    trip keeps the one value."""
    base, _ = _load(TRUCK)
    more, _ = _load(TRUCK.replace('gas_volume = "1.5 L"', 'gas_volume = "1.8 L"'))
    assert all(c.gas_volume is None for c in base.circuits)
    assert more.model.equilibrium.gas_volume[0] == pytest.approx(1.8e-3 * 7.2e6 ** (1 / 1.4) /
                                                                 more.model.equilibrium.gas_pressure[0] ** (1 / 1.4))
    assert base.model.equilibrium.deflection != more.model.equilibrium.deflection
    # a change in Python is live too (no copy made when the file was read)
    front, rear = base.axles
    edited = base.replace(axles=(dataclasses.replace(front, strut=dataclasses.replace(front.strut, gas_volume=1.8e-3)),
                                 rear))
    assert edited.model.equilibrium.deflection == pytest.approx(more.model.equilibrium.deflection, rel=1e-12)


def test_a_charge_given_twice_is_refused_with_the_reason() -> None:
    own = TRUCK.replace('[[circuit]]\nnodes = [{ chamber = "RL.head" }]',
                        '[[circuit]]\ngas_volume = "2 L"\ngas_pressure = "30 bar"\nnodes = [{ chamber = "RL.head" }]')
    own = own.replace('[[circuit]]\nnodes = [{ chamber = "RR.head" }]',
                      '[[circuit]]\ngas_volume = "2 L"\ngas_pressure = "30 bar"\nnodes = [{ chamber = "RR.head" }]')
    with pytest.raises(vf.VehicleFileError, match=r"truck\.toml:\d+: strut\.rear\.gas_volume: not used: every circuit "
                                                  r"that starts at a rear strut gives its own gas_volume"):
        vf.loads_vehicle(own, "truck.toml")
    # without the strut's charge the file reads, and the circuits' own are used
    text = re.sub(r'(\[strut\.rear\][^\[]*?)gas_volume = "2\.5 L"\n', r"\1", own)
    text = re.sub(r'(\[strut\.rear\][^\[]*?)static_pressure = "29 bar"\n', r"\1", text)
    v, _ = _load(text)
    assert v.model.equilibrium.gas_volume[2] != _load(TRUCK)[0].model.equilibrium.gas_volume[2]


@pytest.mark.parametrize("edit, key, why", [
    (lambda t: t.replace("[hydraulics]\nlayout = \"custom\"", "[hydraulics]\nlayout = \"custom\"\npipe_length = 2.0"),
     "hydraulics.pipe_length", "a custom netlist's pipes are its nodes'"),
    (lambda t: t + '\n[strut.spare]\nhead_area = 0.01\ngas_volume = 0.001\nstatic_pressure = 3e6\norifice_area = 1e-4\n',
     "strut.spare", "no axle's strut is 'spare'"),
    (lambda t: t.replace('orifice_area = "100 mm^2"', 'orifice_area = "100 mm^2"\ndamper = "multistage"'),
     "strut.rear.orifice_area", "its damper is not 'fixed'"),
    (lambda t: t.replace('{ chamber = "RR.head" }', '{ chamber = "RR.head", pipe_length = 3.0 }'),
     "circuit[3].nodes[0].pipe_length", "its link is an orifice, not a pipe"),
    (lambda t: t.replace("[body]\n", "[body]\nbody_length = \"9 m\"\n"), "body.body_length", "pitch_inertia is given"),
    (lambda t: t.replace("tyre_lift_off = true ", "tyre_lift_off = false\ntyre_contact_smoothing = 0.02 "),
     "environment.tyre_contact_smoothing", "tyre_lift_off = false"),
    (lambda t: t + "\n[compressible]\nthermal_time_constant = 3.0\n", "compressible.thermal_time_constant",
     "the gas model is polytropic"),
])
def test_a_key_the_vehicle_does_not_use_is_refused_with_the_reason(edit: Any, key: str, why: str) -> None:
    bad = edit(TRUCK)
    assert bad != TRUCK
    with pytest.raises(vf.VehicleFileError) as e:
        vf.loads_vehicle(bad, "truck.toml")
    assert f": {key}: not used: " in str(e.value) and why in str(e.value), str(e.value)


def test_a_used_conditional_key_left_out_is_missing() -> None:
    bad = TRUCK.replace('orifice_area = "100 mm^2"\n', "")
    with pytest.raises(vf.VehicleFileError, match=r"strut\.rear\.orifice_area: missing \(the vehicle uses it"):
        vf.loads_vehicle(bad, "truck.toml")


# -- every key of every shipped vehicle changes the result ------------------------------------

def _leaves(data: Any, prefix: str = "") -> Iterator[Tuple[str, Any]]:
    if isinstance(data, dict):
        for k, v in data.items():
            yield from _leaves(v, f"{prefix}.{k}" if prefix else k)
    elif isinstance(data, list) and data and all(isinstance(x, dict) for x in data):
        for i, v in enumerate(data):
            yield from _leaves(v, f"{prefix}[{i}]")
    else:
        yield prefix, data


def _set(data: Any, path: str, value: Any) -> None:
    parts = re.findall(r"[^.\[\]]+|\[\d+\]", path)
    node = data
    for part in parts[:-1]:
        node = node[int(part[1:-1])] if part.startswith("[") else node[part]
    node[parts[-1]] = value


def _perturbed(value: Any, param: schema.Param) -> Any:
    ureg_value = value
    if isinstance(value, str):
        ureg_value = vf._to_si(value, param.unit or "")
    if isinstance(value, bool):
        return not value
    if param.kind == "int":
        return int(value) + 1
    if isinstance(ureg_value, list):
        return [1.1 * vf._to_si(x, param.unit or "") if isinstance(x, str) else 1.1 * x for x in ureg_value]
    x = float(ureg_value)
    if x == 0.0:
        return param.plausible.low * 10 if param.plausible else 1.0
    return x * 1.1


def _probe_states(model: Any, fidelity: Any, n: int = 24) -> List[np.ndarray]:
    """Fixed states around rest that reach every law of the right-hand side: strut
    deflections beyond the end stops' travel, tyres near and past lift-off, strut velocities
    that open the dampers' valves and leave a dyno table's samples, fast pipe flows."""
    rng = np.random.default_rng(7)
    rest = np.asarray(model.rest_state(fidelity), float)
    scale = np.asarray(model.state_scale(fidelity), float)
    nq = np.asarray(model.strut_kinematics).shape[1]
    out = []
    for _ in range(n):
        y = rest.copy()
        y[:nq] += rng.uniform(-0.15, 0.15, nq)
        y[nq:2 * nq] += rng.uniform(-2.0, 2.0, nq)
        y[2 * nq:] += rng.uniform(-0.3, 0.3, rest.size - 2 * nq) * scale[2 * nq:]
        out.append(y)
    return out


def _signature(v: Any) -> List[np.ndarray]:
    """What a vehicle does: its equilibrium, its linearisation, its right-hand side at fixed
    states at both fidelities (every law: stops, contact, valves, pipes), and a bump run for
    the arrays derived after it (gas temperatures)."""
    m = v.model
    eq = m.equilibrium
    out = [np.asarray(x, float) for x in (eq.deflection, eq.p1, eq.p2, eq.gas_volume, eq.tyre_load)]
    lin = m.linearize(True)
    out += [np.asarray(lin.stiffness), np.asarray(lin.damping)]
    levelled = isinstance(v, hl.FullVehicle) and v.levelling_time_constant > 0
    fidelities = ("incompressible",) if levelled else ("incompressible", "compressible")
    available = []
    for fidelity in fidelities:
        code = hl.compressible.FIDELITIES[fidelity]
        try:
            probes = _probe_states(m, code)
        except ValueError:  # the design is outside this fidelity (e.g. a fluid column emptied at rest): a result too
            out.append(np.array([np.inf]))
            continue
        available.append(fidelity)
        for y in probes:
            try:
                out.append(np.asarray(m.derivatives(code, list(y)), float))
            except (ValueError, RuntimeError):  # a state outside the model (a collapsed gas volume)
                out.append(np.array([np.nan]))
    road = hl.excitation.half_sine(height=0.25, duration=0.25, start=0.05, wheels="left")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", hl.ModelValidityWarning)
        for fidelity in available:
            # A run the solver cannot finish is a result too: its prefix and where it stopped
            # (the tri-axle truck with a 10 % larger front rod area stops at 0.15 s, compressible).
            if isinstance(v, hl.FullVehicle):
                res = hl.simulate(v, road=road, speed=15.0, t_end=0.4, dt=2e-3, fidelity=fidelity, outputs="all",
                                       on_error="partial")
            else:
                res = hl.simulate(v, road=road, t_end=0.4, dt=2e-3, fidelity=fidelity, outputs="all",
                                  on_error="partial")
            out += [np.asarray(getattr(res, a), float) for a in ("t", "q", "p2", "gas_temperature", "tyre_force")]
            out.append(np.asarray(res.cavitating, float))
    return out


#: Keys whose effect needs a state these runs do not reach, with the reason (each still
#: reaches the core: it is not dead data, its threshold is not crossed).
_THRESHOLD = {
    "compressible.vapour_pressure": "the cavitation flag's threshold: no chamber falls to it in the runs",
    # The thesis' oil (0.6 Pa s) keeps its 30 mm pipes laminar: Re = rho v D / mu = 40 v [m/s],
    # far below the laminar-turbulent blend at any flow a strut drives (tested for the truck's oil).
    **{f"{n}:compressible.{k}": "the laminar-turbulent blend's ends: the thesis' pipes stay laminar"
       for n in ("IC-1", "IC-2", "IC-3") for k in ("laminar_reynolds", "turbulent_reynolds")},
}


def _param(path: str, vehicle_type: str) -> schema.Param:
    if vehicle_type == "roll-plane":
        section, _, key = path.partition(".")
        if section in vf.ROLL_PLANE:
            return vf.ROLL_PLANE[section][key]
        if section == "damper":
            return schema.lookup("strut.*.damper." + key)
    if path.startswith("damper"):
        return schema.lookup("strut.*." + path)
    return schema.lookup(path)


@pytest.mark.parametrize("name", vf.vehicle_names())
def test_every_key_of_a_shipped_vehicle_changes_the_result(name: str) -> None:
    import tomllib
    import tomli_w

    text = (vf.VEHICLE_DIR / f"{name}.toml").read_text()
    data = tomllib.loads(text)
    kind = data["type"]
    base = _signature(_load(text)[0])
    dead = []
    for path, value in _leaves(data):
        if path in ("format", "version", "type", "name", "description") or isinstance(value, str) and not re.match(
                r"^[-\d.]", value):
            continue  # the format's own keys, and names and choices (layouts, strut types, chambers, models)
        param = _param(path, kind)
        if param.kind not in ("number", "pair", "int", "bool", "array") or path in _THRESHOLD or \
                f"{name}:{path}" in _THRESHOLD:
            continue
        changed = tomllib.loads(text)
        _set(changed, path, _perturbed(value, param))
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", hl.ModelValidityWarning)
                v = vf.loads_vehicle(tomli_w.dumps(changed), f"{name}.toml")
        except vf.VehicleFileError:
            continue  # refused with the reason: out of range, or it makes another key unused (a flag)
        sig = _signature(v)
        if all(a.shape == b.shape and np.array_equal(a, b, equal_nan=True) for a, b in zip(base, sig)):
            dead.append(path)
    assert not dead, f"{name}: keys that change nothing: {dead}"


# -- inf travel, check --strict ---------------------------------------------------------------

def test_inf_travel_removes_the_end_stop() -> None:
    road = hl.excitation.half_sine(height=0.25, duration=0.2, start=0.05, wheels="both")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", hl.ModelValidityWarning)
        stopped = hl.simulate(hl.preset("IC-3"), road=road, t_end=0.6, outputs="all")
        free = hl.simulate(hl.preset("IC-3").replace(bump_travel=math.inf, rebound_travel=math.inf), road=road, t_end=0.6, outputs="all")
    assert np.abs(stopped.stop_force).max() > 1e3 and np.abs(free.stop_force).max() == 0.0
    text = (vf.VEHICLE_DIR / "IC-3.toml").read_text().replace("bump_travel = 0.07", "bump_travel = inf")
    cfg, _ = _load(text, "IC-3.toml")
    assert cfg.bump_travel == math.inf
    with pytest.raises(vf.VehicleFileError, match=r"bump_travel: got -inf: expected a finite number or inf"):
        vf.loads_vehicle(text.replace("bump_travel = inf", "bump_travel = -inf"), "IC-3.toml")
    # with both travels inf the stops' own keys change nothing, and are refused
    both = text.replace("rebound_travel = 0.1", "rebound_travel = inf")
    with pytest.raises(vf.VehicleFileError, match=r"strut\.stop_stiffness: not used: both travels are inf"):
        vf.loads_vehicle(both, "IC-3.toml")


def test_check_prints_every_warning_and_strict_fails(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "truck.toml"
    path.write_text(TRUCK.replace('pipe_diameter = "16 mm" }', "pipe_diameter = 20 }", 1)
                    .replace('bump_travel = "90 mm"', "bump_travel = 80"))
    assert cli.main(["check", str(path)]) == cli.OK
    out = capsys.readouterr()
    assert out.err.count("ModelValidityWarning") == 2 and "circuit[0].nodes[1].pipe_diameter = 20 m" in out.err
    assert "2 warnings" in out.out
    assert cli.main(["check", "--strict", str(path)]) == cli.BAD_INPUT
    out = capsys.readouterr()
    assert out.err.count("ModelValidityWarning") == 2 and "--strict" in out.err
    assert cli.main(["check", "--strict", "truck"]) == cli.OK


def test_plausibility_rows_are_the_schemas() -> None:
    for (where, name), r in plausibility.RANGES.items():
        p = schema.api_param(where, name)
        if where != "hl.excitation":
            assert p is not None and p.plausible is not None
            assert (r.low, r.high, r.why) == (p.plausible.low, p.plausible.high, p.plausible.why)


# -- saving keeps what the user wrote ---------------------------------------------------------

@pytest.mark.parametrize("name", vf.vehicle_names())
def test_saving_a_loaded_file_writes_it_as_it_was(name: str) -> None:
    path = vf.VEHICLE_DIR / f"{name}.toml"
    assert vf.dumps_vehicle(hl.load_vehicle(path)) == path.read_text()


def test_saving_an_edited_file_changes_the_edited_line_only(tmp_path: Path) -> None:
    import difflib
    truck = hl.load_vehicle("truck")
    front, rear = truck.axles
    edited = truck.replace(axles=(front, dataclasses.replace(rear, mass=1200.0,
                                                              strut=dataclasses.replace(rear.strut, gas_volume=2.6e-3))))
    out = tmp_path / "truck.toml"
    hl.save_vehicle(edited, out)
    diff = [d for d in difflib.unified_diff(TRUCK.splitlines(), out.read_text().splitlines(), lineterm="", n=0)
            if d[:1] in "+-" and not d.startswith(("+++", "---"))]
    assert sorted(diff) == sorted(['-gas_volume = "2.5 L"', "+gas_volume = 0.0026", '-mass = "1100 kg"', "+mass = 1200.0"]), diff
    assert hl.load_vehicle(out) == edited
    # a change that leaves a key unused drops it, with the rest of the file as written
    multi = truck.replace(axles=(front, dataclasses.replace(rear, strut=dataclasses.replace(rear.strut, damper="multistage"))))
    hl.save_vehicle(multi, out)
    text = out.read_text()
    assert 'orifice_area = "100 mm^2"' not in text and 'orifice_area = "60 mm^2"' in text and "# Rear: a single" in text
    assert hl.load_vehicle(out) == multi


from hypothesis import given, settings, strategies as st  # noqa: E402


@settings(max_examples=25, deadline=None)
@given(mass=st.floats(300.0, 3000.0), k=st.floats(3e5, 3e6), v0=st.floats(1e-3, 4e-3), p0=st.floats(2.5e6, 3.5e6),
       travel=st.one_of(st.just(math.inf), st.floats(0.05, 0.2)), own=st.booleans(), from_file=st.booleans())
def test_load_of_save_is_the_vehicle(tmp_path_factory: pytest.TempPathFactory, mass: float, k: float, v0: float,
                                     p0: float, travel: float, own: bool, from_file: bool) -> None:
    """load_vehicle(save_vehicle(v)) == v for a vehicle changed in Python, saved in the
    style of its file or as a new document."""
    truck = hl.load_vehicle("truck")
    if not from_file:
        object.__setattr__(truck, "_source", None)
    front, rear = truck.axles
    circuits = truck.circuits
    if own:  # the rear circuits' own charges; the rear strut's then unused
        circuits = circuits[:2] + tuple(dataclasses.replace(c, gas_volume=v0, gas_pressure=p0) for c in circuits[2:])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", hl.ModelValidityWarning)
        v = truck.replace(axles=(front, dataclasses.replace(rear, mass=mass, tyre_stiffness=k, strut=dataclasses.replace(
            rear.strut, gas_volume=v0, static_pressure=p0, bump_travel=travel))), circuits=circuits)
        path = hl.save_vehicle(v, tmp_path_factory.mktemp("v") / "v.toml")
        back = hl.load_vehicle(path)
    if own:  # the rear strut's own charge is unused and not written: it reads back as the placeholder
        assert back.circuits == v.circuits and back.model.equilibrium.deflection == v.model.equilibrium.deflection
    else:
        assert back == v


# -- parameters by the path a file spells -----------------------------------------------------

def test_get_and_replace_by_key_path() -> None:
    truck = hl.load_vehicle("truck")
    assert truck.get("axle.front.tyre_stiffness") == 900e3 and truck.get("body.mass") == 11000.0
    assert truck.get("circuit[0].nodes[1].chamber") == "FR.rod"
    soft = truck.replace({"axle.front.tyre_stiffness": "950 kN/m", "strut.rear.static_pressure": 3.1e6})
    assert soft.axles[0].tyre_stiffness == 950e3 and soft.station_struts()[2].static_pressure == 3.1e6
    assert soft.get("strut.rear.static_pressure") == 3.1e6 and soft != truck
    assert truck.get("axle.front.tyre_stiffness") == 900e3  # immutable: a new vehicle
    # checked as the file would be, naming the path
    with pytest.raises(ValueError, match=r"^replace: axle\.front\.mass = -1 kg: expected > 0 kg$"):
        truck.replace({"axle.front.mass": -1.0})
    with pytest.warns(hl.ModelValidityWarning, match=r"replace: axle\.front\.tyre_stiffness = 3e\+07 N/m is outside"):
        truck.replace({"axle.front.tyre_stiffness": 3e7})
    with pytest.raises(ValueError, match=r"strut\.rear\.orifice_aera: no such parameter in this vehicle \(did you mean "
                                         r"'strut\.rear\.orifice_area'"):
        truck.get("strut.rear.orifice_aera")
    # a change that leaves a key unused drops it; setting the unused key itself is refused
    valve = truck.replace({"strut.rear.damper": "multistage"})
    with pytest.raises(ValueError, match=r"strut\.rear\.orifice_area: not used by this vehicle: its damper is not"):
        valve.get("strut.rear.orifice_area")
    with pytest.raises(ValueError, match=r"strut\.rear\.orifice_area: not used: its damper is not 'fixed'"):
        truck.replace({"strut.rear.damper": "multistage", "strut.rear.orifice_area": 1e-4})
    with pytest.raises(ValueError, match="not both"):
        truck.replace({"body.mass": 1.0}, wheelbase=5.0)
    # the roll plane's paths are its file's; the preset it came from is kept
    cfg = hl.preset("IC-3").replace({"strut.orifice_area": "200 mm^2", "vehicle.tyre_stiffness": (3.5e6, 3.6e6)})
    assert cfg.orifice_area == pytest.approx(2e-4) and cfg.tyre_stiffness == (3.5e6, 3.6e6)
    assert cfg.preset_name == "IC-3" and cfg.get("vehicle.tyre_stiffness") == (3.5e6, 3.6e6)


def test_a_roll_plane_answers_to_the_schema_paths_too() -> None:
    # The paths (body.mass, axle.<name>.tyre_stiffness) on the one-axle vehicle, whose
    # file spells them vehicle.sprung_mass, vehicle.tyre_stiffness.
    cfg = hl.preset("IC-3")
    assert cfg.get("body.mass") == cfg.get("vehicle.sprung_mass") == cfg.sprung_mass
    assert cfg.get("axle.front.tyre_stiffness") == cfg.get("axle.tyre_stiffness") == cfg.tyre_stiffness
    assert cfg.replace({"body.mass": 12e3}).sprung_mass == 12e3
    with pytest.raises(ValueError, match="body.mas: no such parameter"):
        cfg.get("body.mas")
