"""Helpers of the sphinx-gallery configuration (``docs/conf.py``)."""

import os
import tempfile
from pathlib import Path


def _out_dir():
    out = os.environ.get("MESHLINES_GALLERY_OUT")
    return Path(out) if out else Path(tempfile.mkdtemp(prefix="meshlines-gallery-"))


_OUT = None


def reset_argv(gallery_conf, script_vars):
    """Command-line arguments of a gallery script: an output file in a scratch folder.

    Example scripts that save a figure take its path as their first argument (default: the current
    folder); the gallery passes a scratch path so that building the documentation writes nothing into
    ``examples/`` (``MESHLINES_GALLERY_OUT`` names the folder; default a new temporary one).
    """
    global _OUT
    if _OUT is None:
        _OUT = _out_dir()
        _OUT.mkdir(parents=True, exist_ok=True)
    return [str(_OUT / (Path(script_vars["src_file"]).stem + ".png"))]
