"""The thesis' lost inputs identified from its own numbers (issue 19).

Four inputs were lost with the thesis' figures: the steady turn's rise (Fig 4.1), the
measured lane change (Fig 4.2), the half-sine bump (Fig 4.4) and the rounded step (Fig
4.5). For each, a few free parameters (bounded by what the thesis' text allows) are fitted
to a small named *calibration* set of thesis numbers; every other row that uses the input
is a *prediction*, computed with the fitted input and never used in the fit. The model
itself is never tuned: only the inputs' parameters move, inside their stated bounds.

The fit is weighted least squares (scipy's ``least_squares``, bounded, in log coordinates
normalised to the bounds) from the documented default and a few seeded random starts. Each
residual is (ours - thesis) / sigma with sigma the precision the thesis prints (half a unit
of its last digit, at least 1 %: a value read off a figure). The parameters' standard
uncertainty is the linearised one, (J^T J)^-1 scaled by the reduced chi-square when the
fit has degrees of freedom left; it is propagated to every prediction row the same way.

The other causes of the gaps are checked in thesis/causes.py."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

from . import reproduction, studies
from .reproduction import number
from .._typing import FloatArray
from ..config import G

SEED = 19  #: the random starts of every fit (issue 19)
STARTS = 3  #: seeded random starts beside the documented default
MAX_NFEV = 30  #: model evaluations per start (least_squares' budget)
RANGE_POINTS = 5  #: grid points per parameter (log-spaced) for the plausible range of each row


@dataclass(frozen=True)
class Parameter:
    name: str  # keyword of studies.inputs
    lower: float
    upper: float
    unit: str
    reason: str  # why these bounds, from the thesis' text
    fitted: bool = True  # False: held at the default in the fit, spanned in the range check


@dataclass(frozen=True)
class LostInput:
    name: str
    figure: str
    study: str  # the study whose input it is (studies.INPUTS); others share it (see also)
    also: Tuple[str, ...]  # other studies that use the same input
    parameters: Tuple[Parameter, ...]
    calibration: Tuple[str, ...]  # row keys fitted
    uses: Tuple[str, ...]  # key prefixes of every row (numbers, rankings) that uses the input
    rows: Callable[[Dict[str, float]], List[reproduction.Row]]  # overrides -> the rows that need only this input

    def defaults(self) -> Dict[str, float]:
        return {p.name: float(studies.INPUTS[self.study][p.name]) for p in self.parameters}


def _steady_turn_rows(ov: Dict[str, float]) -> List[reproduction.Row]:
    runs = reproduction.run_study("steady_turn", ov)
    return reproduction.numbers_steady_turn({"runs": {"steady_turn": runs},
                                             "summary": {"steady_turn": studies.summary(runs)}})


def _lane_change_rows(ov: Dict[str, float]) -> List[reproduction.Row]:
    runs = reproduction.run_study("lane_change", ov)
    return reproduction.numbers_lane_change({"runs": {"lane_change": runs},
                                             "summary": {"lane_change": studies.summary(runs)}})


def _bump_rows(ov: Dict[str, float]) -> List[reproduction.Row]:
    runs = reproduction.run_study("in_phase_bump", ov)
    return reproduction.numbers_in_phase_bump({"runs": {"in_phase_bump": runs},
                                               "summary": {"in_phase_bump": studies.summary(runs)}})


def _step_rows(ov: Dict[str, float]) -> List[reproduction.Row]:
    from . import chapter5

    return reproduction.numbers5_step({"step": chapter5.compare("right_wheel_step", **ov)})


LOST_INPUTS: Tuple[LostInput, ...] = (
    LostInput(
        "steady turn's rise", "Fig 4.1", "steady_turn", (),
        (Parameter("rate", 1.0, 20.0, "1/s", "a steady turn entered in 0.2-4 s (90 % rise 3.89/rate): Sec 4.2.1 "
                   "calls it a rounded step, the final 2.5 m/s^2 is stated"),),
        ("steady_turn_roll_frequency_unconnected",),
        ("steady_turn_",), _steady_turn_rows),
    LostInput(
        "measured lane change", "Fig 4.2", "lane_change", (),
        (Parameter("amplitude", 0.25 * G, 0.35 * G, "m/s^2", "Sec 4.2.1: a maximum of \"0.3 g\", printed to one digit"),
         Parameter("frequency", 0.2, 0.4, "Hz", "Sec 4.2.1: \"of the order of 0.3 Hz\"; one datum fits one parameter, "
                   "so it stays at 0.3 Hz in the fit and spans its range in the range check", fitted=False)),
        ("lane_change_peak_roll_unconnected",),
        ("lane_change_", "c5_lane_change"), _lane_change_rows),
    LostInput(
        "half-sine bump", "Fig 4.4", "in_phase_bump", ("out_of_phase_bump",),
        (Parameter("height", 0.01, 0.10, "m", "Sec 4.2.2: road undulations are 0.005-0.013 m, a bump is an obstacle "
                   "above that; 0.1 m already lifts the thesis' tyres several times over (NOTES.md item 9)"),
         Parameter("duration", 0.05, 0.5, "s", "a 1-10 m long bump at Chapter 5's 20 m/s")),
        ("in_phase_bump_acceleration_ratio_IC-2", "in_phase_bump_acceleration_ratio_IC-3"),
        ("in_phase_", "out_of_phase_"), _bump_rows),
    LostInput(
        "rounded step", "Fig 4.5", "right_wheel_step", (),
        (Parameter("height", 0.01, 0.10, "m", "as the bump: above the 0.013 m undulations of Sec 4.2.2, at most a "
                   "0.1 m kerb"),
         Parameter("rate", 4.0, 200.0, "1/s", "a step rises faster than the body's ~1 s period (90 % in under 1 s) "
                   "and no faster than a tyre's ~0.2 m contact patch passes it at 20 m/s (~0.02 s)")),
        ("c5_step_vertical_velocity_fixed", "c5_step_roll_velocity_fixed", "c5_step_vertical_acceleration_fixed",
         "c5_step_roll_acceleration_fixed"),
        ("step_", "c5_step_"), _step_rows),
)


#: Thesis numbers printed with a trailing zero, which a float loses: key -> half a unit of
#: the printed last digit ("1.0 rad/s^2", Sec 5.3).
PRINTED = {"c5_step_roll_acceleration_multistage": 0.05}


def printed_precision(value: float, key: str = "") -> float:
    """Half a unit of the last digit the thesis prints (0.14 -> 0.005, 1.5 -> 0.05)."""
    if key in PRINTED:
        return PRINTED[key]
    text = repr(float(value))
    decimals = len(text.split(".")[1].rstrip("0")) if "." in text else 0
    return 0.5 * 10.0 ** (-decimals)


def sigma(value: float, key: str = "") -> float:
    """The weight of a thesis number in a fit: its printed precision, at least 1 %."""
    return max(printed_precision(value, key), 0.01 * abs(value))


# -- the fit -------------------------------------------------------------------------------------

@dataclass
class Fit:
    lost: LostInput
    values: Dict[str, float]  # fitted (and held) parameters
    std: Dict[str, float]  # their standard uncertainty (fitted ones)
    at_bound: List[str]
    calibration: Dict[str, Tuple[float, float]]  # key -> (thesis, ours)
    prediction_std: Dict[str, float]  # key -> sigma of ours, propagated
    ranges: Dict[str, Tuple[float, float]]  # key -> (min, max) over the plausible box
    chi2: float
    dof: int
    evaluations: int
    seconds: float
    identifiable: bool = True
    starts: List[Tuple[Dict[str, float], float]] = field(default_factory=list)  # (start, final cost)


class _Model:
    """The rows of one lost input as a function of its fitted parameters, counted."""

    def __init__(self, lost: LostInput) -> None:
        self.lost = lost
        self.fitted = [p for p in lost.parameters if p.fitted]
        self.held = {p.name: float(studies.INPUTS[lost.study][p.name]) for p in lost.parameters if not p.fitted}
        self.lo: FloatArray = np.log([p.lower for p in self.fitted])
        self.hi: FloatArray = np.log([p.upper for p in self.fitted])
        self.evaluations = 0

    def x(self, u: npt.ArrayLike) -> FloatArray:
        return np.exp(self.lo + np.asarray(u, float) * (self.hi - self.lo))

    def u(self, x: npt.ArrayLike) -> FloatArray:
        log_x: FloatArray = np.log(np.asarray(x, float))
        return (log_x - self.lo) / (self.hi - self.lo)

    def overrides(self, x: FloatArray) -> Dict[str, float]:
        return {**self.held, **{p.name: float(v) for p, v in zip(self.fitted, x)}}

    def rows(self, overrides: Dict[str, float]) -> Dict[str, reproduction.Row]:
        self.evaluations += 1
        return {r.key: r for r in self.lost.rows(overrides)}

    def residuals(self, u: npt.ArrayLike) -> FloatArray:
        rows = self.rows(self.overrides(self.x(u)))
        return np.array([(number(rows[k].ours) - number(rows[k].thesis)) / sigma(number(rows[k].thesis), k)
                         for k in self.lost.calibration])


def _finite(rows: Dict[str, reproduction.Row]) -> Dict[str, float]:
    return {k: float(r.ours) for k, r in rows.items() if isinstance(r.ours, float) and math.isfinite(r.ours)}


def fit(lost: LostInput, seed: int = SEED, starts: int = STARTS, max_nfev: int = MAX_NFEV) -> Fit:
    """Fit ``lost``'s free parameters to its calibration rows; propagate to the rest."""
    from scipy.optimize import least_squares

    t0 = time.perf_counter()
    m = _Model(lost)
    n = len(m.fitted)
    rng = np.random.default_rng(seed)
    u_default = m.u([lost.defaults()[p.name] for p in m.fitted])
    tried, best = [], None
    for u0 in [u_default] + [rng.uniform(0.05, 0.95, n) for _ in range(starts)]:
        # scipy documents diff_step as a float or an array; its stubs know only the array.
        sol = least_squares(m.residuals, u0, bounds=(0.0, 1.0), diff_step=1e-2,  # type: ignore[arg-type]
                            max_nfev=max_nfev, x_scale=1.0)
        tried.append(({p.name: float(v) for p, v in zip(m.fitted, m.x(u0))}, float(2 * sol.cost)))
        if best is None or sol.cost < best.cost:
            best = sol
    assert best is not None  # the documented default is always a start
    x = m.x(best.x)
    # Central differences in u at the optimum (one-sided at a bound): the calibration
    # residuals' Jacobian and every numeric row's sensitivity.
    base = _finite(m.rows(m.overrides(x)))
    h = 0.02
    jac = {k: np.zeros(n) for k in base}
    for j in range(n):
        up, dn = best.x.copy(), best.x.copy()
        up[j], dn[j] = min(1.0, best.x[j] + h), max(0.0, best.x[j] - h)
        ru, rd = _finite(m.rows(m.overrides(m.x(up)))), _finite(m.rows(m.overrides(m.x(dn))))
        for k in base:
            if k in ru and k in rd:
                jac[k][j] = (ru[k] - rd[k]) / (up[j] - dn[j])
            else:
                jac[k][j] = np.nan
    rows = m.rows(m.overrides(x))
    J = np.array([jac[k] / sigma(number(rows[k].thesis), k) for k in lost.calibration])
    r = np.array([(number(rows[k].ours) - number(rows[k].thesis)) / sigma(number(rows[k].thesis), k)
                  for k in lost.calibration])
    chi2, dof = float(r @ r), len(lost.calibration) - n
    jtj = J.T @ J
    identifiable = bool(np.all(np.isfinite(jtj)) and np.linalg.cond(jtj) < 1e10)
    cov_u = (np.linalg.inv(jtj) if identifiable else np.full((n, n), np.inf)) * (max(1.0, chi2 / dof) if dof > 0 else 1.0)
    dxdu = x * (m.hi - m.lo)  # x = exp(lo + u (hi - lo))
    std = {p.name: float(math.sqrt(cov_u[j, j]) * dxdu[j]) for j, p in enumerate(m.fitted)}
    pred_std = {}
    for k, g in jac.items():
        if k in lost.calibration:
            continue
        pred_std[k] = float(math.sqrt(max(0.0, float(g @ cov_u @ g)))) if identifiable and np.all(np.isfinite(g)) else float("inf")
    at_bound = [p.name for p, u in zip(m.fitted, best.x) if u < 1e-3 or u > 1 - 1e-3]
    ranges = plausible_ranges(lost, m)
    for k, v in base.items():  # the fitted input is a plausible one too
        lo, hi = ranges.get(k, (v, v))
        ranges[k] = (min(lo, v), max(hi, v))
    return Fit(lost, m.overrides(x), std, at_bound, {k: (number(rows[k].thesis), number(rows[k].ours))
               for k in lost.calibration},
               pred_std, ranges, chi2, dof, m.evaluations, time.perf_counter() - t0, identifiable, tried)


