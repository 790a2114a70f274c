"""Computed checks of the causes the reproduction report gives for its gaps (issue 19).

A cause that is never checked is an excuse. Each gap's cause gets a computation that could
refute it: the rows blamed on quadratic damping a sweep of the harmonic amplitude over the
road range the thesis names (Sec 4.2.2), the rows read off a figure (or given as an
approximate value) the precision the thesis prints, the rows of a lost input the range
that inputs within their stated bounds reach and the identified input's prediction band
(thesis/identification.py), and the rest the computation their cause names."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Dict, List, NamedTuple, Optional, Sequence, Tuple

import numpy as np

from . import identification, reproduction, studies
from ..analysis.frequency_response import Transmissibility
from ..config import PRESETS
from .identification import Fit
from .reproduction import Row, number

#: Sec 4.2.2: "0.005 m ... very good roads", "0.013 m or less" on medium-quality roads;
#: the thesis' own 0.01 m is the report's sweep, not run again.
AMPLITUDES = (0.005, 0.0075, 0.013)


@dataclass(frozen=True)
class Check:
    supported: bool  # does the computation support the cause?
    text: str


class AmplitudeRow(NamedTuple):
    """Where a row blamed on quadratic damping is read off a sweep."""

    chapter: int  # 4 or 5
    config: str  # a preset (Chapter 4) or a damper kind (Chapter 5)
    mode: str  # "bounce" or "roll"
    gravity: bool  # the gravity roll moment
    side: str  # "sprung" or "unsprung"
    what: str  # "frequency", "value" of the peak, or "at_hop": sprung T at wheel hop


#: The results of :func:`amplitude_sweeps`: {row key: {amplitude: value}}, wall time [s],
#: number of sweeps.
AmplitudeSweeps = Tuple[Dict[str, Dict[float, float]], float, int]


def _amplitude_rows() -> Dict[str, AmplitudeRow]:
    """Row key -> (chapter, preset or damper, mode, gravity roll moment, side, what)."""
    out: Dict[str, AmplitudeRow] = {}
    for n in PRESETS:
        out[f"table_4_1_damped_sprung_{n}"] = AmplitudeRow(4, n, "bounce", True, "sprung", "frequency")
        out[f"table_4_1_damped_unsprung_{n}"] = AmplitudeRow(4, n, "bounce", True, "unsprung", "frequency")
        out[f"table_4_2_damped_sprung_{n}_gravity_off"] = AmplitudeRow(4, n, "roll", False, "sprung", "frequency")
        for g in (False, True):
            out[f"table_4_2_damped_unsprung_{n}_gravity_{'on' if g else 'off'}"] = AmplitudeRow(4, n, "roll", g, "unsprung", "frequency")
    out["c5_fixed_bounce_peak"] = AmplitudeRow(5, "fixed", "bounce", False, "sprung", "value")
    out["c5_sprung_at_hop_fixed"] = AmplitudeRow(5, "fixed", "bounce", False, "sprung", "at_hop")
    out["c5_sprung_at_hop_multistage"] = AmplitudeRow(5, "multistage", "bounce", False, "sprung", "at_hop")
    out["c5_unsprung_bounce_resonance_fixed"] = AmplitudeRow(5, "fixed", "bounce", False, "unsprung", "frequency")
    out["c5_unsprung_bounce_resonance_multistage"] = AmplitudeRow(5, "multistage", "bounce", False, "unsprung", "frequency")
    out["c5_unsprung_roll_resonance_fixed"] = AmplitudeRow(5, "fixed", "roll", False, "unsprung", "frequency")
    out["c5_unsprung_roll_resonance_multistage"] = AmplitudeRow(5, "multistage", "roll", False, "unsprung", "frequency")
    return out


AMPLITUDE_ROWS = _amplitude_rows()
#: The amplitude checks' grid: the report's (same spacing, so the same peak refinement)
#: around the body and wheel-hop peaks, without its slow 0.2-0.5 Hz end.
CHECK_FREQUENCIES = studies.SWEEP_FREQUENCIES[(studies.SWEEP_FREQUENCIES >= 0.5) & (studies.SWEEP_FREQUENCIES <= 8.0)]


def _read(tr: Transmissibility, side: str, what: str) -> float:
    from ..analysis.frequency_response import resonances

    pk = resonances(tr)
    if what == "frequency":
        return float(getattr(pk, side).frequency)
    if what == "value":
        return float(getattr(pk, side).value)
    return float(np.interp(pk.unsprung.frequency, tr.freq, tr.sprung))  # sprung T at wheel hop


def amplitude_sweeps(amplitudes: Sequence[float] = AMPLITUDES, progress: bool = False) -> AmplitudeSweeps:
    """({row key: {amplitude: value}} for every row blamed on quadratic damping, wall time
    [s], number of sweeps)."""
    from . import chapter5
    from ..analysis.frequency_response import transmissibility
    from .presets import preset

    t0 = time.perf_counter()
    need = sorted({v[:4] for v in AMPLITUDE_ROWS.values()}, key=str)
    c5 = chapter5.configs(gravity_roll_moment=False)
    sweeps: Dict[Tuple[int, str, str, bool, float], Transmissibility] = {}
    for c, n, mode, g in need:
        cfg = preset(n).replace(gravity_roll_moment=g) if c == 4 else c5[n]
        for a in amplitudes:
            sweeps[(c, n, mode, g, a)] = transmissibility(cfg, CHECK_FREQUENCIES, mode, a, progress=progress, label=n,
                                                          method=studies.METHODS["incompressible"], **studies.SWEEP_SETTINGS)
    out = {k: {a: float(_read(sweeps[(c, n, mode, g, a)], side, what)) for a in amplitudes}
           for k, (c, n, mode, g, side, what) in AMPLITUDE_ROWS.items()}
    return out, time.perf_counter() - t0, len(sweeps)


def amplitude_check(thesis: float, values: Dict[float, float]) -> Check:
    """Does an amplitude of the road range bring the row within 2 % of (or across) the
    thesis' value?"""
    amps = sorted(values)
    rel = [values[a] / thesis - 1 for a in amps]
    text = "amplitude " + ", ".join(f"{1e3 * a:g} mm: {values[a]:.4g}" for a in amps)
    within = [f"{1e3 * a:g} mm" for a, r in zip(amps, rel) if abs(r) <= reproduction.AGREE]
    equal = [f"{1e3 * (a0 + (a1 - a0) * r0 / (r0 - r1)):.1f} mm"
             for a0, a1, r0, r1 in zip(amps[:-1], amps[1:], rel[:-1], rel[1:]) if r0 * r1 < 0]
    if within or equal:
        said = ([f"within 2 % at {', '.join(within)}"] if within else []) + (
            [f"equal (interpolated) at {', '.join(equal)}"] if equal else [])
        return Check(True, f"{text}: the thesis' value, {'; '.join(said)} (the thesis states 10 mm)")
    return Check(False, f"{text}: no amplitude of {1e3 * amps[0]:g}-{1e3 * amps[-1]:g} mm reaches the thesis' value")


