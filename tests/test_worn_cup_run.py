"""The worn cup as a pipeline stage: the configuration section ``worn_cup`` (and a simulator's
``liner_thickness_mm``) refused in one line naming key and value by jsonschema and by hipdyn's
checker; ``hipdyn worn-cup NAME`` on a 3 ms walking cycle (its dataset holds the mesh's volume,
the linear extrapolation of the first interval and the attributes of its entry), its one-line
errors; the figure's loader, which refuses a dataset of another configuration; the notebook
and the report's table."""

from __future__ import annotations

import copy
import math

import jsonschema
import numpy as np
import pytest
import xarray as xr
import yaml

from hipdyn.cli import main
from hipdyn.config import Config, ConfigError, load_config
from hipdyn.config.schema import SCHEMA, check
from hipdyn.io.provenance import ProvenanceError

from helpers import ROOT

DELETE = object()


def _set(data, path, value):
    node = data
    for p in path[:-1]:
        node = node[p]
    if value is DELETE:
        del node[path[-1]]
    else:
        node[path[-1]] = value


# ---------------------------------------------------------------------------------------
# the configuration
# ---------------------------------------------------------------------------------------
def test_the_configured_entries(cfg):
    """fig08a: the wear run of docs/spatial.md, section 8, for 10 million cycles in updates of
    0.25 million (section 14's numbers); saikko_1994: his simulator's one 32 mm head for his
    five million cycles; both on the couple's 5 mm liner with Saikko's k, on the 1 x 2 deg grid."""
    a, s = cfg.worn_cup("fig08a"), cfg.worn_cup("saikko_1994")
    assert (a.source, a.source_name, a.case, a.million_cycles, a.update_every_million_cycles, a.updates) == \
        ("wear_run", "fig08a", "fig08a", 10.0, 0.25, 40)
    assert (s.source, s.source_name, s.case, s.million_cycles, s.updates) == ("simulator", "saikko_1994", "fig08a", 5.0, 20)
    for wc in (a, s):
        assert wc.couple == "ceramic_on_polyethylene" and wc.head_diameter == 0.032 and wc.clearance == 150e-6
        assert wc.liner_thickness == 5e-3 and wc.wear_factor_mm3_per_Nm == 8e-8 and wc.grid_cells == (90, 180)
        assert wc.cycles == wc.million_cycles * 1e6 and wc.cup_radius == pytest.approx(0.01615, rel=1e-15)
    assert s.source_label == "simulator saikko_1994, 32 mm head" and a.source_label == "wear run fig08a"
    jsonschema.Draft202012Validator(SCHEMA).validate(cfg.data)
    with pytest.raises(ConfigError, match=r"^worn_cup: 'nope' is not in worn_cup \(known: fig08a, saikko_1994\)$"):
        cfg.worn_cup("nope")


