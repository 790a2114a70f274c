"""Measured road profiles from files: a CSV of distance or time with the left and right
wheel tracks' elevations, or an ASAM OpenCRG ``.crg`` surface sampled along its reference
line at the two wheel tracks' lateral offsets. Either becomes a :class:`RoadProfile`, and
``profile.to_input(speed)`` the engine's ``hl.excitation.sampled_road``.

OpenCRG files are read with the PyPI package ``pyopencrg`` (all four formats; its reading
of the ASCII variants LRFI/LDFI, wrapped records included, is checked against files we
write by hand in tests/data/roads/): ``pip install "hydrolink[crg]"``."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, Mapping, Optional, Tuple

import numpy as np

from .. import excitation, plausibility
from .._typing import FloatArray, PathLike
from ..measured_csv import Column, increasing, read_columns

#: Names the CSV's first column may have: a distance [length] or a time [time].
ABSCISSAE = ("x", "s", "distance", "t", "time")
#: The bus's wheel tracks (tyre track 2 x 1.03 m) as OpenCRG lateral offsets v [m] (left +).
BUS_OFFSETS = (1.03, -1.03)


def checked_speed(speed: object, why: str) -> float:
    """``speed`` [m/s] as a float in (0, 200); ValueError saying ``why`` it is needed."""
    if isinstance(speed, bool) or not isinstance(speed, (int, float, np.floating)) or not (0 < speed < 200):
        raise ValueError(f"speed: {why}, a number in (0, 200) m/s; got {speed!r}")
    return float(speed)


@dataclass(frozen=True)
class RoadProfile:
    """Elevations [m] of the left and right wheel tracks (positive up) against distance
    [m] along the road (``kind == "distance"``) or time [s] (``kind == "time"``)."""

    abscissa: FloatArray  #: distance [m] or time [s], strictly increasing
    left: FloatArray  #: left track elevation [m]
    right: FloatArray  #: right track elevation [m]
    kind: str  #: "distance" or "time"
    source: str = ""  #: the file it was read from

    def __post_init__(self) -> None:
        if self.kind not in ("distance", "time"):
            raise ValueError(f"kind: expected 'distance' or 'time', got {self.kind!r}")
        for name in ("abscissa", "left", "right"):
            a = np.asarray(getattr(self, name), dtype=float)
            if a.ndim != 1 or a.shape != np.shape(self.abscissa):
                raise ValueError(f"{name}: expected a 1-D array as long as abscissa {np.shape(self.abscissa)}, "
                                 f"got shape {a.shape}")
            object.__setattr__(self, name, a)

    def times(self, speed: Optional[float] = None) -> FloatArray:
        """Times [s] at which the vehicle meets the samples: a distance profile driven at
        ``speed`` [m/s] from its first sample at t = 0; a time profile's own times."""
        if self.kind == "time":
            if speed is not None:
                raise ValueError(f"speed: {self.source or 'the profile'} is a time record; expected None, got {speed!r}")
            return self.abscissa
        out: FloatArray = (self.abscissa - self.abscissa[0]) / checked_speed(speed, "a distance profile needs the "
                                                                                "vehicle speed")
        return out

    def to_input(self, speed: Optional[float] = None) -> excitation.RoadInput:
        """The road input ``hl.excitation.sampled_road(t, left, right)`` (see :meth:`times`)."""
        return excitation.sampled_road(self.times(speed), self.left, self.right)


def load_csv(path: PathLike, units: Optional[Mapping[str, str]] = None) -> RoadProfile:
    """A profile from a CSV: a header ``x [m], left [mm], right [mm]`` (the first column
    ``x``, ``s`` or ``distance`` in a length, or ``t``/``time`` in a time; any of m, mm, cm,
    km, um, in, ft, s, ms, min, h) and rows of numbers; ``#`` lines are comments.
    ``units`` gives units the header lacks, e.g. ``{"x": "m", "left": "mm", "right": "mm"}``."""
    wanted: Dict[str, Tuple[str, ...]] = {name: ("length", "time") for name in ABSCISSAE}
    wanted.update(left=("length",), right=("length",))
    cols = read_columns(path, wanted, units)
    first = [c for c in cols.values() if c.name in ABSCISSAE]
    missing = [n for n in ("left", "right") if n not in cols]
    if len(first) != 1 or missing:
        raise ValueError(f"{path}: columns {', '.join(map(repr, cols))}; expected one of "
                         f"{', '.join(map(repr, ABSCISSAE))} and 'left', 'right'")
    x = first[0]
    increasing(path, x)
    profile = RoadProfile(x.values, cols["left"].values, cols["right"].values,
                          "distance" if x.dimension == "length" else "time", str(path))
    check_units(profile, {"abscissa": x, "left": cols["left"], "right": cols["right"]})
    return profile


