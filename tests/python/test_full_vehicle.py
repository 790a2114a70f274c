"""The full vehicle from Python: construction and errors, the roll-plane special case, the
rear wheels' delay, manoeuvre signs, layouts' mode rates, self-levelling, both fidelities,
and the scenarios."""

import importlib.util
import pickle
from pathlib import Path

import numpy as np
import pytest

import hydrolink as hl
from hydrolink.output import recording
from hydrolink.thesis import layouts

ROOT = Path(__file__).resolve().parents[2]


def _load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "scenarios" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_construction_errors_name_the_field():
    with pytest.raises(ValueError, match="layout"):
        hl.FullVehicle.from_roll_plane(hl.preset("IC-3"), layout="diagonal")
    with pytest.raises(ValueError, match="cg_to_front"):
        hl.FullVehicle.from_roll_plane(hl.preset("IC-3"), cg_to_front=9.0)
    with pytest.raises(ValueError, match="rod_side_area"):
        hl.FullVehicle.from_roll_plane(hl.preset("unconnected"), layout="x")
    with pytest.raises(ValueError, match="config"):
        hl.FullVehicle.from_roll_plane("IC-3")
    with pytest.raises(ValueError, match="speed"):
        hl.simulate(hl.FullVehicle.from_roll_plane(hl.preset("IC-3")), road=hl.excitation.half_sine(0.05, 0.2, 0.1), speed=-1.0)
    bus = hl.FullVehicle.from_roll_plane(hl.preset("IC-3"), layout="pitch", wheelbase=5.5)
    assert pickle.loads(pickle.dumps(bus)) == bus
    assert bus.label == "IC-3-pitch" and bus.model.netlist_name == "pitch"


def test_two_identical_axles_under_one_input_are_the_roll_plane_model():
    cfg = hl.preset("IC-3")
    road = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")
    lat = hl.excitation.lane_change()
    with hl.validity.collecting():  # the thesis' bump lifts the wheels: the findings are compared below
        rp = hl.simulate(cfg, road=road, lateral=lat, t_end=3.0, dt=1e-2, rtol=1e-10)
        fv = hl.simulate(hl.FullVehicle.from_roll_plane(cfg), road=road, lateral=lat, t_end=3.0, dt=1e-2, rtol=1e-10)
    assert [f.condition for f in rp.warnings] == [f.condition for f in fv.warnings] == ["tyre_lift_off"]
    assert fv.warnings[0].first_time == rp.warnings[0].first_time
    for a, b in ((rp.bounce, fv.bounce), (rp.roll, fv.roll), (rp.axle_bounce, fv.q[:, 3]), (rp.axle_roll, fv.q[:, 4])):
        assert np.abs(a - b).max() <= 1e-6 * np.abs(a).max()
    assert np.abs(fv.pitch).max() < 1e-9


def test_rear_wheels_follow_the_front_after_wheelbase_over_speed():
    bus = hl.FullVehicle.from_roll_plane(hl.preset("IC-3"), layout="x")
    with pytest.warns(hl.ModelValidityWarning, match="tyre_lift_off"):  # the 0.05 m bump, as on the roll plane
        res = hl.simulate(bus, road=hl.excitation.half_sine(0.05, 0.2, 0.1, "left"), speed=20.0, t_end=1.0, dt=1e-3, outputs="all")
    k = int(round(bus.wheelbase / 20.0 / 1e-3))
    assert np.allclose(res.road[k:, 2], res.road[:-k, 0]) and res.road[:, 1].max() == 0.0
    # The front bump pitches the nose up first, then the rear one pitches it down.
    i_front, i_rear = np.argmax(res.pitch), np.argmin(res.pitch)
    assert res.pitch[i_front] > 0 and res.pitch[i_rear] < 0 and res.t[i_front] < res.t[i_rear]


def test_a_failed_full_vehicle_run_can_return_its_prefix():
    # The one run driver: on_error="partial" as for hl.simulate, every array cut at the failure.
    v = hl.FullVehicle.from_roll_plane(hl.preset("IC-3"), layout="roll")
    bump = hl.excitation.half_sine(0.05, 0.02, 0.2, "out-of-phase")
    with pytest.raises(hl.SimulationError, match="CV_TOO_MUCH_WORK"):
        hl.simulate(v, road=bump, t_end=0.5, dt=0.01, max_steps=40, method="adams")
    with hl.validity.collecting():  # the prefix may or may not reach the bump's lift-off
        res = hl.simulate(v, road=bump, t_end=0.5, dt=0.01, max_steps=40, on_error="partial",
                               method="adams")
    assert not res.complete and res.error.flag == "CV_TOO_MUCH_WORK"
    n = len(res.t)
    assert 2 <= n < 51 and res.q.shape == (n, 7) and res.p2.shape == (n, 4) and res.longitudinal.shape == (n,)
    with pytest.warns(hl.ModelValidityWarning, match="tyre_lift_off"):
        full = hl.simulate(v, road=bump, t_end=0.5, dt=0.01, outputs="all")
    assert full.complete and full.error is None
    np.testing.assert_array_equal(full.q[:n], res.q)  # the same steps up to the failure
    with pytest.raises(ValueError, match="on_error"):
        hl.simulate(v, on_error="ignore")


