"""Sphinx settings of the API reference (``make docs``: build/docs/html, warnings fail it).

autodoc imports the installed package (``make docs`` installs it first); napoleon reads the
Google-style sections (Args, Returns, Raises) of function and class docstrings; ``#:``
comments document the fields of the parameter dataclasses and the module constants.
"""

import re

from sphinx.ext.napoleon import Config as NapoleonConfig, GoogleDocstring

import hydrolink

project = "hydrolink"
author = "hydrolink developers"
release = version = hydrolink.__version__

# napoleon is applied by hand below (_napoleon), not loaded as an extension: it would read the
# first "word: text" of every field comment ("m^2, a_2 (NOTES.md: ...)") as a type.
extensions = ["sphinx.ext.autodoc"]
autodoc_member_order = "bysource"
autodoc_typehints = "signature"
autodoc_preserve_defaults = True
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": False}
# The aliases' names in signatures, not their expansions.
autodoc_type_aliases = {
    "PerSide": "hydrolink.config.PerSide",
    "DamperChoice": "hydrolink.config.DamperChoice",
    "Damper": "hydrolink.dampers.Damper",
    "FloatArray": "hydrolink._typing.FloatArray",
    "IntArray": "hydrolink._typing.IntArray",
    "BoolArray": "hydrolink._typing.BoolArray",
    "Seed": "hydrolink._typing.Seed",
    "npt.ArrayLike": "numpy.typing.ArrayLike",
    "Panel": "hydrolink.output.plotting.Panel",
    "PathLike": "hydrolink._typing.PathLike",
    "Curve": "hydrolink.output.recording.Curve",
    "RGB": "hydrolink.output.recording.RGB",
    "Job": "hydrolink.batch.Job",
    "Metrics": "hydrolink.batch.Metrics",
    "MetricsFunction": "hydrolink.batch.MetricsFunction",
    "BatchResult": "hydrolink.batch.BatchResult",
    "RunArgs": "hydrolink.simulation.RunArgs",
}
html_theme = "alabaster"
html_theme_options = {"nosidebar": False}
html_static_path: list[str] = []
templates_path: list[str] = []
exclude_patterns: list[str] = []

# help() shows a parameter class's fields as a "Fields" list appended to its docstring
# (hydrolink._field_docs); here autodoc documents each field itself, typed, from the same
# ``#:`` comments, so the appended list is left out of the class's text.
_FIELDS_HEADING = "Fields (``name = default``"


def _drop_fields_list(app, what, name, obj, options, lines):
    if what == "class":
        for i, line in enumerate(lines):
            if line.startswith(_FIELDS_HEADING):
                del lines[i:]
                break


_NAPOLEON = NapoleonConfig(napoleon_google_docstring=True, napoleon_numpy_docstring=False)


def _napoleon(app, what, name, obj, options, lines):
    """Google-style sections of functions, methods, classes and modules; attribute and data
    docs (the ``#:`` comments) are left as written."""
    if what in ("function", "method", "class", "exception", "module"):
        lines[:] = GoogleDocstring(lines, _NAPOLEON, app, what, name, obj, options).lines()


_ALIAS_REPR = re.compile(r"TypeAliasForwardRef\('(?:[\w.]*\.)?(\w+)'\)")


def _alias_names(app, what, name, obj, options, signature, return_annotation):
    """An alias nested in a generic (``Sequence[Job]``) comes out as its repr,
    TypeAliasForwardRef('hydrolink.batch.Job'): shown by its name like the others."""
    fix = (lambda text: _ALIAS_REPR.sub(r"\1", text) if text else text)
    return fix(signature), fix(return_annotation)


def setup(app):
    app.connect("autodoc-process-signature", _alias_names)
    app.connect("autodoc-process-docstring", _drop_fields_list)
    app.connect("autodoc-process-docstring", _napoleon)
