"""Vehicles on more than two axles: the shipped three-axle truck (tri-axle.toml) and built
ones, checked against physics (static balance, the roll plane they must reduce to, fluid
volume), the file round trip and the file's errors."""

import dataclasses

import numpy as np
import pytest

import hydrolink as hl

G = 9.81


def _tri():
    truck = hl.load_vehicle("tri-axle")
    assert isinstance(truck, hl.FullVehicle)
    return truck


def test_the_three_axle_truck_names_its_stations_and_coordinates():
    truck = _tri()
    assert truck.axle_names == ("front", "middle", "rear")
    assert truck.stations == ("FL", "FR", "ML", "MR", "RL", "RR")
    assert truck.coordinates == ("z_b", "phi", "theta", "z_1", "theta_1", "z_2", "theta_2", "z_3", "theta_3")
    assert np.allclose(truck.axle_distances(), [0.0, 4.0, 5.35])
    assert np.allclose(truck.station_positions()[:, 0], 3.15 - np.repeat([0.0, 4.0, 5.35], 2))


def test_static_equilibrium_balances_forces_and_moments_and_the_tandem_shares_its_load():
    """At rest the tyres carry the whole weight; the body's pitch moment about its c.g.
    balances (the struts' moments plus the gravity moment m g h phi); the load-sharing
    tandem (both left heads on one accumulator) puts equal loads on its two axles."""
    truck = _tri()
    eq = truck.model.equilibrium
    d = truck.to_design().vehicle
    axle_mass = np.array([a.mass for a in d.axles])
    tyre = np.asarray(eq.tyre_load)
    weight = (d.body_mass + axle_mass.sum()) * G
    assert abs(tyre.sum() - weight) <= 1e-9 * weight
    # Each axle: its tyres carry its struts' load and its own weight.
    strut = np.asarray(eq.load) * np.asarray(truck.struts_per_station())
    per_axle = lambda v: v.reshape(-1, 2).sum(axis=1)  # noqa: E731
    assert np.allclose(per_axle(tyre), per_axle(strut) + axle_mass * G, rtol=1e-9)
    # The body's pitch: sum of x_i F_i over the struts plus m g h phi (eq 4.3's pitch twin) is zero.
    x = truck.station_positions()[:, 0]
    phi = eq.q[1]
    moment = x @ strut + d.body_mass * d.pitch_centre_height * G * phi
    assert abs(moment) <= 1e-8 * d.body_mass * G * d.wheelbase
    assert abs(per_axle(tyre)[1] - per_axle(tyre)[2]) <= 1e-9 * tyre.sum()
    p3 = np.asarray(eq.p3)
    assert p3[2] == p3[4] and p3[3] == p3[5]  # ML and RL share an accumulator, MR and RR the other


def _axle_from(cfg: hl.Config) -> hl.Axle:
    """The whole roll-plane axle of ``cfg`` as one hl.Axle."""
    return hl.Axle(mass=cfg.unsprung_mass, roll_inertia=cfg.unsprung_inertia, tyre_stiffness=cfg.tyre_stiffness,
                   tyre_damping=cfg.tyre_damping, strut_half_track=cfg.strut_half_track,
                   tyre_half_track=cfg.tyre_half_track, struts_per_station=cfg.struts_per_side,
                   anti_roll_stiffness=cfg.anti_roll_stiffness,
                   strut=(hl.Strut.from_config(cfg, 0), hl.Strut.from_config(cfg, 1)))


