"""The range every parameter and input has on road vehicles of this kind: ONE table.

A value outside its range is not refused (a deliberate study may go there) but gives a
:class:`~hydrolink.validity.ModelValidityWarning` naming the field, its value and the usual
range: most often the unit is wrong (``strut_half_track=700`` meant in mm,
``half_sine(height=50)`` meant in mm, ``gas_volume=6.72`` meant in litres). Values that are
physically inconsistent, not merely unusual, are a ``ValueError`` of the C++ core instead
(``validate()`` in ``cpp/src/core/params.cpp`` and the static equilibrium in
``cpp/src/vehicles/vehicle_model.cpp``): an orifice or rod area at or above the piston area,
a strut outboard of its tyre, a gas charge the static load compresses below a quarter of its
design volume.

"This kind" is a wheeled road vehicle on hydro-pneumatic or gas-spring struts, from a small
car (a 0.4 L sphere, a 20 mm bore) to the thesis' bus and a heavy truck; the ranges are wide
on purpose: a factor of about 3 beyond the extremes of that span, so that a value outside
is more likely a unit than a design. Where a field is 0 by choice (no tyre damping, no
anti-roll bar, an unconnected strut's rod side) 0 is accepted and only positive values are
checked.

The table is rendered into ``docs/parameters.md`` by :func:`markdown_table` (a test checks
that the file matches).

What cannot be flagged honestly: a lateral or longitudinal acceleration of 0.3 m/s^2 meant
as 0.3 g is a plausible gentle manoeuvre as a step (``rounded_step_acceleration``); only a
lane change says more, since its amplitude, frequency and cycles fix how far it moves the
vehicle sideways: ``lane_change(amplitude=0.3)`` at 0.3 Hz moves it 0.53 m, not a lane (the
thesis' 0.3 g: 5.2 m), and is flagged by its lateral offset.
"""

from __future__ import annotations

import contextlib
import contextvars
import dataclasses
import math
import os
import sys
import warnings
from dataclasses import dataclass
from types import FrameType
from typing import Any, Iterable, Iterator, List, Optional, Sequence, Tuple

from . import schema
from .validity_warning import ModelValidityWarning

__all__ = ["Range", "RANGES", "check", "check_fields", "check_chambers", "chamber_travel", "deferred", "hint",
           "lane_change_offset", "markdown_table"]


@dataclass(frozen=True)
class Range:
    """The usual range of one parameter: ``low <= |value| <= high`` (``unit``), ``why``."""

    where: str  #: what takes it: "Config", "FullVehicle" or an input builder of hl.excitation
    name: str  #: the parameter's name there
    low: float  #: the smallest usual magnitude
    high: float  #: the largest usual magnitude
    unit: str  #: SI unit of low and high
    why: str  #: where the range comes from (what lies at its ends)
    zero_ok: bool = False  #: 0 is a deliberate choice (nothing there), not checked

    def contains(self, value: float) -> bool:
        magnitude = abs(value)
        return (self.zero_ok and magnitude == 0.0) or self.low <= magnitude <= self.high

    def describe(self) -> str:
        return f"{self.low:g} to {self.high:g} {self.unit}".rstrip()


_X = "hl.excitation"
#: The inputs' rows' ``where``.
X = _X


def _parameter_ranges() -> list[Range]:
    """The rows of the Python API's parameter classes: each field's usual range from its
    declaration in :mod:`hydrolink.schema` (the one place it is written)."""
    out = []
    for where, fields in schema.API_FIELDS.items():
        for name, path in fields.items():
            p = schema.lookup(path)
            if p.plausible is not None:
                out.append(Range(where, name, p.plausible.low, p.plausible.high, p.unit or "-", p.plausible.why,
                                 p.plausible.zero_ok))
    return out


