"""The report's two readings of the thesis (issue 19): the documented default inputs and
the ones identified from the thesis' own numbers (thesis/identification.py), every gap's
cause checked (thesis/causes.py), and the counts of the report's summary."""

from __future__ import annotations

import time
from typing import Dict, List, Optional, Sequence, TypedDict

from . import causes, reproduction
from .reproduction import Chapter4, Chapter5, Row
from .identification import SEED, Fit, identified_inputs, identify, role


def row_id(row: Row) -> str:
    """A row's stable id: its key, or section and quantity."""
    return row.key or f"{row.section}|{row.quantity}"


def _agrees(row: Row) -> bool:
    return row.relative is not None and abs(row.relative) <= reproduction.AGREE


def tally(rows: Sequence[Row], rows_id: Sequence[Row], fits: Sequence[Fit], supported: Dict[str, Optional[bool]]) -> Dict[str, int]:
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


def tally_rankings(ranks: Sequence[Row], ranks_id: Sequence[Row], fits: Sequence[Fit]) -> Dict[str, int]:
    pred = [b for b in ranks_id if role(b.key, fits) == "prediction"]
    return {"rankings": len(ranks), "default_hold": sum(bool(r.holds) for r in ranks),
            "identified_hold": sum(bool(r.holds) for r in ranks_id), "prediction": len(pred),
            "prediction_hold": sum(bool(r.holds) for r in pred)}


class Readings(TypedDict):
    """What :func:`both_readings` returns."""

    fits: List[Fit]  #: one per lost input (identification.LOST_INPUTS)
    t_fit: float  #: wall time of the fits [s]
    seed: int
    rows: List[Row]  #: Chapters 3-4's numbers, default inputs
    rows5: List[Row]  #: Chapter 5's, default inputs
    ranks: List[Row]  #: Chapters 3-4's rankings, default inputs
    ranks5: List[Row]
    rows_id: List[Row]  #: the same with the identified inputs
    rows5_id: List[Row]
    ranks_id: List[Row]
    ranks5_id: List[Row]
    t_amp: float  #: wall time of the amplitude checks' sweeps [s]
    n_amp: int  #: their number
    checks: Dict[str, List[causes.Check]]  #: row_id -> every computed check of its cause
    tally: Dict[str, Dict[str, int]]  #: chapter ("3-4", "5") -> counts (TALLY_COLUMNS)
    tally_rankings: Dict[str, Dict[str, int]]  #: chapter -> counts (TALLY_RANKING_COLUMNS)


def both_readings(d: Chapter4, d5: Chapter5, seed: int = SEED, progress: bool = False) -> Readings:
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
    rows, rows5 = reproduction.numbers(d), reproduction.numbers5(d5)
    ranks, ranks5 = reproduction.rankings(d), reproduction.rankings5(d5)
    rows_id, rows5_id = reproduction.numbers(d_id), reproduction.numbers5(d5_id)
    ranks_id, ranks5_id = reproduction.rankings(d_id), reproduction.rankings5(d5_id)
    amps, t_amp, n_amp = causes.amplitude_sweeps(progress=progress)
    by_key = {r.key: r for r in rows + rows5 if r.key}
    for k, by in amps.items():  # the thesis' 0.01 m: the report's own sweep (test_identification
        by[0.01] = reproduction.number(by_key[k].ours)  # checks that the checks' grid reads it the same)
    verdict = reproduction.gravity_verdict(d)
    checks: Dict[str, List[causes.Check]] = {}
    for rs, rks in ((rows_id, ranks_id), (rows5_id, ranks5_id)):
        for r in rs:
            checks[row_id(r)] = causes.check(r, rs, fits, amps, verdict, rks)
    supported = {k: any(c.supported for c in cs) if cs else None for k, cs in checks.items()}
    return {"fits": fits, "t_fit": t_fit, "seed": seed, "rows": rows, "rows5": rows5, "ranks": ranks, "ranks5": ranks5,
            "rows_id": rows_id, "rows5_id": rows5_id, "ranks_id": ranks_id, "ranks5_id": ranks5_id,
            "t_amp": t_amp, "n_amp": n_amp, "checks": checks,
            "tally": {"3-4": tally(rows, rows_id, fits, supported), "5": tally(rows5, rows5_id, fits, supported)},
            "tally_rankings": {"3-4": tally_rankings(ranks, ranks_id, fits), "5": tally_rankings(ranks5, ranks5_id, fits)}}


TALLY_COLUMNS = ("numbers", "default_within", "calibration", "calibration_within", "prediction", "prediction_within",
                 "other", "other_within", "still_out", "still_out_supported")
TALLY_RANKING_COLUMNS = ("rankings", "default_hold", "identified_hold", "prediction", "prediction_hold")


def tally_by_input(b: Readings) -> Dict[str, Dict[str, int]]:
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
