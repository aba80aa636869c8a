# SPDX-License-Identifier: MIT
# Sphinx configuration of the documentation site (Debian's python3-sphinx and
# python3-myst-parser). Built by the test suite: tests/docs/build_site.py, ctest docs_site,
# into build/docs/html; `import gics` must work (PYTHONPATH=build/python).
project = "GICS Studio"
author = "GICS Studio contributors"
copyright = "GICS Studio contributors, MIT licence"
release = "0.1.0"

extensions = ["myst_parser", "sphinx.ext.autodoc", "sphinx.ext.napoleon"]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = ["_build", "results"]
myst_heading_anchors = 3  # [text](#gics-render) links to "## gics render"
# Pages link to files of the repository outside docs/ (sources, scripts, tests): on the site
# they are plain links; tests/docs/build_site.py checks that every such file exists.
suppress_warnings = ["myst.xref_missing"]

autodoc_default_options = {"members": True, "undoc-members": True, "show-inheritance": True}
autodoc_member_order = "bysource"
autodoc_typehints = "signature"

html_theme = "alabaster"
html_theme_options = {"page_width": "1240px", "sidebar_width": "230px"}  # commands fit a line
html_title = "GICS Studio"
html_static_path = []


def _plain_bars(app, what, name, obj, options, lines):
    """Docstrings are plain text for help(): |x| is an absolute value there, not a
    reStructuredText substitution."""
    for i, line in enumerate(lines):
        lines[i] = line.replace("|", "\\|")


def _no_pybind_base(app, name, obj, options, bases):
    """Every bound class derives from pybind11_object: an implementation detail, not a base
    a reader can use."""
    bases[:] = [b for b in bases if getattr(b, "__name__", "") != "pybind11_object"]


def setup(app):
    app.connect("autodoc-process-docstring", _plain_bars)
    app.connect("autodoc-process-bases", _no_pybind_base)
