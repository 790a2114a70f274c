"""help() for the parameter structs: each field's default, unit and meaning, appended to the
class docstring from the ``#:`` comment beside (or above) the field, so the one place a field
is described is where it is declared (Sphinx reads the same comments)."""

from __future__ import annotations

import dataclasses
import inspect
import re
from typing import TypeVar

_T = TypeVar("_T", bound=type)

_FIELD = re.compile(r"^\s+(\w+)\s*:[^#]*?(?:#:\s*(.*\S))?\s*$")
_ABOVE = re.compile(r"^\s+#:\s*(.*\S)\s*$")


def field_comments(cls: type) -> dict[str, str]:
    """{field: its ``#:`` comment} from the class source ({} when the source is not there)."""
    try:
        lines = inspect.getsource(cls).splitlines()
    except (OSError, TypeError):
        return {}
    out: dict[str, str] = {}
    above: list[str] = []
    for line in lines[1:]:
        m = _ABOVE.match(line)
        if m:
            above.append(m.group(1))
            continue
        m = _FIELD.match(line)
        if m and (m.group(2) or above):
            out[m.group(1)] = " ".join(above + ([m.group(2)] if m.group(2) else []))
        above = []
    return out


def _default(f: dataclasses.Field[object]) -> str:
    if f.default is not dataclasses.MISSING:
        return repr(f.default)
    if f.default_factory is not dataclasses.MISSING:
        return repr(f.default_factory())
    return "required"


def document_fields(cls: _T) -> _T:
    """Class decorator (after @dataclass): append "Fields" to the docstring, one entry per
    public field: ``name = default`` and, indented, "unit, meaning" from its comment."""
    comments = field_comments(cls)
    entries = []
    for f in dataclasses.fields(cls):
        if f.name.startswith("_"):
            continue
        text = comments.get(f.name, "")
        entries.append(f"    {f.name} = {_default(f)}\n        {text}" if text else f"    {f.name} = {_default(f)}")
    if entries:
        doc = inspect.cleandoc(cls.__doc__ or "")
        cls.__doc__ = (doc + "\n\nFields (``name = default``, then unit, meaning; \"-\" for none):\n\n"
                       + "\n".join(entries) + "\n")
    return cls
