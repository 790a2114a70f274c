"""The thesis' incompressible IC-3 roll-plane model written again in plain numpy, from the
equations (2.1)-(2.4), (2.43)-(2.52), for the benchmark only (not part of the package):
what a Python user would write. `make_numba()` compiles the same code with numba."""

from __future__ import annotations

import math

import numpy as np

import hydrolink as hl


def parameters(cfg: "hl.Config", height=0.05, duration=0.2, start=0.1):
    """A flat float64 vector of everything the RHS needs (numba friendly)."""
    a2, a1 = cfg.side("head_area")[0], cfg.side("rod_side_area")[0]
    eq = hl.static_equilibrium(cfg)
    st = cfg.model.static_force
    p = [cfg.sprung_mass, cfg.sprung_inertia, cfg.unsprung_mass, cfg.unsprung_inertia,
         cfg.side("tyre_stiffness")[0], cfg.side("tyre_damping")[0], cfg.side("strut_half_track")[0],
         cfg.side("tyre_half_track")[0], cfg.roll_centre_height, cfg.struts_per_side, cfg.gravity,
         cfg.density, cfg.discharge_coefficient, cfg.polytropic_index, cfg.atmospheric_pressure,
         a2, a1, cfg.side("gas_volume")[0], cfg.side("static_pressure")[0], cfg.side("orifice_area")[0],
         math.pi * cfg.pipe_diameter**4 / (128 * cfg.viscosity * cfg.pipe_length),
         eq.deflection[0], eq.deflection[1], st[0], st[1], height, duration, start]
    return np.array(p, dtype=np.float64)


def rhs(t, y, p, out):
    ms, Is, mu, Iu, kt, ct, l, lw, h2, nu, g = p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9], p[10]
    rho, cd, n, pa, a2, a1, v0, p0, a, K = p[11], p[12], p[13], p[14], p[15], p[16], p[17], p[18], p[19], p[20]
    zl0, zr0, fl0, fr0, hb, db, tb = p[21], p[22], p[23], p[24], p[25], p[26], p[27]
    xs, ths, xu, thu, vxs, vths, vxu, vthu = y[0], y[1], y[2], y[3], y[4], y[5], y[6], y[7]
    zl = zl0 + xs - xu - (ths - thu) * l                     # eq (2.16)
    zr = zr0 + xs - xu + (ths - thu) * l
    vl = vxs - vxu - (vths - vthu) * l                       # eq (2.40)
    vr = vxs - vxu + (vths - vthu) * l
    c = p0 * v0**n
    p3l = c * (v0 + a2 * zl - a1 * zr) ** (-n)               # eqs (2.46), (2.47)
    p3r = c * (v0 + a2 * zr - a1 * zl) ** (-n)
    gain = rho / (2 * cd * cd * a * a)
    ql = a1 * vr - a2 * vl                                   # eq (2.43)
    qr = a1 * vl - a2 * vr
    p2l = p3l + gain * ql * abs(ql)                          # eq (2.44)
    p2r = p3r + gain * qr * abs(qr)
    p1l = p2r + a1 * vl / K                                  # eqs (2.48), (2.49)
    p1r = p2l + a1 * vr / K
    Fl = nu * (p2l * a2 - p1l * a1 - pa * (a2 - a1) - fl0)   # eq (2.51)
    Fr = nu * (p2r * a2 - p1r * a1 - pa * (a2 - a1) - fr0)
    xt = 0.0
    vt = 0.0
    tau = t - tb
    if 0.0 <= tau <= db:                                     # out-of-phase half-sine bump
        w = math.pi / db
        xt = hb * math.sin(w * tau)
        vt = hb * w * math.cos(w * tau)
    Ftl = kt * (xt - (xu - lw * thu)) + ct * (vt - (vxu - lw * vthu))
    Ftr = kt * (-xt - (xu + lw * thu)) + ct * (-vt - (vxu + lw * vthu))
    T = ms * h2 * g * ths                                    # eq (4.3), no lateral input
    out[0], out[1], out[2], out[3] = vxs, vths, vxu, vthu
    out[4] = (Fl + Fr) / ms                                  # eqs (2.30)-(2.33)
    out[5] = (-l * Fl + l * Fr + T) / Is
    out[6] = (Ftl + Ftr - Fl - Fr) / mu
    out[7] = (-lw * Ftl + lw * Ftr + l * Fl - l * Fr) / Iu


def make_numba():
    """(njit rhs, numbalsoda cfunc address) of the same equations."""
    import numba
    from numbalsoda import lsoda_sig

    jrhs = numba.njit(rhs)

    @numba.cfunc(lsoda_sig)
    def crhs(t, u, du, p):
        y = numba.carray(u, (8,))
        out = numba.carray(du, (8,))
        pp = numba.carray(p, (28,))
        jrhs(t, y, pp, out)

    return jrhs, crhs.address
