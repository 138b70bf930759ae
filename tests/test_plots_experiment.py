"""Plotting helpers of the experiment and recurrence figures: labelled axes, files written, consistent values."""

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from bearingrqa.experiment import Thermistor
from bearingrqa.plots import (
    RingTemperatures,
    model_quantifier_figure,
    nanmean_std,
    nearest,
    normalised_series_figure,
    one_window_table,
    quantifier_label,
    quantifier_vs_ric,
    recurrence_figure,
    recurrence_of_window,
    save_figure,
    speed_colours,
    temperature_figure,
)
from bearingrqa.plots.style import DPI
from bearingrqa.rqa import (
    QUANTIFIERS,
    RQASettings,
    delay_embed,
    distance_matrix,
    fixed_rate_threshold,
    rqa_from_matrix,
    rqa_window,
)


def _labelled(fig):
    for ax in fig.axes:
        if ax.get_visible() and ax.has_data():
            assert ax.get_xlabel() and ax.get_ylabel(), ax


def _model_cube():
    rng = np.random.default_rng(0)
    rics, speeds = np.array([5.0, 25.0, 45.0]), np.array([10.0, 30.0])
    data = {q: (("ric", "speed", "window"), rng.random((3, 2, 4))) for q in QUANTIFIERS}
    return xr.Dataset(data, coords={"ric": rics, "speed": speeds, "window": np.arange(4)})


def test_nearest_keeps_target_order_and_drops_duplicates():
    assert nearest([8, 16, 25, 32, 40, 48], [8, 25, 48]) == [8.0, 25.0, 48.0]
    assert nearest([8, 32, 48], [8, 25, 48]) == [8.0, 32.0, 48.0]
    assert nearest([16], [8, 25, 48]) == [16.0]


def test_nanmean_std_ignores_nan():
    mean, std = nanmean_std(np.array([[1.0, 3.0, np.nan], [np.nan, np.nan, np.nan]]))
    assert mean[0] == 2.0 and std[0] == 1.0
    assert np.isnan(mean[1]) and np.isnan(std[1])


def test_style_helpers():
    assert quantifier_label("TT") == "trapping time TT (samples)"
    colours = speed_colours([30.0, 10.0, 50.0])
    assert set(colours) == {10.0, 30.0, 50.0} and len(set(colours.values())) == 3


def test_model_quantifier_figure_one_line_per_speed(tmp_path):
    cube = _model_cube()
    table = quantifier_vs_ric(cube, "DET")
    assert len(table) == 6
    assert table.loc[0, "mean"] == pytest.approx(float(cube["DET"].isel(ric=0, speed=0).mean()))
    fig = model_quantifier_figure(cube, "DET", figure_number="7.21")
    ax = fig.axes[0]
    assert len(ax.get_lines()) == 2
    assert "RIC" in ax.get_xlabel() and "(µm)" in ax.get_xlabel() and "DET" in ax.get_ylabel()
    assert fig._suptitle.get_text().startswith("Fig. 7.21.")
    written = save_figure(fig, [tmp_path / "f.png", tmp_path / "sub" / "f.pdf"])
    assert all(p.stat().st_size > 1000 for p in written)


def test_a_figure_saved_in_two_formats_is_laid_out_once(tmp_path, monkeypatch):
    """The PDF keeps the positions the PNG's save laid out (one constrained layout per figure, not one per file),
    and the PNG is the one a PNG-only save writes."""
    from matplotlib.layout_engine import ConstrainedLayoutEngine

    layouts = []
    execute = ConstrainedLayoutEngine.execute
    monkeypatch.setattr(ConstrainedLayoutEngine, "execute", lambda self, fig: layouts.append(fig) or execute(self, fig))
    save_figure(model_quantifier_figure(_model_cube(), "DET"), [tmp_path / "f.png", tmp_path / "f.pdf"])
    assert len(layouts) == 1 and (tmp_path / "f.pdf").stat().st_size > 1000
    save_figure(model_quantifier_figure(_model_cube(), "DET"), [tmp_path / "alone.png"])
    assert (tmp_path / "f.png").read_bytes() == (tmp_path / "alone.png").read_bytes()


def _pdf_streams(path):
    """The decompressed streams of a PDF Matplotlib wrote, in file order."""
    import re
    import zlib

    found = re.finditer(rb"stream\r?\n(.*?)\r?\nendstream", path.read_bytes(), re.S)
    return [zlib.decompress(m.group(1)) for m in found]


GLYPH_TABLES = {"glyf", "loca", "hmtx", "hhea", "maxp", "post", "cmap"}  # the tables that list or count glyphs


def _assert_same_font_but_layout(program: bytes, reference: bytes) -> None:
    """``program`` is the font subset ``reference`` less its GSUB, GPOS and GDEF tables: the same glyphs in the same
    order (``reference`` may add, after them, glyphs only its substitution table reaches, such as ligatures), with the
    same outlines, widths and code points, and every other table the same but for head's checksum adjustment (a
    sum over the whole file)."""
    import io

    from fontTools.ttLib import TTFont

    lean, full = TTFont(io.BytesIO(program)), TTFont(io.BytesIO(reference))
    assert set(full.keys()) - set(lean.keys()) == {"GSUB", "GPOS", "GDEF"}
    assert set(lean.keys()) <= set(full.keys())
    order = lean.getGlyphOrder()
    assert full.getGlyphOrder()[: len(order)] == order
    for name in order:
        assert lean["glyf"][name].compile(lean["glyf"]) == full["glyf"][name].compile(full["glyf"]), name
        assert lean["hmtx"][name] == full["hmtx"][name], name
    assert lean["cmap"].getBestCmap().items() <= full["cmap"].getBestCmap().items()
    for tag in set(lean.reader.keys()) - GLYPH_TABLES:
        a, b = lean.reader[tag], full.reader[tag]
        if tag == "head":
            a, b = a[:8] + a[12:], b[:8] + b[12:]
        assert a == b, tag


