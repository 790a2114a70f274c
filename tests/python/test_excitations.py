"""The excitation family: amplitudes, rates against differences, continuity, sums."""

import numpy as np
import pytest

import hydrolink as hl
from hydrolink import excitation as ex


def _road(inp, t):
    x, xd = inp(t)
    return np.array(x), np.array(xd)


@pytest.mark.parametrize("make", [
    lambda: ex.half_sine(0.05, 0.2, 0.1, "out-of-phase"),
    lambda: ex.rounded_step(0.05, 30.0, 0.1, "right"),
    lambda: ex.harmonic(0.01, 2.0, "both", 0.1),
])
def test_road_rates_are_the_derivatives(make):
    inp = make()
    for t in np.linspace(0.12, 0.9, 9):
        h = 1e-6
        xp, _ = _road(inp, t + h)
        xm, _ = _road(inp, t - h)
        _, xd = _road(inp, t)
        np.testing.assert_allclose(xd, (xp - xm) / (2 * h), rtol=1e-5, atol=1e-9)


def test_rounded_step_shape():
    inp = ex.rounded_step(height=0.05, rate=30.0, start=0.1, wheels="right")
    assert _road(inp, 0.1)[0].tolist() == [0.0, 0.0]
    assert _road(inp, 0.1 + 1e-7)[1][1] == pytest.approx(0.0, abs=1e-3)  # C^1 at the start
    assert _road(inp, 5.0)[0] == pytest.approx([0.0, 0.05], abs=1e-12)
    x90 = _road(inp, 0.1 + 3.89 / 30.0)[0][1]  # 1 - (1 + g t) e^-gt = 0.9 at g t = 3.89
    assert x90 == pytest.approx(0.045, rel=1e-3)
    assert inp.kinks() == [0.1]


def test_lateral_inputs():
    turn = ex.rounded_step_acceleration()  # thesis: 2.5 m/s^2
    assert turn(100.0) == pytest.approx(2.5)
    assert turn(0.0) == 0.0
    lane = ex.lane_change()  # 0.3 g at 0.3 Hz, one cycle
    t = np.linspace(0, 5, 5001)
    a = np.array([lane(x) for x in t])
    assert a.max() == pytest.approx(0.3 * 9.81, rel=1e-4) and a.min() == pytest.approx(-0.3 * 9.81, rel=1e-4)
    assert lane(1 / 0.3 + 0.01) == 0.0
    assert lane.kinks() == pytest.approx([0.0, 1 / 0.3])


def test_sums_with_plus_and_functions():
    a = ex.half_sine(0.05, 0.2, 0.1, "left")
    b = ex.harmonic(0.01, 1.0, "right", 0.0)
    s = a + b
    for t in (0.05, 0.2, 0.7):
        np.testing.assert_allclose(_road(s, t)[0], _road(a, t)[0] + _road(b, t)[0], atol=1e-15)
    assert sorted(ex.road_sum(a, b).kinks()) == sorted(a.kinks() + b.kinks())
    lat = ex.lane_change() + ex.rounded_step_acceleration(amplitude=1.0)
    assert lat(100.0) == pytest.approx(1.0)
    # road and manoeuvre at once
    with pytest.warns(hl.ModelValidityWarning, match="tyre_lift_off"):  # a 0.05 m bump under one wheel
        res = hl.simulate(hl.preset("IC-3"), road=s, lateral=lat, t_end=1.0, dt=0.01, outputs="all")
    assert np.isfinite(res.q).all() and np.abs(res.roll).max() > 0


@pytest.mark.parametrize("call,fragment", [
    (lambda: ex.rounded_step(rate=0.0), "rate"),
    (lambda: ex.harmonic(frequency=-1.0), "frequency"),
    (lambda: ex.lane_change(cycles=0.0), "cycles"),
    (lambda: ex.rounded_step_acceleration(amplitude=float("nan")), "amplitude"),
    (lambda: ex.harmonic(wheels="all"), "wheels"),
    (lambda: ex.road_sum(ex.half_sine(), 3.0), "parts[1]"),
])
def test_bad_excitation_parameters(call, fragment):
    with pytest.raises(ValueError, match=fragment.replace("[", r"\[").replace("]", r"\]")):
        call()


def test_one_acceleration_input_for_lateral_and_longitudinal():
    # The same builder makes the steady turn (lateral) and the braking (longitudinal): braking
    # pitches the nose down, turning rolls the body, and neither input does the other's work.
    bus = hl.FullVehicle.from_roll_plane(hl.preset("IC-3"), layout="roll")
    brake = ex.rounded_step_acceleration(-0.3 * hl.G, 4.0, 0.5)
    assert isinstance(brake, ex.AccelerationInput)
    braking = hl.simulate(bus, longitudinal=brake, t_end=4.0, dt=1e-2)
    turning = hl.simulate(bus, lateral=ex.rounded_step_acceleration(2.5, 4.0, 0.5), t_end=4.0, dt=1e-2)
    assert braking.pitch[-1] < -1e-3 and abs(braking.roll).max() < 1e-9
    assert turning.roll[-1] > 1e-3 and abs(turning.pitch).max() < 1e-9
    np.testing.assert_allclose(braking.longitudinal[-1], -0.3 * hl.G, rtol=1e-3)


@pytest.mark.parametrize("build,name", [
    (lambda v: ex.sampled_road([0.0, 0.201], [0.0, 0.0], [0.0, v]), "right"),
    (lambda v: ex.sampled_road([0.0, 0.201], [v, -v], [0.0, 0.0]), "left"),
    (lambda v: ex.sampled_acceleration([0.0, 0.201], [0.0, v]), "a"),
])
@pytest.mark.filterwarnings("ignore::hydrolink.ModelValidityWarning")  # 1e300 m/s^2 is unusual, on purpose
def test_samples_whose_slope_overflows_are_refused(build, name):
    # found by the fuzz: 1.8e308 m over 0.2 s made the interpolant NaN inside the record
    with pytest.raises(ValueError, match=f"^{name}: samples 0 and 1"):
        build(1.7976931348623157e308)
    assert np.isfinite(np.asarray(_road(build(1e300), 0.2) if name != "a" else build(1e300)(0.2))).all()


@pytest.mark.filterwarnings("ignore::hydrolink.ModelValidityWarning")  # 1e300 m is unusual, on purpose
def test_a_harmonic_road_whose_rate_overflows_is_refused():
    # Found by the sanitizer run's fuzz: a finite amplitude whose rate 2 pi f A is inf gave an
    # infinite tyre force from a finite road.
    with pytest.raises(ValueError, match=r"amplitude: expected \|amplitude\| 2 pi frequency finite"):
        hl.excitation.harmonic(1.7976931348623157e308, 1.0)
    hl.excitation.harmonic(1e300, 1.0)  # its rate is still a number