# (path below worn_cup, value, where jsonschema reports it, how hipdyn's message starts)
BAD = [
    (("fig08a", "liner_thickness_mm"), -5.0, "worn_cup.fig08a.liner_thickness_mm",
     "worn_cup.fig08a.liner_thickness_mm: -5.0 must be > 0"),
    (("fig08a", "liner_thickness_mm"), 0.0, "worn_cup.fig08a.liner_thickness_mm",
     "worn_cup.fig08a.liner_thickness_mm: 0.0 must be > 0"),
    (("fig08a", "million_cycles"), 0, "worn_cup.fig08a.million_cycles", "worn_cup.fig08a.million_cycles: 0 must be > 0"),
    (("fig08a", "million_cycles"), -10.0, "worn_cup.fig08a.million_cycles",
     "worn_cup.fig08a.million_cycles: -10.0 must be > 0"),
    (("fig08a", "million_cycles"), "10", "worn_cup.fig08a.million_cycles",
     "worn_cup.fig08a.million_cycles: '10' must be a number"),
    (("fig08a", "update_every_million_cycles"), -0.25, "worn_cup.fig08a.update_every_million_cycles",
     "worn_cup.fig08a.update_every_million_cycles: -0.25 must be > 0"),
    (("fig08a", "update_every_million_cycles"), DELETE, "worn_cup.fig08a",
     "worn_cup.fig08a.update_every_million_cycles: missing key"),
    (("fig08a", "simulator"), "saikko_1994", "worn_cup.fig08a",
     "worn_cup.fig08a: give exactly one of wear_run or simulator; it gives wear_run 'fig08a' and simulator 'saikko_1994'"),
    (("fig08a", "wear_run"), DELETE, "worn_cup.fig08a",
     "worn_cup.fig08a: give exactly one of wear_run or simulator; it gives none of them (value {'million_cycles': 10.0"),
    (("fig08a", "colour"), "red", "worn_cup.fig08a", "worn_cup.fig08a.colour: unknown key (value 'red')"),
    (("fig08a", "wear_run"), "", "worn_cup.fig08a.wear_run", "worn_cup.fig08a.wear_run: '' must not be empty"),
    (("saikko_1994", "head_diameter_mm"), 5.0, "worn_cup.saikko_1994.head_diameter_mm",
     "worn_cup.saikko_1994.head_diameter_mm: 5.0 must be in [10, 60]"),
    (("fig08a", "polar_cells"), 0, "worn_cup.fig08a.polar_cells", "worn_cup.fig08a.polar_cells: 0 must be in [1, 180]"),
    (("fig08a", "azimuth_cells"), 2.5, "worn_cup.fig08a.azimuth_cells",
     "worn_cup.fig08a.azimuth_cells: 2.5 must be an integer"),
    (("a/b",), {}, "worn_cup", "worn_cup: the name 'a/b' must match"),
    (("fig08a", "in_report"), "yes", "worn_cup.fig08a.in_report", "worn_cup.fig08a.in_report: 'yes' must be"),
]


@pytest.mark.parametrize("path, value, where, message", BAD,
                         ids=[".".join(b[0]) + ("-del" if b[1] is DELETE else f"={b[1]!r}") for b in BAD])
def test_schema_and_checker_refuse_the_same_bad_values(config_data, path, value, where, message):
    """Each value the schema can judge is refused by jsonschema (what Snakemake runs) at the
    key, and by hipdyn's checker in one line naming the key and the value."""
    data = copy.deepcopy(config_data)
    _set(data["worn_cup"], path, value)
    errors = list(jsonschema.Draft202012Validator(SCHEMA).iter_errors(data))
    assert where in {".".join(map(str, e.absolute_path)) for e in errors}, [e.message for e in errors]
    for run in (lambda: check(data), lambda: Config(data)):
        with pytest.raises(ConfigError) as err:
            run()
        assert str(err.value).startswith(message) and "\n" not in str(err.value), str(err.value)


def _multi_head(d):
    d["worn_cup"]["fig08a"] = {"simulator": "head_size_series", "million_cycles": 1.0, "update_every_million_cycles": 0.5}


def _hard_run(d):
    d["wear"]["fig08a"].update(couple="ceramic_on_ceramic", wear_factor_mm3_per_Nm=1e-7)


def _pe_metal_run(d):
    d["wear"]["fig08a"].update(couple="metal_on_polyethylene", wear_factor_mm3_per_Nm=1e-7)


def _hard_simulator(d):
    d["simulators"]["saikko_1994"]["couple"] = "metal_on_metal"