def test_pdf_fonts_lack_only_the_layout_tables(tmp_path):
    """save_figure's PDF is Matplotlib's own PDF of the figure but for the embedded fonts' GSUB, GPOS and GDEF
    tables (and the glyphs only they reach): every other stream byte for byte, so the same glyph numbers at the
    same places, and the fonts' glyphs the same."""
    def figure():
        fig = model_quantifier_figure(_model_cube(), "DET")
        fig.axes[0].set_xlabel("radial clearance RIC (µm), office ffi ε τ Ψ $\\epsilon^2$")
        return fig

    save_figure(figure(), [tmp_path / "ours.pdf"])
    figure().savefig(tmp_path / "matplotlib.pdf", dpi=DPI)  # as save_figure saves
    ours, theirs = _pdf_streams(tmp_path / "ours.pdf"), _pdf_streams(tmp_path / "matplotlib.pdf")
    assert len(ours) == len(theirs) > 3
    truetype = [b[:4] == b"\0\1\0\0" for b in theirs]  # the embedded font programs
    assert sum(truetype) >= 2  # the text font and the math font
    for a, b, font in zip(ours, theirs, truetype, strict=True):
        if font:
            _assert_same_font_but_layout(a, b)
        else:
            assert a == b


def test_recurrence_of_window_matches_the_rqa():
    rng = np.random.default_rng(1)
    t = np.arange(400)
    window = np.sin(2 * np.pi * t / 37.0) + 0.3 * rng.normal(size=t.size)
    settings = RQASettings()
    R, eps = recurrence_of_window(window, tau=3, m=3, rate=settings.rate, norm=settings.norm, theiler=1)
    emb = delay_embed(window, 3, 3)
    assert eps == pytest.approx(fixed_rate_threshold(emb, settings.rate, "max", 1))
    assert np.array_equal(R, distance_matrix(emb, "max") <= eps)
    ours = rqa_from_matrix(R, settings)
    direct = rqa_window(window, settings, 3, 3)
    for q in QUANTIFIERS:
        assert ours[q] == pytest.approx(direct[q], nan_ok=True), q


def test_recurrence_of_window_fills_the_theiler_band():
    window = np.sin(np.arange(300) / 5.0)
    R, _ = recurrence_of_window(window, tau=2, m=2, theiler=3)
    assert R.diagonal().all() and np.array_equal(R, R.T)
    emb = delay_embed(window, 2, 2)
    near = np.abs(emb[1:] - emb[:-1]).max(axis=1)
    assert R.diagonal(1).sum() >= 1 and R.diagonal(1).sum() <= near.size


def test_recurrence_figure_axes_in_seconds(tmp_path):
    fig = recurrence_figure(np.eye(50, dtype=bool), dt_s=0.00064, title="RP", figure_number="7.36", info="w 0")
    _labelled(fig)
    assert "(s)" in fig.axes[0].get_xlabel() and fig._suptitle.get_text().startswith("Fig. 7.36. RP")
    save_figure(fig, [tmp_path / "rp.png"])
    assert (tmp_path / "rp.png").exists()


def test_normalised_series_figure_marks_windows():
    z = np.random.default_rng(2).normal(size=7000)
    fig = normalised_series_figure(z, 1562.5, filtered=z * 0.5, window_samples=3000, n_show=12000, title="x")
    top, bottom = fig.axes
    assert top.get_ylabel() and bottom.get_ylabel() and "(s)" in bottom.get_xlabel()
    for ax in (top, bottom):
        dashed = [ln for ln in ax.get_lines() if ln.get_linestyle() == "--"]
        assert len(dashed) == 2  # boundaries at 3000 and 6000 samples
    assert len(normalised_series_figure(z, 1562.5, title="y").axes) == 1


def test_temperature_figure_from_voltages(tmp_path):
    therm = Thermistor()
    t = np.arange(2000) / 1562.5
    series = [RingTemperatures.from_voltages(s, 25.0, t, therm.voltage(30 + s / 10 + 2 + 0 * t),
                                             therm.voltage(30 + s / 10 + 0 * t), therm) for s in (30.0, 10.0)]
    assert series[0].inner_c.mean() - series[0].outer_c.mean() == pytest.approx(2.0, abs=1e-9)
    means = pd.DataFrame([{"ric_um": 25.0, "speed_hz": s.speed_hz, "inner_c": s.inner_c.mean(),
                           "outer_c": s.outer_c.mean()} for s in series])
    fig = temperature_figure(series, means, bearing="B01", data_source="virtual-rig")
    _labelled(fig)
    assert "°C" in fig.axes[0].get_ylabel() and "not measured" in fig._suptitle.get_text()
    save_figure(fig, [tmp_path / "t.png", tmp_path / "t.pdf"])
    assert (tmp_path / "t.pdf").stat().st_size > 1000


def test_temperature_figure_without_temperatures():
    fig = temperature_figure([], None, bearing="X1")
    assert "not recorded" in fig._suptitle.get_text()
    assert fig.axes[0].get_ylabel()


def test_one_window_table_layout():
    values = {q: float(i) for i, q in enumerate(QUANTIFIERS)}
    table = one_window_table(values, {"ENTR": 0.281})
    assert list(table.index) == [q for q in QUANTIFIERS if q != "RR"]
    assert table.loc["ENTR", "study_table_4_1"] == 0.281 and np.isnan(table.loc["DET", "study_table_4_1"])
