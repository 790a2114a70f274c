"""Characteristic curves (Figs 3.5-3.8) against the thesis' closed forms."""

import numpy as np
import pytest

import hydrolink as hl

V = np.linspace(-0.5, 0.5, 11)


def _orifice_gain(cfg):
    a = cfg.side("orifice_area")[0]
    return cfg.density / (2 * cfg.discharge_coefficient**2 * a**2)


def test_unconnected_damping_eq_3_44_same_in_bounce_and_roll():
    cfg = hl.preset("unconnected")
    a2 = cfg.side("head_area")[0]
    expected = _orifice_gain(cfg) * a2**3 * V * np.abs(V)  # eq (3.44) with C_d^2 (reading notes item 7)
    np.testing.assert_allclose(hl.damping_force_curve(cfg, V, "bounce"), expected, rtol=1e-10, atol=1e-6)
    np.testing.assert_allclose(hl.damping_force_curve(cfg, V, "roll"), expected, rtol=1e-10, atol=1e-6)


@pytest.mark.parametrize("name", ["IC-1", "IC-2", "IC-3"])
def test_interconnected_damping_eqs_3_47_3_48(name):
    cfg = hl.preset(name)
    a1, a2 = cfg.side("rod_side_area")[0], cfg.side("head_area")[0]
    beta = a2 / a1
    laminar = 128 * cfg.viscosity * cfg.pipe_length * a1**2 / (np.pi * cfg.pipe_diameter**4)
    g = _orifice_gain(cfg) * a1**3
    bounce = g * (beta - 1) ** 3 * V * np.abs(V) + laminar * V
    roll = g * (beta + 1) ** 3 * V * np.abs(V) + laminar * V
    np.testing.assert_allclose(hl.damping_force_curve(cfg, V, "bounce"), bounce, rtol=1e-10, atol=1e-6)
    np.testing.assert_allclose(hl.damping_force_curve(cfg, V, "roll"), roll, rtol=1e-10, atol=1e-6)
    # Sec 3.7: roll damping exceeds bounce damping; IC-3's small beta makes it > 3x.
    ratio = hl.damping_force_curve(cfg, [0.3], "roll")[0] / hl.damping_force_curve(cfg, [0.3], "bounce")[0]
    assert ratio > (3.0 if name == "IC-3" else 1.5)


@pytest.mark.parametrize("name", hl.PRESETS)
def test_curves_meet_the_static_properties_at_design_height(name):
    cfg = hl.preset(name)
    sp = hl.static_properties(cfg)
    assert hl.suspension_rate_curve(cfg, [0.0])[0] == pytest.approx(sp.suspension_rate, rel=1e-12)
    k, x = hl.roll_stiffness_curve(cfg, [0.0])
    assert k[0] == pytest.approx(sp.roll_stiffness, rel=1e-9)
    assert abs(x[0]) < 1e-12


@pytest.mark.parametrize("name", hl.PRESETS)
def test_gas_springs_harden_in_compression_and_roll_stiffness_falls_with_roll(name):
    # Sec 3.7: progressively hardening rates (Fig 3.5); roll stiffness decreasing with roll (Fig 3.6).
    cfg = hl.preset(name)
    rate = hl.suspension_rate_curve(cfg, np.linspace(-0.03, 0.03, 7))
    assert np.all(np.diff(rate) < 0)  # more compression (z < 0) -> stiffer
    k, _ = hl.roll_stiffness_curve(cfg, np.linspace(0.0, 0.08, 5))
    assert np.all(np.diff(k) < 0)


def test_unconnected_roll_stiffness_eq_3_26_with_heave_from_3_28():
    # Independent check: solve g(x, phi) = 0 (eq 3.28) by bisection and evaluate eq (3.26).
    cfg = hl.preset("unconnected")
    n, p0, v0, a2, l, nu = cfg.polytropic_index, 7e5, 0.00672, 0.0289, 0.7, 4
    phi = 0.06

    def g(x):
        return (v0 + (x - l * phi) * a2) ** -n + (v0 + (x + l * phi) * a2) ** -n - 2 * v0**-n

    lo, hi = -0.05, 0.05
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if g(lo) * g(mid) > 0 else (lo, mid)
    x = 0.5 * (lo + hi)
    vm, vp = v0 + a2 * (x - l * phi), v0 + a2 * (x + l * phi)
    dxdphi = l * (vp ** (n + 1) - vm ** (n + 1)) / (vp ** (n + 1) + vm ** (n + 1))  # eq (3.29)
    k = n * p0 * v0**n * a2**2 * l**2 * nu * ((1 - dxdphi / l) / vm ** (n + 1) + (1 + dxdphi / l) / vp ** (n + 1))
    ours, heave = hl.roll_stiffness_curve(cfg, [phi])
    assert heave[0] == pytest.approx(x, rel=1e-8)
    assert ours[0] == pytest.approx(k, rel=1e-8)
