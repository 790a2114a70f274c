"""The Python API surface: names, shapes, immutability, errors."""

import threading
import time

import numpy as np
import pytest

import hydrolink as hl


def test_presets_and_replace():
    assert hl.PRESETS == ("unconnected", "anti-roll-bar", "IC-1", "IC-2", "IC-3")
    cfg = hl.preset("IC-3")
    assert cfg.hydraulic_layout == "roll"
    assert hl.preset("anti-roll-bar").anti_roll_stiffness == pytest.approx(264.6e3)
    cfg2 = cfg.replace(orifice_area=2e-4)
    assert cfg2.orifice_area == 2e-4 and cfg.orifice_area == 3e-4
    with pytest.raises(Exception):
        cfg.orifice_area = 1.0  # frozen
    with pytest.raises(ValueError, match="unknown config field"):
        cfg.replace(orifice=1.0)
    with pytest.raises(ValueError, match="expected one of"):
        hl.preset("IC-9")


def test_per_side_fields_and_asymmetric_equilibrium():
    cfg = hl.preset("IC-3").replace(strut_half_track=(0.6, 0.8), head_area=(0.0250, 0.0245))
    assert cfg.side("strut_half_track") == (0.6, 0.8)
    eq = hl.static_equilibrium(cfg)
    assert eq.load[0] > eq.load[1]  # the c.g. is nearer the left strut
    # At rest each circuit has one pressure: chamber I_l sits in the right circuit.
    assert eq.p1[0] == pytest.approx(eq.p3[1], rel=1e-12)
    assert eq.p2[0] == pytest.approx(eq.p3[0], rel=1e-12)
    assert eq.deflection[0] != pytest.approx(eq.deflection[1])
    res = hl.simulate(cfg, t_end=1.0, dt=0.01)
    assert np.abs(res.q).max() < 1e-12  # the asymmetric vehicle also rests at its equilibrium


@pytest.mark.parametrize("field,value,fragment", [
    ("sprung_mass", -1.0, "sprung_mass: expected > 0, got -1"),
    ("unsprung_inertia", 0.0, "unsprung_inertia: expected > 0"),
    ("head_area", float("nan"), "head_area: expected a finite number"),
    ("gas_volume", float("inf"), "gas_volume: expected a finite number"),
    ("rod_side_area", 0.03, "rod_side_area[left]: expected < head_area[left]"),
    ("static_pressure", 101300.0, "static_pressure[left]: expected > atmospheric_pressure"),
    ("static_pressure", 5e4, "static_pressure[left]: expected > atmospheric_pressure"),
    ("orifice_area", (3e-4, -1e-4), "orifice_area[right]: expected > 0"),
    ("pipe_diameter", 0.0, "pipe_diameter: expected > 0"),
    ("struts_per_side", 0, "struts_per_side"),
    ("polytropic_index", 3.0, "polytropic_index"),
    ("density", "oil", "density: expected a number"),
    ("layout", "diagonal", "layout: expected one of"),
])
def test_bad_parameters_raise_value_error_naming_the_field(field, value, fragment):
    with pytest.raises(ValueError) as e:
        hl.preset("IC-3").replace(**{field: value})
    assert fragment in str(e.value)


def test_interconnected_layout_needs_a_rod_side_area():
    with pytest.raises(ValueError, match="rod_side_area.*layout 'roll'"):
        hl.preset("unconnected").replace(layout="roll")


def test_one_name_per_layout_on_both_vehicles():
    assert hl.LAYOUTS == ("auto", "unconnected", "roll")
    assert set(hl.LAYOUTS) - {"auto"} <= set(hl.FULL_LAYOUTS) == {"unconnected", "roll", "pitch", "x"}
    ic = hl.preset("IC-3")
    assert ic.hydraulic_layout == "roll" and hl.FullVehicle.from_roll_plane(ic).hydraulic_layout == "roll"
    assert hl.FullVehicle.from_roll_plane(hl.preset("unconnected")).hydraulic_layout == "unconnected"
    with pytest.raises(ValueError, match="layout: expected one of 'auto', 'unconnected', 'roll', got 'x'"):
        ic.replace(layout="x")  # the full vehicle's layout, not a roll-plane one


