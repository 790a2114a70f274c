"""Tyre lift-off and end stops (issue 15): the tyre only pushes, a wheel off the ground flies
free until it lands, the 0.3 m obstacle hits the bump stop and stays within the stop's
compression, the energy balances over the jump, rest is rest, the thesis' studies stay clear
of the stops, and tyre_lift_off=False is the thesis' linear tyre."""

import numpy as np
import pytest

import hydrolink as hl
from hydrolink.thesis.presets import preset as thesis_preset

OBSTACLE = dict(height=0.3, duration=0.2, start=0.1)  # the 0.3 m obstacle under the left wheel


@pytest.fixture(scope="module")
def jump():
    cfg = hl.preset("IC-3")
    with pytest.warns(hl.ModelValidityWarning, match="tyre_lift_off.*off the ground"):  # and says so
        return cfg, hl.simulate(cfg, road=hl.excitation.half_sine(0.3, 0.2, 0.1, "left"), t_end=3.0, dt=2e-4, outputs="all")


def _linear(cfg, res, damping=True):
    """The left tyre's linear law, eqs (2.3), (2.4), where the road is still (its rate 0);
    ``damping=False``: its spring alone."""
    k, c = cfg.side("tyre_stiffness")[0], cfg.side("tyre_damping")[0]
    lw = cfg.side("tyre_half_track")[0]
    spring = k * (res.road[:, 0] - res.q[:, 2] + lw * res.q[:, 3])
    return spring + c * (-res.qd[:, 2] + lw * res.qd[:, 3]) if damping else spring


def _static(cfg):
    return np.asarray(cfg.model.equilibrium.tyre_load)


def test_lift_off_is_the_default_and_the_thesis_keeps_its_tyre():
    assert hl.preset("IC-3").tyre_lift_off and not thesis_preset("IC-3").tyre_lift_off
    with pytest.raises(ValueError, match="tyre_lift_off"):
        hl.preset("IC-3").replace(tyre_lift_off=1)
    with pytest.raises(ValueError, match="tyre_contact_smoothing"):
        hl.preset("IC-3").replace(tyre_contact_smoothing=-0.1)


def test_the_tyre_only_pushes_and_the_wheel_lands_again(jump):
    cfg, res = jump
    static = _static(cfg)
    total = res.tyre_force + static
    assert np.all(np.isfinite(res.tyre_force)) and total.min() >= 0.0
    off = ~res.in_contact
    assert off[:, 0].any(), "the 0.3 m obstacle lifts the left wheel"
    np.testing.assert_array_equal(total[off], 0.0)      # off the ground: no spring, no damper
    assert np.all(total[res.in_contact] > 0.0)
    assert res.in_contact[-1].all(), "both wheels are back on the ground"
    # Off the ground (past the obstacle: the road level and still) the tyre's spring does not
    # touch, or its linear law, damper included, would pull the axle down: min(F_s, F) <= 0.
    after = off[:, 0] & (res.t > 0.3)
    assert after.any()
    contact = np.minimum(_linear(cfg, res, damping=False), _linear(cfg, res)) + static[0]
    assert contact[after].max() <= 0.0
    # and it lands where its spring first touches, however fast it closes: there are samples
    # where the linear law, its damper closing on the road, would already push (the old law's
    # early contact) while the spring has not touched
    early = after & (_linear(cfg, res) + static[0] > 0.0)
    assert early.any() and (_linear(cfg, res, damping=False)[early] + static[0]).max() <= 0.0


def test_a_wheel_off_the_ground_flies_free(jump):
    """Axle bounce and roll: m_u x_u'' = -(strut forces) + (tyre forces), the tyre's being -static
    (zero total) while the wheel is up; with both wheels up the axle's acceleration is the struts'
    absolute force over its mass minus g."""
    cfg, res = jump
    static = _static(cfg)
    l, lw = np.asarray(cfg.side("strut_half_track")), np.asarray(cfg.side("tyre_half_track"))
    ft = np.where(res.in_contact, res.tyre_force, -static)
    strut = res.strut_force + res.stop_force
    bounce = (-strut.sum(axis=1) + ft.sum(axis=1)) / cfg.unsprung_mass
    roll = (-(strut[:, 1] * l[1] - strut[:, 0] * l[0]) + (ft[:, 1] * lw[1] - ft[:, 0] * lw[0]) +
            cfg.anti_roll_stiffness * (res.q[:, 1] - res.q[:, 3])) / cfg.unsprung_inertia
    off = ~res.in_contact[:, 0]
    np.testing.assert_allclose(res.qdd[off, 2], bounce[off], rtol=1e-9, atol=1e-9 * 9.81)
    np.testing.assert_allclose(res.qdd[off, 3], roll[off], rtol=1e-9, atol=1e-9)


def test_the_obstacle_hits_the_bump_stop_and_stays_within_its_compression(jump):
    """The strut passes its bump travel by the stop's compression d only: where it is deepest
    (d' = 0) the stop carries N_u (k d + k3 d^3), and d stays a fraction of the travel."""
    cfg, res = jump
    assert np.all(np.isfinite(res.stop_force)) and np.all(np.isfinite(res.z))
    travel = np.asarray(cfg.side("bump_travel"))
    into = -res.z - travel  # compression beyond the bump travel
    s = int(np.argmax(into.max(axis=0)))
    i = int(np.argmax(into[:, s]))
    d = into[i, s]
    assert d > 0.0 and res.stop_force[:, s].max() > 0.0, "the 0.3 m obstacle reaches the bump stop"
    k, k3, c = (cfg.side(n)[s] for n in ("stop_stiffness", "stop_cubic_stiffness", "stop_damping"))
    n = cfg.struts_per_side
    elastic = n * (k * d + k3 * d**3)
    assert abs(res.stop_force[i, s] - elastic) <= n * c * abs(res.zd[i, s]) + 1e-6 * elastic
    assert d < 0.5 * travel[s]
    # Away from the stops, no stop force; the rebound stop pulls, the bump stop pushes.
    clear = (-res.z < travel) & (res.z < np.asarray(cfg.side("rebound_travel")))
    assert np.all(res.stop_force[clear] == 0.0)
    assert np.all(res.stop_force[res.z > 0.0] <= 0.0) and np.all(res.stop_force[res.z < 0.0] >= 0.0)


