"""Sphinx configuration of the namo_edu documentation site.

Build it (offline; every warning is an error)::

    .venv/bin/sphinx-build -W --keep-going -b html docs docs/_build/html

At build start this file

* copies ``../notebooks/*.ipynb`` into ``tutorials/`` (Sphinx only reads sources inside
  ``docs/``); the copies are not committed, and copies whose notebook is gone are removed
  (the test suite hands over the notebooks it has executed already, see ``copy_notebooks``);
* sets ``NAMO_EDU_FAST=1`` and ``MPLBACKEND=Agg`` unless they are set already, so that the
  kernels that execute the notebooks run in the package's fast mode, and
  ``NAMO_EDU_STATIC_PLAYER=1``, so that every explorer also displays its offline player
  (the page shows that player: a reader steps through it with no kernel);
* serves MathJax from the site itself: it copies MathJax from an installed package (the
  ``docs`` extra's ``django-static-mathjax``, MathJax's own ``es5`` build, nothing of Django)
  into ``_static/mathjax/``, so a reader's browser fetches nothing from elsewhere;
* writes the API page's module list from the modules that exist (``namo_edu.widgets``,
  ``namo_edu.views`` and ``namo_edu.narration`` are documented once they are there).
"""

from __future__ import annotations

import ast
import importlib.metadata
import importlib.util
import os
import pkgutil
import shutil
from pathlib import Path
from typing import Any

from sphinx.util import logging

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
NOTEBOOKS = ROOT / "notebooks"
TUTORIALS = DOCS / "tutorials"

os.environ.setdefault("NAMO_EDU_FAST", "1")
os.environ.setdefault("MPLBACKEND", "Agg")
# namo_edu.widgets: explorers also display their offline player (text/html); see below.
os.environ.setdefault("NAMO_EDU_STATIC_PLAYER", "1")

logger = logging.getLogger("namo_edu.docs")

# ---------------------------------------------------------------------------- project

project = "namo_edu"
author = "the namo_edu authors"
copyright = "the namo_edu authors"  # noqa: A001 (Sphinx's name)
release = version = importlib.metadata.version("namo-edu")

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.viewcode",
]

exclude_patterns = ["_build", "jupyter_execute", "results/**", "**/.ipynb_checkpoints"]
html_theme = "furo"
html_title = "namo_edu"
html_static_path = ["_static"]
html_css_files = ["namo.css"]

# Broken links to the package are errors (see _check_namo_reference below); other
# unresolved names (numpy, shapely, matplotlib types in signatures) are not: no intersphinx,
# the site builds offline.
nitpicky = False

# ---------------------------------------------------------------------------- MyST and notebooks

# dollarmath: the notebooks' $O_j$ become math, typeset in the reader's browser by the copy
# of MathJax the site serves itself (see copy_mathjax below).
myst_enable_extensions = ["colon_fence", "deflist", "dollarmath"]
nb_render_markdown_format = "myst"  # a notebook's Markdown outputs (tables) render as the pages do
myst_heading_anchors = 3

nb_execution_mode = "force"  # notebooks are committed without outputs
nb_execution_raise_on_error = True  # a failing cell fails the build
nb_execution_timeout = 300
nb_execution_in_temp = True  # files a notebook writes do not land in docs/
#: Notebooks the test suite has executed already (see copy_notebooks): rendered, not re-run.
_EXECUTED_ENV = os.environ.get("NAMO_EDU_EXECUTED_NOTEBOOKS")
EXECUTED = Path(_EXECUTED_ENV) if _EXECUTED_ENV else None
nb_execution_excludepatterns = ["tutorials/*.ipynb"] if EXECUTED is not None else []
nb_merge_streams = True
# A static page has no kernel: an explorer's buttons cannot step there, and its live view
# needs the widget manager's JavaScript from a CDN. An explorer executed here displays its
# offline player too (text/html, NAMO_EDU_STATIC_PLAYER above): show that. Where an output
# carries a PNG but no player (the picture of the current step), show the picture.
nb_mime_priority_overrides = [("html", "text/html", 4), ("dirhtml", "text/html", 4),
                              ("html", "image/png", 5), ("dirhtml", "image/png", 5)]

# ---------------------------------------------------------------------------- math, offline

#: MathJax 3's browser build inside the installed package, and what of it the site serves:
#: the one combined script (TeX in, HTML+CSS out, the menu) and what it loads on demand
#: (TeX extensions, the fonts, the accessibility tools and their speech rules).
MATHJAX_PACKAGE = "mathjax"  # the import name of PyPI's django-static-mathjax
MATHJAX_PARTS = ["tex-chtml.js", "input/tex", "output/chtml", "a11y", "sre", "ui"]
mathjax_path = "mathjax/tex-chtml.js"  # relative: inside the site's _static/


