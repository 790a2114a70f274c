"""Road and manoeuvre inputs: thin builders of C++ objects evaluated inside the
right-hand side (no Python callbacks during a run).

Two kinds, each a C++ type:

- road inputs (``RoadInput``): vertical displacements [m] at the two tyre-terrain contacts
  (positive up): :func:`half_sine`, :func:`rounded_step`, :func:`harmonic`,
  :func:`sampled_road`, :func:`road_sum`;
- acceleration inputs (``AccelerationInput``): a body acceleration a(t) [m/s^2], used as
  the lateral a_y (``lateral=``: the roll moment T = m_s h_2 (a_y + g theta_s), eqs
  4.1-4.3; a_y > 0 rolls the body right side up) or, on the full vehicle, as the
  longitudinal a_x (``longitudinal=``; a_x < 0 brakes): :func:`rounded_step_acceleration`,
  :func:`lane_change`, :func:`sampled_acceleration`, :func:`acceleration_sum`.

``+`` adds inputs of a kind.
"""

from __future__ import annotations

from typing import Optional, Tuple, TypeVar, Union

import numpy as np
import numpy.typing as npt

from . import _core, plausibility
from ._typing import FloatArray
from .config import G

#: Per-tyre gains of a road input: "both" in phase, one wheel, or left +h / right -h.
WHEELS: dict[str, Tuple[float, float]] = {"both": (1.0, 1.0), "left": (1.0, 0.0), "right": (0.0, 1.0), "out-of-phase": (1.0, -1.0)}

_X = "hl.excitation"  # the inputs' rows of hydrolink.plausibility.RANGES

RoadInput = _core.RoadInput
#: An acceleration a(t) [m/s^2], lateral or longitudinal by where it is passed.
AccelerationInput = _core.AccelerationInput


_Input = TypeVar("_Input", bound=Union[_core.RoadInput, _core.AccelerationInput])


def _spec(obj: _Input, builder: str, *args: object, **kwargs: object) -> _Input:
    """Remember how an input was built, so it pickles (for Dask workers) by rebuilding."""
    obj._spec = (builder, args, kwargs)
    return obj


def _rebuild(builder: str, args: Tuple[object, ...], kwargs: dict[str, object]) -> object:
    return globals()[builder](*args, **kwargs)


def _reduce(self: Union[RoadInput, AccelerationInput]) -> Tuple[object, _core._Spec]:
    spec = getattr(self, "_spec", None)
    if spec is None:
        raise TypeError(f"{type(self).__name__} built outside hydrolink.excitation cannot be pickled")
    return (_rebuild, spec)


# The compiled classes get their Python side here, in one place: pickling by rebuilding and
# ``+`` that keeps the result picklable (the stub types both as the module's own).
for _cls in (RoadInput, AccelerationInput):
    _cls.__reduce__ = _reduce  # type: ignore[method-assign, assignment]
def sample_times(x: object) -> list[FloatArray]:
    """The sample times [s] of every sampled record an input is made of (sampled_road,
    sampled_acceleration, also inside sums); none for an input defined at every time."""
    spec = getattr(x, "_spec", None)
    if spec is None:
        return []
    builder, args, _ = spec
    if builder in ("sampled_road", "sampled_acceleration"):
        return [np.asarray(args[0], float)]
    if builder in ("road_sum", "acceleration_sum"):
        return [r for part in args for r in sample_times(part)]
    return []


def time_span(x: object) -> Optional[Tuple[float, float]]:
    """(first, last) time [s] an input has data for: the span all its sampled records share
    (outside its record a sampled input holds its end value); None for an input defined at
    every time (the analytic ones). Also the inputs' ``time_span`` attribute."""
    records = sample_times(x)
    if not records:
        return None
    return (max(float(r[0]) for r in records), min(float(r[-1]) for r in records))


for _cls in (RoadInput, AccelerationInput):
    _cls.time_span = property(time_span)  # type: ignore[method-assign, assignment]
RoadInput.__add__ = lambda a, b: road_sum(a, b)  # type: ignore[method-assign, assignment, return-value]
AccelerationInput.__add__ = lambda a, b: acceleration_sum(a, b)  # type: ignore[method-assign, assignment, return-value]


