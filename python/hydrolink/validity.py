"""When a result or a parameter leaves the range the model was made for.

``ModelValidityWarning`` is the one warning category of hydrolink's validity findings: a
run whose assumptions broke (cavitation in the incompressible fidelity, angles beyond the
small-angle equations, a tyre off the ground, an end stop reached, ...) and a parameter
outside the range any road vehicle of this kind has (a hint that a unit is wrong). It is a
``UserWarning``, so ``warnings.simplefilter("ignore", hl.ModelValidityWarning)`` silences it
and ``"error"`` makes it an exception, as for any Python warning.

Every ``hl.Result`` and ``hl.FullResult`` carries ``res.warnings``: a list of
:class:`Finding` from the detectors below, one per condition that held (:data:`CONDITIONS`,
bounds in docs/model.md, "Where the model's assumptions break"). ``hl.simulate``
emits one ``ModelValidityWarning`` summarising them; inside
:func:`collecting` they keep them on the result only (the thesis studies do: their runs are
the thesis' reading on purpose). :func:`flags` gives the ``flag_<condition>`` columns of
``hl.metrics.ride_metrics`` and the batch tables.
"""

from __future__ import annotations

import contextlib
import contextvars
import math
import warnings
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Dict, List, NamedTuple, Optional, Protocol, Tuple

import numpy as np
import numpy.typing as npt

from . import _core
from .validity_warning import ModelValidityWarning

if TYPE_CHECKING:
    from .compressible import CompressibleHydraulics

__all__ = ["ModelValidityWarning", "Finding", "CONDITIONS", "SMALL_ANGLE_BOUND", "LAMINAR_REYNOLDS",
           "DAMPER_VELOCITY_RANGE", "MS_SPACING", "collecting", "is_collecting", "detect", "flags", "emit", "summary"]


class Vehicle(Protocol):
    """What the detectors read of the vehicle that ran (a Config and a FullVehicle alike)."""

    @property
    def tyre_lift_off(self) -> bool: ...

    @property
    def compressible(self) -> CompressibleHydraulics: ...


#: The conditions a finding may name (the ``flag_<condition>`` columns, in this order).
CONDITIONS = ("cavitation", "large_angle", "tyre_lift_off", "end_stop", "turbulent_pipe", "damper_range", "input_coverage")

#: rad, the small-angle bound: cos x departs from the equations' 1 by 1 % (arccos 0.99 =
#: 0.1415 rad); -, the laminar pipe law's transition Reynolds number (eq 2.38, Sec. 3.7);
#: m/s, the strut velocities the multi-stage damper's characteristic is given for (Sec. 5.2):
#: the core's numbers (cpp/include/hydrolink/runs/validity_bounds.hpp says why each), which
#: the FMU's findings use too.
SMALL_ANGLE_BOUND: float = _core.SMALL_ANGLE_BOUND
LAMINAR_REYNOLDS: float = _core.LAMINAR_REYNOLDS
DAMPER_VELOCITY_RANGE: float = _core.DAMPER_VELOCITY_RANGE
#: s. A sampled input whose median sample spacing is at least this and whose record is at
#: least MS_SPAN_RATIO times longer than the run looks like a record in milliseconds (1 ms
#: samples read as 1 s apart): a road or a manoeuvre sampled every 0.5 s or more misses
#: every body and axle mode (1-12 Hz).
MS_SPACING = 0.5
MS_SPAN_RATIO = 100.0


@dataclass(frozen=True)
class Finding:
    """One condition under which the model's assumptions broke during a run."""

    condition: str  #: -, one of :data:`CONDITIONS`
    message: str  #: -, what happened, where, and the bound used
    first_time: float  #: s, when it first happened
    duration: float  #: s, how long it held in total (sample cells)
    extent: float  #: how far: the worst value reached, in ``unit``
    unit: str  #: -, the unit of ``extent``
    advice: str  #: -, what to do
    spans: Tuple[Tuple[float, float], ...] = ()  #: s, the (start, end) intervals where it held

    def __str__(self) -> str:
        return f"{self.condition}: {self.message} ({self.advice})"


class _Run(Protocol):
    """What the detectors read of a Result or a FullResult."""

    t: npt.NDArray[np.float64]
    q: npt.NDArray[np.float64]
    zd: npt.NDArray[np.float64]
    p1: npt.NDArray[np.float64]
    p2: npt.NDArray[np.float64]
    orifice_flow: npt.NDArray[np.float64]
    pipe_reynolds: npt.NDArray[np.float64]
    cavitating: npt.NDArray[np.bool_]
    in_contact: npt.NDArray[np.bool_]
    stop_force: npt.NDArray[np.float64]
    fidelity: str