@pytest.mark.parametrize("n", [3, 4])
def test_identical_unconnected_axles_under_one_input_are_the_roll_plane_model(n):
    """n copies of the roll plane's axle (unconnected struts, its bar), evenly spaced about
    the c.g., under a body n times the roll plane's, on one road at one time with a lane
    change: every axle moves as the roll plane, the body does not pitch."""
    cfg = hl.preset("anti-roll-bar")
    spacing = 1.4
    axle = _axle_from(cfg)
    axles = tuple(dataclasses.replace(axle, position=i * spacing if 0 < i < n - 1 else None) for i in range(n))
    wheelbase = (n - 1) * spacing
    veh = hl.FullVehicle.from_roll_plane(cfg, axles=axles, body_mass=n * cfg.sprung_mass, roll_inertia=n * cfg.sprung_inertia,
                                         wheelbase=wheelbase, cg_to_front=wheelbase / 2, layout="unconnected")
    road = hl.excitation.half_sine(0.03, 0.2, 0.1, "out-of-phase")
    lat = hl.excitation.lane_change()
    with hl.validity.collecting():
        rp = hl.simulate(cfg, road=road, lateral=lat, t_end=3.0, dt=1e-2, rtol=1e-10)
        mv = hl.simulate(veh, road=road, lateral=lat, t_end=3.0, dt=1e-2, rtol=1e-10)
    for a, b in ((rp.bounce, mv.bounce), (rp.roll, mv.roll)):
        assert np.abs(a - b).max() <= 1e-6 * np.abs(a).max()
    for i in range(n):
        assert np.abs(rp.axle_bounce - mv.q[:, 3 + 2 * i]).max() <= 1e-6 * np.abs(rp.axle_bounce).max()
        assert np.abs(rp.axle_roll - mv.q[:, 4 + 2 * i]).max() <= 1e-6 * np.abs(rp.axle_roll).max()
        assert np.abs(rp.p2[:, 0] - mv.p2[:, 2 * i]).max() <= 1e-6 * np.abs(rp.p2[:, 0] - rp.p2[0, 0]).max()
    assert np.abs(mv.pitch).max() < 1e-9


def test_a_bump_reaches_each_axle_after_its_distance_over_the_speed():
    truck = _tri()
    speed = 10.0
    with hl.validity.collecting():
        res = hl.simulate(truck, road=hl.excitation.half_sine(0.02, 0.1, 0.1, "left"), speed=speed,
                               t_end=1.0, dt=1e-3, outputs="all")
    for a, dist in enumerate(truck.axle_distances()):
        k = int(round(dist / speed / 1e-3))
        assert np.allclose(res.road[k:, 2 * a], res.road[: len(res.t) - k, 0], atol=1e-12)
    assert res.road[:, 1::2].max() == 0.0  # the right wheels stay on a flat road


def test_both_fidelities_agree_in_a_steady_turn():
    truck = _tri()
    lat = hl.excitation.rounded_step_acceleration(2.0, 3.0, 0.5)
    with hl.validity.collecting():
        ri = hl.simulate(truck, lateral=lat, t_end=3.0, dt=1e-2)
        rc = hl.simulate(truck, lateral=lat, t_end=3.0, dt=1e-2, fidelity="compressible")
    assert rc.stats["fidelity"] == "compressible" and rc.complete
    assert abs(ri.roll[-1]) > 1e-3  # the turn rolls the body
    # The fluid's and the hoses' compliance add to the gas springs': the compressible truck
    # rolls a little more, never less (2 % here, at 87 bar).
    assert abs(ri.roll[-1]) < abs(rc.roll[-1]) < 1.05 * abs(ri.roll[-1])
    # The compressible model keeps each circuit's fluid: mass is conserved to the solver's tolerance.
    m = rc.fluid_mass
    assert np.abs(m - m[0]).max() <= 1e-6 * np.abs(m[0]).max()


def test_the_interconnected_tandem_stiffens_roll():
    """The tandem's rod sides piped across (the shipped layout) against the same struts
    each on its own accumulator: a steady turn rolls the body less."""
    truck = _tri()
    vented = truck.replace(circuits=tuple(hl.Circuit(nodes=(hl.Node(f"{st}.head"),)) for st in truck.stations))
    lat = hl.excitation.rounded_step_acceleration(2.0, 3.0, 0.5)
    with hl.validity.collecting():
        roll_ic = hl.simulate(truck, lateral=lat, t_end=3.0, dt=1e-2).roll[-1]
        roll_un = hl.simulate(vented, lateral=lat, t_end=3.0, dt=1e-2).roll[-1]
    assert 0 < abs(roll_ic) < 0.7 * abs(roll_un)