def plausible_ranges(lost: LostInput, model: Optional[_Model] = None) -> Dict[str, Tuple[float, float]]:
    """(min, max) of every numeric row over a grid spanning every parameter's bounds (held
    ones too): whether any plausible input reaches a thesis value."""
    m = model or _Model(lost)
    axes = [np.exp(np.linspace(math.log(p.lower), math.log(p.upper), RANGE_POINTS)) for p in lost.parameters]
    grid = np.meshgrid(*axes, indexing="ij")
    out: Dict[str, Tuple[float, float]] = {}
    for point in zip(*(g.ravel() for g in grid)):
        vals = _finite(m.rows({p.name: float(v) for p, v in zip(lost.parameters, point)}))
        for k, v in vals.items():
            lo, hi = out.get(k, (v, v))
            out[k] = (min(lo, v), max(hi, v))
    return out


def identify(seed: int = SEED) -> List[Fit]:
    return [fit(lost, seed=seed) for lost in LOST_INPUTS]


def identified_inputs(fits: Sequence[Fit]) -> reproduction.Inputs:
    """{study: overrides} for reproduction.compute(inputs=...), every study of each input."""
    out: reproduction.Inputs = {}
    for f in fits:
        for s in (f.lost.study,) + f.lost.also:
            out[s] = dict(f.values)
    return out


def role(key: str, fits: Sequence[Fit]) -> str:
    """"calibration", "prediction" (uses an identified input, never fitted) or ""."""
    for f in fits:
        if key in f.lost.calibration:
            return "calibration"
    for f in fits:
        if any(key.startswith(p) for p in f.lost.uses):
            return "prediction"
    return ""


def fit_of(key: str, fits: Sequence[Fit]) -> Optional[Fit]:
    for f in fits:
        if key in f.lost.calibration or any(key.startswith(p) for p in f.lost.uses):
            return f
    return None