def test_the_thesis_studies_stay_clear_of_the_stops():
    """The largest strut strokes of the thesis' studies (the unconnected bus's lane change,
    IC-3's in-phase bump) stay inside the travel: its numbers do not move."""
    for name, kw in (("unconnected", dict(lateral=hl.excitation.lane_change())),
                     ("IC-3", dict(road=hl.excitation.half_sine(0.05, 0.2, 0.1)))):
        cfg = thesis_preset(name)
        with hl.validity.collecting():  # the thesis' bump cavitates and its tyre pulls: not this test's point
            res = hl.simulate(cfg, t_end=6.0, dt=1e-2, **kw)
        assert np.all(res.stop_force == 0.0)
        assert res.z.max() < 0.9 * min(cfg.side("rebound_travel")) and -res.z.min() < 0.9 * min(cfg.side("bump_travel"))


def test_energy_balances_over_the_jump(jump):
    """Kinetic energy plus the gravity roll moment's potential about equilibrium changes by the
    work of the strut, end-stop and tyre force increments: the model's power balance, to
    0.1 % of the largest kinetic energy (the trapezoid rule on 0.2 ms samples)."""
    cfg, res = jump
    m = np.array([cfg.sprung_mass, cfg.sprung_inertia, cfg.unsprung_mass, cfg.unsprung_inertia])
    kinetic = 0.5 * (res.qd ** 2 * m).sum(axis=1)
    potential = -0.5 * cfg.sprung_mass * cfg.gravity * cfg.roll_centre_height * res.q[:, 1] ** 2
    lw = np.asarray(cfg.side("tyre_half_track"))
    contact_rate = res.qd[:, [2]] + np.outer(res.qd[:, 3], [-lw[0], lw[1]])
    strut = res.strut_force + res.stop_force
    power = (strut * res.zd).sum(axis=1) + (res.tyre_force * contact_rate).sum(axis=1)
    work = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(res.t))])
    energy = kinetic + potential - (kinetic[0] + potential[0])
    assert np.abs(energy - work).max() < 1e-3 * kinetic.max()


def test_rest_is_rest():
    for cfg in (hl.preset("IC-3"), hl.preset("unconnected")):
        res = hl.simulate(cfg, t_end=0.5, dt=0.1)
        assert np.all(res.q == 0.0) and np.all(res.in_contact)


def test_lift_off_false_is_the_linear_tyre_and_lift_off_changes_nothing_in_contact():
    cfg = thesis_preset("IC-3")
    with pytest.warns(hl.ModelValidityWarning, match="pulling the axle down"):
        res = hl.simulate(cfg, road=hl.excitation.half_sine(0.3, 0.2, 0.1, "left"), t_end=1.0, dt=1e-3, outputs="all")
    after = res.t > 0.3  # past the obstacle: the road level and still
    np.testing.assert_allclose(res.tyre_force[after, 0], _linear(cfg, res)[after], rtol=1e-12, atol=1e-6)
    assert res.tyre_force[:, 0].min() < -_static(cfg)[0]            # the thesis' tyre pulls
    assert not res.in_contact[:, 0].all()                           # and the result says when
    # A run that stays on the ground is the same with and without lift-off, bit for bit.
    road = hl.excitation.half_sine(0.01, 0.2, 0.1)
    a, b = hl.simulate(cfg, road=road, t_end=1.0), hl.simulate(cfg.replace(tyre_lift_off=True), road=road, t_end=1.0)
    assert b.in_contact.all()
    np.testing.assert_array_equal(a.q, b.q)


# tsit5 too: it stopped with RK_STEP_TOO_SMALL at the rear axle's kink (t = 0.7 s), where a
# step of one ulp left a proposal too small to restart from (one_step_method.cpp, reinit).
@pytest.mark.parametrize("method", [None, "tsit5", "dopri5"])
def test_the_full_vehicle_lifts_off_too(method):
    bus = hl.FullVehicle.from_roll_plane(hl.preset("IC-3"))
    with pytest.warns(hl.ModelValidityWarning, match="tyre FL.* off the ground"):
        res = hl.simulate(bus, road=hl.excitation.half_sine(0.3, 0.2, 0.1, "left"), speed=10.0, t_end=1.5,
                               method=method, outputs="all")
    static = np.asarray(bus.model.equilibrium.tyre_load)
    assert res.in_contact.shape == (len(res.t), 4) and not res.in_contact[:, 0].all()
    assert (res.tyre_force + static).min() >= 0.0 and np.all(np.isfinite(res.tyre_force))
    with pytest.warns(hl.ModelValidityWarning, match="pulling the axle down"):
        thesis = hl.simulate(hl.FullVehicle.from_roll_plane(thesis_preset("IC-3")),
                                  road=hl.excitation.half_sine(0.3, 0.2, 0.1, "left"), speed=10.0, t_end=1.5, outputs="all")
    assert (thesis.tyre_force + static).min() < 0.0
    assert res.stop_force.shape == (len(res.t), 4) and np.all(np.isfinite(res.stop_force))
    assert res.stop_force[:, 0].max() > 0.0  # FL's bump stop
