#!/usr/bin/env python3
"""hydrolink against what a Python user could use instead, measured in one run.

One 10 s out-of-phase-bump run of IC-3 (0.05 m over 0.2 s, rtol 1e-8, output every 1 ms):
hydrolink (C++: CVODE Adams and BDF, the Dormand-Prince 5(4) stepper "dopri5") vs
scipy.integrate.solve_ivp (LSODA, BDF, Radau) on the same equations in numpy, scikit-sundae
(CVODE, Python right-hand side) and numbalsoda (LSODA with a numba-compiled right-hand side);
each with its time, its ratios to hydrolink, and its largest difference from a reference
(hydrolink BDF at rtol 1e-12). dopri5 runs twice: at the same tolerances as everyone, and at
the loosest atol of a ladder at which it is at least as accurate as hydrolink's Adams (equal
accuracy; chosen in the run, not by hand). Then the right-hand-side floor, the explicit pair
(RK45 vs DOP853, measured with scipy), sweep throughput, batch scaling, memory per run and
the issue-6 targets against these numbers; for issue 17 (items 3, 4) the same runs recording the
states only (outputs="states") against their own floor, and batches of both.

    python benchmarks/run.py [--quick]        # needs: pip install ".[bench]"
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
import time
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import hydrolink as hl  # noqa: E402
from model_numpy import make_numba, parameters, rhs  # noqa: E402
from hydrolink._machine import describe

T_END, DT, RTOL, ATOL = 10.0, 1e-3, 1e-8, 1e-10
# The atol ladder from which "equal accuracy" is chosen in the run: the loosest rung at which a
# method is at least as accurate as the one it is compared with (rungs about 1.5x apart near
# the usual answer, so the choice costs little beyond the tolerance it needs).
ATOL_LADDER = (1e-10, 7e-11, 5e-11, 4e-11, 3e-11, 2.5e-11, 2e-11, 1.5e-11, 1.2e-11, 1e-11, 7e-12, 5e-12, 3e-12,
               2e-12, 1e-12)


def best(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def _load() -> str:
    one, five, fifteen = os.getloadavg()
    return f"load average {one:.1f} / {five:.1f} / {fifteen:.1f} on {os.cpu_count()} cores"


def _cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def sweep_section(args):
    """5 presets x 200 frequencies: wall and CPU time of each setting beside the load, and
    each setting's largest difference from a tight-tolerance sweep."""
    print("\n## Sweep throughput: 5 presets x 200 frequencies (0.2-12 Hz), bounce, all cores\n")
    freqs = np.linspace(0.2, 12.0, 200 if not args.quick else 60)
    # Until issue 17 every frequency ran from rest at rtol 1e-8 (the first two rows); the
    # defaults now continue each from the previous one's steady state (chains of 8) at rtol 1e-6:
    # the steady-state tolerance 1e-3, not the integration, sets the accuracy (measured below).
    from_rest = dict(chain_length=1, rtol=1e-8, atol=1e-10)
    settings = {
        "adams": dict(method="adams", **from_rest),
        "dopri5": dict(method="dopri5", **from_rest),
        "default": dict(),
        "reference": dict(method="dopri5", chain_length=8, tolerance=1e-5, rtol=1e-10, atol=1e-13),
    }
    sweeps = {}
    print("| setting | options | frequencies | wall [s] | CPU [s] | cycles a frequency | max rel. difference "
          "from the reference | load during |")
    print("|---|---|---:|---:|---:|---:|---:|---|")
    out = {}
    for label in ("reference", "adams", "dopri5", "default"):
        c0, t0 = _cpu(), time.perf_counter()
        out[label] = [hl.transmissibility(hl.preset(name), freqs, "bounce", progress=False, **settings[label])
                      for name in hl.PRESETS]
        sweeps[label + " time"], sweeps[label + " cpu"] = time.perf_counter() - t0, _cpu() - c0
        sweeps[label + " load"] = _load()
    for label in ("adams", "dopri5", "default", "reference"):
        diff = max(float(np.max(np.abs(getattr(b, k) - getattr(a, k)) / np.abs(getattr(a, k))))
                   for a, b in zip(out["reference"], out[label]) for k in ("sprung", "unsprung"))
        sweeps[label + " diff"] = diff
        cycles = np.mean(np.concatenate([t.cycles for t in out[label]]))
        opts = ", ".join(f"{k}={v}" for k, v in settings[label].items()) or "none (method=None, chain_length=8, rtol=1e-6)"
        print(f"| {label} | {opts} | {5 * len(freqs)} | {sweeps[label + ' time']:.2f} | {sweeps[label + ' cpu']:.2f} "
              f"| {cycles:.1f} | {diff:.1e} | {sweeps[label + ' load']} |")
    print("\nCPU: the process's user + kernel seconds (both threads); on 2 free cores the wall time is about half "
          "of it. The reference: steady-state tolerance 1e-5, rtol 1e-10.")
    return sweeps