class Station(NamedTuple):
    """A station's strut as the damper detector reads it, without a hl.Strut's checks (the
    configuration that ran has passed them)."""

    head_area: float
    rod_side_area: float
    damper: object


class StationStrut(Protocol):
    """What the damper detector reads of a station's strut (a hl.Strut)."""

    @property
    def head_area(self) -> float: ...
    @property
    def rod_side_area(self) -> float: ...
    @property
    def damper(self) -> object: ...


#: The inputs a run used, by the argument's name ("road", "lateral", ...; None: not given).
Inputs = Mapping[str, object]


# -- spans of a boolean mask over the samples ---------------------------------------------------

def _spans(t: npt.NDArray[np.float64], mask: npt.NDArray[np.bool_]) -> Tuple[Tuple[float, float], ...]:
    """The intervals where ``mask`` holds, each sample standing for its cell (half way to
    its neighbours), clipped to the run."""
    if not mask.any():
        return ()
    edges = np.concatenate([[t[0]], 0.5 * (t[1:] + t[:-1]), [t[-1]]])
    m = np.concatenate([[False], mask, [False]]).astype(np.int8)
    starts = np.flatnonzero(np.diff(m) == 1)
    ends = np.flatnonzero(np.diff(m) == -1)  # exclusive sample index
    return tuple((float(edges[a]), float(edges[b])) for a, b in zip(starts, ends))


def _finding(condition: str, t: npt.NDArray[np.float64], mask: npt.NDArray[np.bool_], message: str,
             extent: float, unit: str, advice: str) -> Finding:
    spans = _spans(t, mask)
    first = float(t[np.flatnonzero(mask)[0]])
    return Finding(condition, message, first, float(sum(b - a for a, b in spans)), float(extent), unit, advice, spans)


def _any(mask: npt.NDArray[np.bool_], axis: int) -> npt.NDArray[np.bool_]:
    if axis == 1 and mask.ndim == 2 and mask.shape[1] > 0:
        # Column by column: numpy's any(axis=1) over a few columns costs a reduction per row
        # (30 times slower on a 10 000 x 2 mask).
        rows = np.array(mask[:, 0], dtype=bool)
        for c in range(1, mask.shape[1]):
            rows |= mask[:, c]
        return rows
    return np.asarray(mask.any(axis=axis), dtype=bool)


def _where(names: Sequence[str], columns: npt.NDArray[np.bool_]) -> str:
    return ", ".join(n for n, c in zip(names, columns) if c)


# -- the detectors ------------------------------------------------------------------------------

def _cavitation(res: _Run, vehicle: Vehicle, stations: Sequence[str]) -> List[Finding]:
    if res.fidelity != "incompressible":
        return []  # the compressible fidelity models cavitation
    cav = np.asarray(res.cavitating, bool)
    if not cav.any():
        return []
    lowest = np.minimum(res.p1, res.p2)
    pv = vehicle.compressible.vapour_pressure
    return [_finding("cavitation", res.t, _any(cav, 1),
                     f"absolute chamber pressure below the vapour pressure ({pv / 1e3:g} kPa abs) at "
                     f"{_where(stations, _any(cav, 0))}, lowest {lowest.min() / 1e3:.4g} kPa abs",
                     float(lowest.min()), "Pa abs",
                     "the thesis model has no cavitation; run fidelity='compressible'")]


def _large_angle(res: _Run, angles: Mapping[str, int]) -> List[Finding]:
    a = np.abs(res.q[:, list(angles.values())])
    big = a > SMALL_ANGLE_BOUND
    if not big.any():
        return []
    return [_finding("large_angle", res.t, _any(big, 1),
                     f"{_where(list(angles), _any(big, 0))} beyond the small-angle range "
                     f"{SMALL_ANGLE_BOUND:.4f} rad (there cos x departs from the equations' 1 by 1 %), "
                     f"largest {a.max():.4g} rad", float(a.max()), "rad",
                     "the equations are linear in the angles: results beyond the bound are not physical; "
                     "check the input's size and units")]


def _turbulent_pipe(res: _Run, vehicle: Vehicle) -> List[Finding]:
    if res.fidelity == "compressible" and vehicle.compressible.turbulent_friction:
        return []  # its pipe friction blends into Blasius beyond laminar_reynolds
    re = np.abs(np.asarray(res.pipe_reynolds, float))
    if re.size == 0:
        return []
    over = re > LAMINAR_REYNOLDS
    if not over.any():
        return []
    pipes = [f"pipe {i}" for i in range(re.shape[1])]
    return [_finding("turbulent_pipe", res.t, _any(over, 1),
                     f"Reynolds number in {_where(pipes, _any(over, 0))} above {LAMINAR_REYNOLDS:g}, the laminar "
                     f"limit of the pipe law (eq 2.38), largest {re.max():.4g}", float(re.max()), "-",
                     "the laminar pipe law underestimates the drop; run fidelity='compressible' (turbulent "
                     "friction) or use a wider pipe")]


