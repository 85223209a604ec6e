"""Sphinx configuration of the pps_gym docs: MyST Markdown pages, the furo theme, autodoc for the API.

The environment pages are generated at every build from the registered envs (``docs/envpages.py``): their
docstrings, observation layouts and info keys; so is the training config-key reference, from the config's
fields, schema and key docs (``docs/configpage.py``), and the API reference of what a task's author imports,
from the modules' ``__all__`` (``docs/apipage.py``): a public name without a docstring fails the build.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import apipage
import configpage
import envpages
from sphinx.errors import ExtensionError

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
#: the envs' Gymnasium-style "Arguments" section is prose (the env pages read it), not numpydoc's parameter list
napoleon_custom_sections = ["Arguments"]
suppress_warnings = ["myst.xref_missing"]  # links to files of the repository (scripts, CSVs) are not pages


def _generate(app):
    envpages.write_pages(Path(app.srcdir) / "environments")
    configpage.write_page(Path(app.srcdir) / "training")
    missing = apipage.undocumented()
    if missing:
        raise ExtensionError(f"public names without a docstring (an API entry says what each is): {missing}")
    apipage.write_page(Path(app.srcdir))


def setup(app):
    app.connect("builder-inited", _generate)
