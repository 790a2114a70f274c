"""hydrolink's compressible IC-3 roll-plane model (``fidelity="compressible"``, default
``hl.CompressibleHydraulics()``: fixed orifices, polytropic gas, one pipe segment, rigid
walls, no air) written again in plain Python/numpy for the benchmark only (not part of the
package): what a Python user would write. It mirrors cpp/src/hydraulics/compressible_network.cpp,
cpp/include/hydrolink/hydraulics/{fluid_compressibility,orifice_flow,pipe_friction}.hpp
and VehicleModel::derivatives / accelerations (cpp/src/vehicles/vehicle_model.cpp), one axle.

State y (16) = [q (4): x_s, theta_s, x_u, theta_u; qd (4); h (8)], h in the order of
``cfg.model.hydraulic_state_names``:
  h0 p[strut 0 chamber II]  h1 p[strut 1 chamber I]  h2 p[strut 1 chamber II]
  h3 p[strut 0 chamber I]   h4 V_gas[circuit 0]      h5 V_gas[circuit 1]
  h6 Q pipe of circuit 0 (strut 1 chamber I -> strut 0 chamber II)
  h7 Q pipe of circuit 1 (strut 0 chamber I -> strut 1 chamber II)
Circuit c: chamber II of strut c -> fixed orifice -> accumulator c; chamber I of strut
1 - c -> pipe -> chamber II of strut c. `make_numba()` compiles the same code with numba.
"""

from __future__ import annotations

import math

import numpy as np

import hydrolink as hl

NY = 16
NAMES = ("p[strut 0 chamber II]", "p[strut 1 chamber I]", "p[strut 1 chamber II]", "p[strut 0 chamber I]",
         "V_gas[circuit 0]", "V_gas[circuit 1]", "Q[branch 1, pipe segment]", "Q[branch 3, pipe segment]")
#: hydrolink's per-state absolute-tolerance scales for IC-3 (CompressibleNetwork: 1 for the
#: mechanics, 1 % of the rest pressure [Pa], the rest gas volume [m^3], chamber I's area
#: times 1 m/s [m^3/s])
STATE_SCALE = np.array(hl.preset("IC-3").model.state_scale(hl._core.Fidelity.compressible))


def parameters(cfg: "hl.Config", lane=(0.3 * 9.81, 0.3, 1.0, 0.0), bump=(0.02, 0.2, 1.0, 1.0, -1.0)):
    """A flat float64 vector of everything the RHS needs (numba friendly).

    lane: (amplitude [m/s^2], frequency [Hz], cycles, start [s]) of hl.excitation.lane_change;
    bump: (height [m], duration [s], start [s], left gain, right gain) of hl.excitation.half_sine.
    """
    c = cfg.compressible
    m = cfg.model
    if tuple(m.hydraulic_state_names) != NAMES:
        raise ValueError(f"unexpected hydraulic state layout {m.hydraulic_state_names}")
    if (c.wall_bulk_modulus != 0.0 or c.air_fraction != 0.0 or c.pipe_segments != 1 or c.gas_model != "polytropic"
            or c.valve_time_constant != 0.0 or cfg.damper != "fixed" or not c.turbulent_friction):
        raise ValueError("model_compressible_numpy covers the default CompressibleHydraulics() only")
    a2, a1 = cfg.side("head_area")[0], cfg.side("rod_side_area")[0]
    eq = m.equilibrium
    J, G = np.asarray(m.strut_kinematics), np.asarray(m.tyre_kinematics)
    n = cfg.polytropic_index
    area = 0.25 * math.pi * cfg.pipe_diameter**2
    half_pipe = 0.5 * area * cfg.pipe_length  # one segment: half its volume at each end
    # the orifice blend's width: the fixed one, or Merritt's for this orifice (orifice_flow.hpp)
    dpt = c.orifice_transition_pressure
    if dpt is None:
        dpt = (math.pi * cfg.discharge_coefficient**2 * cfg.viscosity**2
               / (8.0 * cfg.density * c.orifice_laminar_coefficient**4 * cfg.side("orifice_area")[0]))
    p = [cfg.sprung_mass, cfg.sprung_inertia, cfg.unsprung_mass, cfg.unsprung_inertia,                 # 0-3
         cfg.side("tyre_stiffness")[0], cfg.side("tyre_damping")[0], cfg.roll_centre_height,           # 4-6
         cfg.struts_per_side, cfg.gravity, 1.0 if cfg.gravity_roll_moment else 0.0, cfg.anti_roll_stiffness,  # 7-10
         cfg.density, cfg.viscosity, cfg.discharge_coefficient, n, cfg.atmospheric_pressure,           # 11-15
         a2, a1, cfg.side("orifice_area")[0],                                                          # 16-18
         c.bulk_modulus, c.vapour_pressure, dpt,                                                       # 19-21
         a2 * c.head_column + c.head_dead_volume + half_pipe,                                          # 22 V_II at design
         a1 * c.rod_column + c.rod_dead_volume + half_pipe,                                            # 23 V_I at design
         cfg.pipe_length, cfg.pipe_diameter, area, c.entry_loss + c.exit_loss,                         # 24-27
         c.inertance_factor * cfg.density * cfg.pipe_length / area,                                    # 28 inertance
         c.laminar_reynolds, c.turbulent_reynolds,                                                     # 29-30
         eq.deflection[0], eq.deflection[1], m.static_force[0], m.static_force[1],                     # 31-34
         eq.gas_pressure[0] * eq.gas_volume[0] ** n, eq.gas_pressure[1] * eq.gas_volume[1] ** n,       # 35-36
         *J[0], *J[1], *G[0], *G[1],                                                                   # 37-52
         *lane, *bump]                                                                                 # 53-56, 57-61
    return np.array(p, dtype=np.float64)


