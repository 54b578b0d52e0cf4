"""Sphinx configuration of the package's documentation: the docs/ pages (Markdown, through MyST), the
README as the first page, and an API reference generated from the docstrings (autodoc, autosummary).

Built by ``.ci/run`` with warnings as errors::

    python -m sphinx -W --keep-going -j auto -b html docs docs/_build/html
"""
import os
import sys

sys.path.insert(0, os.path.abspath(".."))

project = "ancf-models"
author = "the ancf-models developers"
extensions = ["myst_parser", "sphinx.ext.autodoc", "sphinx.ext.autosummary", "sphinx.ext.mathjax"]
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