def test_simulate_outputs():
    cfg = hl.preset("IC-3")
    road = hl.excitation.half_sine(height=0.05, duration=0.2, start=0.1, wheels="out-of-phase")
    t = np.linspace(0, 2, 501)
    lat = hl.excitation.sampled_acceleration(t, 0.5 * np.sin(2 * np.pi * 0.3 * t))
    with pytest.warns(hl.ModelValidityWarning, match="tyre_lift_off"):  # the thesis' bump lifts the wheels
        res = hl.simulate(cfg, road=road, lateral=lat, t_end=2.0, dt=4e-3, rtol=1e-8, atol=1e-10, outputs="all")
    n = 501
    assert res.t.shape == (n,)
    for name in ("q", "qd", "qdd"):
        assert getattr(res, name).shape == (n, 4)
    for name in ("z", "zd", "p1", "p2", "p3", "strut_force", "tyre_force", "damper_stage", "road"):
        assert getattr(res, name).shape == (n, 2)
    assert res.damper_stage.dtype.kind == "i" and set(np.unique(res.damper_stage)) == {1}
    np.testing.assert_array_equal(res.roll, res.q[:, 1])
    np.testing.assert_array_equal(res.axle_bounce, res.q[:, 2])
    assert res.road[:, 0].max() == pytest.approx(0.05, rel=1e-3) and res.road[:, 1].min() == pytest.approx(-0.05, rel=1e-3)
    # qd is the derivative of q: compare with a central difference of the output
    dq = np.gradient(res.q[:, 1], res.t)
    assert np.abs(dq[5:-5] - res.qd[5:-5, 1]).max() < 2e-3 * np.abs(res.qd[:, 1]).max()
    for k in ("steps", "rhs_evals", "jac_evals", "wall_time"):
        assert k in res.stats
    assert res.stats["steps"] > 0 and res.stats["restarts"] >= 2  # stopped and restarted at the bump's kinks
    assert not res.q.flags.writeable


def test_sampled_road_reproduces_the_half_sine():
    cfg = hl.preset("IC-1")
    bump = hl.excitation.half_sine(0.03, 0.25, 0.2, "right")
    ts = np.linspace(0, 2.0, 4001)  # the whole run: a shorter record would hold its end (input_coverage)
    right = np.array([bump(t)[0][1] for t in ts])
    sampled = hl.excitation.sampled_road(ts, np.zeros_like(ts), right)
    a = hl.simulate(cfg, road=bump, t_end=2.0, dt=0.01)
    b = hl.simulate(cfg, road=sampled, t_end=2.0, dt=0.01)
    assert np.abs(a.q - b.q).max() < 2e-3 * np.abs(a.q).max()


def test_steady_lateral_acceleration_matches_the_linear_static_roll():
    # A small constant a_y: at rest again, K q = B a (the gravity term included in K).
    # A slow cosine ramp excites almost no oscillation (the lightly damped roll mode would
    # otherwise ring for a long time at this amplitude).
    cfg = hl.preset("IC-2")
    t = np.linspace(0.0, 20.0, 401)
    ay = 0.05 * np.where(t < 10.0, 0.5 * (1 - np.cos(np.pi * t / 10.0)), 1.0)
    res = hl.simulate(cfg, lateral=hl.excitation.sampled_acceleration(t, ay), t_end=20.0, dt=0.5)
    lin = cfg.model.linearize(True)
    q = np.linalg.solve(np.asarray(lin.stiffness), np.asarray(lin.lateral) * 0.05)
    assert res.roll[-1] == pytest.approx(q[1], rel=5e-3)
    assert res.axle_roll[-1] == pytest.approx(q[3], rel=5e-3)
    assert abs(res.bounce[-1]) < 0.01 * 0.7 * abs(q[1])  # heave is second order in roll


def test_adams_bdf_and_jacobians_agree():
    cfg = hl.preset("IC-3")
    road = hl.excitation.half_sine(0.05, 0.2, 0.1, "left")
    with hl.validity.collecting():  # the 0.05 m bump lifts a wheel in each: the same findings, compared below
        runs = [hl.simulate(cfg, road=road, t_end=2.0, dt=0.01, rtol=1e-9, atol=1e-12, method=m, jacobian=j)
                for m, j in (("adams", "analytic"), ("bdf", "analytic"), ("bdf", "finite-difference"))]
    assert all([f.condition for f in r.warnings] == ["tyre_lift_off"] for r in runs)
    scale = np.abs(runs[0].q).max()
    for r in runs[1:]:
        assert np.abs(r.q - runs[0].q).max() < 1e-6 * scale


@pytest.mark.parametrize("method", ["dopri5", "tsit5"])
def test_explicit_method_agrees_with_cvode_and_says_so(method):
    cfg = hl.preset("IC-3")
    road = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")
    with hl.validity.collecting():  # the thesis' bump lifts the wheels (test_validity); the methods are compared here
        ref = hl.simulate(cfg, road=road, t_end=2.0, dt=0.01, rtol=1e-11, atol=1e-13, method="bdf")
        rk = hl.simulate(cfg, road=road, t_end=2.0, dt=0.01, rtol=1e-9, atol=1e-12, method=method)
    assert np.abs(rk.q - ref.q).max() < 1e-6 * np.abs(ref.q).max()
    assert rk.stats["method"] == method and rk.stats["restarts"] == 2  # the bump's two kinks
    assert rk.stats["steps"] > 0 and rk.stats["rhs_evals"] >= 6 * rk.stats["steps"]
    assert rk.stats["jac_evals"] == 0 and rk.stats["linear_setups"] == 0