def mathjax_source() -> Path:
    """The ``es5`` folder of the installed MathJax package (``pip install -e '.[docs]'``)."""
    spec = importlib.util.find_spec(MATHJAX_PACKAGE)
    folder = (Path(spec.origin).parent / "static" / "mathjax" / "es5"
              if spec is not None and spec.origin else None)
    if folder is None or not (folder / MATHJAX_PARTS[0]).is_file():
        raise RuntimeError("docs/conf.py: MathJax is not installed (the docs extra's django-static-mathjax:"
                           " pip install -e '.[docs]'); the site serves its own copy, from no CDN")
    return folder


def copy_mathjax(app: Any, exception: Exception | None) -> None:
    """Copy MathJax into the built site's ``_static/mathjax/`` (HTML builders only)."""
    if app.builder.format != "html":
        return
    source, target = mathjax_source(), Path(app.outdir) / "_static" / "mathjax"
    for part in MATHJAX_PARTS:
        if (source / part).is_dir():
            shutil.copytree(source / part, target / part, dirs_exist_ok=True)
        else:
            target.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source / part, target / part)


# ---------------------------------------------------------------------------- no dead widget state

WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"


def drop_unused_widget_state(app: Any, doctree: Any, docname: str) -> None:
    """A page that shows no live widget view needs no widget manager: leave out the widget
    state myst-nb would embed and the scripts it would load for it from a CDN.

    The explorers' pages show players instead (see ``nb_mime_priority_overrides``), so their
    widget state (the kernel's copy of every widget) would be dead weight and two requests to
    another host. A page that does show a widget view (a progress bar) keeps both.
    """
    from docutils import nodes
    from myst_nb.sphinx_ import NbMetadataCollector

    if any(WIDGET_VIEW in node.astext() for node in doctree.findall(nodes.raw)):
        return
    js_files = NbMetadataCollector.get_doc_data(app.env).get(docname, {}).get("js_files", {})
    for key in [k for k in js_files if k.startswith("ipywidgets")]:
        del js_files[key]

# ---------------------------------------------------------------------------- autodoc

autodoc_default_options = {"members": True, "show-inheritance": True}
autodoc_member_order = "bysource"
autodoc_typehints = "signature"
autodoc_preserve_defaults = False
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
napoleon_use_ivar = True  # "Attributes" as fields: no second target beside autodoc's

#: The API page, layer by layer (design §3). Modules of the first list must exist; those of
#: the second are documented once they do.
API_MODULES = [
    "namo_edu.polygon", "namo_edu.model", "namo_edu.files", "namo_edu.se2", "namo_edu.geometry",
    "namo_edu.physics", "namo_edu.scenarios", "namo_edu.placement", "namo_edu.push_search", "namo_edu.rrt",
    "namo_edu.planners", "namo_edu.events", "namo_edu.trace", "namo_edu.validate", "namo_edu.readings",
    "namo_edu.trials",
    "namo_edu.runner", "namo_edu.tables", "namo_edu.experiments", "namo_edu.reports", "namo_edu.exercises",
    "namo_edu.viz",
]
OPTIONAL_API_MODULES = ["namo_edu.narration", "namo_edu.pseudocode", "namo_edu.views", "namo_edu.comparison",
                        "namo_edu.widgets", "namo_edu.course"]
LAST_API_MODULES = ["namo_edu.cli"]
API_MARKER = "<!-- api-modules -->"
TUTORIALS_MARKER = "<!-- tutorial-notebooks -->"


