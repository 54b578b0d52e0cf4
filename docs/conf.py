"""Sphinx configuration of the package's documentation: the docs/ pages (Markdown, through MyST), the
README as the first page, and an API reference generated from the docstrings (autodoc, autosummary;
numpydoc parameter sections through napoleon).

Built by ``.ci/run`` with warnings as errors::

    python -m sphinx -W --keep-going -j auto -b html docs docs/_build/html
"""
import os
import sys

sys.path.insert(0, os.path.abspath(".."))

project = "ancf-models"
author = "the ancf-models developers"
copyright = "2026, the ancf-models developers"
# napoleon (part of Sphinx) renders the docstrings' numpydoc sections (Parameters, Returns, Raises) as field lists
extensions = ["myst_parser", "sphinx.ext.autodoc", "sphinx.ext.autosummary", "sphinx.ext.napoleon",
              "sphinx.ext.mathjax"]
napoleon_google_docstring = False
napoleon_numpy_docstring = True
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "api/generated/*.rst.tmp"]
# MyST: ``$...$`` maths and headings as link targets (``page.md#heading``)
myst_enable_extensions = ["dollarmath"]
myst_heading_anchors = 3
# the API reference: one page per module, generated when the docs are built (docs/api/generated/)
autosummary_generate = True
# a module documents what it defines; a package's re-exports (``__all__``) link to their definitions
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": True,
                           "member-order": "bysource", "ignore-module-all": True}
autodoc_typehints = "description"
autodoc_class_signature = "separated"
html_theme = "alabaster"
html_title = "ancf-models"
html_static_path: list = []


def _numpydoc_sections(app, what, name, obj, options, lines):
    """napoleon's reading of the docstrings' sections (Parameters, Returns, Raises), for everything but
    data and attributes: their one-line comments (``#: The kinds of tables: key -> ...``) are sentences,
    which napoleon would take as ``type: description`` pairs."""
    from sphinx.ext.napoleon import _process_docstring

    if what not in ("data", "attribute"):
        _process_docstring(app, what, name, obj, options, lines)


def setup(app):
    """napoleon's docstring hook replaced by :func:`_numpydoc_sections`."""
    from sphinx.ext.napoleon import _process_docstring

    for listener in list(app.events.listeners.get("autodoc-process-docstring", [])):
        if listener.handler is _process_docstring:
            app.disconnect(listener.id)
    app.connect("autodoc-process-docstring", _numpydoc_sections)
