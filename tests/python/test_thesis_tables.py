"""The thesis' published static and modal numbers (Tables 3.3, 4.1-4.3), side by side."""

import numpy as np
import pytest

import hydrolink as hl

# Table 3.3: load [kg], suspension rate [kN/m], effective static deflection [m],
# roll stiffness [kN m/rad], roll stiffness amplification [-].
TABLE_3_3 = {
    "unconnected": (14110, 960, 0.144, 470.4, 1.0),
    "anti-roll-bar": (14110, 960, 0.144, 735, 1.56),
    "IC-1": (14110, 960, 0.144, 735, 1.56),
    "IC-2": (14110, 960, 0.144, 735, 1.56),
    "IC-3": (14110, 610, 0.227, 735, 2.46),
}


@pytest.mark.parametrize("name", hl.PRESETS)
def test_table_3_3_within_one_percent(name):
    sp = hl.static_properties(hl.preset(name))
    ours = (sp.load_capacity_mass, sp.suspension_rate / 1e3, sp.static_deflection, sp.roll_stiffness / 1e3,
            sp.roll_stiffness_amplification)
    for label, thesis, value in zip(("load", "rate", "deflection", "roll stiffness", "amplification"),
                                    TABLE_3_3[name], ours):
        assert value == pytest.approx(thesis, rel=0.01), f"{name} {label}: thesis {thesis}, ours {value:.4g}"


def test_interconnection_amplifies_roll_stiffness_as_eq_3_42():
    for name in ("IC-1", "IC-2", "IC-3"):
        cfg = hl.preset(name)
        beta = cfg.side("head_area")[0] / cfg.side("rod_side_area")[0]
        assert hl.static_properties(cfg).roll_stiffness_amplification == pytest.approx(((beta + 1) / (beta - 1)) ** 2,
                                                                                      rel=1e-9)


def test_anti_roll_bar_from_geometry_eq_2_24():
    # k_g = pi G d^4 l_b / (32 r^2): a 40 mm steel bar, 1 m long, 0.3 m levers.
    k = hl.anti_roll_bar_stiffness(shear_modulus=79.3e9, diameter=0.04, length=1.0, lever=0.3)
    assert k == pytest.approx(np.pi * 79.3e9 * 0.04**4 * 1.0 / (32 * 0.09), rel=1e-12)
    with pytest.raises(ValueError, match="diameter"):
        hl.anti_roll_bar_stiffness(79.3e9, -0.04, 1.0, 0.3)


# Tables 4.1, 4.2: bracketed undamped frequencies [Hz]; Table 4.3: computed (zeta = 0.2).
UNCONNECTED_UNDAMPED = {"bounce_sprung": 1.23, "bounce_unsprung": 7.55, "roll_sprung": 0.76, "roll_unsprung": 7.31}
TABLE_4_3 = {"bounce_sprung": 1.21, "bounce_unsprung": 7.4, "roll_sprung": 0.74, "roll_unsprung": 7.16}


@pytest.mark.parametrize("mode", sorted(UNCONNECTED_UNDAMPED))
def test_unconnected_natural_frequencies_tables_4_1_4_2(mode):
    nf = hl.natural_frequencies(hl.preset("unconnected"))
    assert getattr(nf, mode) == pytest.approx(UNCONNECTED_UNDAMPED[mode], rel=0.01)


@pytest.mark.parametrize("mode", sorted(TABLE_4_3))
def test_table_4_3_computed_row(mode):
    nf = hl.natural_frequencies(hl.preset("unconnected")).damped(0.2)
    assert getattr(nf, mode) == pytest.approx(TABLE_4_3[mode], rel=0.01)


def _two_dof(m1, m2, k, kt):
    m = np.diag([m1, m2])
    kk = np.array([[k, -k], [-k, k + kt]])
    return np.sort(np.sqrt(np.linalg.eigvals(np.linalg.solve(m, kk)).real)) / (2 * np.pi)


@pytest.mark.parametrize("name", hl.PRESETS)
def test_modes_equal_the_two_dof_problems_of_notes_item_6(name):
    # Symmetric designs decouple into a bounce and a roll 2-DOF problem. The thesis prints
    # 0.97 Hz for the 735 kN m/rad suspensions' sprung roll; this computation gives about
    # 0.94 Hz (reading notes item 6) - we report it, we do not tune it.
    cfg = hl.preset(name)
    sp = hl.static_properties(cfg)
    kt = cfg.side("tyre_stiffness")[0]
    lw = cfg.side("tyre_half_track")[0]
    # Pure-bounce rate at equilibrium differs from design height by < 1e-3 for IC-2/IC-3.
    b = _two_dof(cfg.sprung_mass, cfg.unsprung_mass, sp.suspension_rate, 2 * kt)
    r = _two_dof(cfg.sprung_inertia, cfg.unsprung_inertia, sp.roll_stiffness, 2 * kt * lw**2)
    nf = hl.natural_frequencies(cfg)
    assert (nf.bounce_sprung, nf.bounce_unsprung) == pytest.approx(tuple(b), rel=2e-3)
    assert (nf.roll_sprung, nf.roll_unsprung) == pytest.approx(tuple(r), rel=2e-3)


def test_gravity_roll_moment_lowers_the_roll_frequency():
    cfg = hl.preset("unconnected")
    assert hl.natural_frequencies(cfg, gravity_roll_moment=True).roll_sprung < hl.natural_frequencies(cfg).roll_sprung