def test_manoeuvres_pitch_and_roll_the_body_the_right_way():
    brake = layouts.run("roll", "braking")
    accel = layouts.run("roll", "acceleration")
    turn = layouts.run("x", "turn")
    assert brake.pitch[-1] < 0 < accel.pitch[-1]  # nose down braking, up accelerating
    rp = hl.simulate(hl.preset("IC-3"), lateral=hl.excitation.rounded_step_acceleration(2.5, 4.0, 0.5), t_end=8.0, dt=2e-3)
    assert abs(turn.roll[-1] - rp.roll[-1]) < 1e-6  # X: the roll-coupled pair on each diagonal


def test_layouts_stiffen_the_modes_they_couple():
    p = {lay: hl.mode_properties(layouts.vehicle(lay)) for lay in layouts.LAYOUT_VEHICLES}
    k = {lay: {m: v["stiffness"] for m, v in props.items()} for lay, props in p.items()}
    assert k["roll"]["roll"] > 2 * k["pitch"]["roll"] and k["pitch"]["pitch"] > 2 * k["roll"]["pitch"]
    assert k["x"]["roll"] == pytest.approx(k["roll"]["roll"]) and k["x"]["pitch"] == pytest.approx(k["pitch"]["pitch"])
    assert k["x"]["warp"] < 0.5 * k["roll"]["warp"]
    for lay in p:
        for m in ("bounce", "pitch", "roll", "warp"):
            assert k[lay][m] > 0 and p[lay][m]["damping"] > 0


def test_self_levelling_restores_height_pitch_and_pressures():
    runs = layouts.payload_step("roll", t_end=20.0)
    passive, levelled = runs.values()
    tail = passive.t >= 15.0
    err_p, err_l = layouts.height_error(passive)[tail].mean(axis=0), layouts.height_error(levelled)[tail].mean(axis=0)
    assert err_p[2] < -0.05 and np.abs(err_l).max() < 1e-3 * abs(err_p[2])
    assert levelled.levelled_volume[-1].sum() > 0  # fluid was pumped in
    # Every strut back at design height: the body pitches as the axles do on their loaded
    # tyres (the tyres touch the road unloaded at the design position), phi = (z_f - z_r) / l.
    q = levelled.q[tail].mean(axis=0) + np.asarray(levelled.vehicle.model.equilibrium.q)
    assert q[1] == pytest.approx((q[3] - q[5]) / levelled.vehicle.wheelbase, abs=1e-5)


def test_compressible_full_vehicle_agrees_with_the_thesis_fidelity():
    bus = hl.FullVehicle.from_roll_plane(hl.preset("IC-3"), layout="pitch")
    lat = hl.excitation.rounded_step_acceleration(2.5, 4.0, 0.5)
    with hl.validity.collecting():  # the pitch layout, soft in roll, reaches its rebound stops in this turn
        ri = hl.simulate(bus, lateral=lat, t_end=4.0, dt=1e-2)
        rc = hl.simulate(bus, lateral=lat, t_end=4.0, dt=1e-2, fidelity="compressible")
    assert rc.stats["fidelity"] == "compressible" and rc.stats["method"] == "rodas5p"
    assert abs(rc.roll[-1] - ri.roll[-1]) < 0.02 * abs(ri.roll[-1])


@pytest.mark.parametrize("name,args", [
    ("full_vehicle", ["--manoeuvre", "twist", "--layout", "x", "--layout", "roll"]),
    ("self_levelling", ["--t-end", "6"]),
])
def test_full_vehicle_scenarios(name, args, tmp_path, capsys):
    rrd = tmp_path / f"{name}.rrd"
    assert _load(name).main(["--save", str(rrd), *args]) == 0
    assert "wrote" in capsys.readouterr().out
    assert rrd.stat().st_size > 1000 and rrd.with_suffix(".png").stat().st_size > 10_000
    paths = recording.entity_paths(rrd)
    assert any(p.endswith("/struts") for p in paths) and any("/strut_RL/chamber_II" in p for p in paths)