def _own_resolution(key: str, value: float) -> float:
    """Our own reading's resolution: half the sweep grid's step where a row is the first
    grid frequency of a divergence (Sec 5.4); interpolated or refined readings 0."""
    if key in ("c5_bounce_identical_below", "c5_roll_identical_below"):
        f = studies.SWEEP_FREQUENCIES
        i = int(np.clip(np.searchsorted(f, value), 1, f.size - 1))
        return 0.5 * float(f[i] - f[i - 1])
    return 0.0


def reading_check(row: Row) -> Check:
    """A value read off a (lost) figure or given approximately: is ours within the
    precision the thesis prints (half a unit of its last digit; the axes were lost with the
    figures) plus our own reading's?"""
    p, own = identification.printed_precision(number(row.thesis), row.key), _own_resolution(row.key, number(row.ours))
    ok = abs(number(row.ours) - number(row.thesis)) <= p + own + 1e-12
    return Check(ok, f"printed {row.thesis:g} reads ±{p:g}" + (f", our grid ±{own:g}" if own else "") +
                 f": ours {number(row.ours):.4g} is {'inside' if ok else 'outside'}")


def derived_ratio_check(row: Row, rows: Sequence[Row]) -> Check:
    """A ratio of two printed thesis numbers (Sec 5.3's multi-stage / fixed) is known only
    to their printed precisions: is ours inside that interval?"""
    by = {r.key: r for r in rows}
    num, den = by[row.key.replace("_ratio", "_multistage")], by[row.key.replace("_ratio", "_fixed")]
    rel = (identification.printed_precision(number(num.thesis), num.key) / number(num.thesis)
           + identification.printed_precision(number(den.thesis), den.key) / number(den.thesis))
    ok = abs(number(row.ours) / number(row.thesis) - 1) <= rel
    return Check(ok, f"{num.thesis:g} / {den.thesis:g} as printed: ±{100 * rel:.1f} %; ours "
                     f"{100 * _relative(row):+.1f} % is {'inside' if ok else 'outside'}")


