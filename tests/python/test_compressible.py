"""The compressible fidelity from Python: arguments, results, physics checks (mass,
convergence to the thesis model, cavitation, modes) and the paths into batches and sweeps."""

import pickle

import numpy as np
import pytest

import hydrolink as hl

BUMP = hl.excitation.half_sine(height=0.02, duration=0.2, start=0.1, wheels="out-of-phase")


def test_default_is_the_thesis_model_and_compressible_is_chosen_per_run():
    cfg = hl.preset("IC-3")
    ri = hl.simulate(cfg, road=BUMP, t_end=1.0)
    rc = hl.simulate(cfg, road=BUMP, t_end=1.0, fidelity="compressible")
    assert ri.fidelity == "incompressible" and rc.fidelity == "compressible"
    assert rc.stats["method"] == "rodas5p" and ri.stats["method"] == "tsit5"
    for k in ("steps", "rhs_evals", "jac_evals", "nonlinear_failures", "error_test_failures"):
        assert rc.stats[k] >= 0
    assert rc.stats["jac_evals"] > 0
    assert ri.hydraulic_state.shape == (ri.t.size, 0) and ri.fluid_mass.shape == (ri.t.size, 0)
    assert rc.hydraulic_state.shape[1] == len(rc.hydraulic_state_names) == 8  # 4 chambers, 2 gases, 2 pipes
    assert rc.pipe_flow.shape == rc.pipe_reynolds.shape == (rc.t.size, 2)
    # Same motion to a few per cent on the thesis' bus; the pressures start equal.
    assert np.allclose(rc.p2[0], ri.p2[0], rtol=1e-12)
    err = np.abs(rc.roll - ri.roll).max() / np.abs(ri.roll).max()
    assert 1e-4 < err < 0.1


def test_bad_fidelity_and_compressible_fields_are_named():
    cfg = hl.preset("IC-3")
    with pytest.raises(ValueError, match="fidelity"):
        hl.simulate(cfg, fidelity="stiff")
    with pytest.raises(ValueError, match="bulk_modulus"):
        cfg.replace(compressible=hl.CompressibleHydraulics(bulk_modulus=-1.0))
    with pytest.raises(ValueError, match="compressible.pipe_segments"):
        hl.CompressibleHydraulics(pipe_segments=0)
    with pytest.raises(ValueError, match="compressible.gas_model"):
        hl.CompressibleHydraulics(gas_model="van der waals")
    with pytest.raises(ValueError, match="turbulent_reynolds"):
        cfg.replace(compressible=hl.CompressibleHydraulics(turbulent_reynolds=10.0))


def test_fluid_mass_is_conserved_with_every_option_on():
    comp = hl.CompressibleHydraulics(gas_model=("thermal", "polytropic"), pipe_segments=3, air_fraction=0.01,
                                     wall_bulk_modulus=5e9, valve_time_constant=0.005)
    cfg = hl.preset("IC-3").replace(damper="multistage", compressible=comp)
    res = hl.simulate(cfg, road=BUMP, lateral=hl.excitation.lane_change(), t_end=3.0, rtol=1e-9,
                      fidelity="compressible")
    drift = np.abs(res.fluid_mass - res.fluid_mass[0]).max(axis=0) / res.fluid_mass[0]
    assert np.all(drift < 1e-9), drift
    # The thermal accumulator warms in compression and cools in expansion.
    t = res.gas_temperature[:, 0]
    assert t.max() > 293.15 + 0.1 and t.min() < 293.15 - 0.1
    assert len(res.hydraulic_state_names) == 4 + 4 + 2 + 1 + 6 + 2  # nodes incl. 4 inner, gases, 1 T, 6 flows, 2 valves


def test_thermal_gas_tends_to_the_adiabatic_and_isothermal_limits():
    lat = hl.excitation.lane_change()
    def run(gas_model, n=1.38, tau=2.0):
        comp = hl.CompressibleHydraulics(gas_model=gas_model, thermal_time_constant=tau)
        cfg = hl.preset("IC-3").replace(polytropic_index=n, compressible=comp)
        return hl.simulate(cfg, road=BUMP, lateral=lat, t_end=2.0, rtol=1e-9, fidelity="compressible")
    for n, tau in ((1.4, 1e7), (1.0, 1e-5)):  # no heat exchange: adiabatic; instant: isothermal
        thermal, poly = run("thermal", tau=tau), run("polytropic", n=n)
        rel = np.abs(thermal.roll - poly.roll).max() / np.abs(poly.roll).max()
        assert rel < 1e-3, (n, tau, rel)
    # In between, the roll response lies between the two limits at its peak.
    mid = np.abs(run("thermal").roll).max()
    lo, hi = sorted(np.abs(run("polytropic", n=n).roll).max() for n in (1.0, 1.4))
    assert lo <= mid <= hi


