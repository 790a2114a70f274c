"""Chapter 5: dampers in configs, damper characteristics, random roads, ride metrics."""

import numpy as np
import pytest
from scipy import integrate, signal
from scipy.special import k1

import hydrolink as hl
from hydrolink.thesis import chapter5
from hydrolink.analysis import metrics, roads


# -- dampers ------------------------------------------------------------------------------------

def test_damper_choice_in_the_config():
    cfg = hl.preset("IC-3")
    assert cfg.damper == "fixed"
    ms = cfg.replace(damper="multistage")
    assert ms.damper == hl.MultiStageDamper()
    pair = cfg.replace(damper=("fixed", hl.MultiStageDamper(tuning=1.3)))
    assert pair.side("damper")[1].tuning == 1.3
    with pytest.raises(ValueError, match="damper"):
        cfg.replace(damper="semi-active")
    with pytest.raises(ValueError, match=r"damper\[left\].open_area"):
        cfg.replace(damper=hl.MultiStageDamper(open_area=1e-4))
    with pytest.raises(ValueError, match="damper.tuning"):
        hl.MultiStageDamper(tuning=float("nan"))


def test_multistage_result_reports_stages_and_stage_one_equals_the_fixed_orifice():
    cfgs = chapter5.configs()
    small = hl.excitation.half_sine(0.002, 0.5, 0.1, "out-of-phase")  # slow and small: stage I only
    a = hl.simulate(cfgs["fixed"], road=small, t_end=2.0, dt=0.01)
    b = hl.simulate(cfgs["multistage"], road=small, t_end=2.0, dt=0.01)
    assert set(np.unique(b.damper_stage)) == {1}
    np.testing.assert_allclose(a.q, b.q, rtol=1e-6, atol=1e-10)
    big = hl.simulate(cfgs["multistage"], road=hl.excitation.rounded_step(), t_end=2.0, dt=0.002)
    assert set(np.unique(big.damper_stage)) == {1, 2, 3}


def test_characteristics_match_the_notes_presets():
    c = hl.damper_characteristic(chapter5.configs()["multistage"], np.linspace(0, 0.5, 501))
    v_crack = c.velocity[np.argmax(c.stage >= 2)]
    v_open = c.velocity[np.argmax(c.stage >= 3)]
    assert v_crack == pytest.approx(0.09, abs=0.002)  # NOTES.md: p_01 at 0.09 m/s, p_02 at 0.28 m/s
    assert v_open == pytest.approx(0.28, abs=0.002)
    stage2 = c.stage == 2
    assert c.pressure[stage2].min() >= 150e3 - 1 and c.pressure[stage2].max() <= 156e3 + 1
    # alpha peaks at the crack (Fig 5.2) and falls through stage II
    assert abs(c.velocity[np.argmax(c.alpha)] - v_crack) < 0.005
    assert np.all(np.diff(c.alpha[stage2]) < 0)


# -- roads -----------------------------------------------------------------------------------------

@pytest.mark.parametrize("road", ["asphalt", "paved", "dirt"])
def test_eq_5_8_equals_eq_5_7_and_the_filter_reproduces_it(road):
    w = np.linspace(0.01, 500, 5001)
    b1, b2, b3, b4, b5, b6 = roads.coefficients(road, 20.0)
    s8 = (b1 * w**4 + b2 * w**2 + b3) / (w**6 + b4 * w**4 + b5 * w**2 + b6)
    np.testing.assert_allclose(s8, roads.psd(road, 20.0, w), rtol=1e-12)
    flt = roads.shaping_filter(road, 20.0)
    np.testing.assert_allclose(roads.filter_psd(flt, w), roads.psd(road, 20.0, w), rtol=1e-12)
    assert np.all(np.roots(flt.den).real < 0) and np.all(np.roots(flt.num).real < 0)  # stable, minimum phase
    # two-sided: the integral over all omega is sigma_1^2 + sigma_2^2
    total = 2 * integrate.quad(lambda x: roads.psd(road, 20.0, x), 0, np.inf, limit=400)[0]
    assert total == pytest.approx(roads.variance(road), rel=1e-6)