# (edit of the configuration, hipdyn's one line): what only the checker can see
CROSS = [
    (lambda d: _set(d["worn_cup"], ("fig08a", "million_cycles"), math.nan), "worn_cup.fig08a.million_cycles: nan must be finite"),
    (lambda d: _set(d["worn_cup"], ("fig08a", "liner_thickness_mm"), math.inf),
     "worn_cup.fig08a.liner_thickness_mm: inf must be finite"),
    (lambda d: _set(d["worn_cup"], ("fig08a", "wear_run"), "fig08b"),
     "worn_cup.fig08a.wear_run: 'fig08b' is not a run of wear (its runs: fig08a)"),
    (lambda d: _set(d["worn_cup"], ("saikko_1994", "simulator"), "saikko_1993"),
     "worn_cup.saikko_1994.simulator: 'saikko_1993' is not in simulators (known: saikko_1994, head_size_series"),
    (lambda d: _set(d["worn_cup"], ("saikko_1994", "head_diameter_mm"), 28.0),
     "worn_cup.saikko_1994.head_diameter_mm: 28.0 is not a head of simulators.saikko_1994 (its head_diameters_mm: [32.0])"),
    (_multi_head, "worn_cup.fig08a.head_diameter_mm: missing key: simulators.head_size_series has 3 heads "
                  "([22.0, 26.0, 28.0]); give one of them"),
    (lambda d: _set(d["worn_cup"], ("fig08a", "head_diameter_mm"), 32.0),
     "worn_cup.fig08a.head_diameter_mm: 32.0 is for a simulator; the wear run has its own head "
     "(wear.fig08a.head_diameter_mm: 32.0)"),
    (lambda d: _set(d["worn_cup"], ("fig08a", "update_every_million_cycles"), 12.0),
     "worn_cup.fig08a.update_every_million_cycles: 12.0 must not be above million_cycles (10.0)"),
    (lambda d: _set(d["worn_cup"], ("fig08a", "update_every_million_cycles"), 0.001),
     "worn_cup.fig08a.update_every_million_cycles: 0.001 makes 10,000 updates of 10.0 million cycles, more than the "
     "bound of 1000 (hipdyn.config.worn_cup.MAX_UPDATES)"),
    (_hard_run, "worn_cup.fig08a.wear_run: 'fig08a' runs couple 'ceramic_on_ceramic', which has no polyethylene liner "
                "and no wear factor of checked source (only ceramic_on_polyethylene has both)"),
    (_pe_metal_run, "worn_cup.fig08a.wear_run: 'fig08a' runs couple 'metal_on_polyethylene', which has no wear factor "
                    "of checked source (only ceramic_on_polyethylene has both)"),
    (_hard_simulator, "worn_cup.saikko_1994.simulator: 'saikko_1994' runs couple 'metal_on_metal', which has no "
                      "polyethylene liner and no wear factor of checked source"),
    (lambda d: _set(d["worn_cup"], ("fig08a", "liner_thickness_mm"), 20.0),
     "worn_cup.fig08a.liner_thickness_mm: 20.0 must be below the cup radius 16.15 mm"),
    # the simulators' own liner thickness
    (lambda d: _set(d["simulators"], ("saikko_1994", "liner_thickness_mm"), -5.0),
     "simulators.saikko_1994.liner_thickness_mm: -5.0 must be > 0"),
    (lambda d: _set(d["simulators"], ("head_size_series", "liner_thickness_mm"), 11.2),
     "simulators.head_size_series.liner_thickness_mm: 11.2 must be below the cup radius 11.15 mm of its smallest head"),
    (lambda d: (_set(d["simulators"], ("saikko_1994", "liner_thickness_mm"), 5.0), _hard_simulator(d)),
     "simulators.saikko_1994.liner_thickness_mm: 5.0: couple 'metal_on_metal' has no polyethylene liner"),
]


@pytest.mark.parametrize("edit, message", CROSS, ids=[f"cross-{i}" for i in range(len(CROSS))])
def test_the_checker_refuses_what_the_schema_cannot_judge(config_data, edit, message):
    data = copy.deepcopy(config_data)
    edit(data)
    with pytest.raises(ConfigError) as err:
        Config(data)
    assert str(err.value).startswith(message) and "\n" not in str(err.value), str(err.value)