def _damper_range(res: _Run, stations: Sequence[str], struts: Sequence[StationStrut]) -> List[Finding]:
    from .dampers import MultiStageDamper, TableDamper

    dampers = [s.damper for s in struts]
    out: List[Finding] = []
    if not any(isinstance(d, (MultiStageDamper, TableDamper)) for d in dampers):
        return out  # a fixed orifice's law holds at any flow (and this costs a pass over the run)
    head, rod = [s.head_area for s in struts], [s.rod_side_area for s in struts]
    flow = np.asarray(res.orifice_flow, float)
    q = np.abs(flow)
    limit = np.array([(h + r) * DAMPER_VELOCITY_RANGE if isinstance(d, MultiStageDamper) else math.inf
                      for h, r, d in zip(head, rod, dampers)])
    over = q > limit
    if over.any():
        ratio = np.where(np.isfinite(limit), q / np.where(np.isfinite(limit), limit, 1.0), 0.0)
        worst = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
        out.append(_finding("damper_range", res.t, _any(over, 1),
                            f"multi-stage damper flow at {_where(stations, _any(over, 0))} beyond the range its "
                            f"characteristic is given for ((A_1 + A_2) x {DAMPER_VELOCITY_RANGE:g} m/s = "
                            f"{limit[worst[1]]:.4g} m^3/s; Sec. 5.2), largest {q[worst]:.4g} m^3/s",
                            float(q[worst]), "m^3/s",
                            "the fully open valve is extrapolated there; check the valve's data at such flows"))
    # A measured table: the dyno velocity its valve's flow stands for, v = -Q_23 / A_2
    # (table_damper.hpp), outside the samples, where the curve is continued linearly.
    tables: List[Optional[TableDamper]] = [d if isinstance(d, TableDamper) else None for d in dampers]
    lo = np.array([t.velocity[0] if t is not None else -math.inf for t in tables])
    hi = np.array([t.velocity[-1] if t is not None else math.inf for t in tables])
    v = -flow / np.array(head)
    beyond = (v < lo) | (v > hi)
    if beyond.any():
        worst = np.unravel_index(int(np.argmax(np.where(beyond, np.abs(v), 0.0))), v.shape)
        out.append(_finding("damper_range", res.t, _any(beyond, 1),
                            f"measured damper table at {_where(stations, _any(beyond, 0))} run beyond its samples "
                            f"(v = -Q_23 / A_2 outside [{lo[worst[1]]:g}, {hi[worst[1]]:g}] m/s), largest "
                            f"{v[worst]:.4g} m/s", float(abs(v[worst])), "m/s",
                            "the curve is continued linearly with its end slopes there; extend the dyno curve "
                            "to such speeds"))
    return out


def _input_coverage(res: _Run, inputs: Inputs) -> List[Finding]:
    from .excitation import sample_times  # not at import: the config may warn through this module

    out: List[Finding] = []
    if res.t.size < 2:
        return out
    t0, t1 = float(res.t[0]), float(res.t[-1])
    run = t1 - t0
    for name, x in inputs.items():
        for rec in sample_times(x):
            a, b = float(rec[0]), float(rec[-1])
            spacing = float(np.median(np.diff(rec)))
            if spacing >= MS_SPACING and b - a >= MS_SPAN_RATIO * run:
                out.append(Finding("input_coverage",
                                   f"{name}: a record of {b - a:g} s sampled every {spacing:g} s under a {run:g} s "
                                   f"run: its time base looks like milliseconds", t0, run, spacing, "s",
                                   f"give {name}'s sample times in seconds (t / 1000)", ((t0, t1),)))
            tol = 1e-9 * max(1.0, abs(t1))
            if a > t0 + tol:
                out.append(Finding("input_coverage", f"{name}: the record starts at {a:g} s, after the run's start "
                                   f"{t0:g} s (its first value is held before)", t0, min(a, t1) - t0, a - t0, "s",
                                   f"start {name}'s record at the run's start", ((t0, min(a, t1)),)))
            if b < t1 - tol:
                out.append(Finding("input_coverage", f"{name}: the record ends at {b:g} s, before the run's end "
                                   f"{t1:g} s (its last value is held after)", max(b, t0), t1 - max(b, t0),
                                   t1 - max(b, t0), "s", f"extend {name}'s record or end the run at {b:g} s",
                                   ((max(b, t0), t1),)))
    return out