@pytest.mark.parametrize("road", ["asphalt", "dirt"])
def test_generated_profile_has_the_road_psd_and_variance(road):
    t, x = roads.profile(road, 20.0, duration=8000.0, dt=1 / 128, seed=3)
    assert x.var() == pytest.approx(roads.variance(road), rel=0.05)
    f, g = signal.welch(x, fs=128, nperseg=8192)
    edges = 0.2 * 2 ** (np.arange(0, 21) / 3)  # third-octave bands 0.2-20 Hz
    for lo, hi in zip(edges[:-1], edges[1:]):
        sel = (f >= lo) & (f < hi)
        target = (4 * np.pi * roads.psd(road, 20.0, 2 * np.pi * f[sel])).mean()
        assert g[sel].mean() == pytest.approx(target, rel=0.15), (lo, hi)


def test_profiles_are_seeded_and_usable_as_road_input():
    t, a = roads.profile("asphalt", 20.0, duration=5.0, dt=1e-3, seed=7)
    _, b = roads.profile("asphalt", 20.0, duration=5.0, dt=1e-3, seed=7)
    _, c = roads.profile("asphalt", 20.0, duration=5.0, dt=1e-3, seed=8)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    assert t.shape == (5001,) and t[-1] == pytest.approx(5.0)
    res = hl.simulate(hl.preset("IC-3"), road=hl.excitation.sampled_road(t, a, a), t_end=5.0, dt=1e-2)
    assert np.isfinite(res.q).all() and np.abs(res.bounce).max() > 0


@pytest.mark.parametrize("cls", ["A", "C", "E"])
def test_iso_8608_class_rms(cls):
    # RMS over 0.1-2 cycles/m against the class' Gd(n0) (n/n0)^-2 integrated over that band.
    v = 20.0
    t, x = roads.profile(cls, v, duration=4000.0, dt=1 / 128, seed=5)
    f, g = signal.welch(x, fs=128, nperseg=8192)
    sel = (f >= 0.1 * v) & (f <= 2.0 * v)
    measured = np.sqrt(np.trapezoid(g[sel], f[sel]))
    n0, gd = roads.ISO_N0, roads.ISO_8608[cls]
    expected = np.sqrt(gd * n0**2 * (1 / 0.1 - 1 / 2.0))
    assert measured == pytest.approx(expected, rel=0.05)


def test_isotropic_coherence_from_its_definition():
    # gamma = C / S1 with S2(k) ~ (kappa^2 + eta^2)^-3/2 (track PSD ~ kappa^-2): numerically.
    kappa, b = 0.7, 2.06
    s1 = integrate.quad(lambda e: (kappa**2 + e**2) ** -1.5, -np.inf, np.inf)[0]
    c = integrate.quad(lambda e: (kappa**2 + e**2) ** -1.5, 0, np.inf, weight="cos", wvar=b)[0] * 2
    g = roads.track_coherence("A", 1.0, kappa, b)
    assert g == pytest.approx(c / s1, rel=1e-6)
    assert g == pytest.approx(kappa * b * k1(kappa * b), rel=1e-12)


def test_correlated_tracks_excite_roll_identical_ones_do_not():
    t, l, r = roads.two_track_profile("paved", 20.0, duration=20.0, dt=2e-3, seed=2, tracks="correlated")
    assert 0.3 < np.corrcoef(l, r)[0, 1] < 0.999
    t, l2, r2 = roads.two_track_profile("paved", 20.0, duration=20.0, dt=2e-3, seed=2, tracks="identical")
    np.testing.assert_array_equal(l2, r2)
    with pytest.raises(ValueError, match="tracks"):
        roads.two_track_profile("paved", tracks="three")


def test_bad_road_arguments():
    with pytest.raises(ValueError, match="road"):
        roads.psd("gravel", 20.0, [1.0])
    with pytest.raises(ValueError, match="speed"):
        roads.profile("asphalt", speed=-5.0)
    with pytest.raises(ValueError, match="duration"):
        roads.profile("asphalt", duration=float("nan"))


# -- metrics ------------------------------------------------------------------------------------