def test_the_file_round_trips_and_paths_reach_the_middle_axle(tmp_path):
    truck = _tri()
    assert hl.load_vehicle(hl.save_vehicle(truck, tmp_path / "t.toml")) == truck
    assert truck.get("axle.middle.position") == pytest.approx(4.0)
    moved = truck.replace({"axle.middle.position": "4.2 m"})
    assert np.allclose(moved.axle_distances(), [0.0, 4.2, 5.35])
    assert hl.load_vehicle(hl.save_vehicle(moved, tmp_path / "m.toml")) == moved
    text = (tmp_path / "m.toml").read_text()
    assert "position = 4.2 " in text and 'wheelbase = "5.35 m"' in text  # the edit in SI, the rest as written


@pytest.mark.parametrize("edit,match", [
    (lambda t: t.replace('[axle.middle]\nposition = "4.0 m"', '[axle.middle]'), r"axle\.middle\.position: missing"),
    (lambda t: t.replace('[axle.front]\n', '[axle.front]\nposition = "0.5 m"\n'), r"axle\.front\.position: given for the first"),
    (lambda t: t.replace('position = "4.0 m"', 'position = "6.0 m"'), r"axle\.middle\.position"),
    (lambda t: t.replace("[axle.rear]", "[axle.mrear]").replace('"RL.', '"ML.').replace('"RR.', '"MR.'),
     r"axle_names|same stations"),
])
def test_file_errors_name_the_axle_key(edit, match, tmp_path):
    from importlib import resources
    text = (resources.files("hydrolink") / "vehicles" / "tri-axle.toml").read_text()
    path = tmp_path / "bad.toml"
    path.write_text(edit(text))
    with pytest.raises(hl.VehicleFileError, match=match):
        hl.load_vehicle(path)


def test_four_axles_build_and_five_are_refused():
    cfg = hl.preset("unconnected")
    axle = _axle_from(cfg)
    four = tuple(dataclasses.replace(axle, position=x) for x in (None, 1.3, 4.0, None))
    veh = hl.FullVehicle.from_roll_plane(cfg, axles=four, wheelbase=5.3, layout="unconnected")
    assert veh.stations == ("FL", "FR", "SL", "SR", "TL", "TR", "RL", "RR")
    assert veh.model.num_axles == 4
    five = four[:2] + (dataclasses.replace(axle, position=2.0),) + four[2:]
    with pytest.raises(ValueError, match="axles: expected 2 to 4"):
        hl.FullVehicle.from_roll_plane(cfg, axles=five, wheelbase=5.3, layout="unconnected")


@pytest.mark.parametrize("name", ["truck", "offroad-x"])
def test_a_symmetric_two_axle_vehicle_rests_at_the_lever_rule_moved_by_its_pitch_moment(name):
    """Two axles, left-right symmetric: the axle loads are statically determinate, the lever
    rule's m g b / L and m g a / L shifted by the pitch gravity moment m g h_p phi of the rest
    pitch (the tyres touch the road unloaded at the design position, so the axles sink by
    different deflections and the body pitches)."""
    veh = hl.load_vehicle(name)
    assert isinstance(veh, hl.FullVehicle)
    d = veh.to_design().vehicle
    eq = veh.model.equilibrium
    strut = (np.asarray(eq.load) * np.asarray(veh.struts_per_station())).reshape(-1, 2)
    assert np.allclose(strut[:, 0], strut[:, 1], rtol=1e-12)
    a, wheelbase = d.cg_to_front, d.wheelbase
    w, shift = d.body_mass * G, d.body_mass * G * d.pitch_centre_height * eq.q[1] / wheelbase
    assert abs(eq.q[1]) > 1e-6  # the body pitches at rest: the shift below is not zero
    expected = np.array([w * (wheelbase - a) / wheelbase - shift, w * a / wheelbase + shift])
    assert np.allclose(strut.sum(axis=1), expected, rtol=1e-10)


