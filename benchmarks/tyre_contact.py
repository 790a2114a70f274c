"""Accuracy and cost of the tyre contact law's rounding (docs/model.md, "Tyre contact").

For each case the reference is the exact kink (tyre_contact_smoothing = 0) at rtol 1e-11;
(the compressible fidelity through the 0.3 m obstacle, with its cavitation, is too slow
at that tolerance for a benchmark: left out). The rows give the largest error of the axle bounce and the body roll over the run (as a
share of their peak), the time off the ground against the reference, and the solver's cost
at the default tolerances (rtol 1e-8, atol 1e-10) and method, the wall time of the default
call (the states; the arrays read after it, off the clock). Run:

    PYTHONPATH=$PWD/python python benchmarks/tyre_contact.py
"""

from __future__ import annotations

import time
import warnings

import numpy as np

import hydrolink as hl

CASES = {  # name: (config, road, fidelities)
    "IC-3, 0.3 m half-sine under the left wheel": (hl.preset("IC-3"), hl.excitation.half_sine(0.3, 0.2, 0.1, "left"),
                                                   ("incompressible",)),
    "IC-1, the thesis' 0.05 m in-phase half-sine": (hl.preset("IC-1"), hl.excitation.half_sine(0.05, 0.2, 0.1),
                                                    ("incompressible", "compressible")),
}
WIDTHS = (0.0, 0.001, 0.01, 0.05)
T_END, DT = 3.0, 1e-3


def run(cfg: hl.Config, road: hl.excitation.RoadInput, fidelity: str, **tol: float) -> tuple[hl.Result, float, int, int]:
    best = np.inf
    for _ in range(3):  # the shortest of three: a shared machine's noise
        t0 = time.perf_counter()
        res = hl.simulate(cfg, road=road, t_end=T_END, dt=DT, fidelity=fidelity, **tol)  # type: ignore[arg-type]
        best = min(best, time.perf_counter() - t0)
    return res, best, int(res.stats["steps"]), int(res.stats["rhs_evals"])


def main() -> None:
    warnings.simplefilter("ignore", hl.ModelValidityWarning)  # these runs lift off and hit stops on purpose
    print("| case | fidelity | w (share of static load) | axle bounce error | body roll error | "
          "time off ground (ref) | steps | RHS evals | wall [ms] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, (cfg, road, fidelities) in CASES.items():
        for fidelity in fidelities:
            ref, _, _, _ = run(cfg.replace(tyre_contact_smoothing=0.0), road, fidelity, rtol=1e-11, atol=1e-13,
                               max_steps=10_000_000)
            off_ref = (~ref.in_contact).sum(axis=0).max() * DT
            for w in WIDTHS:
                res, wall, steps, evals = run(cfg.replace(tyre_contact_smoothing=w), road, fidelity)
                eb = np.abs(res.q[:, 2] - ref.q[:, 2]).max() / np.abs(ref.q[:, 2]).max()
                peak_roll = np.abs(ref.q[:, 1]).max()  # 0 (round-off) under a bump under both wheels
                er = np.abs(res.q[:, 1] - ref.q[:, 1]).max() / peak_roll if peak_roll > 1e-9 else float("nan")
                off = (~res.in_contact).sum(axis=0).max() * DT
                print(f"| {name} | {fidelity} | {w:g} | {eb:.1e} | {'-' if np.isnan(er) else f'{er:.1e}'} | {off:.3f} s ({off_ref:.3f} s) | "
                      f"{steps} | {evals} | {1e3 * wall:.1f} |")


if __name__ == "__main__":
    main()