def batch_section(args, cfg, road):
    """A batch of 40 short runs on 1 and 2 threads, several repeats: wall time, and each
    thread's CPU time (CLOCK_THREAD_CPUTIME_ID, summed over the jobs it ran), which other
    processes on the machine do not stretch."""
    from hydrolink import _core, batch as hl_batch

    repeats = 3 if args.quick else 7
    print(f"\n## Batch scaling: 40 runs of the out-of-phase bump, {repeats} repeats\n")
    print("C++ batch (_core.simulate_batch, no Python result wrapping): per repeat the wall time and each worker "
          "thread's CPU time over its jobs. On a loaded machine the wall time includes waiting for a core; the "
          "threads' CPU does not: the 2-thread batch's wall time on two free cores is its busiest thread's CPU "
          "(plus the thread start), so 'CPU scaling' = CPU of the 1-thread batch / CPU of the busiest thread of "
          "the 2-thread one is the scaling the code allows. hl.run_batch adds the Python wrapping of each "
          "result (serial).\n")
    print("| method | outputs | threads | wall [s] min / median | per-thread CPU [s] (the repeat of median wall) "
          "| busiest thread CPU [s] min / median | hl.run_batch wall [s] min | load |")
    print("|---|---|---:|---:|---|---:|---:|---|")
    scaling = {}
    for method in ("adams", "dopri5"):
        for outputs in ("all", "states"):
            jobs = [dict(config=cfg.replace(orifice_area=a), road=road, t_end=T_END, dt=DT, method=method,
                         outputs=outputs) for a in np.linspace(2e-4, 5e-4, 40)]
            cargs = [p[1] for p in hl_batch.prepare_jobs(jobs)]
            stats = {}
            for threads in (1, 2):
                walls, busiest, per = [], [], []
                for _ in range(repeats):
                    t0 = time.perf_counter()
                    res = _core.simulate_batch(cargs, threads)
                    walls.append(time.perf_counter() - t0)
                    cpu = np.zeros(threads)
                    for o in res:
                        cpu[o.worker] += o.cpu_time
                    del res  # freed before the next batch: its buffers are the next one's
                    busiest.append(cpu.max())
                    per.append(cpu)
                py_wall = min(best(lambda: hl.run_batch(jobs, threads=threads, progress=False), 1)[0]
                              for _ in range(2 if args.quick else 3))
                med = int(np.argsort(walls)[len(walls) // 2])
                stats[threads] = (min(walls), float(np.median(walls)), min(busiest), float(np.median(busiest)),
                                  py_wall, float(np.sum(per[0])))
                print(f"| {method} | {outputs} | {threads} | {min(walls):.3f} / {np.median(walls):.3f} | "
                      f"{' + '.join(f'{c:.3f}' for c in per[med])} | {min(busiest):.3f} / {np.median(busiest):.3f} | "
                      f"{py_wall:.3f} | {_load()} |")
            one, two = stats[1], stats[2]
            scaling[method, outputs] = dict(wall=one[0] / two[0], cpu=one[2] / two[2], python=one[4] / two[4])
    print("\n| method | outputs | wall scaling (min 1 / min 2) | CPU scaling (1-thread CPU / busiest of 2) "
          "| hl.run_batch wall scaling |")
    print("|---|---|---:|---:|---:|")
    for (method, outputs), s in scaling.items():
        print(f"| {method} | {outputs} | {s['wall']:.2f}x | {s['cpu']:.2f}x | {s['python']:.2f}x |")
    return scaling


def like_with_like(cfg, road, err, nb_call, rep):
    """Issue 17's default-path target, like with like: numbalsoda returns the 8 states at each
    output, so hydrolink records the states only (outputs="states"); each explicit method at
    the rtol of everyone and the loosest atol of a ladder at which it is at least as accurate
    as numbalsoda (equal accuracy: the loosest rung of ATOL_LADDER, chosen in the run), and what
    method=None runs. Best of max(rep, 15) each; numbalsoda timed before and after them, its
    best of both taken."""
    n_best = max(rep, 15)
    wall_nb, (usol, _) = best(nb_call, n_best)
    nb = (wall_nb, err(usol[:, :4]))
    explicit = [m for m in ("dopri5", "tsit5") if m in hl.solver.METHODS]
    default = hl.solver.default_method("incompressible")
    rows = []
    for m in explicit:
        # The same tolerances, then the loosest rung at least as accurate as numbalsoda.
        chosen = [ATOL]
        for a in ATOL_LADDER:
            r = hl.simulate(cfg, road=road, t_end=T_END, dt=DT, rtol=RTOL, atol=a, method=m, outputs="states")
            if err(r.q) <= nb[1]:
                if a != ATOL:
                    chosen.append(a)
                break
        for a in chosen:
            wall, r = best(lambda: hl.simulate(cfg, road=road, t_end=T_END, dt=DT, rtol=RTOL, atol=a, method=m,
                                               outputs="states"), n_best)
            note = "same tolerances" if a == ATOL else "equal accuracy"
            if a == ATOL and len(chosen) == 1:
                note += " = equal accuracy"
            rows.append((m, note, a, wall, r))
    # numbalsoda again after them: on a shared machine its best of both is the fairer one.
    wall_nb = min(wall_nb, best(nb_call, n_best)[0])
    print(f"\n## Like with like: the states at the {int(round(T_END / DT)) + 1} outputs (outputs=\"states\", the default), "
          f"against numbalsoda ({1e3 * wall_nb:.2f} ms, best of {2 * n_best} before and after; difference "
          f"{nb[1]:.1e}); atol ladder {', '.join(f'{a:g}' for a in ATOL_LADDER)}\n")
    print("| method | atol | time [ms] | steps | RHS evals | max rel. difference from reference "
          "| numbalsoda / this |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for m, note, a, wall, r in rows:
        tag = " (method=None)" if m == default else ""
        print(f"| {m}{tag}, {note} | {a:g} | {1e3 * wall:.2f} | {r.stats['steps']} | {r.stats['rhs_evals']} | "
              f"{err(r.q):.1e} | {wall_nb / wall:.2f}x |")
    eq = [(wall, a) for m, note, a, wall, r in rows if m == default and "equal accuracy" in note]
    if eq:
        # outputs="states" is hl.simulate's default: this is the call a user types.
        print(f"\nissue 25 target (the default call, derived arrays on access, >= 2x faster than numbalsoda at "
              f"equal accuracy): {default} at atol {eq[0][1]:g}: numbalsoda / default call = {wall_nb / eq[0][0]:.2f}x")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="fewer repeats, skip the slowest alternatives")
    ap.add_argument("--only", choices=("sweep", "batch"), default=None,
                    help="run one section only (the sweep throughput or the batch scaling)")
    args = ap.parse_args()
    if args.only:
        print(f"# hydrolink benchmarks — {describe()}")
        print(f"# command: python benchmarks/run.py{' --quick' if args.quick else ''} --only {args.only}")
        if args.only == "sweep":
            sweep_section(args)
        else:
            batch_section(args, hl.preset("IC-3"), hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase"))
        return
    rep = 3 if args.quick else 7
    # The thesis' linear tyre that can pull (tyre_lift_off=False), as model_numpy.py writes it:
    # with the preset's lift-off this bump lifts a wheel and the numpy equations are no longer
    # the same ones (their difference from the reference was 0.97). The end stops are not
    # reached (checked below), so the two are the same equations.
    cfg = hl.preset("IC-3").replace(tyre_lift_off=False)
    road = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")
    t_eval = np.linspace(0.0, T_END, int(round(T_END / DT)) + 1)
    warnings.simplefilter("ignore", hl.ModelValidityWarning)  # the linear tyre pulls: the point here
    ref_run = hl.simulate(cfg, road=road, t_end=T_END, dt=DT, rtol=1e-12, atol=1e-14, method="bdf")
    assert not np.any(ref_run.stop_force), "the end stops were reached: model_numpy.py has none"
    ref = ref_run.q
    scale = np.abs(ref).max(axis=0)

    def err(q):
        return float((np.abs(np.asarray(q) - ref).max(axis=0) / scale).max())

    print(f"# hydrolink benchmarks — {describe()}")
    print(f"# command: python benchmarks/run.py{' --quick' if args.quick else ''}; best of {rep}")
    print("\n## One run: IC-3, 10 s out-of-phase bump, rtol 1e-8, output every 1 ms\n")
    rows = []

    def hydrolink_row(label, method, atol=ATOL):
        # Every derived array recorded during the run (outputs="all"), as this table always
        # measured; the default call (the states, the rest on access) is the like-with-like table's.
        wall, res = best(lambda: hl.simulate(cfg, road=road, t_end=T_END, dt=DT, rtol=RTOL, atol=atol, method=method,
                                             outputs="all"), rep)
        rows.append((label, wall, err(res.q), res.stats["rhs_evals"]))
        return wall, res

    runs = {m: hydrolink_row(f"hydrolink ({m})", m) for m in ("adams", "bdf", "dopri5")}
    runs["rodas5p"] = hydrolink_row("hydrolink (rodas5p)", "rodas5p")
    rows.insert(3, rows.pop())  # beside the other hydrolink rows, before the equal-accuracy one
    runs["tsit5"] = hydrolink_row("hydrolink (tsit5)", "tsit5")
    rows.insert(3, rows.pop())
    # Equal accuracy: the loosest atol of the ladder at which dopri5 is as accurate as Adams.
    adams_err = rows[0][2]
    for eq_atol in ATOL_LADDER:
        r = hl.simulate(cfg, road=road, t_end=T_END, dt=DT, rtol=RTOL, atol=eq_atol, method="dopri5")
        if err(r.q) <= adams_err:
            break
    eq_label = f"hydrolink (dopri5, atol {eq_atol:g}: equal accuracy)"
    runs["dopri5-eq"] = hydrolink_row(eq_label, "dopri5", eq_atol)
    base, base_rk = rows[0][1], rows[-1][1]
    p = parameters(cfg)
    y0 = np.zeros(8)

    def f_scipy(t, y):
        out = np.empty(8)
        rhs(t, y, p, out)
        return out

    from scipy.integrate import solve_ivp

    for method in ("LSODA", "BDF", "Radau"):
        if args.quick and method in ("BDF", "Radau"):
            continue
        # max_step as hydrolink sets itself from the bump (duration / 8): else a solver may
        # step over the whole bump from rest.
        wall, sol = best(lambda: solve_ivp(f_scipy, (0, T_END), y0, method=method, t_eval=t_eval, rtol=RTOL, atol=ATOL,
                                           max_step=0.025),
                         1 if method != "LSODA" else min(rep, 3))
        rows.append((f"scipy solve_ivp {method}", wall, err(sol.y[:4].T), sol.nfev))
    try:
        from sksundae.cvode import CVODE

        def f_sk(t, y, yp):
            rhs(t, y, p, yp)

        for method in ("Adams", "BDF"):
            solver = CVODE(f_sk, rtol=RTOL, atol=ATOL, method=method, max_step=0.025)
            wall, sol = best(lambda: solver.solve(t_eval, y0), min(rep, 3))
            rows.append((f"scikit-sundae CVODE {method} (Python RHS)", wall, err(sol.y[:, :4]), 0))
    except ImportError:
        print("(scikit-sundae not installed: pip install '.[bench]')")
    numba_bare = None
    try:
        from numbalsoda import lsoda

        _, address = make_numba()
        lsoda(address, y0, t_eval[:10], data=p, rtol=RTOL, atol=ATOL)  # compile outside the timing
        wall, (usol, ok) = best(lambda: lsoda(address, y0, t_eval, data=p, rtol=RTOL, atol=ATOL), rep)
        rows.append(("numbalsoda LSODA (numba RHS)", wall, err(usol[:, :4]), 0))
        def nb_call():
            return lsoda(address, y0, t_eval, data=p, rtol=RTOL, atol=ATOL)

        numba_bare, _ = best(lambda: lsoda(address, y0, np.array([0.0, T_END]), data=p, rtol=RTOL, atol=ATOL), rep)
    except ImportError:
        print("(numba/numbalsoda not installed: pip install '.[bench]')")
    print("| solver | time [ms] | time / hydrolink (adams) | time / hydrolink (dopri5, equal accuracy) "
          "| max rel. difference from reference |")
    print("|---|---:|---:|---:|---:|")
    for name, wall, e, _ in rows:
        print(f"| {name} | {1e3 * wall:.2f} | {wall / base:.2f}x | {wall / base_rk:.1f}x | {e:.1e} |")
    print(f"\nreference: hydrolink BDF at rtol 1e-12, atol 1e-14; difference = max over the four q of "
          f"max |q - reference| / max |reference|. Every solver rtol {RTOL:g}, atol {ATOL:g} except the "
          f"equal-accuracy dopri5 row (atol {eq_atol:g}).")
    nb = next(((w, e) for n, w, e, _ in rows if n.startswith("numbalsoda")), None)
    if nb is not None:
        default = hl.solver.default_method("incompressible")
        d5, d5e = next((w, e) for n, w, e, _ in rows if n == f"hydrolink ({default})")
        print(f"\nissue 17 target (default method >= 2x faster than numbalsoda), all outputs recorded (outputs=\"all\"): method=None runs "
              f"{default} (was adams): numbalsoda / default = {nb[0] / d5:.2f}x "
              f"(difference {d5e:.1e} against numbalsoda's {nb[1]:.1e}); at equal accuracy (dopri5 atol {eq_atol:g}) "
              f"{nb[0] / base_rk:.2f}x; the old default adams {nb[0] / base:.2f}x (like with like, the states only: "
              f"the next table)")
    if nb is not None:
        like_with_like(cfg, road, err, nb_call, rep)
    lsoda = next((w for n, w, _, _ in rows if n == "scipy solve_ivp LSODA"), None)

    print("\n## The right-hand-side floor\n")
    n_out = len(t_eval)

    def rhs_cost():
        # Measured beside each row (best of 3 short ones): on a shared machine the load moves.
        return min(hl._core.rhs_cost(cfg.model, road, None, 300_000)[0] for _ in range(3))

    cost = rhs_cost()
    print(f"one RHS evaluation: {1e9 * cost:.0f} ns (measured again beside each row); the floor of a run = its RHS "
          f"evaluations (which count one per output for the recorded accelerations, {n_out}) x the cost of one\n")
    print("| run | RHS evals | floor [ms] | run [ms] | run / floor | without the outputs [ms] | RHS | run / floor "
          "| states only (outputs=\"states\") [ms] | RHS | its floor [ms] | run / floor | all / states only |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    floors, states_floors = {}, {}
    for key, label, atol in (("adams", "adams", ATOL), ("dopri5", "dopri5", ATOL),
                             ("dopri5-eq", f"dopri5, atol {eq_atol:g}", eq_atol),
                             ("tsit5", "tsit5", ATOL)):
        method = "dopri5" if key.startswith("dopri5") else key
        # The run with every output, its two-output twin and (issue 17) the same run on the
        # same grid recording the states only: its floor is the stepper's own evaluations.
        c = rhs_cost()
        wall, res = best(lambda: hl.simulate(cfg, road=road, t_end=T_END, dt=DT, rtol=RTOL, atol=atol,
                                             method=method, outputs="all"), rep)
        w0, r0 = best(lambda: hl.simulate(cfg, road=road, t=[0.0, T_END], rtol=RTOL, atol=atol, method=method,
                                          outputs="all"), rep)
        ws, rs = best(lambda: hl.simulate(cfg, road=road, t_end=T_END, dt=DT, rtol=RTOL, atol=atol, method=method,
                                          outputs="states"), rep)
        c = min(c, rhs_cost())
        floor, sfloor = res.stats["rhs_evals"] * c, rs.stats["rhs_evals"] * c
        floors[key] = wall / floor
        states_floors[key] = ws / sfloor
        print(f"| {label} | {res.stats['rhs_evals']} | {1e3 * floor:.2f} | {1e3 * wall:.2f} | {wall / floor:.1f}x | "
              f"{1e3 * w0:.2f} | {r0.stats['rhs_evals']} | {w0 / (r0.stats['rhs_evals'] * c):.1f}x | "
              f"{1e3 * ws:.2f} | {rs.stats['rhs_evals']} | {1e3 * sfloor:.2f} | {ws / sfloor:.2f}x | {wall / ws:.2f}x |")
    if numba_bare is not None:
        print(f"\nnumbalsoda LSODA on the same run with outputs at 0 and {T_END:g} s only: {1e3 * numba_bare:.2f} ms "
              f"(it returns the 8 states at each output; hydrolink records {len(hl.Result._ARRAYS)} arrays, "
              f"with one RHS evaluation a sample)")
    adams_floor = runs["adams"][1].stats["rhs_evals"] * cost
    print(f"\nagainst the Adams run's floor ({1e3 * adams_floor:.2f} ms, fewer RHS calls): dopri5 "
          f"{runs['dopri5'][0] / adams_floor:.1f}x, dopri5 at equal accuracy {runs['dopri5-eq'][0] / adams_floor:.1f}x")

    print("\n## The explicit pair: Dormand-Prince 5(4) (scipy RK45) vs DOP853, same numpy RHS and tolerances\n")
    print("Integrated piecewise between the bump's kinks (as hydrolink stops there), max_step 0.025 s, "
          "outputs every 1 ms by each method's dense output.\n")
    print("| method | steps | RHS evals | max rel. difference from reference |")
    print("|---|---:|---:|---:|")
    pieces = [(0.0, 0.1), (0.1, 0.3), (0.3, T_END)]
    for method in ("RK45", "DOP853"):
        y, nfev, nstep, qs = y0, 0, 0, []
        for a, b in pieces:
            last = b == T_END
            te = t_eval[(t_eval >= a) & ((t_eval <= b) if last else (t_eval < b))]
            sol = solve_ivp(f_scipy, (a, b), y, method=method, rtol=RTOL, atol=ATOL, max_step=0.025, dense_output=True)
            nfev, nstep = nfev + sol.nfev, nstep + sol.t.size - 1
            qs.append(sol.sol(te)[:4].T)
            y = sol.y[:, -1]
        print(f"| {method} | {nstep} | {nfev} | {err(np.vstack(qs)):.1e} |")
    sweeps = sweep_section(args)
    scaling = batch_section(args, cfg, road)

    print("\n## Memory per run\n")
    import tracemalloc

    tracemalloc.start()
    res = hl.simulate(cfg, road=road, t_end=T_END, dt=DT, outputs="all")
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    arrays = sum(getattr(res, n).nbytes for n in hl.Result._ARRAYS)
    print(f"one 10001-sample run: result arrays {arrays / 1e6:.2f} MB, numpy views of the C++ result's "
          f"buffers (no copy); peak Python-heap use during the call {peak / 1e6:.2f} MB (tracemalloc sees numpy's "
          f"own allocations, not the C++ buffers)")
    res = hl.simulate(cfg, road=road, t_end=T_END, dt=DT)
    held = sum(v.nbytes for k, v in vars(res).items() if k in hl.Result._ARRAYS)
    print(f"the same run as called by default (outputs=\"states\"): {held / 1e6:.2f} MB until a derived array is read")

    print("\n## Issue 6 targets, from the numbers above\n")
    if lsoda is not None:
        print(f"- >= 200x faster than scipy LSODA: dopri5 {lsoda / runs['dopri5'][0]:.0f}x (same tolerances), "
              f"{lsoda / runs['dopri5-eq'][0]:.0f}x (equal accuracy); adams {lsoda / runs['adams'][0]:.0f}x")
    print(f"- within 3x of the RHS floor: dopri5 {floors['dopri5']:.1f}x (same tolerances), "
          f"{floors['dopri5-eq']:.1f}x (equal accuracy); adams {floors['adams']:.1f}x")
    print(f"- 5 presets x 200 frequencies under 2 s: dopri5 {sweeps['dopri5 time']:.2f} s, "
          f"adams {sweeps['adams time']:.2f} s")
    print("\n## Issue 17 targets (items 3 and 4), from the numbers above\n")
    print(f"- a run that asks for states only within 1.5x of its RHS floor: dopri5 {states_floors['dopri5']:.2f}x, "
          f"dopri5 at equal accuracy {states_floors['dopri5-eq']:.2f}x; tsit5 {states_floors['tsit5']:.2f}x; "
          f"adams {states_floors['adams']:.2f}x")
    print(f"- 5 presets x 200 frequencies < 0.5 s on 2 cores: the defaults (continued, rtol 1e-6) "
          f"{sweeps['default time']:.2f} s wall, {sweeps['default cpu']:.2f} s CPU ({sweeps['default load']}); "
          f"dopri5 from rest "
          f"{sweeps['dopri5 time']:.2f} s wall, {sweeps['dopri5 cpu']:.2f} s CPU; adams {sweeps['adams time']:.2f} s")
    print("- a batch of 40 short runs >= 1.8x on 2 threads (wall / CPU of the busiest thread): "
          + "; ".join(f"{m} {o} {s['wall']:.2f}x / {s['cpu']:.2f}x" for (m, o), s in scaling.items()))


if __name__ == "__main__":
    main()
