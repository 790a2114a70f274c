"""Results that say when the model's assumptions break (issue 15, part 3): res.warnings, the one
hl.ModelValidityWarning, the flag_<condition> columns and the figures' marks."""

import math
import warnings

import numpy as np
import pytest

import hydrolink as hl
from hydrolink import validity
from hydrolink.thesis.presets import preset as thesis_preset

OUT_OF_PHASE = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")  # the thesis' study (Figs 4.14, 4.15)


def _conditions(res):
    return [f.condition for f in res.warnings]


def test_a_normal_small_run_has_no_finding_and_no_warning():
    # filterwarnings=error: any warning would fail this test
    res = hl.simulate(hl.preset("IC-3"), road=hl.excitation.half_sine(0.01, 0.2, 0.1, "out-of-phase"), t_end=2.0)
    assert res.warnings == []
    assert not any(hl.metrics.ride_metrics(res)[f"flag_{c}"] for c in validity.CONDITIONS)


def test_a_5_m_half_sine_breaks_the_small_angles_and_says_so_once():
    with pytest.warns(hl.ModelValidityWarning, match="usual range"):  # the input's own hint (plausibility)
        road = hl.excitation.half_sine(5.0, 0.2, 0.1, "left")
    with pytest.warns(hl.ModelValidityWarning) as record:
        res = hl.simulate(hl.preset("IC-3"), road=road, t_end=2.0, outputs="all")
    assert len(record) == 1  # one warning summarising every finding
    assert "large_angle" in str(record[0].message) and "res.warnings" in str(record[0].message)
    f = next(f for f in res.warnings if f.condition == "large_angle")
    big = np.abs(res.q[:, [1, 3]]).max(axis=1) > validity.SMALL_ANGLE_BOUND
    assert f.first_time == res.t[np.flatnonzero(big)[0]] and f.first_time > 0.1
    assert f.extent == pytest.approx(np.abs(res.q[:, [1, 3]]).max()) and f.extent > 1.0 and f.unit == "rad"
    assert f.duration == pytest.approx(sum(b - a for a, b in f.spans)) and 0 < f.duration <= 2.0
    assert "0.1415 rad" in f.message and abs(1 - math.cos(validity.SMALL_ANGLE_BOUND) - 0.01) < 1e-12
    assert "cavitation" in _conditions(res)  # -257 MPa abs as well (the numbers)


def test_the_ic1_out_of_phase_bump_cavitates_in_the_thesis_model_only():
    # the demo's reading (the thesis' linear tyre): -653 kPa abs in IC-1's chamber II
    with pytest.warns(hl.ModelValidityWarning, match="run fidelity='compressible'"):
        res = hl.simulate(thesis_preset("IC-1"), road=OUT_OF_PHASE, t_end=1.0, dt=2e-3, outputs="all")
    (f,) = [f for f in res.warnings if f.condition == "cavitation"]
    assert f.unit == "Pa abs" and f.extent == pytest.approx(min(res.p1.min(), res.p2.min())) and f.extent < -5e5
    assert f.advice == "the thesis model has no cavitation; run fidelity='compressible'"
    lo, hi = f.spans[0]
    inside = (res.t >= lo) & (res.t <= hi)
    assert res.cavitating[inside].any(axis=1).all() and not res.cavitating[res.t < lo].any()
    with pytest.warns(hl.ModelValidityWarning, match="tyre_lift_off"):  # the linear tyre still pulls
        comp = hl.simulate(thesis_preset("IC-1"), road=OUT_OF_PHASE, t_end=0.6, dt=2e-3, fidelity="compressible", outputs="all")
    assert "cavitation" not in _conditions(comp) and comp.cavitating.any()  # it models the vapour instead


def test_warnings_are_silenced_as_usual_and_collected_inside_collecting():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", hl.ModelValidityWarning)
        quiet = hl.simulate(hl.preset("IC-3"), road=OUT_OF_PHASE, t_end=0.6, outputs="all")
    with validity.collecting():
        collected = hl.simulate(hl.preset("IC-3"), road=OUT_OF_PHASE, t_end=0.6)
    assert _conditions(quiet) == _conditions(collected) == ["tyre_lift_off"]
    with pytest.warns(hl.ModelValidityWarning):  # collecting() ends with its block
        hl.simulate(hl.preset("IC-3"), road=OUT_OF_PHASE, t_end=0.6, outputs="all")