def _wheels(wheels: str) -> Tuple[float, float]:
    try:
        return WHEELS[wheels]
    except (KeyError, TypeError):
        raise ValueError(f"wheels: expected one of {', '.join(map(repr, WHEELS))}, got {wheels!r}") from None


def _real(name: str, value: float) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a number, got {value!r}") from None


def half_sine(height: float = 0.05, duration: float = 0.2, start: float = 0.1, wheels: str = "both") -> RoadInput:
    """Half-sine bump (Fig 4.4): x = height sin(pi (t - start)/duration) for
    start <= t <= start + duration. height [m] (may be negative: a pothole), duration [s],
    start [s]; wheels: "both", "left", "right" or "out-of-phase" (left +h, right -h)."""
    road = _spec(_core.HalfSineRoad(_real("height", height), _real("duration", duration), _real("start", start),
                                    list(_wheels(wheels))), "half_sine", height, duration, start, wheels)
    plausibility.check(_X, "height", float(height), "half_sine: height")
    return road


def _array(name: str, values: npt.ArrayLike) -> FloatArray:
    a = np.asarray(values, dtype=float)
    if a.ndim != 1:
        raise ValueError(f"{name}: expected a 1-D array, got shape {a.shape}")
    return a


def _finite_slopes(t: FloatArray, name: str, values: FloatArray) -> None:
    """The interpolant's slopes must be finite: samples near the largest float (1e308 m over
    0.2 s) would make the monotone cubic NaN inside the record, silently."""
    if t.shape != values.shape or t.size < 2 or not (np.isfinite(t).all() and np.isfinite(values).all()):
        return  # the core names these (lengths, finiteness)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        dt = np.diff(t)
        slope = np.diff(values) / dt
    resolved = dt >= 1e-13 * np.maximum(1.0, np.abs(t[1:]))  # closer samples: the core's ValueError
    bad = np.flatnonzero(resolved & ~np.isfinite(slope))
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"{name}: samples {i} and {i + 1} ({values[i]!r}, {values[i + 1]!r}) differ by more than a "
                         f"float can hold over {dt[i]!r} s; expected a finite slope")


def sampled_road(t: npt.ArrayLike, left: npt.ArrayLike, right: npt.ArrayLike) -> RoadInput:
    """A measured road profile under each tyre: displacement samples [m] at times t [s]
    (strictly increasing). Interpolated by monotone cubic (PCHIP); the end values are held
    outside the record."""
    times, x_left, x_right = _array("t", t), _array("left", left), _array("right", right)
    _finite_slopes(times, "left", x_left)
    _finite_slopes(times, "right", x_right)
    return _spec(_core.SampledRoad(times, x_left, x_right), "sampled_road", times, x_left, x_right)


def sampled_acceleration(t: npt.ArrayLike, a: npt.ArrayLike) -> AccelerationInput:
    """A recorded acceleration a [m/s^2] (lateral or longitudinal) at times t [s] (strictly
    increasing), interpolated as :func:`sampled_road`."""
    times, values = _array("t", t), _array("a", a)
    _finite_slopes(times, "a", values)
    inp = _spec(_core.SampledLateral(times, values), "sampled_acceleration", times, values)
    peak = float(np.max(np.abs(values))) if values.size else 0.0
    plausibility.check(_X, "amplitude (acceleration)", peak, "sampled_acceleration: max |a|")
    return inp


def road_sum(*parts: RoadInput) -> RoadInput:
    """Several road inputs at once: their displacements add."""
    for i, p in enumerate(parts):
        if not isinstance(p, RoadInput):
            raise ValueError(f"parts[{i}]: expected a road input, got {type(p).__name__}")
    return _spec(_core.RoadSum(list(parts)), "road_sum", *parts)


def acceleration_sum(*parts: AccelerationInput) -> AccelerationInput:
    """Several acceleration inputs at once: their accelerations add."""
    for i, p in enumerate(parts):
        if not isinstance(p, AccelerationInput):
            raise ValueError(f"parts[{i}]: expected an acceleration input, got {type(p).__name__}")
    return _spec(_core.AccelerationSum(list(parts)), "acceleration_sum", *parts)


