"""Per-axle hardware and any circuit (python/hydrolink/hardware.py): two identical axles
are today's split FullVehicle exactly; a netlist given as circuits is the named layout's;
invalid netlists are rejected with the reason; the example vehicles run."""

from __future__ import annotations

import numpy as np
import pytest

import hydrolink as hl

# The runs here compare results or exercise tools; their findings are test_validity's.
pytestmark = pytest.mark.usefixtures("collect_findings")

ROAD = hl.excitation.half_sine(0.05, 0.2, 0.1, "left")
LAT = hl.excitation.rounded_step_acceleration(2.5, 4.0, 0.5)


def _same(a: hl.FullResult, b: hl.FullResult) -> None:
    for name in ("q", "z", "p1", "p2", "p3", "strut_force", "tyre_force", "pipe_flow"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


@pytest.mark.parametrize("preset, layout, fidelity", [("IC-3", "x", "incompressible"), ("unconnected", "unconnected", "incompressible"),
                                                      ("IC-2", "roll", "compressible")])
def test_identical_axles_are_the_split_vehicle_exactly(preset: str, layout: str, fidelity: str) -> None:
    cfg = hl.preset(preset)
    split = hl.FullVehicle.from_roll_plane(cfg, layout=layout, cg_to_front=2.7)
    axle = hl.Axle.from_config(cfg)
    own = hl.FullVehicle.from_roll_plane(cfg, layout=layout, cg_to_front=2.7, axles=(axle, axle))
    assert own.model.equilibrium.q == split.model.equilibrium.q
    kw = dict(road=ROAD, lateral=LAT, speed=15.0, t_end=1.0, dt=1e-2, fidelity=fidelity)
    with hl.validity.collecting():  # the bump may lift a wheel: the same findings on both, compared below
        a, b = hl.simulate(split, **kw), hl.simulate(own, **kw)  # type: ignore[arg-type]
    _same(a, b)
    assert a.warnings == b.warnings
    assert hl.mode_properties(own) == hl.mode_properties(split)


def _paired(partner: list[int], cfg: hl.Config) -> tuple[hl.Circuit, ...]:
    out = []
    stations = hl.hardware.STATIONS
    for s, p in enumerate(partner):
        nodes = [hl.Node(f"{stations[s]}.head")]
        if p >= 0:
            nodes.append(hl.Node(f"{stations[p]}.rod", parent=f"{stations[s]}.head", link="pipe",
                                 pipe_length=cfg.pipe_length, pipe_diameter=cfg.pipe_diameter))
        side = s % 2
        out.append(hl.Circuit(cfg.side("gas_volume")[side], cfg.side("static_pressure")[side], tuple(nodes)))
    return tuple(out)


def test_circuits_reproduce_a_named_layout() -> None:
    cfg = hl.preset("IC-3")
    named = hl.FullVehicle.from_roll_plane(cfg, layout="x")
    own = hl.FullVehicle.from_roll_plane(cfg, circuits=_paired([3, 2, 1, 0], cfg))
    assert own.hydraulic_layout == "custom" and own.model.netlist_name == "custom"
    kw = dict(road=ROAD, speed=15.0, t_end=1.0, dt=1e-2)
    _same(hl.simulate(named, **kw), hl.simulate(own, **kw))  # type: ignore[arg-type]


def test_invalid_netlists_are_rejected_with_the_reason() -> None:
    cfg = hl.preset("IC-3")
    circuits = _paired([1, 0, 3, 2], cfg)
    with pytest.raises(ValueError, match=r"chamber II \(head\) of strut 3 is in no circuit"):
        hl.FullVehicle.from_roll_plane(cfg, circuits=circuits[:3])
    with pytest.raises(ValueError, match="in two places"):
        hl.FullVehicle.from_roll_plane(cfg, circuits=circuits + (hl.Circuit(1e-3, 1e6, (hl.Node("FL.head"),)),))
    with pytest.raises(ValueError, match=r"rod_side_area\[FR\]: expected > 0 for layout 'custom'"):
        hl.FullVehicle.from_roll_plane(hl.preset("unconnected"), circuits=circuits)
    with pytest.raises(ValueError, match=r"nodes\[1\]\.parent"):
        hl.Circuit(1e-3, 1e6, (hl.Node("FL.head"), hl.Node("FR.rod", parent="RR.head", link="pipe")))
    with pytest.raises(ValueError, match="chamber"):
        hl.Node("XX.head")
    with pytest.raises(ValueError, match="circuits"):
        hl.FullVehicle.from_roll_plane(cfg, layout="custom")
    with pytest.raises(ValueError, match="layout"):
        hl.FullVehicle.from_roll_plane(cfg, layout="roll", circuits=circuits)


def test_truck_front_and_rear_differ() -> None:
    truck = hl.load_vehicle("truck")
    assert isinstance(truck, hl.FullVehicle) and truck.axles is not None
    front, rear = truck.axles
    assert front.strut != rear.strut and front.tyre_half_track != rear.tyre_half_track
    e = truck.model.equilibrium
    assert e.tyre_load[2] > e.tyre_load[0]  # the c.g. sits nearer the rear axle
    assert truck.model.num_circuits == 4 and truck.struts_per_station() == (1, 1, 1, 1)
    import pickle
    assert pickle.loads(pickle.dumps(truck)) == truck  # batches ship vehicles to worker processes
    res = hl.simulate(truck, lateral=LAT, t_end=4.0, dt=1e-2)
    bus = hl.simulate(hl.FullVehicle.from_roll_plane(hl.preset("IC-3")), lateral=LAT, t_end=4.0, dt=1e-2)
    assert res.complete and np.sign(res.roll[-1]) == np.sign(bus.roll[-1]) != 0
    assert res.pipe_flow.shape[1] == 2  # only the front pair is piped
    # Without the front interconnection (every strut its own accumulator, rod sides vented)
    # the truck rolls more: the front pair's piping carries roll moment.
    assert truck.circuits is not None
    plain = truck.replace(circuits=tuple(hl.Circuit(c.gas_volume, c.gas_pressure, c.nodes[:1]) for c in truck.circuits))
    res_plain = hl.simulate(plain, lateral=LAT, t_end=4.0, dt=1e-2)
    assert abs(res_plain.roll[-1]) > 1.2 * abs(res.roll[-1])


def test_offroad_x_is_soft_in_warp() -> None:
    v = hl.load_vehicle("offroad-x")
    assert isinstance(v, hl.FullVehicle) and v.hydraulic_layout == "x"
    props = hl.mode_properties(v)
    assert props["warp"]["stiffness"] < 0.5 * props["bounce"]["stiffness"]
    assert props["roll"]["stiffness"] > 10 * props["warp"]["stiffness"]


def test_example_vehicles_scenario(tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    import importlib.util
    from pathlib import Path
    spec = importlib.util.spec_from_file_location(
        "example_vehicles", Path(__file__).resolve().parents[2] / "scenarios" / "example_vehicles.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    rrd = tmp_path / "ex.rrd"
    assert mod.main(["--manoeuvre", "twist", "--duration", "1.0", "--save", str(rrd)]) == 0
    out = capsys.readouterr().out
    assert "truck (custom)" in out and "offroad-x (x)" in out and "tri-axle (custom)" in out
    assert "mm (FL, FR, ML, MR, RL, RR)" in out  # the three-axle truck's six stations, by name
    assert rrd.stat().st_size > 1000 and rrd.with_suffix(".png").stat().st_size > 10_000