def test_a_5_s_road_under_a_60_s_run_and_a_late_road():
    t = np.linspace(0.0, 5.0, 501)
    road = hl.excitation.sampled_road(t, 0.01 * np.sin(2 * np.pi * t), 0.0 * t)
    assert road.time_span == (0.0, 5.0)
    with pytest.warns(hl.ModelValidityWarning, match="the record ends at 5 s"):
        res = hl.simulate(hl.preset("IC-3"), road=road, t_end=60.0, dt=0.01, outputs="all")
    (f,) = res.warnings
    assert (f.condition, f.first_time, f.extent, f.unit, f.spans) == ("input_coverage", 5.0, pytest.approx(55.0), "s",
                                                                      ((5.0, 60.0),))
    late = hl.excitation.sampled_acceleration(t + 20.0, 2.0 + 0.0 * t)
    with pytest.warns(hl.ModelValidityWarning, match="lateral: the record starts at 20 s"):
        res = hl.simulate(hl.preset("IC-3"), lateral=late, t_end=25.0, dt=0.01, outputs="all")
    assert [f.extent for f in res.warnings] == [pytest.approx(20.0)]


def test_a_road_in_milliseconds_and_the_time_span_of_inputs():
    t_ms = np.arange(0.0, 5001.0)  # a 5 s record at 1 ms, its times given in ms
    road = hl.excitation.sampled_road(t_ms, 0.01 * np.sin(2 * np.pi * t_ms / 1000), 0.0 * t_ms)
    with pytest.warns(hl.ModelValidityWarning, match="looks like milliseconds"):
        res = hl.simulate(hl.preset("IC-3"), road=road, t_end=5.0, dt=0.01, outputs="all")
    assert _conditions(res) == ["input_coverage"] and res.warnings[0].extent == 1.0  # the sample spacing [s]
    assert hl.excitation.half_sine().time_span is None and hl.excitation.lane_change().time_span is None
    t = np.linspace(1.0, 4.0, 31)
    both = hl.excitation.sampled_road(t, t * 0, t * 0) + hl.excitation.sampled_road(t - 1.0, t * 0, t * 0) + hl.excitation.harmonic()
    assert both.time_span == (1.0, 3.0)  # where every record has data


def test_turbulent_pipe_flow_beyond_the_laminar_law():
    cfg = hl.preset("IC-3").replace(viscosity=0.005)  # a thin oil: 120 times the Reynolds number
    with pytest.warns(hl.ModelValidityWarning, match="turbulent_pipe"):
        res = hl.simulate(cfg, road=hl.excitation.half_sine(0.02, 0.2, 0.1, "out-of-phase"), t_end=1.0, outputs="all")
    (f,) = [f for f in res.warnings if f.condition == "turbulent_pipe"]
    assert f.extent == pytest.approx(np.abs(res.pipe_reynolds).max()) and f.extent > validity.LAMINAR_REYNOLDS
    assert f.first_time == res.t[np.flatnonzero((np.abs(res.pipe_reynolds) > 2200).any(axis=1))[0]]


def test_a_multistage_damper_beyond_its_characteristic():
    cfg = hl.preset("IC-3").replace(damper="multistage")
    with pytest.warns(hl.ModelValidityWarning, match="damper_range"):
        res = hl.simulate(cfg, road=OUT_OF_PHASE, t_end=1.0, outputs="all")
    (f,) = [f for f in res.warnings if f.condition == "damper_range"]
    limit = (cfg.head_area + cfg.rod_side_area) * validity.DAMPER_VELOCITY_RANGE
    assert f.extent == pytest.approx(np.abs(res.orifice_flow).max()) and f.extent > limit
    # the fixed orifice's law holds at any flow: no finding for it
    assert "damper_range" not in _conditions(hl.simulate(hl.preset("IC-3"), road=hl.excitation.half_sine(
        0.03, 0.2, 0.1, "out-of-phase"), t_end=1.0))


def test_the_full_vehicle_finds_its_own_angles_and_inputs():
    bus = hl.FullVehicle.from_roll_plane(hl.preset("IC-3"), layout="x")
    t = np.linspace(0.0, 1.0, 101)
    with pytest.warns(hl.ModelValidityWarning) as record:
        res = hl.simulate(bus, road=hl.excitation.sampled_road(t, 0.0 * t, 0.0 * t), t_end=2.0, dt=0.01, outputs="all")
    assert len(record) == 1 and _conditions(res) == ["input_coverage"]
    with pytest.warns(hl.ModelValidityWarning, match="usual range"):
        big = hl.excitation.half_sine(5.0, 0.2, 0.1, "both")
    with pytest.warns(hl.ModelValidityWarning, match="body pitch"):
        res = hl.simulate(bus, road=big, speed=5.0, t_end=1.0,
                               on_error="partial", outputs="all")
    assert "large_angle" in _conditions(res)