def test_a_simulators_liner_thickness(config_data):
    """A simulator's liner_thickness_mm is its Simulator's thickness [m] (None without it), and
    the default of a worn cup of that simulator."""
    data = copy.deepcopy(config_data)
    data["simulators"]["saikko_1994"]["liner_thickness_mm"] = 8.0
    cfg = Config(data)
    assert cfg.simulator("saikko_1994").liner_thickness == 8e-3 and cfg.simulator("head_size_series").liner_thickness is None
    wc = cfg.worn_cup("saikko_1994")
    assert wc.liner_thickness == 8e-3 and wc.liner_thickness_origin == "simulators.saikko_1994.liner_thickness_mm"
    data["worn_cup"]["saikko_1994"]["liner_thickness_mm"] = 3.0
    assert Config(data).worn_cup("saikko_1994").liner_thickness == 3e-3


def test_the_other_simulators_heads(config_data):
    """An entry of a simulator of several heads names one of them."""
    data = copy.deepcopy(config_data)
    data["worn_cup"]["hs26"] = {"simulator": "head_size_series", "head_diameter_mm": 26.0, "million_cycles": 1.0,
                                "update_every_million_cycles": 1.0}
    wc = Config(data).worn_cup("hs26")
    assert wc.head_diameter == pytest.approx(0.026, rel=1e-15) and wc.updates == 1 and wc.source_label == "simulator head_size_series, 26 mm head"


# ---------------------------------------------------------------------------------------
# the job, on a 3 ms walking cycle
# ---------------------------------------------------------------------------------------
PERIOD = 0.003  # s: the ISO walking cycle shortened, so that a two-cycle wear run takes about a second


def _short(config_data) -> dict:
    """The article's configuration on a 3 ms cycle: the wear run fig08a of 2 cycles, Saikko's
    simulator at 10 Hz for 2 cycles, and both worn cups for 0.5 million cycles in updates of
    0.25 million on a 10 x 20 grid."""
    d = copy.deepcopy(config_data)
    iso = d["iso14242"]
    iso["load_time_s"] = [t * PERIOD / iso["period_s"] for t in iso["load_time_s"]]
    iso["period_s"] = PERIOD
    d["cases"]["fig08a"]["time"] = {"end_s": PERIOD}
    d.pop("table2")  # its rows read the cases at 0.11 s
    d["wear"]["fig08a"]["cycles"] = 2
    sim = d["simulators"]["saikko_1994"]
    sim.update(frequency_Hz=10.0, cycles=2)
    sim["load"]["time_s"] = [t / 10.0 for t in sim["load"]["time_s"]]
    d["simulators"] = {"saikko_1994": sim}
    grid = {"million_cycles": 0.5, "update_every_million_cycles": 0.25, "polar_cells": 10, "azimuth_cells": 20}
    d["worn_cup"] = {"fig08a": {"wear_run": "fig08a", **grid}, "saikko_1994": {"simulator": "saikko_1994", **grid}}
    return d


@pytest.fixture(scope="module")
def short(tmp_path_factory, config_data):
    """The short configuration and both entries' datasets made by `hipdyn worn-cup`."""
    tmp = tmp_path_factory.mktemp("worn_cup")
    data = _short(config_data)
    path = tmp / "config.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    out = {}
    for name in data["worn_cup"]:
        out[name] = tmp / "worn_cup" / f"{name}.nc"
        assert main(["worn-cup", name, "--config", str(path), "--out", str(out[name])]) == 0
    return {"dir": tmp, "data": data, "config": path, "cfg": load_config(path), **out}