#: The one table: (where, name) -> Range: the parameters' (from the schema) and the inputs'.
#: Per-side fields are checked side by side.
RANGES: dict[Tuple[str, str], Range] = {(r.where, r.name): r for r in _parameter_ranges() + [
    # -- inputs --
    Range(_X, "height", 0.0, 1.0, "m", "road obstacles up to a 1 m drop "
          "(half_sine, rounded_step, sampled_road; a kerb is ~0.15 m)", zero_ok=True),
    Range(_X, "amplitude (road)", 0.0, 1.0, "m", "harmonic road displacement (the thesis 0.01 m)", zero_ok=True),
    Range(_X, "slope (road)", 0.0, 20.0, "-", "a measured profile's rise over distance between samples: a 0.15 m "
          "kerb's face over 1 cm is 15, beyond 20 the columns' units disagree", zero_ok=True),
    Range(_X, "rate (road)", 0.0, 500.0, "m/s", "a time record's rise between samples: a 0.15 m kerb step 1 ms "
          "apart is 150 m/s", zero_ok=True),
    Range(_X, "length (road profile)", 0.5, 1e6, "m", "a measured profile spans an obstacle (a kerb, ~1 m) to 1000 km"),
    Range(_X, "duration (road record)", 0.05, 1e5, "s", "a time record spans a bump (~0.1 s) to a day's drive"),
    Range(_X, "amplitude (acceleration)", 0.0, 15.0, "m/s^2",
          "body acceleration (rounded_step_acceleration, lane_change, sampled_acceleration): tyres grip to ~1.2 g, "
          "15 m/s^2 = 1.5 g", zero_ok=True),
    Range(_X, "lateral offset (lane_change)", 1.0, 20.0, "m",
          "how far the lane change's a_y moves the vehicle sideways: a lane is 2.75-3.75 m (the thesis' 0.3 g at "
          "0.3 Hz: 5.2 m)"),
]}

#: Set while a caller (the vehicle-file reader) checks the values itself, where the user
#: wrote them: the classes it builds then do not check them a second time, by field name.
_DEFERRED: contextvars.ContextVar[bool] = contextvars.ContextVar("hydrolink_plausibility_deferred", default=False)


@contextlib.contextmanager
def deferred() -> Iterator[None]:
    """Within: :func:`check_fields` does nothing (the caller has checked the values)."""
    token = _DEFERRED.set(True)
    try:
        yield
    finally:
        _DEFERRED.reset(token)


def hint(label: str, value: float, unit: str, r: "schema.Plausible") -> str:
    """The warning's text for ``label = value`` outside its usual range ``r``."""
    unit = "" if unit in ("", "-") else unit
    return (f"{label} = {value:g}{' ' + unit if unit else ''} is outside the usual range {r.describe(unit)} of road "
            f"vehicles ({r.why}): is the unit right? (a hint; the model runs as given)")


def _stacklevel() -> int:
    """The warning's stack level: the first frame outside the hydrolink package and the
    dataclass machinery that builds a Config (the user's line that built it or the input)."""
    inside = (os.path.dirname(os.path.abspath(__file__)) + os.sep, os.path.abspath(dataclasses.__file__))
    frame: Optional[FrameType] = sys._getframe(1)
    level = 1
    while frame is not None:
        name = frame.f_code.co_filename
        if not (name.startswith("<") or os.path.abspath(name).startswith(inside)):
            break
        frame = frame.f_back
        level += 1
    return level


def check(where: str, name: str, value: float, label: str = "") -> None:
    """Warn (``ModelValidityWarning``) if ``value`` lies outside the usual range of
    ``RANGES[(where, name)]``; ``label`` names it in the message (default ``name``)."""
    r = RANGES[(where, name)]
    if not math.isfinite(value) or r.contains(value):
        return  # a non-finite value is the validator's ValueError (or inf: no end stop), not a hint
    warnings.warn(hint(label or name, value, r.unit, schema.Plausible(r.low, r.high, r.why, r.zero_ok)),
                  ModelValidityWarning, stacklevel=_stacklevel())


def check_fields(where: str, values: Iterable[Tuple[str, object]]) -> None:
    """:func:`check` on each (name, value) of a parameter struct that the table covers; a
    (left, right) pair is checked per side. Nothing while :func:`deferred`."""
    if _DEFERRED.get():
        return
    for name, value in values:
        if (where, name) not in RANGES or value is None or isinstance(value, bool):
            continue
        if isinstance(value, tuple):
            for side, v in zip(("left", "right"), value):
                check(where, name, float(v), f"{name}[{side}]")
        elif isinstance(value, (int, float)):
            check(where, name, float(value))


