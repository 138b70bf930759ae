"""Leaner TrueType fonts in the workflow's PDFs: the embedded subset of each font without its OpenType layout
tables (GSUB, GPOS, GDEF).

A PDF places every glyph itself (the content stream names each glyph and its position), so no PDF reader uses a
font's substitution and positioning tables. Matplotlib's subsetter (fontTools) keeps them, and closing them over
the figure's glyphs is much of the time of a PDF save: 0.33 s of a 1.21 s save of a 12-panel figure, 0.09 s of a
0.26 s save of Fig 7.21, on the reference machine. Without them the PDF is the same but for those tables: the
same glyphs with the same numbers, outlines and widths, the same content streams (tests/test_plots_experiment.py
checks it).

This reaches into Matplotlib's private ``matplotlib.backends._backend_pdf_ps`` (its ``subset`` name, the fontTools
module it calls); where a Matplotlib version lacks it, PDFs are written as Matplotlib writes them."""

from __future__ import annotations

from contextlib import contextmanager
from functools import cache
from types import SimpleNamespace

LAYOUT_TABLES = ("GSUB", "GPOS", "GDEF")


@cache
def _lean_subset_module():
    """A stand-in for the ``fontTools.subset`` module whose ``Options`` also drop :data:`LAYOUT_TABLES`."""
    from fontTools import subset

    class Options(subset.Options):
        def __init__(self, **kwargs):
            super().__init__(**kwargs)
            self.drop_tables += [t for t in LAYOUT_TABLES if t not in self.drop_tables]

    return SimpleNamespace(Options=Options, load_font=subset.load_font, Subsetter=subset.Subsetter)


@contextmanager
def fonts_without_layout_tables():
    """Within the block, PDFs embed their font subsets without :data:`LAYOUT_TABLES`."""
    from matplotlib.backends import _backend_pdf_ps as pdf_ps

    original = getattr(pdf_ps, "subset", None)
    if not hasattr(original, "Options"):
        yield
        return
    pdf_ps.subset = _lean_subset_module()
    try:
        yield
    finally:
        pdf_ps.subset = original