def lost_input_check(row: Row, fit: Fit) -> Check:
    """A row that uses an identified input: is the thesis' value within the range inputs
    inside the bounds reach, and within two standard uncertainties of our prediction?"""
    lo, hi = fit.ranges.get(row.key, (float("nan"), float("nan")))
    th, ours = number(row.thesis), number(row.ours)
    reach = lo * (1 - reproduction.AGREE) <= th <= hi * (1 + reproduction.AGREE)
    sd = fit.prediction_std.get(row.key, 0.0)
    band = row.key not in fit.lost.calibration and abs(ours - th) <= 2 * sd
    text = f"{fit.lost.figure} inputs within the bounds give {lo:.4g} to {hi:.4g}"
    if row.key not in fit.lost.calibration:
        text += f"; identified {ours:.4g} ± {sd:.2g}"
    if abs(_relative(row)) <= reproduction.AGREE:
        return Check(True, text + ": the identified input gives the thesis' value within 2 %")
    if not reach:
        return Check(False, text + ": no plausible input reaches the thesis' value, the lost input is not the cause")
    if row.key in fit.lost.calibration:
        w = identification.sigma(th, row.key)
        ok = abs(ours - th) <= w
        return Check(ok, text + f"; the fit of its calibration set (chi^2 {fit.chi2:.3g}, {fit.dof} dof) gives {ours:.4g}, "
                     f"{'inside' if ok else 'outside'} the ±{w:.2g} the thesis prints")
    if band:
        return Check(True, text + ": the thesis' value is within two standard uncertainties of the prediction")
    return Check(False, text + ": a plausible input reaches it, the identified one does not (the cause stays open)")


def _relative(row: Row) -> float:
    """``row.relative`` of a numeric row (the checks see no ranking)."""
    rel = row.relative
    if rel is None:
        raise TypeError(f"row: expected a numeric row, got {row.key or row.quantity!r}")
    return rel


def _twin(rows: Sequence[Row], key: str, a: str, b: str) -> Optional[Row]:
    k = key.replace(a, b)
    return next((r for r in rows if r.key == k), None)