def chamber_travel(model: Any, stations: Sequence[str], bump_travel: Sequence[float],
                   rebound_travel: Sequence[float], head_column: float, rod_column: float) -> List[Tuple[str, str]]:
    """(key, message) for each chamber of the compressible model that empties before its
    strut reaches its end stop: chamber II (the head) on the way to the bump stop, chamber I
    (the annulus) to the rebound stop, from the static position (``model.equilibrium``). A
    compressible run that moves the strut that far fails there (the piston meets the
    chamber's end; the incompressible fidelity has no columns). None for a design the
    compressible fidelity refuses (its own error says why) or a stop at inf travel."""
    try:
        empty = model.chamber_empty_deflection()
    except ValueError:
        return []
    rest = model.equilibrium.deflection
    usual = {way: schema.lookup(f"strut.*.{stop}_travel").plausible
             for way, stop in (("below", "bump"), ("above", "rebound"))}
    out: List[Tuple[str, str]] = []
    for s, (name, (head, rod), z0) in enumerate(zip(stations, empty, rest)):
        for key, column, chamber, travel, empties, way in (
                ("compressible.head_column", head_column, "II", bump_travel[s], head, "below"),
                ("compressible.rod_column", rod_column, "I", rebound_travel[s], rod, "above")):
            at_stop = z0 + travel if way == "above" else z0 - travel
            short = at_stop - empties if way == "above" else empties - at_stop  # > 0: empties first
            limits = usual[way]
            if not (math.isfinite(at_stop) and math.isfinite(empties) and short > 0.0) or (
                    limits is not None and not limits.contains(travel)):
                continue  # no stop, or a travel outside its usual range: that travel's own warning says it
            stop = "bump" if way == "below" else "rebound"
            out.append((key, f"{key} = {column:g} m: chamber {chamber} of {name} empties {abs(empties - z0) * 1e3:.1f} mm "
                             f"{way} its static position, before its {stop} stop {abs(at_stop - z0) * 1e3:.1f} mm {way} "
                             f"(the strut rests {abs(z0) * 1e3:.1f} mm {'below' if z0 < 0 else 'above'} design height): "
                             f"a compressible run that moves it that far fails there; a column over "
                             f"{column + short:.3g} m reaches the stop (the compressible fidelity only)"))
    return out


def check_chambers(vehicle: Any) -> None:
    """The vehicle's ``chamber_travel()`` findings as warnings (``ModelValidityWarning``);
    nothing, and nothing computed, while :func:`deferred` (the vehicle-file reader gives
    them at the file's line)."""
    if _DEFERRED.get():
        return
    for _, message in vehicle.chamber_travel():
        warnings.warn(message, ModelValidityWarning, stacklevel=_stacklevel())


def lane_change_offset(amplitude: float, frequency: float, cycles: float) -> float:
    """Lateral displacement [m] at the end of a lane change a_y = A sin(omega t),
    0 <= t <= T = cycles / frequency, from rest: y(T) = (A / omega) (T - sin(omega T) / omega)."""
    omega = 2.0 * math.pi * frequency
    duration = cycles / frequency
    if not (math.isfinite(omega) and math.isfinite(duration) and omega > 0.0):
        return math.inf  # a frequency at the edge of floating point: no lane change of any usual size
    offset = amplitude / omega * (duration - math.sin(2.0 * math.pi * cycles) / omega)
    return offset if math.isfinite(offset) else math.inf


def markdown_table() -> str:
    """The table as Markdown (``docs/parameters.md``)."""
    lines = ["| where | parameter | usual range | unit | why | 0 allowed |", "|---|---|---|---|---|---|"]
    for r in RANGES.values():
        lines.append(f"| {r.where} | `{r.name}` | {r.low:g} to {r.high:g} | {r.unit} | {r.why} | "
                     f"{'yes' if r.zero_ok else ''} |")
    return "\n".join(lines) + "\n"
