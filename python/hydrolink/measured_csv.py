"""A CSV of measured channels (road profiles, manoeuvres): one header line naming each
column with its unit in brackets (``x [m], left [mm], right [mm]``), then rows of numbers.
Lines starting with ``#`` and blank lines are skipped. Units are converted to SI and
checked for their dimension; a unit missing from the header may be given as an argument.
Every error is a ValueError naming the file, the line and what was expected."""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Mapping, Optional, Tuple

import numpy as np

from ._typing import FloatArray, PathLike
from .constants import G

#: unit -> (dimension, factor to SI). A small table: these files carry lengths, times,
#: accelerations, and (a damper's dyno curve) velocities and forces.
UNITS: Dict[str, Tuple[str, float]] = {
    "m": ("length", 1.0), "mm": ("length", 1e-3), "cm": ("length", 1e-2), "km": ("length", 1e3),
    "um": ("length", 1e-6), "µm": ("length", 1e-6), "in": ("length", 0.0254), "ft": ("length", 0.3048),
    "s": ("time", 1.0), "ms": ("time", 1e-3), "min": ("time", 60.0), "h": ("time", 3600.0),
    "m/s^2": ("acceleration", 1.0), "m/s2": ("acceleration", 1.0), "m/s²": ("acceleration", 1.0),
    "g": ("acceleration", G), "ft/s^2": ("acceleration", 0.3048),
    "m/s": ("velocity", 1.0), "mm/s": ("velocity", 1e-3), "cm/s": ("velocity", 1e-2), "in/s": ("velocity", 0.0254),
    "N": ("force", 1.0), "kN": ("force", 1e3), "lbf": ("force", 4.4482216152605),
}
_HEADER = re.compile(r"^\s*([^\[\]]*?)\s*(?:\[\s*([^\[\]]*?)\s*\])?\s*$")


@dataclass(frozen=True)
class Column:
    """One column read: its name (lower case, as in the header), its unit as written, its
    dimension, and its values in SI."""

    name: str
    unit: str
    dimension: str
    values: FloatArray
    lines: Tuple[int, ...]  #: the file's line number of each value


def unit_factor(unit: str, where: str) -> Tuple[str, float]:
    """(dimension, factor to SI) of ``unit``; ValueError naming ``where`` otherwise."""
    key = unit.strip()
    if key in UNITS:
        return UNITS[key]
    if key.lower() in UNITS:
        return UNITS[key.lower()]
    raise ValueError(f"{where}: unknown unit {unit!r}; expected one of {', '.join(UNITS)}")


def read_columns(path: PathLike, wanted: Mapping[str, Tuple[str, ...]],
                 units: Optional[Mapping[str, str]] = None) -> Dict[str, Column]:
    """Read the CSV at ``path``; ``wanted`` maps each role to the dimensions it may have
    (e.g. ``{"x": ("length", "time"), "left": ("length",)}``); the header names the roles
    (case-insensitive; other columns are an error, so a typo is not silently dropped).
    ``units`` gives the unit of a column whose header has none (or overrides it)."""
    p = Path(path)
    if not p.is_file():
        raise ValueError(f"path: no such file {str(p)!r}")
    given = {k.strip().lower(): v for k, v in (units or {}).items()}
    for k in given:
        if k not in wanted:
            raise ValueError(f"units: unknown column {k!r}; expected one of {', '.join(map(repr, wanted))}")
    try:
        text = p.read_text(encoding="utf-8-sig")  # a spreadsheet's byte-order mark is not a column name
    except UnicodeDecodeError as e:
        raise ValueError(f"{p}: not a UTF-8 text file ({e.reason} at byte {e.start})") from None
    header: Optional[List[str]] = None
    header_line = 0
    rows: List[List[float]] = []
    row_lines: List[int] = []
    for lineno, fields in _records(text):
        where = f"{p}, line {lineno}"
        if header is None:
            header, header_line = fields, lineno
            continue
        if len(fields) != len(header):
            raise ValueError(f"{where}: {len(fields)} values; expected {len(header)} (the header's columns)")
        row = []
        for name, field in zip(header, fields):
            try:
                value = float(field)
            except ValueError:
                raise ValueError(f"{where}: column {name!r}: {field.strip()!r} is not a number") from None
            if not math.isfinite(value):
                raise ValueError(f"{where}: column {name!r}: {field.strip()!r}; expected a finite number")
            row.append(value)
        rows.append(row)
        row_lines.append(lineno)
    if header is None:
        raise ValueError(f"{p}: empty; expected a header line such as "
                         f"{', '.join(f'{k} [unit]' for k in wanted)!r} and rows of numbers")
    if len(rows) < 2:
        raise ValueError(f"{p}: {len(rows)} data rows; expected at least 2")
    data = np.asarray(rows, dtype=float)
    out: Dict[str, Column] = {}
    for j, field in enumerate(header):
        where = f"{p}, line {header_line}, column {j + 1}"
        m = _HEADER.match(field)
        name = (m.group(1) if m else field).strip().lower()
        if name not in wanted:
            raise ValueError(f"{where}: unknown column {field.strip()!r}; expected {', '.join(map(repr, wanted))}")
        if name in out:
            raise ValueError(f"{where}: column {name!r} given twice")
        unit = given.get(name) or (m.group(2) if m and m.group(2) else "")
        if not unit:
            raise ValueError(f"{where}: column {name!r} has no unit; expected '{name} [unit]' in the header "
                             f"or units={{{name!r}: ...}}")
        dim, factor = unit_factor(unit, where + f" ({name!r})")
        if dim not in wanted[name]:
            raise ValueError(f"{where}: column {name!r} in {unit!r} is a {dim}; expected a {' or a '.join(wanted[name])}")
        out[name] = Column(name, unit, dim, data[:, j] * factor, tuple(row_lines))
    return out


def _records(text: str) -> List[Tuple[int, List[str]]]:
    """(line number, fields) of every line that is not blank or a # comment."""
    out = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        out.append((lineno, next(csv.reader([line], skipinitialspace=True))))
    return out


def increasing(path: PathLike, column: Column) -> None:
    """The abscissa must be strictly increasing: name the first row where it is not."""
    bad = np.flatnonzero(np.diff(column.values) <= 0)
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"{path}, line {column.lines[i + 1]}: column {column.name!r}: {float(column.values[i + 1])!r} after "
                         f"{float(column.values[i])!r} (line {column.lines[i]}, in SI); expected strictly increasing")