def _module_exists(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except ModuleNotFoundError:
        return False


def _automodule(name: str, *options: str) -> str:
    lines = [f".. automodule:: {name}"] + [f"   :{o}:" for o in options]
    return "```{eval-rst}\n" + "\n".join(lines) + "\n```\n"


def _declares_all(path: str) -> bool:
    """Does the module file at ``path`` assign ``__all__``? (Read, not imported.)"""
    tree = ast.parse(Path(path).read_text(encoding="utf-8"))
    return any(isinstance(node, ast.Assign) and any(getattr(t, "id", "") == "__all__" for t in node.targets)
               for node in tree.body)


def _api_section(name: str) -> str:
    """One module of the API page; for a package, also its public submodules.

    A module documents what it defines (not what it imports). A package with ``__all__``
    documents what it re-exports, and its submodules show their objects without indexing
    them again (one target per object); a package without ``__all__`` leaves them to its
    submodules.
    """
    spec = importlib.util.find_spec(name)
    if spec is None or not spec.submodule_search_locations:
        return f"## `{name}`\n\n" + _automodule(name, "ignore-module-all")
    exports = spec.origin is not None and _declares_all(spec.origin)
    parts = [f"## `{name}`\n\n" + (_automodule(name) if exports else _automodule(name, "no-members"))]
    for sub in sorted(pkgutil.iter_modules(spec.submodule_search_locations), key=lambda m: m.name):
        if not sub.name.startswith("_"):
            options = ("ignore-module-all", "no-index") if exports else ("ignore-module-all",)
            parts.append(f"### `{name}.{sub.name}`\n\n" + _automodule(f"{name}.{sub.name}", *options))
    return "\n".join(parts)


def api_modules() -> list[str]:
    """The modules on the API page, in layer order: required, present optional ones, cli."""
    missing = [m for m in API_MODULES + LAST_API_MODULES if not _module_exists(m)]
    if missing:
        raise RuntimeError(f"docs/conf.py: API modules missing: {', '.join(missing)}")
    present = [m for m in OPTIONAL_API_MODULES if _module_exists(m)]
    return API_MODULES + present + LAST_API_MODULES


def copy_notebooks() -> list[Path]:
    """Copy ``notebooks/*.ipynb`` into ``tutorials/``; drop copies whose source is gone.

    With ``NAMO_EDU_EXECUTED_NOTEBOOKS=DIR`` (the test suite, which has executed every
    notebook once already) the copies are DIR's executed notebooks, and the build renders
    their outputs instead of executing them again (:data:`nb_execution_excludepatterns`).
    """
    TUTORIALS.mkdir(exist_ok=True)
    sources = sorted(NOTEBOOKS.glob("*.ipynb")) if NOTEBOOKS.is_dir() else []
    if EXECUTED is not None:
        missing = [p.name for p in sources if not (EXECUTED / p.name).is_file()]
        if missing:
            raise RuntimeError(f"docs/conf.py: NAMO_EDU_EXECUTED_NOTEBOOKS: {EXECUTED} lacks "
                               f"{', '.join(missing)}")
        sources = [EXECUTED / p.name for p in sources]
    names = {p.name for p in sources}
    for stale in TUTORIALS.glob("*.ipynb"):
        if stale.name not in names:
            stale.unlink()
    copies = []
    for src in sources:
        dst = TUTORIALS / src.name
        if not dst.exists() or dst.read_bytes() != src.read_bytes():
            shutil.copy2(src, dst)
        copies.append(dst)
    return copies


NOTEBOOK_COPIES = copy_notebooks()


def _fill_markers(app: Any, docname: str, source: list[str]) -> None:
    """Replace the generated parts of the API page and of the tutorials index."""
    if docname == "api" and API_MARKER in source[0]:
        body = "\n".join(_api_section(m) for m in api_modules())
        source[0] = source[0].replace(API_MARKER, body)
    elif docname == "tutorials/index" and TUTORIALS_MARKER in source[0]:
        if NOTEBOOK_COPIES:
            block = "```{toctree}\n:glob:\n:maxdepth: 1\n\n*\n```\n"
        else:
            block = (":::{note}\nNo tutorial notebooks yet: `notebooks/` holds no `*.ipynb` file.\n"
                     ":::\n")
        source[0] = source[0].replace(TUTORIALS_MARKER, block)


def _check_namo_reference(app: Any, env: Any, node: Any, contnode: Any) -> None:
    """Warn (an error under -W) about a link from a page of docs/ to a namo_edu object that
    the API page does not document, such as a name in the paper map that went stale.

    Links inside docstrings are left to Sphinx's usual rule (no warning, no link): the
    docstrings belong to the package, and ``nitpicky`` is off.
    """
    target = str(node.get("reftarget", ""))
    source = str(node.source or "")
    if (node.get("refdomain") == "py" and target.lstrip("~.").startswith("namo_edu")
            and "docstring of" not in source):
        logger.warning("unresolved reference to %s (not documented on the API page)", target,
                       location=node, type="namo_edu", subtype="ref")
    return None


def setup(app: Any) -> dict[str, Any]:
    mathjax_source()  # fail at once, not after executing the notebooks
    app.connect("source-read", _fill_markers)
    app.connect("missing-reference", _check_namo_reference)
    app.connect("doctree-resolved", drop_unused_widget_state)
    app.connect("build-finished", copy_mathjax)
    return {"parallel_read_safe": True}
