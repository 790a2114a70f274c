"""Manoeuvres from files: a recorded longitudinal a_x(t) and/or lateral a_y(t) as a CSV
(header ``t [s], a_x [m/s^2], a_y [g]``; units m/s^2, m/s2, g, ft/s^2; time in s, ms, min,
h) become the engine's acceleration inputs, ``hl.excitation.sampled_acceleration``.

    m = hl.manoeuvre_from_csv("brake_and_turn.csv")
    res = hl.simulate(bus, longitudinal=m.longitudinal, lateral=m.lateral, t_end=8.0)
"""

from __future__ import annotations

from typing import Mapping, NamedTuple, Optional

from . import excitation
from ._typing import PathLike
from .measured_csv import increasing, read_columns


class Manoeuvre(NamedTuple):
    """The inputs of a recorded manoeuvre; a channel the file lacks is None."""

    longitudinal: Optional[excitation.AccelerationInput]  #: a_x [m/s^2] (< 0 brakes)
    lateral: Optional[excitation.AccelerationInput]  #: a_y [m/s^2] (> 0 rolls the body right side up)


def manoeuvre_from_csv(path: PathLike, units: Optional[Mapping[str, str]] = None) -> Manoeuvre:
    """Read ``t``/``time`` and at least one of ``a_x``, ``a_y`` from the CSV at ``path``
    (``#`` lines are comments; ``units`` gives units the header lacks, e.g. ``{"a_y": "g"}``).
    ValueError naming the file, line and what was expected."""
    cols = read_columns(path, {"t": ("time",), "time": ("time",), "a_x": ("acceleration",),
                               "a_y": ("acceleration",)}, units)
    times = [c for c in cols.values() if c.name in ("t", "time")]
    if len(times) != 1 or not ({"a_x", "a_y"} & set(cols)):
        raise ValueError(f"{path}: columns {', '.join(map(repr, cols))}; expected 't' (or 'time') and "
                         f"at least one of 'a_x', 'a_y'")
    t = times[0]
    increasing(path, t)
    ax = excitation.sampled_acceleration(t.values, cols["a_x"].values) if "a_x" in cols else None
    ay = excitation.sampled_acceleration(t.values, cols["a_y"].values) if "a_y" in cols else None
    return Manoeuvre(ax, ay)
