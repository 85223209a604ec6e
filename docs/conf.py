"""Sphinx configuration of the pps_gym docs: MyST Markdown pages, the furo theme, autodoc for the API.

The environment pages are generated at every build from the registered envs (``docs/envpages.py``): their
docstrings, observation layouts and info keys; so is the training config-key reference, from the config's
fields (``docs/configpage.py``), the reference of every public module (``docs/referencepage.py``), and the API
reference of what a task's author imports,
from the modules' ``__all__`` (``docs/apipage.py``): a public name without a docstring fails the build.
"""

import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import apipage
import configpage
import envpages
import referencepage
from sphinx.errors import ExtensionError
from sphinx.ext.napoleon.docstring import NumpyDocstring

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
#: ``make test`` builds with ``-n`` (nitpicky): every cross-reference must resolve. The names of other packages
#: resolve nowhere here (no intersphinx: the build runs offline), so they are left out by their package.
nitpick_ignore_regex = [
    (
        r"py:.*",
        r"(numpy|np|NDArray|ArrayLike|numpy\.typing|gymnasium|gym|spaces|torch|th|nn|stable_baselines3|"
        r"sb3_contrib|rl_zoo3|ray|optuna|minari|pybullet|mujoco|matplotlib|scipy|yaml|pandas|imageio)(\..*)?",
    ),
    (r"py:.*", r"(pathlib|collections\.abc|types|typing|argparse|concurrent\.futures|csv|io|os)\..*"),  # the stdlib's
    (r"py:class", r".*\.T"),  # a TypeVar
    (r"py:.*", r"(abc|inspect)\..*|Path|Array|MinariDataset"),  # the stdlib's, and annotations by their alias
]


def _attribute_docstring_as_written(self):
    """Napoleon reads an attribute's or constant's doc comment ``#: rad: the star shape`` as the type ``rad``;
    ours start with their unit that way, so the comment is kept as written."""
    return self._consume_to_end()


NumpyDocstring._parse_attribute_docstring = _attribute_docstring_as_written


def _generate(app):
    envpages.write_pages(Path(app.srcdir) / "environments")
    configpage.write_page(Path(app.srcdir) / "training")
    missing = apipage.undocumented() + referencepage.undocumented()
    if missing:
        raise ExtensionError(f"public names without a docstring (an API entry says what each is): {missing}")
    apipage.write_page(Path(app.srcdir))
    referencepage.write_page(Path(app.srcdir))


#: the numpy-style sections whose ``name : ...`` lines napoleon reads as a name and a type
_FIELD_SECTIONS = ("Attributes", "Parameters", "Other Parameters")
_FIELD = re.compile(r"^(?P<indent>\s*)(?P<names>[\w*]+(?:, [\w*]+)*) : (?P<text>.*)$")


def _prose_fields(app, what, name, obj, options, lines):
    """Our field lists say what a field is and its unit after the colon (``dt : physics time step, s.``), not
    its type (autodoc takes that from the annotation): napoleon would read the prose as a type, so it is moved
    to the field's description before napoleon runs."""
    section = None
    for i, line in enumerate(lines):
        if i + 1 < len(lines) and set(lines[i + 1].strip()) == {"-"} and line.strip():
            section = line.strip()
        match = _FIELD.match(line)
        if section in _FIELD_SECTIONS and match:
            lines[i] = f"{match['indent']}{match['names']}"
            lines.insert(i + 1, f"{match['indent']}    {match['text']}")


def setup(app):
    app.connect("builder-inited", _generate)
    app.connect("autodoc-process-docstring", _prose_fields, priority=400)  # before napoleon's (500)