def test_ride_metrics_and_batch_rows_carry_the_flags():
    # the issue's orifice sweep: the thesis' bump lifts the wheels of some designs
    jobs = [dict(config=hl.preset("IC-3").replace(orifice_area=a), road=OUT_OF_PHASE, t_end=1.0, dt=1e-2)
            for a in (1e-4, 3e-4)] + [dict(config=hl.preset("IC-3"), road=hl.excitation.half_sine(0.01, 0.2, 0.1),
                                           t_end=1.0, dt=1e-2)]
    rows = hl.run_batch(jobs, progress=False, metrics=hl.metrics.ride_metrics)  # a batch emits no warning
    df = hl.batch.table(rows, columns={"orifice_area": [1e-4, 3e-4, 3e-4]})
    flags = [f"flag_{c}" for c in validity.CONDITIONS]
    assert set(flags) <= set(df.columns) and all(df[c].dtype == bool for c in flags)
    assert df["flag_tyre_lift_off"].tolist() == [True, True, False]
    valid = df[~df[flags].any(axis=1)]
    assert len(valid) == 1
    results = hl.run_batch(jobs, progress=False)
    assert [bool(r.warnings) for r in results] == [True, True, False]


def test_the_figure_marks_the_findings_and_the_vapour_pressure():
    from matplotlib.patches import Polygon, Rectangle

    from hydrolink.output import plotting

    with validity.collecting():
        runs = {"IC-1": hl.simulate(thesis_preset("IC-1"), road=OUT_OF_PHASE, t_end=1.0, dt=2e-3)}
    panels = [("roll [rad]", "roll", lambda r: r.roll), ("p2 [kPa abs]", "p2", lambda r: r.p2[:, 0] / 1e3, 1e3)]
    fig = plotting.time_histories(runs, panels, "test")
    starts = sorted(a for f in runs["IC-1"].warnings for a, _ in f.spans)
    assert "cavitation" in _conditions(runs["IC-1"]) and starts
    for ax in fig.axes:
        bands = [p for p in ax.patches if isinstance(p, (Polygon, Rectangle))]
        left = sorted(min(p.get_xy()[:, 0]) if isinstance(p, Polygon) else p.get_x() for p in bands)
        assert left == pytest.approx(starts)  # one band per span of every finding
    vapour = [ln for ln in fig.axes[1].lines if ln.get_linestyle() == "--"]
    assert len(vapour) == 1 and vapour[0].get_ydata()[0] == pytest.approx(2.0)  # 2 kPa abs
    assert not [ln for ln in fig.axes[0].lines if ln.get_linestyle() == "--"]
    assert any(f"cavitation in {hl.DISPLAY_NAMES['IC-1']}" in t.get_text().replace("\n", " ") for t in fig.texts)
    plotting.pyplot.close(fig)


def test_a_tyre_off_the_ground_and_the_thesis_tyre_that_pulls():
    road = hl.excitation.half_sine(0.05, 0.2, 0.1, "both")  # the thesis' in-phase bump lifts the wheels
    with pytest.warns(hl.ModelValidityWarning, match="tyre_lift_off"):
        res = hl.simulate(hl.preset("IC-1"), road=road, t_end=1.0, outputs="all")
    (f,) = [f for f in res.warnings if f.condition == "tyre_lift_off"]
    off = ~res.in_contact.all(axis=1)
    assert f.first_time == res.t[np.flatnonzero(off)[0]] and "off the ground" in f.message and f.unit == "s"
    assert f.extent == pytest.approx(max(b - a for a, b in f.spans)) and 0 < f.extent <= f.duration
    with pytest.warns(hl.ModelValidityWarning, match="pulling the axle down"):
        linear = hl.simulate(hl.preset("IC-1").replace(tyre_lift_off=False), road=road, t_end=1.0, outputs="all")
    (g,) = [g for g in linear.warnings if g.condition == "tyre_lift_off"]
    assert "tyre_lift_off=True" in g.advice
    cfg = hl.preset("IC-1")
    assert linear.tyre_force.min() < -0.5 * (cfg.sprung_mass + cfg.unsprung_mass) * cfg.gravity  # it does pull


def test_a_strut_on_its_end_stop():
    # the 0.3 m obstacle under one wheel: IC-3 reaches its stops (test_contact measures how far)
    with pytest.warns(hl.ModelValidityWarning, match="end_stop"):
        res = hl.simulate(hl.preset("IC-3"), road=hl.excitation.half_sine(0.3, 0.2, 0.1, "left"), t_end=2.0, outputs="all")
    (f,) = [f for f in res.warnings if f.condition == "end_stop"]
    on = (res.stop_force != 0).any(axis=1)
    assert f.first_time == res.t[np.flatnonzero(on)[0]] and f.unit == "N"
    assert f.extent == pytest.approx(np.abs(res.stop_force).max()) and f.extent > 1e3
    assert "bump stop" in f.message and "rebound stop" in f.message
    assert hl.validity.flags(res.warnings)["flag_end_stop"]
