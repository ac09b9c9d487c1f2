"""Sphinx configuration of the mumodel documentation.

Build (warnings are errors, as in CI)::

    python -m sphinx -W --keep-going -b html docs docs/_build/html
    python -m sphinx -W --keep-going -b doctest docs docs/_build/doctest

The gallery's scripts (``examples/``) run during the build, into ``docs/auto_examples``
(generated, git-ignored); a later build runs again only the scripts that changed, so remove
that folder to run every one (``nox -s docs`` does).
"""

from __future__ import annotations

import doctest
import sys
from importlib.metadata import version as _version
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent / "_ext"))

project = "mumodel"
author = "mumodel developers"
copyright = "mumodel developers"
release = _version("mumodel")
version = release

extensions = [
    "myst_parser",
    "numpydoc",
    "sphinx.ext.autodoc",
    "sphinx.ext.doctest",
    "mumodel_docs",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build"]
root_doc = "index"

# The README's headings start at level 2 inside included sections.
myst_heading_anchors = 3
suppress_warnings = ["myst.header"]

autodoc_member_order = "bysource"
autodoc_typehints = "none"  # numpydoc docstrings carry the types; signatures stay readable
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False

# The same doctest options as tests/test_docstrings.py.
doctest_default_flags = (
    doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE | doctest.DONT_ACCEPT_TRUE_FOR_1
)

html_theme = "alabaster"
html_title = "mumodel"

# Docstring examples run in tests/test_docstrings.py, each in its module's namespace; the
# doctest builder runs the examples written in these pages ({doctest} blocks).
doctest_test_doctest_blocks = ""

# The gallery of worked examples: sphinx-gallery rather than MyST-NB, because its sources are
# plain scripts in examples/ that a user runs by hand and a test runs as they are
# (tests/project/test_examples.py), while the build executes them and captures their output
# and figures; notebooks would need a kernel and their outputs kept out of the sources.
sphinx_gallery_conf = {
    "examples_dirs": "../examples",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "within_subsection_order": "FileNameSortKey",
    "abort_on_example_error": True,  # a broken example fails the build (run with -W)
    "download_all_examples": False,
    "remove_config_comments": True,
    "show_memory": False,
    "image_scrapers": ("matplotlib",),
}