@pytest.mark.parametrize("method", ["rk4", "DOPRI5", "", 5, ["dopri5"]])
def test_bad_method_names_method(method):
    with pytest.raises(ValueError, match="method: expected one of 'bdf', 'adams', 'dopri5'"):
        hl.simulate(hl.preset("IC-3"), t_end=0.1, method=method)
    with pytest.raises(ValueError, match="method: expected one of"):
        hl.transmissibility(hl.preset("IC-3"), [1.0], method=method, progress=False)
    with pytest.raises(ValueError, match=r"^jobs\[0\]: method: expected one of"):  # before any job runs
        hl.run_batch([dict(config=hl.preset("IC-3"), t_end=0.1, method=method)], progress=False)


@pytest.mark.parametrize("method", ["dopri5", "tsit5"])
def test_an_explicit_method_is_refused_for_the_stiff_compressible_fidelity(method):
    with pytest.raises(ValueError, match="method: expected 'bdf', 'rodas5p', 'arkode_dirk' or 'adams' for the compressible fidelity"):
        hl.simulate(hl.preset("IC-3"), t_end=0.1, method=method, fidelity="compressible")
    with pytest.raises(ValueError, match="method: expected 'bdf', 'rodas5p', 'arkode_dirk' or 'adams'"):
        hl.transmissibility(hl.preset("IC-3"), [1.0], method=method, fidelity="compressible", progress=False)


def test_dopri5_runs_sweeps_and_batches():
    cfg = hl.preset("IC-3")
    f = [0.8, 5.0]
    a = hl.transmissibility(cfg, f, "roll", progress=False)
    b = hl.transmissibility(cfg, f, "roll", method="dopri5", progress=False)
    assert np.allclose(a.sprung, b.sprung, rtol=2e-3) and np.allclose(a.unsprung, b.unsprung, rtol=2e-3)
    road = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")
    (r,) = hl.run_batch([dict(config=cfg, road=road, t_end=1.0, method="dopri5")], progress=False)
    assert r.stats["method"] == "dopri5" and r.complete
    with pytest.raises(hl.SimulationError) as e:
        hl.simulate(cfg, road=road, t_end=1.0, max_steps=3, method="dopri5")
    assert e.value.flag == "RK_TOO_MUCH_WORK" and len(e.value.state) == 8 and 0 <= e.value.t < 1.0


@pytest.mark.parametrize("kwargs,fragment", [
    (dict(t_end=-1.0), "t_end"),
    (dict(dt=0.0), "dt"),
    (dict(t=[0.0, 0.2, 0.1]), "t[2]"),
    (dict(t=[0.0, float("nan")]), "t[1]"),
    (dict(rtol=-1e-6), "rtol"),
    (dict(atol=float("nan")), "atol"),
    (dict(method="rk4"), "method"),
    (dict(jacobian="magic"), "jacobian"),
    (dict(q0=[0.0, 0.0]), "q0"),
])
def test_bad_run_arguments(kwargs, fragment):
    with pytest.raises(ValueError) as e:
        hl.simulate(hl.preset("IC-3"), **kwargs)
    assert fragment in str(e.value)


