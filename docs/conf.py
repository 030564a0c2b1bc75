"""Sphinx configuration of the meshlines documentation.

Build with ``python -m sphinx -W -b html docs docs/_build/html`` (the test suite does this in a temporary
copy, ``tests/test_docs_build.py``). The pages in ``docs/`` are Markdown (MyST) or reStructuredText; the API
pages are generated from the numpydoc docstrings; the gallery is built by sphinx-gallery from ``examples/``.
"""

import os
import re
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
# the project root: the folder holding examples/ (the test builds a copy of docs/ and names the root)
ROOT = Path(os.environ.get("MESHLINES_DOCS_ROOT", HERE.parent)).resolve()
sys.path.insert(0, str(HERE))  # _gallery.py

os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

import meshlines  # noqa: E402

project = "meshlines"
author = "meshlines developers"
copyright = "meshlines developers"  # noqa: A001 - Sphinx's name
release = version = meshlines.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "**.ipynb_checkpoints", "auto_examples/*.py", "auto_examples/**/*.py"]
templates_path = []
html_static_path = []
html_theme = "alabaster"
html_theme_options = {"page_width": "1240px", "sidebar_width": "220px"}
html_show_sourcelink = False
html_copy_source = False
# MESHLINES_DOCS_QUICK=1 (the test build) leaves out the search index, a fifth of the build's time
QUICK = os.environ.get("MESHLINES_DOCS_QUICK") == "1"

# Markdown: GitHub-style heading anchors (## 2.3 Geometric kernels -> #23-geometric-kernels), so the section
# numbers the code cites ("docs/method.md §2.3") are link targets on the site and on the repository page alike.
myst_heading_anchors = 3
myst_enable_extensions = ["dollarmath"]

# API pages: one page per public subpackage, members as listed in its __all__.
autodoc_default_options = {"members": True, "member-order": "bysource"}
autodoc_typehints = "none"  # the numpydoc Parameters sections carry the types
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

# The gallery: every example script named plot_*.py is executed and its figures are captured.
sphinx_gallery_conf = {
    "examples_dirs": [str(ROOT / "examples")],
    "gallery_dirs": ["auto_examples"],
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "plot_gallery": "True",
    "reset_argv": "_gallery.reset_argv",
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "show_memory": False,
    "show_signature": False,
}

# numpydoc turns "References" into citations that the text need not cite
suppress_warnings = ["ref.citation"]

# Docstrings write absolute values and norms in plain text (|κ|, |x − y|); reStructuredText would read
# |...| as a substitution. Escape the bars outside literals and roles before the docstring is parsed.
_LITERAL = re.compile(r"(``.+?``|:[\w:.-]+:`[^`]*`|`[^`]*`_*)")


def _escape_bars(app, what, name, obj, options, lines):
    for i, line in enumerate(lines):
        stripped = line.lstrip()
        # line blocks and table rows start with "| ", grid-table borders with "+-" or "+="
        if "|" not in line or stripped.startswith(("| ", "+-", "+=")) or stripped == "|":
            continue
        parts = _LITERAL.split(line)
        lines[i] = "".join(p if k % 2 else p.replace("|", r"\|") for k, p in enumerate(parts))


def _numpydoc_with_cached_template():
    """numpydoc compiles its Jinja template anew for every docstring and signature (about half of the build
    time here); this wrapper compiles it once per builder and is otherwise numpydoc's own function."""
    import numpydoc.docscrape_sphinx as npds
    from jinja2 import FileSystemLoader
    from jinja2.sandbox import SandboxedEnvironment
    from sphinx.jinja2glue import BuiltinTemplateLoader

    templates = {}

    def get_doc_object(obj, what=None, doc=None, config=None, builder=None):
        config = {} if config is None else config
        if id(builder) not in templates:
            dirs = [str(Path(npds.__file__).parent / "templates")]
            if builder is None:  # numpydoc's signature handler passes no builder
                loader = FileSystemLoader(dirs)
            else:
                loader = BuiltinTemplateLoader()
                loader.init(builder, dirs=dirs)
            templates[id(builder)] = SandboxedEnvironment(loader=loader).get_template(
                "numpydoc_docstring.rst"
            )
        config["template"] = templates[id(builder)]
        return npds.get_doc_object_orig(
            obj,
            what=what,
            doc=doc,
            config=config,
            class_doc=npds.SphinxClassDoc,
            func_doc=npds.SphinxFunctionDoc,
            obj_doc=npds.SphinxObjDoc,
        )

    return get_doc_object


def setup(app):
    import numpydoc.numpydoc

    app.connect("autodoc-process-docstring", _escape_bars, priority=400)
    if QUICK:
        app.connect("builder-inited", lambda app: setattr(app.builder, "search", False))
    # after the extensions' own setup, which binds numpydoc's module-level get_doc_object
    numpydoc.numpydoc.get_doc_object = _numpydoc_with_cached_template()