def test_ride_metrics_of_a_full_vehicle_cover_every_station_and_its_pitch():
    """hl.metrics.ride_metrics takes a FullResult: the roll plane's keys, then the pitch's;
    the tyre-load and working-space figures are the worst station's, checked against the
    arrays; the static loads are the equilibrium's (each station's own)."""
    truck = _tri()
    road = hl.excitation.harmonic(0.01, 2.0, "left")
    with hl.validity.collecting():
        res = hl.simulate(truck, road=road, speed=15.0, t_end=3.0, dt=5e-3)
    m = hl.metrics.ride_metrics(res, skip=1.0)
    keys = list(hl.metrics.RIDE_METRICS) + list(hl.metrics.PITCH_METRICS)
    assert list(m)[: len(keys)] == keys
    for key in keys:
        assert np.isfinite(m[key]) and m[key] > 0
    sel = res.t >= 1.0
    static = np.asarray(truck.model.equilibrium.tyre_load)
    per_station = np.sqrt(np.mean(res.tyre_force[sel] ** 2, axis=0)) / static
    assert m["rms_dynamic_tyre_load"] == pytest.approx(per_station.max(), rel=1e-12)
    assert m["rms_working_space"] == pytest.approx(np.sqrt(np.mean(res.z[sel] ** 2, axis=0)).max(), rel=1e-12)
    assert m["peak_working_space"] == np.abs(res.z[sel]).max()
    # the roll plane keeps its keys and values (its static tyre load is (m_s + m_u) g / 2 a side)
    cfg = hl.preset("IC-3")
    rp = hl.simulate(cfg, road=road, t_end=3.0, dt=5e-3)
    mr = hl.metrics.ride_metrics(rp, skip=1.0)
    assert "weighted_rms_pitch" not in mr
    side = (cfg.sprung_mass + cfg.unsprung_mass) * cfg.gravity / 2.0
    expected = max(np.sqrt(np.mean(rp.tyre_force[rp.t >= 1.0] ** 2, axis=0))) / side
    assert mr["rms_dynamic_tyre_load"] == pytest.approx(expected, rel=1e-12)


def test_modes_of_any_vehicle_and_the_roll_plane_inside_identical_axles():
    """hl.modes takes any vehicle. n identical unconnected axles under a body n times the
    roll plane's, symmetric fore and aft: the roll plane's four undamped frequencies are
    among the vehicle's (its in-phase motions), and the damped ones too; the tri-axle
    truck, left-right symmetric, has each undamped mode either symmetric (no roll in its
    shape) or antisymmetric (no bounce or pitch)."""
    cfg = hl.preset("anti-roll-bar")
    axle = _axle_from(cfg)
    n, spacing = 3, 1.4
    axles = tuple(dataclasses.replace(axle, position=spacing if i == 1 else None) for i in range(n))
    veh = hl.FullVehicle.from_roll_plane(cfg, axles=axles, body_mass=n * cfg.sprung_mass, roll_inertia=n * cfg.sprung_inertia,
                                         wheelbase=2 * spacing, cg_to_front=spacing, layout="unconnected")
    for damped in (False, True):
        rp = [m.frequency for m in hl.modes(cfg, damped=damped, gravity_roll_moment=False) if m.frequency > 0]
        mv = np.array([m.frequency for m in hl.modes(veh, damped=damped, gravity_roll_moment=False) if m.frequency > 0])
        assert len(rp) == 4 and len(mv) >= 4
        for f in rp:
            assert np.min(np.abs(mv - f)) <= 1e-6 * f, (damped, f, mv)
    truck = _tri()
    undamped = hl.modes(truck, damped=False)
    assert len(undamped) == 9 and all(m.shape.shape == (9,) for m in undamped)
    roll = [2, 4, 6, 8]  # theta, theta_1, theta_2, theta_3
    for m in undamped:
        s = np.abs(m.shape) / np.abs(m.shape).max()
        vertical = np.delete(s, roll)
        assert min(s[roll].max(), vertical.max()) < 1e-8, m
    damped = hl.modes(truck, "compressible")
    assert {m.kind for m in damped} == {"mechanical", "hydraulic"}
    assert all(m.dominant in truck.coordinates + tuple(f"{c}_dot" for c in truck.coordinates) or m.kind == "hydraulic"
               for m in damped)
    with pytest.raises(ValueError, match="^fidelity: the undamped modes"):
        hl.modes(truck, "compressible", damped=False)