def test_layouts_report(tmp_path):
    assert _load("full_vehicle_layouts").main(["--out", str(tmp_path)]) == 0
    text = (tmp_path / "layouts.md").read_text()
    for needle in ("| unconnected |", "| roll |", "| pitch |", "| x |", "warp", "Wk RMS driver", "python scenarios/full_vehicle_layouts.py"):
        assert needle in text, needle
    assert len(list((tmp_path / "layouts").glob("*.png"))) == 3


def test_one_simulate_runs_either_vehicle_and_names_what_a_vehicle_cannot_take():
    """hl.simulate takes a roll plane or a full vehicle (there is no second entry point);
    what one of them cannot take is refused by name: a roll plane's a_x, rear road or
    speed; initial coordinates of the wrong length name the vehicle's coordinates; a batch
    of a full vehicle (its C++ job holds no axle delays) names its config."""
    assert not hasattr(hl, "simulate_full")
    road = hl.excitation.half_sine(0.02, 0.2, 0.1, "left")
    assert isinstance(hl.simulate(hl.preset("IC-3"), road=road, t_end=0.2), hl.Result)
    truck = hl.load_vehicle("tri-axle")
    res = hl.simulate(truck, road=road, speed=10.0, t_end=0.2)
    assert isinstance(res, hl.FullResult) and res.q.shape[1] == 9
    for key, value in (("longitudinal", hl.excitation.rounded_step_acceleration(-2.0, 0.1, 1.0)),
                       ("rear_road", road), ("speed", 10.0)):
        with pytest.raises(ValueError, match=f"^{key}: expected None for a roll-plane vehicle"):
            hl.simulate(hl.preset("IC-3"), t_end=0.1, **{key: value})
    with pytest.raises(ValueError, match=r"^q0: expected 9 values \(z_b, phi, theta, z_1, theta_1, .*theta_3\)"):
        hl.simulate(truck, q0=[0.0] * 7, t_end=0.1)
    with pytest.raises(ValueError, match="^y0: expected the whole state or q0 and qd0, not both"):
        hl.simulate(truck, q0=[0.0] * 9, y0=[0.0] * 18, t_end=0.1)
    lifted = hl.simulate(truck, q0=[0.01] + [0.0] * 8, t_end=0.1)
    assert lifted.q[0, 0] == 0.01  # q0 is where the run starts


def test_a_batch_of_full_vehicles_equals_their_runs_and_writes_a_study(tmp_path):
    """run_batch takes full vehicles like roll planes (mixed in one batch): each job's
    FullResult equals hl.simulate's bit for bit (a road each axle meets at its delay, a
    braking a_x, the three-axle truck among them); metrics get the FullResult; a study
    written to out= reads back and a rerun skips every job."""
    road = hl.excitation.half_sine(0.02, 0.2, 0.1, "left")
    brake = hl.excitation.rounded_step_acceleration(-3.0, 4.0, 0.1)
    jobs = [dict(config=hl.load_vehicle("tri-axle"), road=road, speed=12.0, t_end=0.6, dt=1e-3),
            dict(config=hl.load_vehicle("truck"), longitudinal=brake, t_end=0.6, dt=1e-3),
            dict(config=hl.preset("IC-3"), road=road, t_end=0.6, dt=1e-3)]
    results = hl.run_batch(jobs, threads=2, progress=False)
    for job, r in zip(jobs, results):
        with hl.validity.collecting():  # the tri-axle's 16 mm pipes run turbulent: not what is checked
            ref = hl.simulate(**{("vehicle" if k == "config" else k): v for k, v in job.items()})
        assert type(r) is type(ref)
        assert np.array_equal(r.q, ref.q) and np.array_equal(r.p2, ref.p2)
    assert isinstance(results[0], hl.FullResult) and results[0].q.shape[1] == 9
    assert np.abs(results[0].q[:, 1]).max() > 1e-5  # the delayed axles pitch the body
    assert np.abs(results[1].q[:, 1]).max() > 1e-4  # braking pitches the truck

    def peaks(res):
        return {"peak_roll": float(np.abs(res.roll).max()), "stations": float(res.z.shape[1])}

    rows = hl.run_batch(jobs, metrics=peaks, progress=False)
    assert [r["stations"] for r in rows] == [6.0, 4.0, 2.0]
    assert rows[0]["peak_roll"] == float(np.abs(results[0].roll).max())
    out = tmp_path / "study"
    study = hl.run_batch(jobs, metrics=peaks, out=out, progress=False)
    assert (study.ran, study.failed, study.skipped) == (3, 0, 0)
    assert study.table()["peak_roll"].tolist() == [r["peak_roll"] for r in rows]
    again = hl.run_batch(jobs, metrics=peaks, out=out, progress=False)
    assert (again.ran, again.skipped) == (0, 3)  # the full vehicles' jobs are recognised on disk