def test_difference_from_the_thesis_model_shrinks_with_stiffer_oil():
    base = hl.preset("IC-3").replace(compressible=hl.CompressibleHydraulics(
        turbulent_friction=False, entry_loss=0.0, exit_loss=0.0, orifice_transition_pressure=10.0))
    ri = hl.simulate(base, road=BUMP, t_end=1.0, dt=2e-3, method="bdf", rtol=1e-9)
    diffs = []
    for factor in (10.0, 100.0, 1000.0):
        comp = base.compressible
        cfg = base.replace(compressible=hl.CompressibleHydraulics(
            **{**comp.__dict__, "bulk_modulus": comp.bulk_modulus * factor, "inertance_factor": 1.0 / factor}))
        rc = hl.simulate(cfg, road=BUMP, t_end=1.0, dt=2e-3, rtol=1e-9, fidelity="compressible")
        diffs.append(np.abs(rc.roll - ri.roll).max() / np.abs(ri.roll).max())
    assert diffs[1] < diffs[0] / 5 and diffs[2] < diffs[1] / 5, diffs


def test_cavitation_is_flagged_where_the_thesis_model_goes_below_zero_absolute():
    cfg = hl.preset("IC-3").replace(tyre_lift_off=False)  # the thesis' tyre: lift-off spares the chambers
    big = hl.excitation.half_sine(height=0.05, duration=0.2, start=0.1, wheels="out-of-phase")
    lat = hl.excitation.lane_change(amplitude=3.0, frequency=0.5, start=0.0)
    with pytest.warns(hl.ModelValidityWarning, match="cavitation"):  # said in the thesis model only
        ri = hl.simulate(cfg, road=big, lateral=lat, t_end=2.0, outputs="all")
    with pytest.warns(hl.ModelValidityWarning, match="tyre_lift_off"):  # the thesis' linear tyre pulls
        rc = hl.simulate(cfg, road=big, lateral=lat, t_end=2.0, fidelity="compressible", outputs="all")
    assert "cavitation" in [f.condition for f in ri.warnings] and "cavitation" not in [f.condition for f in rc.warnings]
    assert min(ri.p1.min(), ri.p2.min()) < 0.0 and ri.cavitating.any()
    assert min(rc.p1.min(), rc.p2.min()) > 0.0 and rc.cavitating.any() and not rc.cavitating.all()


def test_compressible_modes_add_hydraulic_modes_and_keep_the_mechanical_ones():
    cfg = hl.preset("IC-3")
    inc = [m for m in hl.modes(cfg, "incompressible", gravity_roll_moment=False) if m.frequency > 0]
    com = hl.modes(cfg, "compressible", gravity_roll_moment=False)
    mech = [m for m in com if m.kind == "mechanical" and m.frequency > 0]
    hyd = [m for m in com if m.kind == "hydraulic" and m.frequency > 0]
    assert len(inc) == len(mech) == 4 and len(hyd) >= 1
    # Sprung modes within 2 %, and the undamped incompressible ones match natural_frequencies.
    nf = hl.natural_frequencies(cfg)
    assert abs(inc[0].frequency - nf.roll_sprung) / nf.roll_sprung < 0.01
    for a, b in zip(inc[:2], mech[:2]):
        assert abs(a.frequency - b.frequency) / a.frequency < 0.02
    assert min(m.frequency for m in hyd) > 20.0  # the oil columns ring far above the body
    # Much stiffer oil pushes the hydraulic modes up as sqrt(beta).
    stiff = cfg.replace(compressible=hl.CompressibleHydraulics(bulk_modulus=1.5e11))
    hyd100 = [m for m in hl.modes(stiff, "compressible") if m.kind == "hydraulic" and m.frequency > 0]
    assert 8.0 < min(m.frequency for m in hyd100) / min(m.frequency for m in hyd) < 12.0


def test_compressible_runs_in_batches_sweeps_and_pickles():
    cfg = hl.preset("IC-3").replace(compressible=hl.CompressibleHydraulics(pipe_segments=2))
    assert pickle.loads(pickle.dumps(cfg)) == cfg
    jobs = [dict(config=cfg, road=BUMP, t_end=1.0, fidelity=f) for f in ("incompressible", "compressible")]
    out = hl.run_batch(jobs, threads=2, progress=False)
    single = hl.simulate(cfg, road=BUMP, t_end=1.0, fidelity="compressible")
    assert out[1].fidelity == "compressible" and np.array_equal(out[1].roll, single.roll)
    tr = hl.transmissibility(cfg, [1.0, 8.0], mode="roll", progress=False, fidelity="compressible")
    ti = hl.transmissibility(cfg, [1.0, 8.0], mode="roll", progress=False)
    assert np.all(tr.converged) and np.allclose(tr.sprung, ti.sprung, rtol=0.2)