def test_static_properties_of_each_axle_are_the_roll_planes_on_identical_axles():
    """hl.static_properties of a full vehicle: Table 3.3 per axle (the others held at design
    height). Built of the roll plane's own axle three times (unconnected, its bar), every
    axle has the roll plane's properties; the tri-axle truck's two tandem axles, alike and
    on one load-sharing circuit a side, have equal rates."""
    cfg = hl.preset("anti-roll-bar")
    axle = _axle_from(cfg)
    axles = tuple(dataclasses.replace(axle, position=1.4 if i == 1 else None) for i in range(3))
    veh = hl.FullVehicle.from_roll_plane(cfg, axles=axles, body_mass=3 * cfg.sprung_mass, roll_inertia=3 * cfg.sprung_inertia,
                                         wheelbase=2.8, cg_to_front=1.4, layout="unconnected")
    rp = hl.static_properties(cfg)
    per_axle = hl.static_properties(veh)
    assert list(per_axle) == list(veh.axle_names)
    for props in per_axle.values():
        for f in dataclasses.fields(rp):
            assert getattr(props, f.name) == pytest.approx(getattr(rp, f.name), rel=1e-12), f.name
    truck = hl.static_properties(_tri())
    assert set(truck) == {"front", "middle", "rear"}
    assert truck["middle"].suspension_rate == pytest.approx(truck["rear"].suspension_rate, rel=1e-12)
    assert all(p.load_capacity > 0 and p.suspension_rate > 0 and p.roll_stiffness > 0 for p in truck.values())


def test_one_recording_for_any_vehicles_side_by_side(tmp_path):
    """hydrolink.output.recording.record_runs writes the runs of any vehicles with one logger:
    the tri-axle's six stations, and a roll plane beside it in the same recording, each
    station's panel over the runs whose vehicle has that station."""
    from hydrolink.output import recording

    with hl.validity.collecting():
        tri = hl.simulate(_tri(), road=hl.excitation.half_sine(0.02, 0.2, 0.1, "left"), speed=12.0, t_end=0.5, dt=1e-2)
    rp = hl.simulate(hl.preset("IC-3"), t_end=0.5, dt=1e-2)
    path = recording.record_runs(tmp_path / "tri.rrd", {"tri": tri}, "test")
    paths = recording.entity_paths(path)
    assert {"/signals/tri/strut_ML/chamber_II", "/signals/tri/strut_RR/deflection", "/world/tri/middle_axle",
            "/signals/tri/body/pitch", "/signals/tri/strut_FL/damper_flow", "/signals/tri/pipe_0/flow"} <= paths
    both = recording.record_runs(tmp_path / "both.rrd", {"tri": tri, "IC-3": rp}, "test")
    paths = recording.entity_paths(both)
    assert {"/signals/tri/strut_ML/chamber_II", "/signals/IC-3/strut_left/chamber_II", "/world/IC-3/axle",
            "/signals/IC-3/pipe_right_I_to_left_II/flow"} <= paths
    assert "/signals/IC-3/body/pitch" not in paths and "/signals/IC-3/input/longitudinal_acceleration" not in paths
    scalars = recording.read_scalars(both)
    np.testing.assert_allclose(scalars["/signals/IC-3/strut_right/chamber_II"][1], rp.p2[:, 1] / 1e3, rtol=1e-6)
    np.testing.assert_allclose(scalars["/signals/tri/strut_RR/deflection"][1], 1e3 * tri.z[:, 5], rtol=1e-6, atol=1e-9)
