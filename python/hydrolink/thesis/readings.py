"""The report's two readings of the thesis (issue 19): the documented default inputs and
the ones identified from the thesis' own numbers (thesis/identification.py), every gap's
cause checked (thesis/causes.py), and the counts of the report's summary."""

from __future__ import annotations

import time
from typing import Dict, Optional, Sequence

from . import causes, reproduction
from .identification import SEED, Fit, identified_inputs, identify, role


def row_id(row) -> str:
    """A row's stable id: its key, or section and quantity."""
    return row.key or f"{row.section}|{row.quantity}"


def _agrees(row) -> bool:
    return row.relative is not None and abs(row.relative) <= reproduction.AGREE


def tally(rows, rows_id, fits: Sequence[Fit], supported: Dict[str, Optional[bool]]) -> Dict[str, int]:
    """The summary's counts of one chapter from its rows in both readings (same order):
    numbers, within 2 % with the default inputs, calibration / prediction rows (identified
    inputs) and within 2 %, the others, the rows still out and those whose cause a computed
    check supports (``supported``: row key -> verdict, None without a check)."""
    num = [(a, b) for a, b in zip(rows, rows_id) if a.relative is not None]
    c = {"numbers": len(num), "default_within": sum(_agrees(a) for a, _ in num)}
    for r in ("calibration", "prediction", ""):
        sel = [b for a, b in num if role(a.key, fits) == r]
        name = r or "other"
        c[f"{name}"], c[f"{name}_within"] = len(sel), sum(_agrees(b) for b in sel)
    out = [b for _, b in num if not _agrees(b)]
    c["still_out"] = len(out)
    c["still_out_supported"] = sum(bool(supported.get(row_id(b))) for b in out)
    return c


def tally_rankings(ranks, ranks_id, fits: Sequence[Fit]) -> Dict[str, int]:
    pred = [b for b in ranks_id if role(b.key, fits) == "prediction"]
    return {"rankings": len(ranks), "default_hold": sum(bool(r.holds) for r in ranks),
            "identified_hold": sum(bool(r.holds) for r in ranks_id), "prediction": len(pred),
            "prediction_hold": sum(bool(r.holds) for r in pred)}


def both_readings(d, d5, seed: int = SEED, progress: bool = False) -> dict:
    """The report's identified reading beside the default one: fit the lost inputs,
    recompute every study with them (statics and sweeps, which use no lost input, are
    reused from ``d``, ``d5``), check every gap's cause, count. Used by
    scenarios/reproduce_thesis.py --identify and by the test that regenerates its counts."""
    t0 = time.perf_counter()
    fits = identify(seed=seed)
    t_fit = time.perf_counter() - t0
    inputs = identified_inputs(fits)
    d_id = reproduction.compute(inputs=inputs, reuse=d)
    d5_id = reproduction.compute5(inputs=inputs, reuse=d5)
    out = {"fits": fits, "t_fit": t_fit, "seed": seed,
           "rows": reproduction.numbers(d), "rows5": reproduction.numbers5(d5),
           "ranks": reproduction.rankings(d), "ranks5": reproduction.rankings5(d5),
           "rows_id": reproduction.numbers(d_id), "rows5_id": reproduction.numbers5(d5_id),
           "ranks_id": reproduction.rankings(d_id), "ranks5_id": reproduction.rankings5(d5_id)}
    amps, out["t_amp"], out["n_amp"] = causes.amplitude_sweeps(progress=progress)
    by_key = {r.key: r for r in out["rows"] + out["rows5"] if r.key}
    for k, by in amps.items():  # the thesis' 0.01 m: the report's own sweep (test_identification
        by[0.01] = float(by_key[k].ours)  # checks that the checks' grid reads it the same)
    verdict = reproduction.gravity_verdict(d)
    checks = {}
    for rs, rks in ((out["rows_id"], out["ranks_id"]), (out["rows5_id"], out["ranks5_id"])):
        for r in rs:
            checks[row_id(r)] = causes.check(r, rs, fits, amps, verdict, rks)
    out["checks"] = checks
    supported = {k: any(c.supported for c in cs) if cs else None for k, cs in checks.items()}
    out["tally"] = {"3-4": tally(out["rows"], out["rows_id"], fits, supported),
                    "5": tally(out["rows5"], out["rows5_id"], fits, supported)}
    out["tally_rankings"] = {"3-4": tally_rankings(out["ranks"], out["ranks_id"], fits),
                             "5": tally_rankings(out["ranks5"], out["ranks5_id"], fits)}
    return out


TALLY_COLUMNS = ("numbers", "default_within", "calibration", "calibration_within", "prediction", "prediction_within",
                 "other", "other_within", "still_out", "still_out_supported")
TALLY_RANKING_COLUMNS = ("rankings", "default_hold", "identified_hold", "prediction", "prediction_hold")


def tally_by_input(b: dict) -> Dict[str, Dict[str, int]]:
    """Per lost input: its calibration and prediction rows within 2 % (identified), its
    prediction rows within 2 % with the default input, and its rankings that hold in
    both readings."""
    from .identification import fit_of

    out = {}
    for f in b["fits"]:
        c = dict.fromkeys(("calibration", "calibration_within", "prediction", "prediction_within",
                           "prediction_default_within", "rankings", "rankings_default_hold", "rankings_identified_hold"), 0)
        for a, r in zip(b["rows"] + b["rows5"], b["rows_id"] + b["rows5_id"]):
            if a.relative is None or fit_of(a.key, b["fits"]) is not f:
                continue
            k = role(a.key, b["fits"])
            c[k] += 1
            c[f"{k}_within"] += _agrees(r)
            if k == "prediction":
                c["prediction_default_within"] += _agrees(a)
        for a, r in zip(b["ranks"] + b["ranks5"], b["ranks_id"] + b["ranks5_id"]):
            if fit_of(a.key, b["fits"]) is f:
                c["rankings"] += 1
                c["rankings_default_hold"] += bool(a.holds)
                c["rankings_identified_hold"] += bool(r.holds)
        out[f.lost.name] = c
    return out