def _tyre_lift_off(res: _Run, vehicle: Vehicle, stations: Sequence[str]) -> List[Finding]:
    off = ~np.asarray(res.in_contact, bool)
    if off.size == 0 or not off.any():
        return []
    rows = _any(off, 1)
    longest = max(b - a for a, b in _spans(res.t, rows))
    where = _where(stations, _any(off, 0))
    if vehicle.tyre_lift_off:
        return [_finding("tyre_lift_off", res.t, rows, f"tyre {where} off the ground (no load), longest {longest:.3g} s",
                         longest, "s", "the wheel leaves the road: no road holding, a landing impact; check the "
                         "input's size")]
    return [_finding("tyre_lift_off", res.t, rows, f"tyre {where} pulling the axle down (total tyre force < 0: the "
                     f"thesis' linear tyre, tyre_lift_off=False), longest {longest:.3g} s", longest, "s",
                     "a real tyre leaves the ground instead; run with tyre_lift_off=True")]


def _end_stop(res: _Run, stations: Sequence[str]) -> List[Finding]:
    force = np.asarray(res.stop_force, float)
    on = force != 0.0  # the stop law is exactly 0 off the elastomer (cpp: never pulling)
    if on.size == 0 or not on.any():
        return []
    rows = _any(on, 1)
    bump, rebound = _where(stations, _any(force > 0.0, 0)), _where(stations, _any(force < 0.0, 0))
    where = "; ".join(p for p in (f"bump stop at {bump}" if bump else "", f"rebound stop at {rebound}" if rebound
                                  else "") if p)
    peak = float(np.abs(force).max())
    return [_finding("end_stop", res.t, rows, f"strut on its end stop ({where}), peak stop force {peak:.4g} N",
                     peak, "N", "the strut used its whole travel: the elastomer stop carries the load (a harsh "
                     "event, or travel and charge too small for it)")]


def detect(res: _Run, vehicle: Vehicle, *, angles: Mapping[str, int], stations: Sequence[str],
           struts: Sequence[StationStrut], inputs: Optional[Inputs] = None) -> List[Finding]:
    """Every finding of one run: ``angles`` names the columns of ``res.q`` that are angles,
    ``stations`` the per-station columns and ``struts`` each station's strut (its damper and
    areas); ``inputs`` the inputs it ran with."""
    if res.t.size == 0:
        return []
    return (_cavitation(res, vehicle, stations) + _large_angle(res, angles) + _tyre_lift_off(res, vehicle, stations)
            + _end_stop(res, stations)
            + _turbulent_pipe(res, vehicle) + _damper_range(res, stations, struts)
            + _input_coverage(res, inputs or {}))


def flags(findings: Sequence[Finding]) -> Dict[str, bool]:
    """``{"flag_<condition>": bool}`` for every condition of :data:`CONDITIONS` (True: it
    happened), the columns a design search filters on."""
    held = {f.condition for f in findings}
    return {f"flag_{c}": c in held for c in CONDITIONS}


def summary(label: str, findings: Sequence[Finding]) -> str:
    """One text for all findings of a run."""
    parts = [f"{f.condition} from t = {f.first_time:.4g} s for {f.duration:.4g} s: {f.message}; {f.advice}"
             for f in findings]
    return (f"{label}: {len(findings)} model-validity finding{'s' if len(findings) > 1 else ''} "
            f"(details in res.warnings): " + " | ".join(parts))


_COLLECTING: contextvars.ContextVar[bool] = contextvars.ContextVar("hydrolink_validity_collecting", default=False)


@contextlib.contextmanager
def collecting() -> Iterator[None]:
    """Runs inside keep their findings on ``res.warnings`` and emit no warning (a study that
    reads them itself); usable as a decorator too."""
    token = _COLLECTING.set(True)
    try:
        yield
    finally:
        _COLLECTING.reset(token)


def is_collecting() -> bool:
    """True inside :func:`collecting`."""
    return _COLLECTING.get()


def emit(label: str, findings: Sequence[Finding], stacklevel: int = 2) -> None:
    """One ModelValidityWarning for the findings of a run (none if there are none, or inside
    :func:`collecting`). ``stacklevel`` counts from the caller of emit."""
    if findings and not _COLLECTING.get():
        warnings.warn(summary(label, findings), ModelValidityWarning, stacklevel=stacklevel + 1)