def test_orifice_blend_width_is_merritts_laminar_law_of_each_orifice():
    # Default (None): dp_t = pi C_d^2 mu^2 / (8 rho delta^4 a) (orifice_flow.hpp, docs/model.md),
    # 181 Pa for the presets' 3e-4 m^2 orifice: the same modes as that number given explicitly.
    cfg = hl.preset("unconnected")
    assert cfg.compressible.orifice_transition_pressure is None
    a = cfg.side("orifice_area")[0]
    dpt = np.pi * cfg.discharge_coefficient**2 * cfg.viscosity**2 / (
        8.0 * cfg.density * cfg.compressible.orifice_laminar_coefficient**4 * a)
    assert dpt == pytest.approx(181.1, abs=0.1)

    def roll_zeta(c):
        modes = hl.modes(c, fidelity="compressible")
        return next(m.damping_ratio for m in modes if m.dominant == "theta_s_dot")

    derived = roll_zeta(cfg)
    assert derived == pytest.approx(roll_zeta(cfg.replace(compressible=hl.CompressibleHydraulics(
        orifice_transition_pressure=dpt))), rel=1e-9)
    # A smaller delta widens the laminar range (dp_t ~ delta^-4) and damps more; the old fixed
    # 1 kPa width damped the small-amplitude roll 2.3x more (measured 0.0529 against 0.0227).
    assert roll_zeta(cfg.replace(compressible=hl.CompressibleHydraulics(orifice_laminar_coefficient=0.15))) > derived
    assert roll_zeta(cfg.replace(compressible=hl.CompressibleHydraulics(orifice_transition_pressure=1e3))) > 2 * derived
    with pytest.raises(ValueError, match="orifice_transition_pressure"):
        hl.CompressibleHydraulics(orifice_transition_pressure=0.0)
    with pytest.raises(ValueError, match="orifice_laminar_coefficient"):
        hl.CompressibleHydraulics(orifice_laminar_coefficient=-0.2)


def _sagging_truck():
    """The tri-axle truck with 1.1x the front struts' annulus: the 84 bar charge carries the
    front axle's load only 114.5 mm below design height."""
    v = hl.load_vehicle("tri-axle")
    return v, {"strut.front.rod_side_area": 1.1 * v.get("strut.front.rod_side_area")}


def test_a_chamber_that_empties_before_its_stop_is_named_when_built_and_when_the_run_fails(tmp_path):
    v, change = _sagging_truck()
    with pytest.warns(hl.ModelValidityWarning) as caught:
        sag = v.replace(change)
    messages = [str(w.message) for w in caught if "chamber II" in str(w.message)]
    assert len(messages) == 2 and "of FL" in messages[0] and "of FR" in messages[1]
    # Closed form: chamber II holds A_2 head_column + head_dead_volume + half its pipe at design
    # height (the FL.head -> FR.rod pipe, 2 m of 16 mm), so it empties at z = -V0 / A_2.
    a2, c = sag.get("strut.front.head_area"), sag.compressible
    v0 = a2 * c.head_column + c.head_dead_volume + 0.5 * np.pi * 0.008**2 * 2.0
    z_rest = sag.model.equilibrium.deflection[0]
    assert f"empties {(z_rest + v0 / a2) * 1e3:.1f} mm below its static position" in messages[0]
    assert f"the strut rests {-z_rest * 1e3:.1f} mm below design height" in messages[0]
    assert sag.chamber_travel()[0][0] == "compressible.head_column" and v.chamber_travel() == []
    # The run that compresses it that far fails, and the failure says where and why.
    road = hl.excitation.half_sine(0.25, 0.2, 0.1)
    with pytest.raises(hl.SimulationError) as failed:
        hl.simulate(sag, road=road, speed=10.0, t_end=0.5, dt=1e-3, fidelity="compressible")
    text = str(failed.value)
    assert "chamber II of FL holds" in text and f"empty at {-v0 / a2:.4g} m" in text
    assert "compressible.head_column = 0.15 m" in text
    hl.simulate(v, road=road, speed=10.0, t_end=0.5, dt=1e-3, fidelity="compressible")  # the shipped truck runs
    # Read from a file, the warning names the file and the line of the key.
    from hydrolink.vehicle_file import VEHICLE_DIR
    source = (VEHICLE_DIR / "tri-axle.toml").read_text()
    assert 'rod_side_area = "84.2 cm^2"' in source and "[compressible]" not in source
    edited = source.replace('rod_side_area = "84.2 cm^2"', 'rod_side_area = "92.62 cm^2"', 1)
    edited += '\n[compressible]\nhead_column = "150 mm"\n'
    path = tmp_path / "sagging.toml"
    path.write_text(edited)
    line = edited.splitlines().index('head_column = "150 mm"') + 1
    with pytest.warns(hl.ModelValidityWarning) as caught:
        hl.load_vehicle(path)
    assert [str(w.message).split(": chamber II of ")[1][:2] for w in caught] == ["FL", "FR"]
    assert all(f"sagging.toml:{line}: compressible.head_column = 0.15 m: chamber II" in str(w.message) for w in caught)