def check_units(profile: RoadProfile, columns: Optional[Mapping[str, Column]] = None) -> None:
    """A ModelValidityWarning at the file (and line) for each channel whose values are
    outside the usual range of road profiles, most often a unit the header gets wrong: a
    record that spans too little road or time (``x [mm]`` over metres), elevations beyond
    a metre once a straight grade is taken off, or steps between samples steeper than a
    kerb's face (``left [m]`` over millimetres). ``columns``: the CSV's, for the lines."""
    def where(name: str, i: int) -> str:
        c = (columns or {}).get(name)
        line = f":{c.lines[i]}" if c is not None and len(c.lines) > i else ""
        label = c.name if c is not None else name
        return f"{profile.source or 'road profile'}{line}: {label}"

    x = profile.abscissa
    if x.size < 2:
        return
    span = float(x[-1] - x[0])
    if profile.kind == "distance":
        plausibility.check(plausibility.X, "length (road profile)", span, f"{where('abscissa', len(x) - 1)} spans")
    else:
        plausibility.check(plausibility.X, "duration (road record)", span, f"{where('abscissa', len(x) - 1)} spans")
    for name in ("left", "right"):
        z = getattr(profile, name)
        grade = np.polyval(np.polyfit(x - x[0], z, 1), x - x[0])
        i = int(np.argmax(np.abs(z - grade)))
        plausibility.check(plausibility.X, "height", float(abs(z[i] - grade[i])),
                           f"{where(name, i)}: elevation off its straight grade")
        step = np.abs(np.diff(z) / np.diff(x))
        j = int(np.argmax(step))
        plausibility.check(plausibility.X, "slope (road)" if profile.kind == "distance" else "rate (road)",
                           float(step[j]), f"{where(name, j + 1)}: "
                           + ("slope dz/dx" if profile.kind == "distance" else "rate dz/dt") + " between samples")


def from_csv(path: PathLike, speed: Optional[float] = None,
             units: Optional[Mapping[str, str]] = None) -> excitation.RoadInput:
    """:func:`load_csv` as a road input: a distance profile needs ``speed`` [m/s]."""
    return load_csv(path, units).to_input(speed)


def load_crg(path: PathLike, offsets: Tuple[float, float] = BUS_OFFSETS,
             increment: Optional[float] = None) -> RoadProfile:
    """The two wheel tracks of an OpenCRG surface: elevations at lateral offsets
    ``offsets = (v_left, v_right)`` [m] from the reference line (OpenCRG's v, positive to
    the left; default the bus's +-1.03 m), every ``increment`` [m] along it (default the
    file's REFERENCE_LINE_INCREMENT), from its start to its end. Elevations are OpenCRG's
    absolute ones (grid, reference-line slope and banking) less the reference line's
    elevation at the start, so a profile starts near zero whatever the file's altitude."""
    p = Path(path)
    if not p.is_file():
        raise ValueError(f"path: no such file {str(p)!r}")
    try:
        import pyopencrg
    except ImportError as e:
        raise ImportError('reading OpenCRG files needs pyopencrg: pip install "hydrolink[crg]"') from e
    try:
        road = pyopencrg.read(str(p), check="strict")  # a header that disagrees with its data is refused
    except (ValueError, OSError, IndexError, KeyError) as e:  # CrgCheckError, CrgFormatError are ValueErrors
        msg = str(e).strip()
        raise ValueError(msg if msg.startswith(str(p)) else f"{p}: not a readable OpenCRG file: {msg}") from None
    u = np.asarray(road.u, float)
    v = np.asarray(road.v, float)
    try:
        v_left, v_right = (float(o) for o in offsets)
    except (TypeError, ValueError):
        raise ValueError(f"offsets: expected (v_left, v_right) in m, got {offsets!r}") from None
    for name, o in (("offsets[0] (left)", v_left), ("offsets[1] (right)", v_right)):
        if not (math.isfinite(o) and v.min() <= o <= v.max()):
            raise ValueError(f"{name}: {o!r} m; expected within the surface's width [{v.min():g}, {v.max():g}] m of {p}")
    step = float(u[1] - u[0]) if increment is None and u.size > 1 else increment
    if step is None or isinstance(step, bool) or not (math.isfinite(step) and 0 < step <= u[-1] - u[0]):
        raise ValueError(f"increment: {step!r}; expected a number in (0, {u[-1] - u[0]:g}] m (the surface's length)")
    s = u[0] + step * np.arange(int(math.floor((u[-1] - u[0]) / step + 1e-9)) + 1)
    z0 = float(road.uv_to_z(np.array([u[0]]), np.array([0.0]))[0])
    left = np.asarray(road.uv_to_z(s, np.full_like(s, v_left)), float) - z0
    right = np.asarray(road.uv_to_z(s, np.full_like(s, v_right)), float) - z0
    for name, z in (("left", left), ("right", right)):
        bad = np.flatnonzero(~np.isfinite(z))
        if bad.size:
            raise ValueError(f"{p}: the {name} track has no elevation at u = {s[bad[0]]:g} m (missing data in the "
                             f"surface); expected a finite elevation along the whole track")
    profile = RoadProfile(s, left, right, "distance", str(p))
    check_units(profile)
    return profile


def from_crg(path: PathLike, speed: float, offsets: Tuple[float, float] = BUS_OFFSETS,
             increment: Optional[float] = None) -> excitation.RoadInput:
    """:func:`load_crg` as a road input met at ``speed`` [m/s]."""
    return load_crg(path, offsets, increment).to_input(speed)
