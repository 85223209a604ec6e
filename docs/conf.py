"""Sphinx configuration of the pps_gym docs: MyST Markdown pages, the furo theme, autodoc for the API.

The environment pages are generated at every build from the registered envs (``docs/envpages.py``): their
docstrings, observation layouts and info keys; so is the training config-key reference, from the config's
fields, schema and key docs (``docs/configpage.py``), so that the pages cannot drift from the code.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import configpage
import envpages

project = "pps_gym"
author = "the pps_gym developers"
copyright = "2026, the pps_gym developers"
extensions = ["myst_parser", "sphinx.ext.autodoc", "sphinx.ext.napoleon"]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
html_theme = "furo"
html_title = "pps_gym"
exclude_patterns = ["_build", "results/**", "data/**", "examples/*.py", "datasets/**", "baselines/**", "benchmarks/**"]
myst_heading_anchors = 3
autodoc_member_order = "bysource"
autodoc_typehints = "description"
napoleon_numpy_docstring = True
napoleon_google_docstring = False
suppress_warnings = ["myst.xref_missing"]  # links to files of the repository (scripts, CSVs) are not pages


def _generate(app):
    envpages.write_pages(Path(app.srcdir) / "environments")
    configpage.write_page(Path(app.srcdir) / "training")


def setup(app):
    app.connect("builder-inited", _generate)