def test_the_dataset_holds_the_meshs_volume_and_the_linear_extrapolation(short):
    """The volume at every update is the map's; at the end it is the worn surface's
    (mesh_volume of the recession, to 1e-12); the linear volume is the first interval's volume
    per cycle times the cycles; the first update is the linear one."""
    from hipdyn.analysis.wear import CupGrid, map_volume
    from hipdyn.analysis.worn_cup import mesh_volume

    for name in ("fig08a", "saikko_1994"):
        ds = xr.load_dataset(short[name])
        grid = CupGrid(float(ds.attrs["cup_radius_mm"]) * 1e-3, 10, 20)
        np.testing.assert_allclose(ds["cell_area"].values, grid.area, rtol=1e-14)
        assert float(ds["volume"][-1]) == pytest.approx(mesh_volume(grid, ds["depth"].values), rel=1e-12)
        assert float(ds["volume"][-1]) == pytest.approx(map_volume(grid, ds["map_depth"].values), rel=1e-12)
        np.testing.assert_array_equal(ds["cycles"].values, [0.0, 2.5e5, 5e5])
        np.testing.assert_array_equal(ds["interval"].values, [0.0, 2.5e5])
        np.testing.assert_allclose(ds["volume_linear"].values, float(ds["volume_per_cycle"][0]) * ds["cycles"].values,
                                   rtol=1e-15)
        np.testing.assert_allclose(ds["volume"].values,
                                   np.concatenate([[0.0], np.cumsum(ds["volume_per_cycle"].values * 2.5e5)]), rtol=1e-14)
        assert float(ds["volume"][1]) == float(ds["volume_linear"][1])
        assert float(ds["max_depth"][-1]) == pytest.approx(float(ds["depth"].max()), rel=1e-15)
        assert 0 < float(ds["volume"][-1]) and np.all(np.diff(ds["max_depth"].values) > 0)


def test_the_dataset_records_its_entry(short):
    """Its attributes: the entry, source, head, liner, wear factor, fingerprint, the run's
    attributes, and the 5 % crossing of WearHistory.linear_holds_until (NaN when it holds
    throughout); units and long names on every variable, angles in rad."""
    from hipdyn.analysis.worn_cup import WearHistory
    from hipdyn.io.worn_cup_dataset import worn_cup_fingerprint

    cfg = short["cfg"]
    for name, source, label in (("fig08a", "wear_run", "wear run fig08a"),
                                ("saikko_1994", "simulator", "simulator saikko_1994, 32 mm head")):
        ds = xr.load_dataset(short[name])
        a = ds.attrs
        assert (a["worn_cup"], a["worn_cup_source"], a["worn_cup_source_name"], a["worn_cup_source_label"]) == \
            (name, source, name, label)
        assert a["worn_cup_sha256"] == worn_cup_fingerprint(cfg, name) and a["id"] == f"worn_cup-{name}-{a['worn_cup_sha256'][:12]}"
        assert (a["couple"], a["head_diameter_mm"], a["liner_thickness_mm"], a["wear_factor_mm3_per_Nm"]) == \
            ("ceramic_on_polyethylene", 32.0, 5.0, 8e-8)
        assert (a["million_cycles"], a["update_every_million_cycles"], a["updates"], a["run_cycles"], a["steady_cycle"]) == \
            (0.5, 0.25, 2, 2, 1)
        assert a["case"] == "fig08a" and a["radial_clearance_um"] == 150.0 and a["output_step_s"] == 1e-4
        assert a["foundation_modulus_Pa"] == pytest.approx(3.699e9, rel=1e-3) and a["linear_tolerance"] == 0.05
        assert a["hipdyn_version"] and a["Conventions"] == "CF-1.10, ACDD-1.3"
        h = WearHistory(ds["cycles"].values, ds["volume"].values, ds["volume_linear"].values,
                        ds["volume_per_cycle"].values, ds["max_depth"].values, ds["max_depth_linear"].values,
                        ds["depth"].values, ds["map_depth"].values)
        for q in ("volume", "max_depth"):
            until = h.linear_holds_until(0.05, q)
            recorded = float(a[f"linear_holds_until_{q}"])
            assert (math.isnan(recorded) if until is None else recorded == until), (name, q, recorded, until)
        for v, var in ds.variables.items():
            assert var.attrs["units"] and (v in ds.coords or var.attrs["long_name"]), v
        assert ds["polar"].attrs["units"] == "rad" and ds["azimuth"].attrs["units"] == "rad"
        assert float(ds["polar"].max()) < math.pi / 2