def check(row: Row, rows: Sequence[Row], fits: Sequence[Fit], amplitudes: Optional[Dict[str, Dict[float, float]]],
          verdict: Optional[Dict[bool, float]] = None, ranks: Sequence[Row] = ()) -> List[Check]:
    """Every computed check of ``row``'s cause (empty: none applies)."""
    out: List[Check] = []
    cause = row.cause or ""
    rel = row.relative
    if rel is None:
        return out
    if not np.isfinite(number(row.ours)):
        return [Check(False, "no value with this input: the metric finds fewer than two free swings within the run")]
    fit = identification.fit_of(row.key, fits) if row.key else None
    if fit is not None and row.key in fit.ranges:
        out.append(lost_input_check(row, fit))
    if row.key.startswith("c5_step_") and row.key.endswith("_ratio"):
        out.append(derived_ratio_check(row, rows))
    if amplitudes and row.key in amplitudes and "quadratic damping" in cause:
        out.append(amplitude_check(number(row.thesis), amplitudes[row.key]))
    if "read off" in cause or "approximate value" in cause:
        out.append(reading_check(row))
    if "gravity term out" in cause and verdict is not None:
        twin = _twin(rows, row.key, "gravity_on", "gravity_off")
        ok = twin is not None and verdict[False] < verdict[True] and abs(_relative(twin)) <= reproduction.AGREE
        out.append(Check(ok, f"without the gravity term: {twin.ours:.4g} ({100 * _relative(twin):+.1f} %); mean of "
                         f"Table 4.2's sprung rows {100 * verdict[False]:.1f} % off without, {100 * verdict[True]:.1f} % with"
                         if twin is not None else "no twin row"))
    if cause.startswith("reading notes item 6"):
        un = next((r for r in rows if r.quantity == "undamped roll frequency, sprung, Unconnected"), None)
        ok = un is not None and abs(_relative(un)) <= reproduction.AGREE
        out.append(Check(ok, "the same 2-DOF computation gives the unconnected's 0.76 Hz "
                         f"({100 * _relative(un):+.1f} %)" if un is not None else "no unconnected row"))
    if cause.startswith("measurement"):
        comp = [r for r in rows if r.section == "Table 4.3" and r.quantity.startswith("computed")]
        ok = bool(comp) and all(abs(_relative(r)) <= reproduction.AGREE for r in comp)
        out.append(Check(ok, f"the thesis' own computed row of Table 4.3 agrees ({sum(abs(_relative(r)) <= reproduction.AGREE for r in comp)}"
                         f" of {len(comp)} within 2 %): the gap is the bus, not the model"))
    if cause.startswith("the thesis rounds"):
        beta = 9.0
        f = (beta + 1) ** 3 / (beta - 1) ** 3
        ok = abs(number(row.ours) / f - 1) <= reproduction.AGREE
        out.append(Check(ok, f"(beta+1)^3/(beta-1)^3 = {f:.3f} for beta = 9; ours {number(row.ours):.3f}"))
    if cause.startswith("a bound, not a value"):
        ok = number(row.ours) < number(row.thesis)
        out.append(Check(ok, f"{number(row.ours):.3g} {'<' if ok else '>='} {row.thesis:g}: the bound "
                         f"{'holds' if ok else 'fails'}"))
    if cause.startswith("eq (5.7)"):
        from ..analysis import roads

        l1, l2, tau, _, _ = roads.TABLE_5_1["asphalt"]
        f = 20.0 * np.sqrt(tau ** 2 - l2 ** 2) / (2 * np.pi)
        ok = abs(number(row.ours) / f - 1) <= reproduction.AGREE
        out.append(Check(ok, f"eq (5.7)'s second term peaks at v sqrt(tau^2 - lambda_2^2) / (2 pi) = {f:.3f} Hz at "
                         f"20 m/s; ours {number(row.ours):.4g}"))
    if cause.startswith("rounding: Table 3.2"):
        out.append(Check(abs(rel) <= 0.005, f"{100 * rel:+.2f} %: within the 14115/14110 kg rounding"))
    if "\"similar\"" in cause:
        rk = next((r for r in ranks if r.key == "static_arb_largest_roll_stiffness"), None)
        if rk is not None:
            out.append(Check(bool(rk.holds), f"the anti-roll bar's roll stiffness is the largest when rolled: {rk.ours}"))
    return out
