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

import dataclasses
import math
import os
import sys
import warnings
from dataclasses import dataclass
from types import FrameType
from typing import Iterable, Optional, Tuple

from .validity_warning import ModelValidityWarning

__all__ = ["Range", "RANGES", "check", "check_fields", "lane_change_offset", "markdown_table"]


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


_C, _F, _X = "Config", "FullVehicle", "hl.excitation"

#: The one table: (where, name) -> Range. Per-side fields are checked side by side.
RANGES: dict[Tuple[str, str], Range] = {(r.where, r.name): r for r in (
    # -- bodies and tyres (Table 3.1) --
    Range(_C, "sprung_mass", 100.0, 1e5, "kg", "a small car's body (~800 kg) to a 40 t truck's"),
    Range(_C, "unsprung_mass", 10.0, 2e4, "kg", "a car's axle (~50 kg) to a truck's tandem; the thesis 3616 kg"),
    Range(_C, "sprung_inertia", 50.0, 5e5, "kg m^2", "a car's roll inertia (~400) to a loaded truck's"),
    Range(_C, "unsprung_inertia", 5.0, 5e4, "kg m^2", "a car's axle to a truck's; the thesis 3820"),
    Range(_C, "tyre_stiffness", 5e4, 2e7, "N/m", "one car tyre (~2e5) to four truck tyres a side (the thesis 3.6e6)"),
    Range(_C, "tyre_damping", 10.0, 1e5, "N s/m", "tyres are lightly damped (the thesis 9500)", zero_ok=True),
    Range(_C, "strut_half_track", 0.2, 2.0, "m", "half the track of a narrow car's to a wide truck's (legal width 2.6 m)"),
    Range(_C, "tyre_half_track", 0.3, 2.0, "m", "as strut_half_track; the thesis 1.03 m"),
    Range(_C, "roll_centre_height", 0.01, 3.0, "m", "c.g. above the roll centre: a few cm (car) to 1-2 m (tall truck)",
          zero_ok=True),
    Range(_C, "gravity", 9.7, 9.9, "m/s^2", "on the Earth's surface 9.76 to 9.83"),
    Range(_C, "anti_roll_stiffness", 1e3, 1e7, "N m/rad", "a car's bar (~2e4) to a truck's (the thesis 2.6e5)",
          zero_ok=True),
    # -- oil and gas --
    Range(_C, "density", 600.0, 1200.0, "kg/m^3", "mineral oils ~850, water-glycol ~1070"),
    Range(_C, "viscosity", 1e-3, 5.0, "Pa s", "hot thin oil to cold thick oil (the thesis 0.6)"),
    Range(_C, "discharge_coefficient", 0.4, 1.0, "-", "sharp-edged orifices ~0.6, rounded ones up to 1"),
    Range(_C, "atmospheric_pressure", 5e4, 1.1e5, "Pa", "5500 m altitude to sea level (absolute)"),
    # -- struts (Table 3.2) --
    Range(_C, "gas_volume", 5e-5, 0.05, "m^3", "a car's 0.4 L sphere to a truck's 20 L accumulator (the thesis 6.7 L)"),
    Range(_C, "static_pressure", 2e5, 3e7, "Pa", "absolute: gas springs from 2 bar to hydro-pneumatic struts at 300 bar"),
    Range(_C, "head_area", 1e-4, 0.1, "m^2", "an 11 mm to a 36 cm bore (the thesis 19 cm)"),
    Range(_C, "rod_side_area", 1e-5, 0.1, "m^2", "the annulus of such a bore", zero_ok=True),
    Range(_C, "orifice_area", 1e-7, 5e-3, "m^2", "0.1 mm^2 (a car's bleed) to 50 cm^2 (the thesis 3 cm^2)"),
    Range(_C, "bump_travel", 0.01, 0.5, "m", "strut compression to the bump stop: a car's ~0.07 m to an off-road "
          "truck's (inf: no stop, not checked)"),
    Range(_C, "rebound_travel", 0.01, 0.5, "m", "strut extension to the rebound stop (inf: no stop, not checked)"),
    Range(_C, "stop_stiffness", 1e3, 1e8, "N/m", "elastomer stops, linear part (the default 3e5)", zero_ok=True),
    Range(_C, "stop_cubic_stiffness", 1e5, 1e12, "N/m^3", "elastomer stops, cubic part (the default 1.2e9)",
          zero_ok=True),
    Range(_C, "stop_damping", 10.0, 1e5, "N s/m", "elastomer stops' damping (the default 3000)", zero_ok=True),
    Range(_C, "pipe_length", 0.1, 30.0, "m", "across one axle to the length of an articulated truck"),
    Range(_C, "pipe_diameter", 2e-3, 0.1, "m", "a 2 mm hose to a 10 cm pipe (the thesis 3 cm)"),
    # -- the full vehicle --
    Range(_F, "wheelbase", 1.5, 15.0, "m", "a city car's (~2.3 m) to a long coach's (the default 6 m)"),
    Range(_F, "body_length", 2.0, 25.0, "m", "a city car to an articulated bus"),
    Range(_F, "body_mass", 100.0, 1e5, "kg", "as sprung_mass"),
    Range(_F, "pitch_inertia", 100.0, 2e6, "kg m^2", "a car's (~1500) to a loaded coach's"),
    Range(_F, "pitch_centre_height", 0.01, 3.0, "m", "as roll_centre_height", zero_ok=True),
    # -- inputs --
    Range(_X, "height", 0.0, 1.0, "m", "road obstacles up to a 1 m drop "
          "(half_sine, rounded_step; a kerb is ~0.15 m)", zero_ok=True),
    Range(_X, "amplitude (road)", 0.0, 1.0, "m", "harmonic road displacement (the thesis 0.01 m)", zero_ok=True),
    Range(_X, "amplitude (acceleration)", 0.0, 15.0, "m/s^2",
          "body acceleration (rounded_step_acceleration, lane_change, sampled_acceleration): tyres grip to ~1.2 g, "
          "15 m/s^2 = 1.5 g", zero_ok=True),
    Range(_X, "lateral offset (lane_change)", 1.0, 20.0, "m",
          "how far the lane change's a_y moves the vehicle sideways: a lane is 2.75-3.75 m (the thesis' 0.3 g at "
          "0.3 Hz: 5.2 m)"),
)}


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
        return  # a non-finite value is the validator's ValueError, not a hint
    warnings.warn(f"{label or name} = {value:g} {r.unit} is outside the usual range {r.describe()} of road vehicles "
                  f"({r.why}): is the unit right? (a hint; the model runs as given)",
                  ModelValidityWarning, stacklevel=_stacklevel())


def check_fields(where: str, values: Iterable[Tuple[str, object]]) -> None:
    """:func:`check` on each (name, value) of a parameter struct that the table covers; a
    (left, right) pair is checked per side."""
    for name, value in values:
        if (where, name) not in RANGES or value is None or isinstance(value, bool):
            continue
        if isinstance(value, tuple):
            for side, v in zip(("left", "right"), value):
                check(where, name, float(v), f"{name}[{side}]")
        elif isinstance(value, (int, float)):
            check(where, name, float(value))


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
