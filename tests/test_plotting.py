"""hipdyn.figures: envelope decimation, deterministic saving (.style), input fallback and
figure layout (.article)."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from matplotlib.colors import to_rgb

from hipdyn.figures import article, style


def test_envelope_keeps_every_extreme_of_a_fast_oscillation():
    t = np.linspace(0.0, 1.0, 100001)
    y = np.sin(2 * np.pi * 2000 * t) * (1 + t)  # 2 kHz: plain decimation to 4000 points aliases it
    te, ye = style.envelope(t, y, n_bins=2000)
    assert te.size == ye.size == 4000
    assert np.all(np.diff(te) >= 0)
    # each group's min and max are kept: the envelope reaches the true extremes
    assert ye.max() == pytest.approx(y.max())
    assert ye.min() == pytest.approx(y.min())
    # late groups swing nearly the full amplitude (1 + t), not an aliased fraction of it
    assert ye[-20:].max() > 1.95 and ye[-20:].min() < -1.95


def test_envelope_passes_short_series_and_refuses_bad_input():
    t = np.arange(10.0)
    te, ye = style.envelope(t, t**2, n_bins=10)
    assert np.array_equal(te, t) and np.array_equal(ye, t**2)
    with pytest.raises(ValueError, match="same length"):
        style.envelope(t, t[:-1])
    with pytest.raises(ValueError, match="n_bins"):
        style.envelope(t, t, n_bins=0)


def _stick_slip(n=100001, f_hz=4500.0):
    """|M|-like series over 1 s: a slow trend 3 + 3 sin(2 pi t) with a 4.5 kHz sawtooth of
    amplitude 2 riding on it (the friction-induced oscillation of Fig. 9)."""
    t = np.linspace(0.0, 1.0, n)
    trend = 3.0 + 3.0 * np.sin(2 * np.pi * t)
    saw = 2.0 * (2.0 * ((t * f_hz) % 1.0) - 1.0)
    return t, trend, trend + saw


def test_a_dense_oscillation_is_a_band_of_its_min_max_per_bin_with_the_mean_inside():
    import matplotlib.pyplot as plt

    t, trend, y = _stick_slip()
    fig, ax = plt.subplots()
    drawn = style.plot_series(ax, t, y, n_bins=2000, smooth_bins=5)
    assert drawn["kind"] == "band" and drawn["bin_s"] == pytest.approx(0.5e-3) and drawn["window_s"] == pytest.approx(2.5e-3)
    # the band's outline holds, for every bin of 50 samples, exactly the min and max of the data
    verts = drawn["band"].get_paths()[0].vertices
    edges = np.linspace(0, t.size, 2001).astype(int)
    lo = np.array([y[a:b].min() for a, b in zip(edges[:-1], edges[1:])])
    hi = np.array([y[a:b].max() for a, b in zip(edges[:-1], edges[1:])])
    assert np.isin(lo, verts[:, 1]).all() and np.isin(hi, verts[:, 1]).all()
    assert verts[:, 1].min() == pytest.approx(y.min()) and verts[:, 1].max() == pytest.approx(y.max())
    # the line (running mean) lies inside the band, follows the trend, not the sawtooth's extremes
    line = drawn["line"].get_ydata()
    assert line.size == 2000
    inner = slice(2, -2)  # the running mean's window is cut at both ends
    assert np.all(line[inner] >= lo[inner]) and np.all(line[inner] <= hi[inner])
    centre = drawn["line"].get_xdata()
    assert np.max(np.abs(line[inner] - np.interp(centre[inner], t, trend))) < 0.1  # sawtooth span 4
    # the band is paler than the line, and behind it
    assert np.mean(drawn["band"].get_facecolor()[0][:3]) > np.mean(to_rgb(drawn["line"].get_color())) + 0.3
    assert drawn["band"].get_zorder() < drawn["line"].get_zorder()
    plt.close(fig)


def test_a_sparse_or_smooth_series_stays_a_plain_line():
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    # few samples (at most 2 per bin): every sample, unchanged, no band
    t = np.linspace(0.0, 1.0, 3000)
    y = np.sin(2 * np.pi * 400 * t)
    drawn = style.plot_series(ax, t, y, n_bins=2000)
    assert drawn["kind"] == "line" and drawn["band"] is None
    assert np.array_equal(drawn["line"].get_ydata(), y)
    # many samples of a smooth curve with one impact spike: the min/max line keeps the spike
    t, trend, _ = _stick_slip()
    y = trend.copy()
    y[30000] += 5.0
    drawn = style.plot_series(ax, t, y, n_bins=2000)
    assert drawn["kind"] == "envelope" and drawn["band"] is None
    assert drawn["line"].get_ydata().max() == pytest.approx(y.max())
    assert len(ax.collections) == 0  # no band was drawn at all
    assert style.band_legend(ax, drawn) is None
    plt.close(fig)


def test_the_dense_test_tells_oscillation_from_a_steep_ramp():
    """A ramp that crosses the whole range within one bin is not an oscillation (its excursion
    beyond the net change is 0); a sawtooth is."""
    t = np.linspace(0.0, 1.0, 100001)
    ramp = np.tanh((t - 0.5) * 5000.0)
    assert not style.is_dense(style.bin_statistics(t, ramp, 2000))
    assert style.is_dense(style.bin_statistics(t, _stick_slip()[2], 2000))
    stats = style.bin_statistics(t, np.where(t < 0.5, np.nan, ramp), 2000)
    assert np.isnan(stats["lo"][0]) and stats["count"][0] == 0 and stats["excursion"][0] == 0
    with pytest.raises(ValueError, match="n_bins"):
        style.bin_statistics(t, ramp, 0)
    with pytest.raises(ValueError, match="smooth_bins = 4"):
        style.running_mean(stats, 4)


def test_fig09_draws_the_moment_as_band_and_mean_with_the_article_labels():
    t, _, y = _stick_slip()
    ds = xr.Dataset({"moment": ("time", -y), "x": ("time", np.zeros_like(t)), "y": ("time", np.full_like(t, 4.99e-5))},
                    coords={"time": t})
    fig = article.fig09_moment({"a": ds, "b": ds})
    ax = fig.get_axes()[0]
    assert ax.get_ylabel() == "Moment magnitude |M| (N m)" and fig.get_axes()[1].get_xlabel() == "Time (s)"
    assert len(ax.collections) == 1 and len(ax.get_lines()) == 1
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["min-max, 0.5 ms bins", "mean over 2.5 ms"]
    # |M|: the band spans the magnitude, not the signed moment
    ylo, yhi = ax.collections[0].get_paths()[0].vertices[:, 1].min(), ax.collections[0].get_paths()[0].vertices[:, 1].max()
    assert ylo == pytest.approx(np.abs(y).min()) and yhi == pytest.approx(np.abs(y).max())


def test_save_figure_is_byte_reproducible(tmp_path, cfg):
    paths = []
    for k in range(2):
        fig = article.fig04_stribeck(cfg.case("fig08a"))
        png, pdf = tmp_path / f"f{k}.png", tmp_path / f"sub{k}/f{k}.pdf"
        style.save_figure(fig, png, pdf)
        paths.append((png, pdf))
    (a_png, a_pdf), (b_png, b_pdf) = paths
    assert a_png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert a_pdf.read_bytes()[:4] == b"%PDF"
    assert a_png.read_bytes() == b_png.read_bytes()
    assert a_pdf.read_bytes() == b_pdf.read_bytes()
    assert b"CreationDate" not in a_pdf.read_bytes()
    assert not list(tmp_path.glob(".*.tmp"))


def test_cycle_inputs_falls_back_to_the_config_and_reads_a_file(tmp_path, cfg):
    ds = article.cycle_inputs(cfg, tmp_path / "absent.nc")
    assert set(ds.data_vars) == {"load", "theta", "omega", "theta_ddot"}
    assert float(ds["load"].max()) == pytest.approx(3000.0)
    assert float(ds["load"].min()) >= 0.0
    path = tmp_path / "inputs.nc"
    (ds * 2).to_netcdf(path)
    assert float(article.cycle_inputs(cfg, path)["load"].max()) == pytest.approx(6000.0)
    xr.Dataset({"load": ds["load"]}).to_netcdf(tmp_path / "partial.nc")
    with pytest.raises(ValueError, match="theta"):
        article.cycle_inputs(cfg, tmp_path / "partial.nc")


def test_input_figures_have_units_and_panel_labels(cfg):
    inputs = article.cycle_inputs(cfg)
    fig = article.fig07_flexion(inputs)
    axes = fig.get_axes()
    assert len(axes) == 2
    assert axes[0].get_ylabel().endswith("(deg)") and "rad s" in axes[1].get_ylabel()
    letters = [t.get_text() for ax in axes for t in ax.texts]
    assert letters == ["(a)", "(b)"]
    fig6 = article.fig06_load(inputs, cfg.cycle)
    assert fig6.get_axes()[0].get_ylabel() == "Vertical load (kN)"
    # the curve is in kN: its peak is the 3 kN control value
    line = fig6.get_axes()[0].get_lines()[0]
    assert max(line.get_ydata()) == pytest.approx(3.0)


def test_missing_case_file_names_the_case_and_the_command(tmp_path, cfg):
    with pytest.raises(FileNotFoundError, match=r"fig08a.*hipdyn run fig08a"):
        article.load_cases({"fig08a": tmp_path / "nope.nc"}, cfg)
    with pytest.raises(KeyError, match="fig08b"):
        article.figure_cases(cfg, "fig08", {"fig08a": "x.nc"})


def test_robust_limits_ignore_a_brief_spike():
    y = np.concatenate([[-1e6], np.linspace(0.0, 1.0, 10000)])
    lo, hi = style.robust_limits(y)
    assert -0.2 < lo < 0.0 and 1.0 < hi < 1.2


def _grid_study(shape):
    dims = ["geometry__radial_clearance_um", "geometry__cup_radius_mm", "friction__static_coefficient"][: len(shape)]
    rng = np.random.default_rng(0)
    coords = {d: np.arange(1.0, n + 1.0) for d, n in zip(dims, shape)}
    names = ("max_p_max", "mean_p_max", "max_abs_moment", "mean_abs_moment")
    return xr.Dataset({v: (dims, rng.uniform(1e6, 2e6, shape)) for v in names}, coords=coords)


@pytest.mark.parametrize("shape, n_axes, title", [((4,), 4, ""), ((3, 2), 4, ""), ((3, 2, 2), 4, "at ")])
def test_study_overview_draws_any_grid_study(shape, n_axes, title):
    """The generic study figure: lines for one parameter, maps for two, the first two at the
    first value of the others for three (named in the title)."""
    import matplotlib.pyplot as plt

    from hipdyn.figures import studies

    fig = studies.study_overview(_grid_study(shape))
    panels = [ax for ax in fig.axes if ax.get_label() != "<colorbar>"]
    assert len(panels) == n_axes
    assert (fig._suptitle.get_text() if fig._suptitle else "").startswith(title)
    if len(shape) == 1:
        assert len(panels[0].lines[0].get_xdata()) == shape[0]
    else:
        assert panels[0].images[0].get_array().shape == shape[:2]
    plt.close(fig)


def _convergence_study():
    """A 5 x 3 tolerance x step study whose changes span 1e-8 to 0.2 % (as the real one)."""
    rtol = np.array([1e-8, 1e-7, 1e-6, 1e-5, 1e-4])
    step = np.array([1e-7, 1e-6, 1e-5])
    dims = ["solver__contact__rtol", "solver__contact__max_step_s"]
    rel = np.outer(rtol / 1e-4, step / 1e-5)  # 1 at the loosest setting
    data = {}
    for k, name in enumerate(("p_max_at_probe", "max_p_max", "max_abs_moment")):
        change = 2e-3 * rel ** (0.5 + 0.2 * k)  # fraction, so 0.2 % at the loosest setting
        change[0, 0] = 0.0  # the reference itself
        data[name] = (dims, 1e8 * (1.0 + change))
    return xr.Dataset(data, coords={dims[0]: rtol, dims[1]: step})


def test_convergence_plot_keeps_legend_and_criterion_label_off_the_data():
    """study_convergence.png: the legend is above the panels (it covers no axes), and the
    0.1 % label lies inside its axes, clear of the frame, on every panel."""
    import matplotlib.pyplot as plt

    from hipdyn.figures import studies

    fig = studies.convergence_plot(_convergence_study())
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    (legend,) = fig.legends
    assert not any(ax.get_legend() for ax in fig.axes)
    box = legend.get_window_extent(renderer)
    for ax in fig.axes:
        frame = ax.get_window_extent(renderer)
        assert not box.overlaps(frame), "the legend covers a panel"
        (label,) = [t for t in ax.texts if t.get_text() == "0.1 %"]
        tb = label.get_window_extent(renderer)
        assert frame.x0 < tb.x0 and tb.x1 < frame.x1 and frame.y0 < tb.y0 and tb.y1 < frame.y1 - 1.0, \
            f"the 0.1 % label leaves its axes: {tb} vs {frame}"
        # every point shown is inside the y range, with room above the criterion
        lo, hi = ax.get_ylim()
        ys = np.concatenate([line.get_ydata() for line in ax.get_lines() if line.get_marker() == "o"])
        ys = ys[np.isfinite(ys)]
        assert lo < ys.min() and ys.max() < hi and hi > 0.1 * 10 ** (1 / 3)
    assert "reference (not drawn): rtol 1e-08" in legend.get_title().get_text()
    plt.close(fig)