# ISO 2631-1 Table 3 (weighting factors, rounded to 3 digits) and ISO 8041's values at 100 rad/s.
TABULATED = {"Wk": {0.5: 0.418, 1.0: 0.482, 2.0: 0.531, 8.0: 1.036, 16.0: 0.768},
             "Wd": {1.0: 1.011, 2.0: 0.890, 4.0: 0.512, 8.0: 0.253, 16.0: 0.125},
             "We": {100 / (2 * np.pi): 0.06287}}


@pytest.mark.parametrize("name", sorted(TABULATED))
def test_weightings_against_the_standard(name):
    for f, w in TABULATED[name].items():
        assert metrics.weighting_response(f, name) == pytest.approx(w, abs=0.0015), f
    assert metrics.weighting_response(100 / (2 * np.pi), "Wd") == pytest.approx(0.1261, abs=5e-5)


def test_weighted_rms_of_a_sine_is_the_weighting_times_its_rms():
    fs, f = 1000.0, 5.0
    t = np.arange(0, 60, 1 / fs)
    a = 2.0 * np.sin(2 * np.pi * f * t)
    got = metrics.weighted_rms(a[5000:], fs)  # after the filter's start-up
    assert got == pytest.approx(2.0 / np.sqrt(2) * metrics.weighting_response(f, "Wk"), rel=0.01)
    assert metrics.rms(a) == pytest.approx(np.sqrt(2), rel=1e-3)
    assert metrics.vdv(a, fs, None) == pytest.approx((np.sum(a**4) / fs) ** 0.25)
    assert metrics.crest_factor(a, fs, None) == pytest.approx(np.sqrt(2), rel=1e-3)
    with pytest.raises(ValueError, match="weighting"):
        metrics.weighted_rms(a, fs, "Wz")
    with pytest.raises(ValueError, match="NaN"):
        metrics.weighted_rms(np.array([0.0, np.nan, 1.0]), fs)


def test_ride_metrics_rank_the_multistage_damper_softer():
    (t, l, r), runs = chapter5.random_road("asphalt", 20.0, duration=20.0, seed=1, presets=("IC-3",), dt=2e-3)
    table = chapter5.ride_table(runs)
    fixed, ms = table["IC-3 fixed"], table["IC-3 multistage"]
    assert ms["weighted_rms_vertical"] < fixed["weighted_rms_vertical"]  # Sec 5.5.2: multi-stage rides better
    assert ms["rms_working_space"] > fixed["rms_working_space"]  # ... and uses more working space
    for row in table.values():
        assert all(np.isfinite(v) for v in row.values())


# -- one road generator --------------------------------------------------------------------------

def test_one_road_for_one_seed_in_the_scenario_the_readme_and_both_generators():
    import importlib.util
    import re

    from conftest import ROOT

    # the README's recipe, as written there
    readme = (ROOT / "README.md").read_text()
    line = re.search(r"^t, x = (roads\.profile\(.*\))", readme, re.M).group(1)
    t, x = eval(line, {"roads": roads})
    # the scenario's road with its default arguments
    spec = importlib.util.spec_from_file_location("random_road", ROOT / "scenarios" / "random_road.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    a = mod.parser().parse_args([])
    (ts, left, right), runs = chapter5.random_road(a.road, a.speed, a.duration, a.seed, presets=(), tracks=a.tracks)
    assert runs == {} and (a.road, a.speed, a.duration, a.seed) == ("asphalt", 20.0, 60.0, 1)
    np.testing.assert_array_equal(ts, t)
    np.testing.assert_array_equal(left, x)
    np.testing.assert_array_equal(right, x)
    # the correlated pair keeps the same left track; the right one differs but correlates
    _, cl, cr = roads.two_track_profile("asphalt", 20.0, 60.0, 1e-3, seed=1, tracks="correlated")
    np.testing.assert_array_equal(cl, x)
    assert 0.1 < np.corrcoef(cl, cr)[0, 1] < 0.999
    _, other = roads.profile("asphalt", 20.0, 60.0, 1e-3, seed=2)
    assert not np.array_equal(other, x)