def rest_state(cfg: "hl.Config") -> np.ndarray:
    return np.array(cfg.model.rest_state(hl._core.Fidelity.compressible), dtype=np.float64)


def rhs(t, y, p, out):
    ms, Is, mu, Iu, kt, ct, h2, nu, g, grav, kbar = p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9], p[10]
    rho, visc, cd, n, pa, a2, a1, a = p[11], p[12], p[13], p[14], p[15], p[16], p[17], p[18]
    bl, pv, dpt, v2_0, v1_0 = p[19], p[20], p[21], p[22], p[23]
    L, D, Ap, K, inert, re_lam, re_turb = p[24], p[25], p[26], p[27], p[28], p[29], p[30]
    zeq0, zeq1, f0, f1, ch0, ch1 = p[31], p[32], p[33], p[34], p[35], p[36]
    j00, j01, j02, j03, j10, j11, j12, j13 = p[37], p[38], p[39], p[40], p[41], p[42], p[43], p[44]
    g00, g01, g02, g03, g10, g11, g12, g13 = p[45], p[46], p[47], p[48], p[49], p[50], p[51], p[52]
    lamp, lfreq, lcyc, lstart = p[53], p[54], p[55], p[56]
    bh, bd, bstart, bg0, bg1 = p[57], p[58], p[59], p[60], p[61]
    q0, q1, q2, q3, v0, v1, v2, v3 = y[0], y[1], y[2], y[3], y[4], y[5], y[6], y[7]
    pII0, pI1, pII1, pI0, vg0, vg1, Q0, Q1 = y[8], y[9], y[10], y[11], y[12], y[13], y[14], y[15]
    # strut deflections from design height and their rates, eqs (2.16), (2.10)
    z0 = zeq0 + j00 * q0 + j01 * q1 + j02 * q2 + j03 * q3
    z1 = zeq1 + j10 * q0 + j11 * q1 + j12 * q2 + j13 * q3
    zd0 = j00 * v0 + j01 * v1 + j02 * v2 + j03 * v3
    zd1 = j10 * v0 + j11 * v1 + j12 * v2 + j13 * v3
    # accumulators: polytropic gas p V^n = const
    pg0 = ch0 * vg0 ** (-n)
    pg1 = ch1 * vg1 ** (-n)
    # orifices chamber II -> accumulator: Q = Cd a sqrt(2/rho) dp / (dp^2 + dpt^2)^(1/4)
    k = cd * a * math.sqrt(2.0 / rho)
    d0 = pII0 - pg0
    d1 = pII1 - pg1
    qo0 = k * d0 * (d0 * d0 + dpt * dpt) ** (-0.25)
    qo1 = k * d1 * (d1 * d1 + dpt * dpt) ** (-0.25)
    # pipes chamber I of the other strut -> chamber II: inertance, friction, minor losses
    cfric = visc * L / (2.0 * D * D)
    u = Q0 / Ap
    re = rho * abs(u) * D / visc
    phi = 64.0
    if re > re_lam:
        bla = 0.3164 * re**0.75
        if re >= re_turb:
            phi = bla
        else:
            w = (re - re_lam) / (re_turb - re_lam)
            s = w * w * (3.0 - 2.0 * w)
            phi = (1.0 - s) * 64.0 + s * bla
    loss0 = phi * cfric * u + 0.5 * K * rho * u * abs(u)
    u = Q1 / Ap
    re = rho * abs(u) * D / visc
    phi = 64.0
    if re > re_lam:
        bla = 0.3164 * re**0.75
        if re >= re_turb:
            phi = bla
        else:
            w = (re - re_lam) / (re_turb - re_lam)
            s = w * w * (3.0 - 2.0 * w)
            phi = (1.0 - s) * 64.0 + s * bla
    loss1 = phi * cfric * u + 0.5 * K * rho * u * abs(u)
    # chambers: dp/dt = beta(p) (r(p) Q_net - V') / V; beta = beta_l / phi'(p), r = exp(-phi(p)/beta_l)
    pv2 = pv * pv
    # node 0: strut 0 chamber II (in: pipe 0, out: orifice 0)
    pp = pII0
    out[8] = (bl / (1.0 + pv2 / (pp * pp))) * (math.exp(-((pp - pa) - pv2 * (1.0 / pp - 1.0 / pa)) / bl) * (Q0 - qo0)
                                                 - a2 * zd0) / (v2_0 + a2 * z0)
    # node 1: strut 1 chamber I (out: pipe 0)
    pp = pI1
    out[9] = (bl / (1.0 + pv2 / (pp * pp))) * (math.exp(-((pp - pa) - pv2 * (1.0 / pp - 1.0 / pa)) / bl) * (-Q0)
                                                 + a1 * zd1) / (v1_0 - a1 * z1)
    # node 2: strut 1 chamber II (in: pipe 1, out: orifice 1)
    pp = pII1
    out[10] = (bl / (1.0 + pv2 / (pp * pp))) * (math.exp(-((pp - pa) - pv2 * (1.0 / pp - 1.0 / pa)) / bl) * (Q1 - qo1)
                                                  - a2 * zd1) / (v2_0 + a2 * z1)
    # node 3: strut 0 chamber I (out: pipe 1)
    pp = pI0
    out[11] = (bl / (1.0 + pv2 / (pp * pp))) * (math.exp(-((pp - pa) - pv2 * (1.0 / pp - 1.0 / pa)) / bl) * (-Q1)
                                                  + a1 * zd0) / (v1_0 - a1 * z0)
    out[12] = -qo0
    out[13] = -qo1
    out[14] = (pI1 - pII0 - loss0) / inert
    out[15] = (pI0 - pII1 - loss1) / inert
    # strut forces (one unit), generalised increments over static (eqs 2.17, 2.51, 2.53)
    fl = nu * (pII0 * a2 - pI0 * a1 - pa * (a2 - a1) - f0)
    fr = nu * (pII1 * a2 - pI1 * a1 - pa * (a2 - a1) - f1)
    # inputs: out-of-phase half-sine bump, one-cycle sine lane change
    xb, xbd = 0.0, 0.0
    tau = t - bstart
    if 0.0 <= tau <= bd:
        om = math.pi / bd
        xb = bh * math.sin(om * tau)
        xbd = bh * om * math.cos(om * tau)
    ay = 0.0
    tau = t - lstart
    if 0.0 <= tau <= lcyc / lfreq:
        ay = lamp * math.sin(2.0 * math.pi * lfreq * tau)
    ftl = kt * (bg0 * xb - (g00 * q0 + g01 * q1 + g02 * q2 + g03 * q3)) + ct * (bg0 * xbd - (g00 * v0 + g01 * v1 + g02 * v2 + g03 * v3))
    ftr = kt * (bg1 * xb - (g10 * q0 + g11 * q1 + g12 * q2 + g13 * q3)) + ct * (bg1 * xbd - (g10 * v0 + g11 * v1 + g12 * v2 + g13 * v3))
    roll = ms * h2 * (ay + grav * g * q1)  # eqs (4.1)-(4.3)
    bar = kbar * (q1 - q3)
    out[0], out[1], out[2], out[3] = v0, v1, v2, v3
    out[4] = (j00 * fl + j10 * fr + g00 * ftl + g10 * ftr) / ms
    out[5] = (j01 * fl + j11 * fr + g01 * ftl + g11 * ftr + roll - bar) / Is
    out[6] = (j02 * fl + j12 * fr + g02 * ftl + g12 * ftr) / mu
    out[7] = (j03 * fl + j13 * fr + g03 * ftl + g13 * ftr + bar) / Iu


def make_numba():
    """(njit rhs, numbalsoda cfunc address) of the same equations, integrated in scaled
    states u = y / STATE_SCALE: numbalsoda takes one scalar atol only, and atol on u is
    hydrolink's per-state atol * STATE_SCALE on y (rtol is unchanged by the scaling)."""
    import numba
    from numbalsoda import lsoda_sig

    jrhs = numba.njit(rhs)
    npar = len(parameters(hl.preset("IC-3")))
    scale = STATE_SCALE.copy()

    @numba.cfunc(lsoda_sig)
    def crhs(t, u, du, p):
        uu = numba.carray(u, (NY,))
        out = numba.carray(du, (NY,))
        pp = numba.carray(p, (npar,))
        y = uu * scale
        f = np.empty(NY)
        jrhs(t, y, pp, f)
        for i in range(NY):
            out[i] = f[i] / scale[i]

    return jrhs, crhs.address