# -- Chapter 4 inputs -------------------------------------------------------------------------
# Figs 4.1, 4.2 and 4.5 are lost with the OCR; the shapes below are documented choices,
# each of their numbers a parameter (docs/model.md, "Excitations").



def rounded_step_acceleration(amplitude: float = 2.5, rate: float = 4.0, start: float = 0.0) -> AccelerationInput:
    """A rounded step of acceleration: a = amplitude [1 - (1 + rate tau) e^(-rate tau)],
    tau = t - start >= 0. amplitude [m/s^2] is the final value: as ``lateral=`` the steady
    turn of Fig 4.1 (2.5 m/s^2 in the thesis), as ``longitudinal=`` braking (< 0, e.g.
    -0.3 * hl.G) or accelerating (> 0); rate [1/s]: 4 reaches 90 % after 0.97 s (our
    choice); start [s]."""
    inp = _spec(_core.RoundedStepLateral(_real("amplitude", amplitude), _real("rate", rate), _real("start", start)),
                "rounded_step_acceleration", amplitude, rate, start)
    plausibility.check(_X, "amplitude (acceleration)", float(amplitude), "rounded_step_acceleration: amplitude")
    return inp


def lane_change(amplitude: float = 0.3 * G, frequency: float = 0.3, cycles: float = 1.0,
                start: float = 0.0) -> AccelerationInput:
    """Lane-change lateral acceleration (Fig 4.2, a measured record now lost), modelled as
    ``cycles`` sine cycles a_y = amplitude sin(2 pi frequency (t - start)): the thesis states
    a peak of about 0.3 g at about 0.3 Hz, at 110 km/h. Give a measured record instead with
    :func:`sampled_acceleration`. An amplitude, frequency and cycles that move the vehicle
    less than 1 m or more than 20 m sideways warn (``lane_change(amplitude=0.3)`` meant in g
    moves it 0.53 m; the default 5.2 m): see :mod:`hydrolink.plausibility`."""
    inp = _spec(_core.LaneChangeLateral(_real("amplitude", amplitude), _real("frequency", frequency),
                                        _real("cycles", cycles), _real("start", start)),
                "lane_change", amplitude, frequency, cycles, start)
    plausibility.check(_X, "amplitude (acceleration)", float(amplitude), "lane_change: amplitude")
    if amplitude != 0.0:
        plausibility.check(_X, "lateral offset (lane_change)",
                           plausibility.lane_change_offset(float(amplitude), float(frequency), float(cycles)),
                           f"lane_change(amplitude={float(amplitude):g} m/s^2, frequency={float(frequency):g} Hz, "
                           f"cycles={float(cycles):g}): lateral offset")
    return inp


def rounded_step(height: float = 0.05, rate: float = 30.0, start: float = 0.1, wheels: str = "right") -> RoadInput:
    """Rounded step displacement at the tyre-terrain interface (Fig 4.5): x = height [1 -
    (1 + rate tau) e^(-rate tau)]; height [m], rate [1/s] (30: 90 % after 0.13 s, our
    choice), start [s]; wheels as for :func:`half_sine` (the thesis: "right")."""
    road = _spec(_core.RoundedStepRoad(_real("height", height), _real("rate", rate), _real("start", start),
                                       list(_wheels(wheels))), "rounded_step", height, rate, start, wheels)
    plausibility.check(_X, "height", float(height), "rounded_step: height")
    return road


def harmonic(amplitude: float = 0.01, frequency: float = 1.0, wheels: str = "both", start: float = 0.0) -> RoadInput:
    """Harmonic road input x = amplitude sin(2 pi frequency (t - start)) from ``start``;
    "both" in phase (bounce), "out-of-phase" (roll), Sec. 4.2.2 (0.01 m in the thesis)."""
    road = _spec(_core.HarmonicRoad(_real("amplitude", amplitude), _real("frequency", frequency), _real("start", start),
                                    list(_wheels(wheels))), "harmonic", amplitude, frequency, wheels, start)
    plausibility.check(_X, "amplitude (road)", float(amplitude), "harmonic: amplitude")
    return road
