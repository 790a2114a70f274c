"""What the default call costs and what reading a derived array adds.

hl.simulate records the states only by default; the derived arrays (pressures, forces,
flows, ...) are computed on first access, all at once, in C++, with the run's findings.
For the roll plane and the full vehicle on IC-3 (10 s out-of-phase bump, output every
1 ms, the incompressible fidelity) this prints, best of --repeat each, measured in this run:

- the default call, the same call recording every array during the run (outputs="all"),
  and their ratio;
- the first access to a derived array after the default call: the C++ derivation per
  sample in units of one right-hand-side evaluation (hl._core.rhs_cost, measured beside
  it; the target is at most 2), and the findings' Python time;
- the states-only run's own cost in RHS evaluations, for scale.

    python benchmarks/derived_cost.py [--repeat 7]
"""
from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path

import hydrolink as hl
from hydrolink._machine import describe

sys.path.insert(0, str(Path(__file__).resolve().parent))
from run import best  # noqa: E402  (the benchmarks' one timing helper)

T_END, DT = 10.0, 1e-3


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    warnings.simplefilter("ignore", hl.ModelValidityWarning)  # the findings are timed, not read
    road = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")
    cfg = hl.preset("IC-3")
    cases = [("roll plane", lambda **kw: hl.simulate(cfg, road=road, t_end=T_END, dt=DT, **kw), cfg.model),
             ("full vehicle", lambda **kw: hl.simulate(hl.FullVehicle.from_roll_plane(cfg), road=road, speed=20.0, t_end=T_END,
                                                            dt=DT, **kw), hl.FullVehicle.from_roll_plane(cfg).model)]
    print(f"# derived-array cost — {describe()}")
    print(f"# command: python benchmarks/derived_cost.py --repeat {args.repeat}; best of {args.repeat}\n")
    print("| vehicle | default call [ms] | outputs=\"all\" [ms] | all / default | first access: derive [ms] "
          "| derive per sample [RHS evals] | findings [ms] | default call [RHS evals per sample] |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for name, run, model in cases:
        w_default, res = best(run, args.repeat)
        w_all, _ = best(lambda: run(outputs="all"), args.repeat)
        rows = len(res.t)
        derives, finds = [], []
        for _ in range(args.repeat):
            r = run()
            r.__dict__["_emit_as"] = None  # time the C++ derivation alone, then the findings
            t0 = time.perf_counter()
            r.derive()
            t1 = time.perf_counter()
            r.warnings  # noqa: B018
            derives.append(t1 - t0)
            finds.append(time.perf_counter() - t1)
        rhs = min(hl._core.rhs_cost(model, road, None, 300_000)[0] for _ in range(3))
        d = min(derives)
        print(f"| {name} | {1e3 * w_default:.2f} | {1e3 * w_all:.2f} | {w_all / w_default:.2f}x | {1e3 * d:.2f} | "
              f"{d / rows / rhs:.2f} | {1e3 * min(finds):.2f} | {w_default / rows / rhs:.2f} |")
    print(f"\none RHS evaluation: {1e9 * rhs:.0f} ns (the full vehicle's, the last measured); {rows} samples a run")


if __name__ == "__main__":
    main()
