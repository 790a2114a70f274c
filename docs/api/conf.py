"""Sphinx settings of the API reference (``make docs``: build/docs/html, warnings fail it).

autodoc imports the installed package (``make docs`` installs it first); napoleon reads the
Google-style sections (Args, Returns, Raises) of the docstrings; ``#:`` comments document
the fields of the parameter dataclasses.
"""

import hydrolink

project = "hydrolink"
author = "hydrolink developers"
release = version = hydrolink.__version__

extensions = ["sphinx.ext.autodoc", "sphinx.ext.napoleon"]
napoleon_google_docstring = True
napoleon_numpy_docstring = False
autodoc_member_order = "bysource"
autodoc_typehints = "signature"
autodoc_preserve_defaults = True
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": False}
# The aliases' names in signatures, not their expansions.
autodoc_type_aliases = {
    "PerSide": "hydrolink.config.PerSide",
    "DamperChoice": "hydrolink.config.DamperChoice",
    "Damper": "hydrolink.dampers.Damper",
    "FloatArray": "hydrolink.typing.FloatArray",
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


def setup(app):
    app.connect("autodoc-process-docstring", _drop_fields_list)
