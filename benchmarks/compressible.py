#!/usr/bin/env python3
"""hydrolink's compressible fidelity against what a Python user could use instead, in one run.

One 10 s run of IC-3 with fidelity="compressible" (default hl.CompressibleHydraulics():
16 states, stiff: chamber pressures with a 1.5 GPa bulk modulus, gas volumes, pipe flows)
under a 0.3 g lane change (one 0.3 Hz sine cycle from t = 0) plus an out-of-phase half-sine
bump (0.02 m over 0.2 s at t = 1 s); rtol 1e-8, atol hydrolink's default 1e-10 times its
per-state scales (m and rad 1, Pa 1e4, m^3 6.7e-3, m^3/s 5.5e-3) for every solver; output
every 1 ms. hydrolink (C++/CVODE BDF, analytic and difference-quotient Jacobian) vs
scipy.integrate.solve_ivp (BDF, LSODA with their own finite-difference Jacobians; RK45,
explicit, capped by wall time), scikit-sundae (CVODE BDF, Python right-hand side) and
numbalsoda (LSODA, numba right-hand side), all on the same equations written again in numpy
(benchmarks/model_compressible_numpy.py), validated against hydrolink first. Accuracy: the
largest difference of theta_s (sprung roll) from hydrolink at rtol 1e-11, divided by the
largest |theta_s| of that reference. Issue 17's target is printed from a like-with-like section:
rodas5p (method=None) recording the states only, as numbalsoda returns them, at the loosest rtol
of a ladder at which it is as accurate as numbalsoda (chosen in the run), every output beside it.

    python benchmarks/compressible.py [--repeat N] [--rk45-budget SECONDS]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import hydrolink as hl  # noqa: E402
from hydrolink._machine import describe
from model_compressible_numpy import NY, STATE_SCALE, make_numba, parameters, rest_state, rhs  # noqa: E402
from run import best  # noqa: E402  (best-of-N timing, shared with the main benchmark)

T_END, DT, RTOL, ATOL = 10.0, 1e-3, 1e-8, 1e-10
REF_RTOL, REF_ATOL = 1e-11, 1e-13
MAX_STEP = 0.025  # what hydrolink sets itself: the bump's duration / 8 (the lane change allows 0.167 s)
FID = "compressible"


def inputs():
    return hl.excitation.half_sine(0.02, 0.2, 1.0, "out-of-phase"), hl.excitation.lane_change()


def full_state(res):
    return np.hstack([res.q, res.qd, res.hydraulic_state])


def validate(cfg, p, y0, f, sk_available):
    """Three checks of the numpy RHS against hydrolink; prints and returns nothing."""
    road, lat = inputs()
    print("\n## Validation of the numpy right-hand side against hydrolink\n")
    r0 = np.empty(NY)
    rhs(0.0, y0, p, r0)
    print(f"- at hydrolink's rest state (cfg.model.rest_state): max |f| = {np.abs(r0).max():.1e}")
    # 1. Accelerations: hydrolink records qdd = the RHS's rows 4-7 at each output.
    res = hl.simulate(cfg, road=road, lateral=lat, t_end=T_END, dt=DT, rtol=RTOL, atol=ATOL, fidelity=FID)
    Y, scale = full_state(res), np.abs(res.qdd).max(axis=0)
    worst = 0.0
    for i in range(0, len(res.t), 7):
        d = f(res.t[i], Y[i])
        worst = max(worst, float((np.abs(d[4:8] - res.qdd[i]) / scale).max()))
    print(f"- accelerations (RHS rows 4-7, with the inputs) at {len(range(0, len(res.t), 7))} states of a 10 s run vs "
          f"hydrolink's res.qdd: max difference {worst:.1e} of each row's largest |qdd|")
    # 2. Every row through its derivatives: central differences of the numpy RHS vs
    # hydrolink's analytic Jacobian (cfg.model.jacobian, inputs off: t = 50 s is after both).
    rng = np.random.default_rng(5)
    worst, h = 0.0, 1e-7
    for _ in range(5):
        y = y0.copy()
        y[:4] += rng.normal(0.0, 1e-2, 4)
        y[4:8] += rng.normal(0.0, 0.1, 4)
        y[8:12] *= 1.0 + rng.normal(0.0, 0.2, 4)
        y[12:14] *= 1.0 + rng.normal(0.0, 0.02, 2)
        y[14:16] = rng.uniform(-0.1, 0.1, 2)  # pipe Re up to 5600: laminar, blended and turbulent
        jh = np.asarray(cfg.model.jacobian(hl._core.Fidelity.compressible, y.tolist()))
        jn = np.empty((NY, NY))
        for j in range(NY):
            dy = h * max(abs(y[j]), 1e-2 * STATE_SCALE[j])
            yp, ym = y.copy(), y.copy()
            yp[j] += dy
            ym[j] -= dy
            jn[:, j] = (f(50.0, yp) - f(50.0, ym)) / (2 * dy)
        worst = max(worst, float((np.abs(jn - jh) / np.abs(jh).max(axis=1, keepdims=True)).max()))
    print(f"- all 16 rows through their derivatives: central differences (step 1e-7 relative) of the numpy RHS vs "
          f"hydrolink's analytic Jacobian at 5 random perturbed states: max difference {worst:.1e} of each row's "
          f"largest entry (the differencing's own error is about this size)")
    # 3. A trajectory, both tight.
    span = 1.5
    te = np.linspace(0.0, span, int(round(span / DT)) + 1)
    hr = hl.simulate(cfg, road=road, lateral=lat, t=te, rtol=1e-10, atol=1e-12, fidelity=FID)
    if sk_available:
        from sksundae.cvode import CVODE

        sol = CVODE(lambda t, y, yp: rhs(t, y, p, yp), rtol=1e-10, atol=1e-12 * STATE_SCALE, method="BDF",
                    max_step=MAX_STEP).solve(te, y0)
        th, who = sol.y[:, 1], "scikit-sundae CVODE BDF"
    else:
        from scipy.integrate import solve_ivp

        sol = solve_ivp(lambda t, y: f(t, y), (0.0, span), y0, method="LSODA", t_eval=te, rtol=1e-10,
                        atol=1e-12 * STATE_SCALE, max_step=MAX_STEP)
        th, who = sol.y[1], "scipy LSODA"
    ref = hr.q[:, 1]
    print(f"- trajectory 0-{span:g} s (lane change and the whole bump), hydrolink vs {who} on the numpy RHS, both "
          f"rtol 1e-10, atol 1e-12 x scales: max |theta_s difference| = "
          f"{np.abs(th - ref).max() / np.abs(ref).max():.1e} of max |theta_s|")


def rk45_capped(f, y0, t_eval, atol, budget):
    """solve_ivp's loop for RK45 (step, then dense output at the t_eval passed), stopped
    after `budget` seconds of wall time. Returns wall, t reached, steps, samples (n, 16) with
    NaN past the point reached."""
    from scipy.integrate import RK45

    out = np.full((len(t_eval), NY), np.nan)
    out[0] = y0
    k, steps = 1, 0
    t0 = time.perf_counter()
    solver = RK45(f, 0.0, y0, T_END, rtol=RTOL, atol=atol, max_step=MAX_STEP)
    while solver.status == "running":
        solver.step()
        steps += 1
        j = int(np.searchsorted(t_eval, solver.t, side="right"))
        if j > k:
            out[k:j] = solver.dense_output()(t_eval[k:j]).T
            k = j
        if time.perf_counter() - t0 > budget:
            break
    if solver.status == "failed":
        raise RuntimeError(f"RK45 failed: {solver.message}")
    return time.perf_counter() - t0, solver.t, steps, out


# The rtol ladder of the equal-accuracy rows (atol = rtol x 1e-2, as the rows above): from
# the run's rtol up, the loosest at which rodas5p is at least as accurate as numbalsoda.
RTOL_LADDER = (1e-8, 1.5e-8, 2e-8, 3e-8, 5e-8, 7e-8, 1e-7, 1.5e-7, 2e-7, 3e-7, 5e-7)


def like_with_like(cfg, road, lat, err, nb_call, rows, rep):
    """Issue 17's compressible target, like with like: numbalsoda returns the 16 states at each
    output, so hydrolink records the states only (outputs="states", what the rows above and any
    call without outputs= do; outputs="all" costs one more RHS evaluation a sample). Rodas5p (method=None) at the rtol of
    everyone and at the loosest rtol of RTOL_LADDER at which it is at least as accurate as
    numbalsoda (equal accuracy, chosen in the run); each also with every output recorded.
    Best of max(rep, 7) each, numbalsoda timed again here beside them."""
    n_best = max(rep, 7)
    wall_nb, (usol, _) = best(nb_call, n_best)
    nb = (wall_nb, err(usol[:, 1] * STATE_SCALE[1]))

    def run(tol, outputs):
        return hl.simulate(cfg, road=road, lateral=lat, t_end=T_END, dt=DT, rtol=tol, atol=tol * 1e-2, fidelity=FID,
                           method="rodas5p", outputs=outputs)
    eq, tried = None, []
    for tol in RTOL_LADDER:  # errors grow with rtol but not strictly: stop at the first miss
        e = err(run(tol, "states").q[:, 1])
        tried.append(f"{tol:g}: {e:.1e}")
        if e > nb[1]:
            break
        eq = tol
    met = eq is not None
    if not met:
        print("\nnote: rodas5p is less accurate than numbalsoda at every rtol of the ladder: no equal-accuracy row")
        eq = RTOL
    print(f"\n## Like with like: the 16 states at the {len(usol)} outputs (outputs=\"states\"), against numbalsoda "
          f"({1e3 * nb[0]:.1f} ms, difference {nb[1]:.1e}), best of {n_best}\n")
    print("| rodas5p (method=None) | rtol | atol | outputs | time [ms] | steps | RHS evals | max rel. difference "
          "of theta_s | numbalsoda / this |")
    print("|---|---:|---:|---|---:|---:|---:|---:|---:|")
    got = {}
    for tol, label in ((RTOL, "same tolerances"), (eq, "equal accuracy")):
        if label == "equal accuracy" and eq == RTOL:
            label = "same tolerances = equal accuracy" if met else "same tolerances (less accurate than numbalsoda)"
        for outputs in ("states", "all"):
            wall, res = best(lambda: run(tol, outputs), n_best)
            got[(label, outputs)] = (tol, wall, err(res.q[:, 1]))
            print(f"| {label} | {tol:g} | {tol * 1e-2:g} | {outputs} | {1e3 * wall:.1f} | {res.stats['steps']} | "
                  f"{res.stats['rhs_evals']} | {err(res.q[:, 1]):.1e} | {nb[0] / wall:.2f}x |")
        if eq == RTOL:
            break
    print(f"\nthe rtol ladder (rodas5p's difference at each rung tried, states only; stop at the first less "
          f"accurate than numbalsoda's {nb[1]:.1e}): " + ", ".join(tried))
    last = list(got)[-2:]
    (tol_s, w_s, e_s), (_, w_a, _) = got[last[0]], got[last[1]]
    bdf = rows[0][1]
    print(f"\nissue 17 target (>= 2x faster than numbalsoda at equal accuracy): numbalsoda {1e3 * nb[0]:.1f} ms "
          f"(difference {nb[1]:.1e}); rodas5p (method=None) at rtol {tol_s:g} ("
          f"{'the loosest of the ladder as accurate' if met else 'NOT as accurate: no rung of the ladder is'}, "
          f"{e_s:.1e}), like with like (outputs=\"states\"): {1e3 * w_s:.1f} ms, numbalsoda / rodas5p = "
          f"{nb[0] / w_s:.2f}x; with every output recorded (outputs=\"all\"; the default call records the states): {1e3 * w_a:.1f} ms, "
          f"{nb[0] / w_a:.2f}x; old default BDF (all outputs, rtol {RTOL:g}, first table) {nb[0] / bdf:.2f}x")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=3, help="best of N for each solver but RK45 (default 3)")
    ap.add_argument("--rk45-budget", type=float, default=45.0,
                    help="wall seconds RK45 may run; if it has not reached 10 s by then its time is extrapolated")
    args = ap.parse_args()
    rep = max(1, args.repeat)
    cfg = hl.preset("IC-3")
    road, lat = inputs()
    p, y0 = parameters(cfg), rest_state(cfg)
    atol = ATOL * STATE_SCALE
    t_eval = np.linspace(0.0, T_END, int(round(T_END / DT)) + 1)
    try:
        import sksundae  # noqa: F401

        sk_available = True
    except ImportError:
        sk_available = False

    calls = [0]

    def f(t, y):
        calls[0] += 1
        out = np.empty(NY)
        rhs(t, y, p, out)
        return out

    print(f"# hydrolink benchmarks — {describe()}")
    print(f"# command: python benchmarks/compressible.py{'' if rep == 3 else f' --repeat {rep}'}"
          f"{'' if args.rk45_budget == 45.0 else f' --rk45-budget {args.rk45_budget:g}'}; best of {rep} (RK45: once)")
    validate(cfg, p, y0, f, sk_available)

    ref = hl.simulate(cfg, road=road, lateral=lat, t_end=T_END, dt=DT, rtol=REF_RTOL, atol=REF_ATOL, fidelity=FID,
                     method="bdf")
    ref_th = ref.q[:, 1]
    th_scale = np.abs(ref_th).max()

    def err(th, n=None):
        n = len(ref_th) if n is None else n
        return float(np.abs(np.asarray(th)[:n] - ref_th[:n]).max() / th_scale)

    print(f"\n## One run: IC-3 compressible, 10 s, 0.3 g lane change + out-of-phase 0.02 m bump at 1 s, "
          f"rtol {RTOL:g}, output every 1 ms\n")
    rows, notes, stats = [], [], {}
    for jac in ("analytic", "finite-difference"):
        wall, res = best(lambda: hl.simulate(cfg, road=road, lateral=lat, t_end=T_END, dt=DT, rtol=RTOL, atol=ATOL,
                                             fidelity=FID, jacobian=jac, method="bdf"), rep)
        stats[jac] = res.stats
        rows.append((f"hydrolink CVODE BDF ({jac} Jacobian)", wall, res.stats["steps"], res.stats["rhs_evals"],
                     err(res.q[:, 1])))
    # The one-step L-stable methods (issue 17), beside the old default BDF; rodas5p is what
    # method=None runs now.
    for method in ("rodas5p", "arkode_dirk"):
        wall, res = best(lambda: hl.simulate(cfg, road=road, lateral=lat, t_end=T_END, dt=DT, rtol=RTOL, atol=ATOL,
                                             fidelity=FID, method=method), rep)
        stats[method] = res.stats
        rows.append((f"hydrolink {method} (analytic Jacobian){' = method=None' if method == 'rodas5p' else ''}",
                     wall, res.stats["steps"], res.stats["rhs_evals"], err(res.q[:, 1])))
    for tol in (1e-7, 1e-6, 1e-5):  # looser tolerances: what accuracy costs
        wall, res = best(lambda: hl.simulate(cfg, road=road, lateral=lat, t_end=T_END, dt=DT, rtol=tol,
                                             atol=tol * 1e-2, fidelity=FID, method="rodas5p"), rep)
        rows.append((f"hydrolink rodas5p, rtol {tol:g}, atol {tol * 1e-2:g}", wall, res.stats["steps"],
                     res.stats["rhs_evals"], err(res.q[:, 1])))
    from scipy.integrate import solve_ivp

    for method in ("BDF", "LSODA"):
        def run():
            calls[0] = 0
            return solve_ivp(f, (0.0, T_END), y0, method=method, t_eval=t_eval, rtol=RTOL, atol=atol,
                             max_step=MAX_STEP)
        wall, sol = best(run, rep)
        if sol.status != 0:
            raise RuntimeError(f"solve_ivp {method}: {sol.message}")
        rows.append((f"scipy solve_ivp {method} (numpy RHS, FD Jacobian)", wall, None, calls[0], err(sol.y[1])))
    calls[0] = 0
    wall, t_reached, steps, out = rk45_capped(f, y0, t_eval, atol, args.rk45_budget)
    if t_reached >= T_END:
        rows.append(("scipy solve_ivp RK45 (explicit, numpy RHS)", wall, steps, calls[0], err(out[:, 1])))
    else:
        n = int(np.searchsorted(t_eval, t_reached, side="right"))
        rows.append((f"scipy solve_ivp RK45 (explicit) to t = {t_reached:.2f} s, time x {T_END / t_reached:.2f}",
                     wall * T_END / t_reached, steps, calls[0], err(out[:, 1], n)))
        notes.append(f"RK45 hit the {args.rk45_budget:g} s wall-time cap at t = {t_reached:.3f} s after {wall:.1f} s "
                     f"({steps} steps, {calls[0]} RHS): its time is that wall time scaled by {T_END:g}/"
                     f"{t_reached:.3f} (steps and RHS are those made; its difference is over 0-{t_reached:.2f} s). "
                     f"It takes more steps per second of simulated time once the motion dies down, so the "
                     f"extrapolation underestimates.")
    if sk_available:
        from sksundae.cvode import CVODE

        def f_sk(t, y, yp):
            calls[0] += 1
            rhs(t, y, p, yp)

        solver = CVODE(f_sk, rtol=RTOL, atol=atol, method="BDF", max_step=MAX_STEP)

        def run_sk():
            calls[0] = 0
            return solver.solve(t_eval, y0)
        wall, sol = best(run_sk, rep)
        if not sol.success:
            raise RuntimeError(f"scikit-sundae: {sol.message}")
        rows.append(("scikit-sundae CVODE BDF (Python RHS, DQ Jacobian)", wall, None, calls[0], err(sol.y[:, 1])))
    else:
        notes.append("scikit-sundae not installed (pip install '.[bench]'): its row is missing")
    nb_call = None
    try:
        from numbalsoda import lsoda

        _, address = make_numba()
        u0 = y0 / STATE_SCALE
        lsoda(address, u0, t_eval[:10], data=p, rtol=RTOL, atol=ATOL)  # compile outside the timing
        wall, (usol, ok) = best(lambda: lsoda(address, u0, t_eval, data=p, rtol=RTOL, atol=ATOL), rep)
        if not ok:
            raise RuntimeError("numbalsoda LSODA failed")
        rows.append(("numbalsoda LSODA (numba RHS, FD Jacobian)", wall, None, None, err(usol[:, 1] * STATE_SCALE[1])))
        nb_call = lambda: lsoda(address, u0, t_eval, data=p, rtol=RTOL, atol=ATOL)  # noqa: E731
        notes.append("numbalsoda integrates the states divided by hydrolink's tolerance scales (it takes one scalar "
                     "atol), the same tolerances; it has no max_step (its steps are not limited to 0.025 s)")
    except ImportError:
        notes.append("numba/numbalsoda not installed (pip install '.[bench]'): its row is missing")

    base = rows[0][1]
    print("| solver | time [ms] | time / hydrolink | steps | RHS evals | max rel. difference of theta_s |")
    print("|---|---:|---:|---:|---:|---:|")
    for name, wall, steps, nf, e in rows:
        s = "—" if steps is None else str(steps)
        n = "—" if nf is None else str(nf)
        print(f"| {name} | {1e3 * wall:.1f} | {wall / base:.1f}x | {s} | {n} | {e:.1e} |")
    print(f"\nreference: hydrolink compressible at rtol {REF_RTOL:g}, atol {REF_ATOL:g} x scales "
          f"({ref.stats['steps']} steps); difference = max |theta_s - reference| / max |reference| "
          f"({th_scale:.3e} rad) over the 10001 outputs. RHS evals include the ones spent on finite-difference "
          f"Jacobians (counted in the Python RHS; hydrolink: CVODE's own count). Every solver but numbalsoda has "
          f"max_step {MAX_STEP:g} s, the limit hydrolink sets itself from the bump.")
    for n in notes:
        print(f"note: {n}")
    print("\nhydrolink res.stats:\n")
    keys = ("steps", "rhs_evals", "jac_evals", "linear_setups", "nonlinear_iterations", "nonlinear_failures",
            "error_test_failures", "restarts")
    print("| Jacobian | " + " | ".join(keys) + " |")
    print("|---|" + "---:|" * len(keys))
    for jac, s in stats.items():
        print(f"| {jac} | " + " | ".join(str(s[k]) for k in keys) + " |")
    if nb_call is not None:
        like_with_like(cfg, road, lat, err, nb_call, rows, rep)
    a, d = rows[0][1], rows[1][1]
    print(f"\nfinite-difference vs analytic Jacobian: {1e3 * d:.1f} vs {1e3 * a:.1f} ms ({d / a:.2f}x), "
          f"{stats['finite-difference']['rhs_evals'] - stats['analytic']['rhs_evals']:+d} RHS evals")
    wall_inc, res_inc = best(lambda: hl.simulate(cfg, road=road, lateral=lat, t_end=T_END, dt=DT, rtol=RTOL,
                                                 atol=ATOL, method="adams"), rep)
    print(f"for scale: the thesis' incompressible model on the same inputs (hydrolink, Adams, 8 states): "
          f"{1e3 * wall_inc:.1f} ms, {res_inc.stats['steps']} steps")


if __name__ == "__main__":
    main()