def test_the_wear_run_source_is_the_run_hipdyn_wear_makes(short):
    """The worn cup of a wear run wears the steady cycle `hipdyn wear` computes for that run
    (the same load-sliding integral, to the bit)."""
    wear = short["dir"] / "wear.nc"
    assert main(["wear", "fig08a", "--config", str(short["config"]), "--couple", "ceramic_on_polyethylene",
                 "--head-diameter-mm", "32", "--cycles", "2", "--wear-out", str(wear),
                 "--spatial-out", str(short["dir"] / "spatial.nc")]) == 0
    w, c = xr.load_dataset(wear), xr.load_dataset(short["fig08a"])
    assert float(w["load_sliding_per_cycle"][-1]) == c.attrs["load_sliding_per_cycle_Nm"]
    assert w.attrs["n_steps"] == c.attrs["n_steps"] and w.attrs["motion"] == c.attrs["motion"]


def test_cli_errors_are_one_line(short, tmp_path, capsys):
    """An unknown entry: the configuration's status 2; a liner worn through: status 1; one line
    each, and no dataset left."""
    out = tmp_path / "x.nc"
    assert main(["worn-cup", "nope", "--config", str(short["config"]), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err == "hipdyn: config error: worn_cup: 'nope' is not in worn_cup (known: fig08a, saikko_1994)\n"
    data = copy.deepcopy(short["data"])
    data["worn_cup"]["fig08a"]["liner_thickness_mm"] = 0.005  # 5 um: worn through in the first update
    path = tmp_path / "thin.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    assert main(["worn-cup", "fig08a", "--config", str(path), "--out", str(out)]) == 1
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith("hipdyn: worn-cup fig08a: wear_cup: the recession ") and \
        err[0].endswith("m after 250000 cycles (worn through)"), err
    assert not out.exists() and not list(tmp_path.glob("*.nc*"))


# ---------------------------------------------------------------------------------------
# the figure's loader, the notebook and the report's table
# ---------------------------------------------------------------------------------------
def _edited(short, tmp_path, edit):
    data = copy.deepcopy(short["data"])
    edit(data)
    path = tmp_path / "other.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return load_config(path)


@pytest.mark.parametrize("edit, match", [
    (lambda d: d["worn_cup"]["fig08a"].update(million_cycles=1.0),
     r"records million_cycles 0\.5, but the configuration's worn_cup\.fig08a gives 1\.0 \(rerun it"),
    (lambda d: d["worn_cup"]["fig08a"].update(liner_thickness_mm=8.0),
     r"records liner_thickness_mm 5\.0, but the configuration's worn_cup\.fig08a gives 8\.0"),
    (lambda d: d["worn_cup"]["fig08a"].update(polar_cells=12),
     r"records grid_polar_cells 10, but the configuration's worn_cup\.fig08a gives 12"),
    (lambda d: d["cases"]["fig08a"].update(friction={"static_coefficient": 0.2}),
     r"records worn_cup_sha256 [0-9a-f]{12}, but the configuration's worn_cup\.fig08a, its source and base case give "),
    (lambda d: d["wear"]["fig08a"].update(cycles=3),
     r"records worn_cup_sha256 [0-9a-f]{12}, but the configuration's worn_cup\.fig08a, its source and base case give "),
], ids=["cycles", "liner", "grid", "base-case", "source"])
def test_the_loader_refuses_a_dataset_of_another_configuration(short, tmp_path, edit, match):
    from hipdyn.figures.worn_cup import load_worn_cup

    assert load_worn_cup(short["fig08a"], short["cfg"], "fig08a").attrs["worn_cup"] == "fig08a"
    other = _edited(short, tmp_path, edit)
    with pytest.raises(ProvenanceError, match=r"^worn_cup_path: '.*fig08a\.nc' " + match) as err:
        load_worn_cup(short["fig08a"], other, "fig08a")
    assert "\n" not in str(err.value)


def test_the_loader_refuses_another_entry_a_missing_file_and_an_unknown_name(short, tmp_path):
    from hipdyn.figures.worn_cup import load_worn_cup

    with pytest.raises(ProvenanceError, match=r"records worn_cup 'fig08a', but the configuration's worn_cup\.saikko_1994 "
                                              r"gives 'saikko_1994'"):
        load_worn_cup(short["fig08a"], short["cfg"], "saikko_1994")
    with pytest.raises(FileNotFoundError, match=r"hipdyn worn-cup fig08a"):
        load_worn_cup(tmp_path / "absent.nc", short["cfg"], "fig08a")
    with pytest.raises(KeyError, match=r"worn_cup\.nope: not an entry"):
        load_worn_cup(short["fig08a"], short["cfg"], "nope")
    wear = tmp_path / "not.nc"
    xr.Dataset({"x": ("t", np.zeros(2))}).to_netcdf(wear)
    with pytest.raises(ProvenanceError, match=r"is not a worn_cup dataset \(hipdyn worn-cup writes one\): it lacks 'cycles'"):
        load_worn_cup(wear, short["cfg"], "fig08a")


def test_the_notebook_draws_the_figure(short):
    import papermill as pm

    png, pdf = short["dir"] / "fig" / "worn_cup.png", short["dir"] / "fig" / "worn_cup.pdf"
    pm.execute_notebook(str(ROOT / "notebooks" / "worn_cup.ipynb"), str(short["dir"] / "worn_cup.ipynb"),
                        parameters={"config_path": str(short["config"]), "name": "saikko_1994",
                                    "worn_cup_path": str(short["saikko_1994"]), "png_path": str(png),
                                    "pdf_path": str(pdf)},
                        kernel_name="hipdyn", engine_name="hipdyn", cwd=str(ROOT), progress_bar=False)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and pdf.read_bytes()[:4] == b"%PDF"


def test_the_figure_marks_the_5_percent_crossings(short):
    """A dotted line at each crossing the dataset records, none where the extrapolation holds."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from hipdyn.figures.worn_cup import holds_until, plot_worn_cup

    ds = xr.load_dataset(short["saikko_1994"])
    fig = plot_worn_cup(ds)
    for ax, q in zip(fig.axes[:2], ("volume", "max_depth")):
        lines = [ln for ln in ax.get_lines() if ln.get_linestyle() == ":"]
        until = holds_until(ds, q)
        assert len(lines) == (0 if until is None else 1), q
        if lines:
            assert lines[0].get_xdata()[0] == pytest.approx(until * 1e-6)
    plt.close(fig)


def test_the_reports_table(short):
    """One row per entry: the source, cycles, update interval, volumes at the end, the two
    crossings in 10^6 cycles ("beyond" the history where there is none)."""
    import re

    from hipdyn.report import worn_cup_html

    datasets = {name: xr.load_dataset(short[name]) for name in ("fig08a", "saikko_1994")}
    page = worn_cup_html(datasets)
    assert 'id="worn-cup"' in page
    rows = re.findall(r"<tr>(.*?)</tr>", page)[1:]
    assert len(rows) == 2
    for (name, ds), row in zip(datasets.items(), rows):
        cells = re.findall(r"<td>(.*?)</td>", row)
        assert cells[:4] == [name, ds.attrs["worn_cup_source_label"], "0.5", "0.25"]
        assert float(cells[4]) == pytest.approx(float(ds["volume"][-1]) * 1e9, rel=1e-3)
        assert float(cells[5]) == pytest.approx(float(ds["volume_linear"][-1]) * 1e9, rel=1e-3)
        for cell, q in zip(cells[6:], ("volume", "max_depth")):
            v = float(ds.attrs[f"linear_holds_until_{q}"])
            assert cell == "beyond 0.5" if math.isnan(v) else float(cell) == pytest.approx(v * 1e-6, rel=1e-2)
    assert "no <code>worn_cup</code> entry" in worn_cup_html({})