def test_bad_excitations():
    with pytest.raises(ValueError, match="wheels"):
        hl.excitation.half_sine(wheels="front")
    with pytest.raises(ValueError, match="duration"):
        hl.excitation.half_sine(duration=0.0)
    with pytest.raises(ValueError, match=r"t\[2\]"):
        hl.excitation.sampled_road([0, 1, 1], [0, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match=r"ay\[1\]"):
        hl.excitation.sampled_acceleration([0, 1, 2], [0, np.nan, 0])
    with pytest.raises(ValueError, match="road"):
        hl.simulate(hl.preset("IC-3"), road=np.zeros(3))


def test_simulation_error_carries_time_flag_and_state():
    with pytest.raises(hl.SimulationError) as e:
        hl.simulate(hl.preset("IC-3"), road=hl.excitation.half_sine(0.05, 0.2, 0.0, "both"), t_end=1.0, max_steps=3,
                    method="adams")
    err = e.value
    assert isinstance(err, RuntimeError)
    assert err.flag == "CV_TOO_MUCH_WORK"
    assert 0.0 <= err.t < 1.0 and f"{err.t:.3g}"[:3] in str(err)
    assert len(err.state) == 8 and np.all(np.isfinite(err.state))
    with pytest.raises(hl.SimulationError, match="gas volume of the left strut"):
        hl.simulate(hl.preset("unconnected"), q0=[-0.3, 0, 0, 0])


def test_runs_release_the_gil():
    # Two runs in two threads while this thread keeps ticking. A run that held the GIL would
    # stop this thread for its whole length (the C++ core never hands the GIL back), so the
    # longest pause between two ticks would be about the runs' wall time; with the GIL
    # released it is a scheduling pause. (A merely counting test, ticks > 1000, also passed
    # with the GIL held: the ticks before and after the runs sufficed.)
    cfg = hl.preset("IC-3")
    road = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")
    out = {}

    def run(k):
        with hl.validity.collecting():  # per thread (a context variable): the bump lifts the wheels
            out[k] = hl.simulate(cfg, road=road, t_end=3600.0, dt=0.05, rtol=1e-10, atol=1e-12, method="adams")  # adams: long enough

    threads = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    start = last = time.perf_counter()
    for th in threads:
        th.start()
    longest = 0.0
    while any(th.is_alive() for th in threads):
        now = time.perf_counter()
        longest, last = max(longest, now - last), now
    wall = time.perf_counter() - start
    for th in threads:
        th.join()
    np.testing.assert_array_equal(out[0].q, out[1].q)
    assert wall > 0.5, wall  # long enough for a stall to show beside scheduling pauses
    assert longest < 0.25 * wall, (longest, wall)


UNIT = r"(-|Pa( abs)?|Pa s|m|m\^2|m\^3|m/s\^2|kg|kg m\^2|kg/m\^3|N/m per side|N s/m per side|N/m\^3 per side|N m/rad|s|K)"


@pytest.mark.parametrize("cls", [hl.CompressibleHydraulics, hl.Config, hl.MultiStageDamper, hl.FullVehicle])
def test_help_describes_every_field_with_its_unit(cls):
    import dataclasses
    import pydoc
    import re

    text = pydoc.render_doc(cls, renderer=pydoc.plaintext)
    for f in dataclasses.fields(cls):
        if f.name.startswith("_"):
            continue
        m = re.search(rf"^\s*\|?\s*{f.name} = .*\n\s*\|?\s*(.+)$", text, re.M)
        assert m, f"{cls.__name__}.{f.name} is not in help()"
        assert re.match(UNIT + r"(,| \(|$)", m.group(1)), f"{cls.__name__}.{f.name}: no unit in {m.group(1)!r}"
    if cls is hl.CompressibleHydraulics:
        assert "cpp/include" not in text and "bulk_modulus = 1500000000.0" in text


def test_ride_metrics_keys_are_the_documented_ones():
    res = hl.simulate(hl.preset("IC-3"), road=hl.excitation.harmonic(0.01, 2.0, "left"), t_end=2.0, dt=1e-2)
    m = hl.metrics.ride_metrics(res, skip=0.5)
    assert list(m) == list(hl.metrics.RIDE_METRICS) + [f"flag_{c}" for c in hl.validity.CONDITIONS]
    for key, (unit, meaning) in hl.metrics.RIDE_METRICS.items():
        assert f"{key} [{unit}]" in hl.metrics.ride_metrics.__doc__ and meaning in hl.metrics.ride_metrics.__doc__
        assert np.isfinite(m[key]) and m[key] > 0


def test_a_config_says_what_it_changes_in_its_preset():
    import pickle

    cfg = hl.preset("IC-3").replace(orifice_area=2e-4, name="IC-3 fixed").replace(gravity_roll_moment=False)
    assert cfg.preset_name == "IC-3" and pickle.loads(pickle.dumps(cfg)).preset_name == "IC-3"
    assert cfg.changes() == {"gravity_roll_moment": (False, True), "orifice_area": (2e-4, 3e-4)}
    assert cfg.describe_changes() == ("IC-3 fixed: preset IC-3 with gravity_roll_moment = False (preset: True), "
                                      "orifice_area = 0.0002 m^2 (preset: 0.0003)")
    assert hl.preset("IC-1").describe_changes() == "IC-1: preset IC-1 as it is"
    assert "damper = MultiStageDamper(tuning=1.2) (preset: 'fixed')" in \
        hl.preset("IC-2").replace(damper=hl.MultiStageDamper(tuning=1.2)).describe_changes()
    assert hl.preset("IC-2").changes("IC-3")  # against another preset
    with pytest.raises(ValueError, match="base"):
        hl.Config().changes()  # not made from a preset, no base
