"""The API reference (docs/api, ``make docs``) covers the public API: every name of
``hl.__all__`` and of the public modules is in a page, every public function, class and
method has a docstring, and every field of a public dataclass its ``#:`` comment (the unit
and range the reference shows). Runs without Sphinx: the pages are read as text."""

from __future__ import annotations

import dataclasses
import inspect
import re
import types
from pathlib import Path

import pytest

import hydrolink as hl
from hydrolink import _field_docs
from hydrolink import fmi
from hydrolink.fmi import parameter_file as fmi_parameter_file, variables as fmi_variables
from hydrolink.output import atomic, plotting, recording

PAGES = Path(__file__).resolve().parents[2] / "docs" / "api"
MODULES = [hl.excitation, fmi, fmi_variables, fmi_parameter_file, hl.roads, hl.metrics, hl.batch, hl.distributed, hl.analysis.static,
           hl.analysis.modes, hl.analysis.frequency_response, recording, plotting, atomic]


def _pages() -> str:
    return "\n".join(p.read_text() for p in sorted(PAGES.glob("*.rst")))


def _automodules() -> set[str]:
    return set(re.findall(r"^\.\. automodule:: (\S+)", _pages(), re.M))


def _public(module: types.ModuleType) -> list[tuple[str, object]]:
    """The module's own public names: functions and classes defined in it, and constants."""
    out = []
    for name, obj in vars(module).items():
        if name.startswith("_") or isinstance(obj, types.ModuleType):
            continue
        if getattr(obj, "__module__", module.__name__) != module.__name__ and (inspect.isclass(obj) or callable(obj)):
            continue  # imported from elsewhere: documented there
        if name.isupper() or inspect.isfunction(obj) or inspect.isclass(obj):
            out.append((name, obj))
    return out


def _own_doc(obj: object) -> str:
    doc = obj.__doc__ or ""
    if inspect.isclass(obj) and dataclasses.is_dataclass(obj) and doc.startswith(f"{obj.__name__}("):
        return ""  # the signature dataclasses writes when there is no docstring
    return doc.strip()


def test_every_top_level_name_is_in_the_reference():
    pages, modules = _pages(), _automodules()
    for name in hl.__all__:
        obj = getattr(hl, name)
        if isinstance(obj, types.ModuleType):
            assert obj.__name__ in modules, f"hl.{name}: no page documents module {obj.__name__}"
            continue
        home = getattr(obj, "__module__", None)
        if inspect.isclass(obj) or inspect.isfunction(obj):
            assert f"hydrolink.{name}" in pages or home in modules, f"hl.{name} is in no page of docs/api"
        else:  # a constant: documented where it is defined, under its name there or as hl.<name>
            assert re.search(rf"hydrolink\.\S*\b{name}\b", pages) or f"``hl.{name}``" in pages, \
                f"hl.{name} is in no page of docs/api"


@pytest.mark.parametrize("module", MODULES, ids=lambda m: m.__name__)
def test_every_public_name_is_documented(module):
    assert module.__name__ in _automodules(), f"{module.__name__}: no page documents it"
    for name, obj in _public(module):
        if inspect.isfunction(obj) or inspect.isclass(obj):
            assert _own_doc(obj), f"{module.__name__}.{name}: no docstring"
        if inspect.isclass(obj):
            for meth, fn in vars(obj).items():
                if not meth.startswith("_") and (inspect.isfunction(fn) or isinstance(fn, property)):
                    assert (fn.__doc__ or "").strip(), f"{module.__name__}.{name}.{meth}: no docstring"
            if dataclasses.is_dataclass(obj):
                comments = _field_docs.field_comments(obj)
                for f in dataclasses.fields(obj):
                    if not f.name.startswith("_"):
                        assert comments.get(f.name), f"{module.__name__}.{name}.{f.name}: no #: comment"


@pytest.mark.parametrize("name", [n for n in hl.__all__ if inspect.isclass(getattr(hl, n))])
def test_every_top_level_class_documents_its_fields(name):
    cls = getattr(hl, name)
    assert _own_doc(cls), f"hl.{name}: no docstring"
    if dataclasses.is_dataclass(cls):
        comments = _field_docs.field_comments(cls)
        missing = [f.name for f in dataclasses.fields(cls) if not f.name.startswith("_") and not comments.get(f.name)]
        assert not missing, f"hl.{name}: fields without a #: comment (unit, range): {missing}"