def test_a_full_vehicle_holds_its_own_values():
    # Every value of a full-vehicle file is a field of the vehicle (no roll-plane Config stands
    # in for the body, fluid, environment or pipes): read as written, live in the model.
    truck = hl.load_vehicle("truck")
    assert not hasattr(truck, "config")
    assert (truck.body_mass, truck.roll_inertia, truck.roll_centre_height) == (11000.0, 9000.0, 0.9)
    assert truck.get("body.roll_inertia") == truck.roll_inertia
    heavier = truck.replace({"body.roll_inertia": "18000 kg m^2", "fluid.density": 850.0})
    assert (heavier.roll_inertia, heavier.density) == (18000.0, 850.0)
    assert heavier.to_design().vehicle.roll_inertia == 18000.0 and heavier.to_design().vehicle.fluid.density == 850.0
    assert hl.load_vehicle("truck").replace(roll_inertia=18000.0, density=850.0) == heavier
    lat = hl.excitation.lane_change()
    roll = [np.abs(hl.simulate(v, lateral=lat, t_end=2.0, dt=1e-2).roll).max() for v in (truck, heavier)]
    assert roll[1] != roll[0]  # the body's roll inertia is live
    with pytest.raises(ValueError, match="roll_inertia: expected > 0"):
        truck.replace(roll_inertia=-1.0)
    with pytest.raises(hl.VehicleFileError, match=r"body\.roll_inertia"):
        truck.replace({"body.roll_inertia": -1.0})


def test_from_roll_plane_is_the_config_split_over_two_axles():
    cfg = hl.preset("IC-2").replace(tyre_stiffness=(3.4e6, 3.7e6), viscosity=0.4)
    split = hl.FullVehicle.from_roll_plane(cfg, wheelbase=5.5)
    axle = hl.Axle.from_config(cfg)
    own = hl.FullVehicle(axles=(axle, axle), layout="roll", name="IC-2-roll", wheelbase=5.5,
                         body_mass=cfg.sprung_mass, roll_inertia=cfg.sprung_inertia,
                         roll_centre_height=cfg.roll_centre_height, viscosity=0.4, compressible=cfg.compressible)
    assert split == own
    assert split.axles[0].tyre_stiffness == (1.7e6, 1.85e6) and split.viscosity == 0.4
    assert split.origin == cfg.describe_changes() and split.changes() == {"wheelbase": (5.5, 6.0)}
    moved = split.replace(wheelbase=6.0, body_mass=15e3)
    assert moved.origin == split.origin and moved.changes() == {"body_mass": (15e3, cfg.sprung_mass)}
    with pytest.raises(ValueError, match="unknown FullVehicle field.*sprung_mass"):
        hl.FullVehicle.from_roll_plane(cfg, sprung_mass=1.0)


def test_the_split_carries_per_side_dampers_and_gas_models_at_the_compressible_fidelity():
    # A (left, right) damper pair and gas-model pair go to each axle's left and right
    # stations: with both axles on one road (a delay of ~0) the split is the roll plane.
    cfg = hl.preset("IC-3").replace(compressible={"gas_model": ("thermal", "polytropic")}, damper=("multistage", "fixed"))
    road = hl.excitation.half_sine(0.02, 0.2, 0.1, "out-of-phase")
    kw = dict(road=road, t_end=1.0, dt=1e-3, fidelity="compressible", rtol=1e-9)
    rp = hl.simulate(cfg, **kw)
    fv = hl.simulate(hl.FullVehicle.from_roll_plane(cfg), speed=1e9, **kw)
    assert np.abs(rp.roll - fv.roll).max() <= 1e-6 * np.abs(rp.roll).max()
    for s in (0, 1):  # left, right = FL, FR = RL, RR
        for station in (s, s + 2):
            assert np.abs(rp.gas_temperature[:, s] - fv.gas_temperature[:, station]).max() < 1e-4  # K
            assert np.array_equal(rp.damper_stage[:, s], fv.damper_stage[:, station])
    # the sides differ (a swap would show): the thermal gas and the valve are the left's
    assert np.abs(rp.gas_temperature[:, 0] - rp.gas_temperature[:, 1]).max() > 0.1
    assert rp.damper_stage[:, 0].max() > 1 and rp.damper_stage[:, 1].max() == 1
