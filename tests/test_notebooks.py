"""The figure notebooks and the report notebook run under papermill (kernel hipdyn) on
small datasets made here, write their figures, and the report's Table 2 shows the numbers
of the CSV it was given; the notebooks of the spatial model (wear, spatial, wear_study) draw
a short wear run, a spatial case and a wear study and refuse the files of another run; every
notebook has one parameters cell, no stored output, and the parameters the workflow passes."""

from __future__ import annotations

import copy
import csv
import html.parser
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import papermill as pm
import pytest
import yaml

from hipdyn.analysis.tables import table2
from hipdyn.config import Config
from hipdyn.engines import simulate
from hipdyn.runs.case import to_dataset
from hipdyn.io.netcdf import write_netcdf
from hipdyn.io.provenance import ProvenanceError

from helpers import FIGURES, ROOT, SMALL


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """config-small.yaml with the Table 2 case cut to 0.111 s and fig08d to 0.005 s,
    its cases simulated into NetCDF files."""
    tmp = tmp_path_factory.mktemp("nb")
    data = yaml.safe_load(SMALL.read_text())
    data = copy.deepcopy(data)
    data["cases"]["fig08d"]["time"] = {"end_s": 0.005}
    cfg_path = tmp / "config.yaml"
    cfg_path.write_text(yaml.safe_dump(data))
    cfg = Config(data)
    paths = {}
    for name in cfg.case_names:
        paths[name] = str(write_netcdf(to_dataset(simulate(cfg.case(name)), cfg.analysis), tmp / f"{name}.nc"))
    return {"dir": tmp, "config": str(cfg_path), "cfg": cfg, "case_paths": paths}


def run(notebook: str, out: Path, **params):
    pm.execute_notebook(str(ROOT / "notebooks" / f"{notebook}.ipynb"), str(out), parameters=params,
                        kernel_name="hipdyn", engine_name="hipdyn", cwd=str(ROOT), progress_bar=False)


INPUT_FIGURES = ["fig04", "fig06", "fig07"]


def test_input_figure_notebooks_work_without_the_inputs_file(small):
    """Figs. 4, 6 and 7 fall back to the library when results/inputs/iso14242_1.nc is absent.
    (Every figure notebook, 04-12, also runs under papermill in the pipeline smoke run of
    tests/test_workflow.py, on the small config's datasets.)"""
    tmp = small["dir"]
    for fig in INPUT_FIGURES:
        png, pdf = tmp / "fig" / f"{fig}.png", tmp / "fig" / f"{fig}.pdf"
        run(fig, tmp / f"{fig}.ipynb", config_path=small["config"], inputs_path=str(tmp / "absent.nc"),
            case_paths={}, png_path=str(png), pdf_path=str(pdf))
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", fig
        assert pdf.read_bytes()[:4] == b"%PDF", fig


def test_figure_notebook_fails_clearly_on_a_missing_case(small):
    tmp = small["dir"]
    with pytest.raises(pm.PapermillExecutionError, match="hipdyn run fig08a"):
        run("fig12", tmp / "bad.ipynb", config_path=small["config"],
            case_paths={"fig08a": str(tmp / "missing.nc"), "fig08d": small["case_paths"]["fig08d"]},
            png_path=str(tmp / "bad.png"), pdf_path=str(tmp / "bad.pdf"))


class _Table(html.parser.HTMLParser):
    """Cells of the <table id="table2"> of an HTML page."""

    def __init__(self, ident):
        super().__init__()
        self.ident, self.inside, self.rows, self.cell = ident, False, [], None

    def handle_starttag(self, tag, attrs):
        if tag == "table" and dict(attrs).get("id") == self.ident:
            self.inside = True
        elif self.inside and tag == "tr":
            self.rows.append([])
        elif self.inside and tag == "td":
            self.cell = ""

    def handle_endtag(self, tag):
        if tag == "table":
            self.inside = False
        elif self.inside and tag == "td" and self.cell is not None:
            self.rows[-1].append(self.cell.strip())
            self.cell = None

    def handle_data(self, data):
        if self.cell is not None:
            self.cell += data


def test_report_builds_and_shows_the_table2_csv(small):
    tmp = small["dir"]
    cfg = small["cfg"]
    # the report needs a figure file per figure; any PNG will do for this test
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    png = tmp / "any.png"
    fig = plt.figure(figsize=(8, 4))  # 800 px wide: drawn at least 640 px on the page
    fig.savefig(png)
    plt.close(fig)
    figs = {fig: str(png) for fig in FIGURES}
    import xarray as xr

    rows = table2(cfg, {n: xr.load_dataset(p) for n, p in small["case_paths"].items()})
    t2 = tmp / "table2.csv"
    with open(t2, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    beyond = _beyond_inputs(tmp, small, str(png))
    out = tmp / "report.ipynb"
    run("report", out, config_path=small["config"], inputs_path=str(tmp / "absent.nc"),
        case_paths=small["case_paths"], table1_csv=str(tmp / "absent.csv"), table2_csv=str(t2), figure_paths=figs,
        **beyond)
    res = subprocess.run([str(Path(sys.executable).parent / "hipdyn"), "html", str(out), str(tmp / "reproduction.html")],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    page = (tmp / "reproduction.html").read_text()
    assert "<h1>" in page and "data:image/png;base64" in page
    assert "Traceback" not in page
    # self-contained: a real title, no script or style sheet from the network, each figure described
    from hipdyn import __version__

    assert f"<title>Reproduction of Askari et al. (2014) with hipdyn {__version__}</title>" in page
    assert not re.search(r"<(script|link)\b[^>]*(src|href)=\"?(https?:)?//", page)
    assert "require.js" not in page and "MathJax" not in page and "cdnjs" not in page
    alts = re.findall(r'<img [^>]*alt="([^"]*)"', page)
    # the article's figures, the wear run's two and the wear study's
    assert len(alts) == len(FIGURES) + 3 and "No description has been provided" not in page
    assert all(len(a) > 40 for a in alts), alts
    assert all(int(w) >= 640 for w in re.findall(r'<img [^>]*width="(\d+)"', page))
    parser = _Table("table2")
    parser.feed(page)
    body = [r for r in parser.rows if r]
    assert len(body) == len(rows)
    for shown, row in zip(body, rows):
        assert shown[0] == row["case"]
        # columns: case, R_b, c, then (ours, published, diff %) per quantity
        for k, col in enumerate(("p_dyn_MPa", "p_qs_MPa", "area_dyn_mm2", "area_qs_mm2")):
            ours, pub, diff = shown[3 + 3 * k: 6 + 3 * k]
            assert float(ours) == pytest.approx(row[col], abs=0.005)
            assert float(pub) == pytest.approx(row[col + "_published"], abs=0.005)
            assert float(diff) == pytest.approx(100 * row[col + "_rel_diff"], abs=0.005)


    # beyond the article: each of its tables, with the numbers of the datasets given
    assert "<h2>Beyond the article</h2>" in page
    for ident in ("spatial-planar", "wear-saikko", "wear-study", "head-size", "wear-compare"):
        assert f'id="{ident}"' in page, ident
    assert "The configuration has no <code>worn_cup</code> entry" in page
    compare = _Table("wear-compare")
    compare.feed(page)
    law = [r for r in compare.rows if r and r[2] == "V(28)/V(22), Archard volume law (any k)"][0]
    assert law[3] == "1.3" and float(law[4]) == pytest.approx(32.0 / 23.0, abs=5e-4)  # ours, published
    saikko = _Table("wear-saikko")
    saikko.feed(page)
    ratio = [r for r in saikko.rows if r and r[0] == "ours / his"][0][1]
    assert float(ratio) == pytest.approx(2.5 * 0.935 / 4.1, abs=0.005)  # the fake run's 2.5 mm3 per 10^6 cycles
    head = _Table("head-size")
    head.feed(page)
    ours = [r for r in head.rows if r and r[0].startswith("ours")]
    assert len(ours) == 3 and float(ours[0][2]) == pytest.approx(1.3, abs=5e-4)  # the fake study's 28 / 22 mm ratio
    assert [r for r in head.rows if r and r[0].startswith("published")][0][2].startswith("1.391")


def _beyond_inputs(tmp, small, png) -> dict:
    """The report's inputs beyond the article: the small config's fig08a in the spatial model
    (`hipdyn spatial-case`, its 0.111 s), a made-up wear run of ceramic-on-polyethylene with a
    32 mm head (2.5 mm3 per 10^6 cycles) and a wear study gathered from made-up summaries in
    which the load-sliding integral grows from 22 to 28 mm heads by 1.3."""
    import numpy as np
    import xarray as xr

    from hipdyn.cli import main

    from helpers import CONFIG

    sp = tmp / "spatial_fig08a.nc"
    assert main(["spatial-case", "fig08a", "--config", small["config"], "--out", str(sp)]) == 0
    wear = tmp / "wear.nc"
    xr.Dataset({"volume_per_cycle": ("cycle", np.array([2.5e-15, 2.5e-15]), {"units": "m3"})},
               attrs={"couple": "ceramic_on_polyethylene", "head_diameter_mm": 32.0, "radial_clearance_um": 150.0,
                      "wear_factor_mm3_per_Nm": 8e-8, "volume_per_million_cycles_mm3": 2.5, "steady_cycle": 1}
               ).to_netcdf(wear)
    study = _fake_wear_study(Config(yaml.safe_load(CONFIG.read_text())), tmp / "wear_study.nc")
    return {"spatial_case_paths": {"fig08a": str(sp)},
            "wear_run_paths": {"fig08a": {"wear": str(wear), "wear_png": png, "spatial_png": png}},
            "wear_study_path": str(study), "wear_study_png": png,
            "wear_compare_path": str(_fake_wear_compare_table(tmp / "wear_compare.csv")),
            "worn_cup_paths": {}}  # the small configuration has no worn_cup entry (tests/test_worn_cup_run.py)


def _fake_wear_compare_table(path):
    """The comparison table of `hipdyn wear-compare-table` from made-up runs of the head-size
    series (22 and 28 mm heads, the load-sliding integral 1.3 times larger at 28 mm)."""
    from hipdyn.analysis.wear_compare import TABLE_FIELDS, comparison_table
    from hipdyn.io.tables import write_csv

    runs = [{"simulator": "head_size_series", "head_diameter_mm": d, "contact_model": "hertz", "load_sliding_Nm": ls,
             "work_volume_Nm": ls, "cs_work_volume_Nm": 0.0, "area_sliding_m3": 1e-6, "cs_mean": 0.0}
            for d, ls in ((22.0, 20.0), (28.0, 26.0))]
    return write_csv(comparison_table(runs), TABLE_FIELDS, path)


def _fake_wear_study(cfg, path):
    """A wear study dataset of ``cfg``'s wear study gathered from made-up summaries, in which
    the load-sliding integral grows from 22 to 28 mm heads by 1.3 (and to 32 mm by 1.5)."""
    from hipdyn.runs.gather import wear_study_dataset

    scale = {0.022: 1.0, 0.026: 1.15, 0.028: 1.3, 0.032: 1.5}
    summaries = {}
    for p in cfg.wear_study.points:
        s = {"load_sliding": 20.0 * scale[round(p.head_diameter, 6)], "peak_p_max": 1e7, "peak_abs_moment": 5.0,
             "max_penetration": 1e-5, "contact_share": 1.0, "settling": 0.001, "n_steps": 1.0, "wall_time": 1.0}
        s["volume_per_million"] = 8e-17 * s["load_sliding"] * 1e6 if p.couple == "ceramic_on_polyethylene" else None
        summaries[p.name] = {"point": p.name, **s}
    write_netcdf(wear_study_dataset(cfg, summaries), path)
    return path


# ---------------------------------------------------------------------------------------
# every notebook: one parameters cell, no stored output, the parameters the workflow passes
# ---------------------------------------------------------------------------------------
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))


def _parameters(nb: dict) -> set[str]:
    """The names the notebook's parameters cell assigns."""
    import ast

    cell = next(c for c in nb["cells"] if "parameters" in c["metadata"].get("tags", []))
    tree = ast.parse("".join(cell["source"]))
    return {t.id for node in tree.body if isinstance(node, ast.Assign) for t in node.targets if isinstance(t, ast.Name)}


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_every_notebook_has_one_parameters_cell_first_and_no_stored_output(path):
    """papermill injects the parameters after the cell tagged `parameters`: one such cell, the
    first code cell, so that no code runs before the parameters are set; the notebooks are kept
    without outputs or execution counts (the executed copies are the jobs' logs), in the
    kernel `hipdyn`; a figure notebook takes the configuration and the two files it writes."""
    import json

    nb = json.loads(path.read_text())
    code = [c for c in nb["cells"] if c["cell_type"] == "code"]
    tagged = [c for c in nb["cells"] if "parameters" in c["metadata"].get("tags", [])]
    assert len(tagged) == 1 and tagged[0] is code[0], path.name
    assert all(c["outputs"] == [] and c["execution_count"] is None for c in code), path.name
    assert nb["metadata"]["kernelspec"]["name"] == "hipdyn"
    wanted = {"config_path"} if path.stem == "report" else {"config_path", "png_path", "pdf_path"}
    assert wanted <= _parameters(nb), path.name


#: the notebooks a rule's `notebook` input names (workflow/rules/common.smk)
RULE_NOTEBOOKS = {
    "FIGURE_NOTEBOOK_SOURCE": [p for p in NOTEBOOKS if re.fullmatch(r"fig\d+", p.stem)],
    "REPORT_NOTEBOOK_SOURCE": [ROOT / "notebooks" / "report.ipynb"],
    "study_notebook_source": [p for p in NOTEBOOKS if p.stem == "study" or p.stem.startswith("study_")],
    "WEAR_NOTEBOOK_SOURCE": [ROOT / "notebooks" / "wear.ipynb"],
    "SPATIAL_NOTEBOOK_SOURCE": [ROOT / "notebooks" / "spatial.ipynb"],
    "WEAR_STUDY_NOTEBOOK_SOURCE": [ROOT / "notebooks" / "wear_study.ipynb"],
    "WORN_CUP_NOTEBOOK_SOURCE": [ROOT / "notebooks" / "worn_cup.ipynb"],
}


def test_every_parameter_a_rule_passes_is_one_of_its_notebook():
    """papermill gives a parameter the notebook does not have only a warning, and the notebook
    then uses its default: each `-r NAME` and `-p NAME` of a rule that runs a notebook must be
    assigned in that notebook's parameters cell (and each rule's notebook is known here)."""
    import json

    rules = []
    for smk in sorted((ROOT / "workflow" / "rules").glob("*.smk")):
        for block in re.split(r"^rule ", smk.read_text(), flags=re.M)[1:]:
            m = re.search(r"^\s+notebook=(\w+),$", block, flags=re.M)
            if not m:
                continue
            rule = block.split(":")[0]
            rules.append(rule)
            passed = set(re.findall(r"-[rp] (\w+) ", block))
            assert m.group(1) in RULE_NOTEBOOKS, f"{smk.name}: rule {rule}: notebook {m.group(1)}"
            for nb_path in RULE_NOTEBOOKS[m.group(1)]:
                missing = passed - _parameters(json.loads(nb_path.read_text()))
                assert not missing, f"{smk.name}: rule {rule} passes {sorted(missing)} to {nb_path.name}"
    assert sorted(rules) == ["figure", "report", "spatial_case_figure", "spatial_figure", "study_figure",
                             "wear_figure", "wear_study_figure", "worn_cup_figure"]


# ---------------------------------------------------------------------------------------
# the notebooks of the spatial model
# ---------------------------------------------------------------------------------------
PERIOD = 0.003  # s: a walking cycle of 3 ms, so that a two-cycle wear run takes seconds


@pytest.fixture(scope="module")
def short_wear(tmp_path_factory):
    """The article's configuration on a 3 ms cycle, its wear run fig08a cut to 2 cycles, and
    that run made by `hipdyn wear` with the options the workflow's rule passes."""
    from hipdyn.cli import main

    from helpers import CONFIG

    tmp = tmp_path_factory.mktemp("wear_nb")
    data = yaml.safe_load(CONFIG.read_text())
    iso = data["iso14242"]
    iso["load_time_s"] = [t * PERIOD / iso["period_s"] for t in iso["load_time_s"]]
    iso["period_s"] = PERIOD
    data["wear"] = {"fig08a": {"couple": "ceramic_on_polyethylene", "head_diameter_mm": 32.0, "cycles": 2}}
    data.pop("worn_cup")  # its entry of the wear run needs ceramic_on_polyethylene, which tests below change
    cfg_path = tmp / "config.yaml"
    cfg_path.write_text(yaml.safe_dump(data))
    assert main(["wear", "fig08a", "--config", str(cfg_path), "--couple", "ceramic_on_polyethylene",
                 "--head-diameter-mm", "32.0", "--cycles", "2", "--results", str(tmp)]) == 0
    return {"dir": tmp, "data": data, "config": str(cfg_path), "wear": str(tmp / "wear" / "fig08a.nc"),
            "spatial": str(tmp / "spatial" / "fig08a.nc")}


def _figure_files(png, pdf):
    assert Path(png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert Path(pdf).read_bytes()[:5] == b"%PDF-"


def _printed(out) -> str:
    """What the executed notebook ``out`` printed."""
    import nbformat

    return "".join(o.get("text", "") for c in nbformat.read(str(out), as_version=4).cells for o in c.get("outputs", []))


def test_the_wear_and_spatial_notebooks_draw_a_wear_run(short_wear):
    """notebooks/wear.ipynb and spatial.ipynb (source "wear") on the run's two files: the
    figures are written and the printed numbers are those of the datasets."""
    import numpy as np
    import xarray as xr

    tmp = short_wear["dir"]
    png, pdf = tmp / "fig" / "wear_fig08a.png", tmp / "fig" / "wear_fig08a.pdf"
    run("wear", tmp / "wear.ipynb", config_path=short_wear["config"], case="fig08a", wear_path=short_wear["wear"],
        png_path=str(png), pdf_path=str(pdf))
    _figure_files(png, pdf)
    wear = xr.load_dataset(short_wear["wear"])
    assert (f"{wear.attrs['volume_per_million_cycles_mm3']:.4g} mm3 per 10^6 cycles from cycle 2 of 2"
            in _printed(tmp / "wear.ipynb"))
    png, pdf = tmp / "fig" / "spatial_fig08a.png", tmp / "fig" / "spatial_fig08a.pdf"
    run("spatial", tmp / "spatial.ipynb", config_path=short_wear["config"], case="fig08a", source="wear",
        spatial_path=short_wear["spatial"], png_path=str(png), pdf_path=str(pdf))
    _figure_files(png, pdf)
    sp = xr.load_dataset(short_wear["spatial"])
    t = sp["time"].values
    steady = sp["moment"].values[:, t >= t[-1] - PERIOD + 0.5 * (t[1] - t[0])]  # the last whole cycle
    assert f"peak |M| {np.sqrt((steady ** 2).sum(axis=0)).max():.3g} N m" in _printed(tmp / "spatial.ipynb")


@pytest.mark.parametrize("edit, notebook, match", [
    ({"head_diameter_mm": 28.0}, "wear", r"records head_diameter_mm 32\.0, but the configuration's wear\.fig08a gives 28\.0"),
    ({"cycles": 3}, "spatial", r"records cycles 2, but the configuration's wear\.fig08a gives 3"),
    ({"cup_inclination_deg": 45.0}, "wear", r"records cup_inclination_deg 0\.0, but the configuration's wear\.fig08a gives 45\.0"),
    ({"couple": "metal_on_metal", "wear_factor_mm3_per_Nm": 1e-7}, "spatial",
     r"records couple 'ceramic_on_polyethylene', but the configuration's wear\.fig08a gives 'metal_on_metal'"),
    ({"wear_factor_mm3_per_Nm": 1e-7}, "wear", r"records wear_factor_mm3_per_Nm 8e-08, but .* gives 1e-07"),
], ids=["head", "cycles", "cup", "couple", "wear-factor"])
def test_the_wear_run_checks_refuse_the_files_of_another_run(short_wear, tmp_path, edit, notebook, match):
    """A configuration whose wear run is not the one the files record: the check the notebook
    runs first (hipdyn.figures.wear.load_wear_run / load_spatial) stops with one line naming
    the parameter, the file and the setting."""
    from hipdyn.config import load_config
    from hipdyn.figures import wear

    data = copy.deepcopy(short_wear["data"])
    data["wear"]["fig08a"].update(edit)
    cfg = tmp_path / "other.yaml"
    cfg.write_text(yaml.safe_dump(data))
    other = load_config(cfg)
    with pytest.raises(ProvenanceError, match=f"{notebook}_path: .*{match}") as err:
        if notebook == "wear":
            wear.load_wear_run(short_wear["wear"], other, "fig08a", "wear")
        else:
            wear.load_spatial(short_wear["spatial"], other, "fig08a", "wear")
    assert "\n" not in str(err.value)


@pytest.mark.parametrize("notebook, path_key", [("wear", "wear_path"), ("spatial", "spatial_path")])
def test_the_wear_notebooks_stop_on_the_files_of_another_run(short_wear, tmp_path, notebook, path_key):
    """The notebooks run that check before they draw: with another run's configuration each
    stops on its line and writes no figure."""
    data = copy.deepcopy(short_wear["data"])
    data["wear"]["fig08a"]["cycles"] = 3
    cfg = tmp_path / "other.yaml"
    cfg.write_text(yaml.safe_dump(data))
    params = {path_key: short_wear[notebook]} | ({"source": "wear"} if notebook == "spatial" else {})
    with pytest.raises(pm.PapermillExecutionError, match=fr"{path_key}: .*records cycles 2, but the configuration's "
                                                         r"wear\.fig08a gives 3"):
        run(notebook, tmp_path / "out.ipynb", config_path=str(cfg), case="fig08a", png_path=str(tmp_path / "x.png"),
            pdf_path=str(tmp_path / "x.pdf"), **params)
    assert not (tmp_path / "x.png").exists()


def test_the_spatial_check_names_a_file_of_the_wrong_kind(short_wear, tmp_path):
    """The wear map given where the trajectory is read, a missing file, and a source that is
    neither kind: one line each (hipdyn.figures.wear.load_spatial, which notebooks/spatial.ipynb
    runs before it draws)."""
    from hipdyn.config import load_config
    from hipdyn.figures import wear

    cfg = load_config(short_wear["config"])
    with pytest.raises(ProvenanceError, match=r"spatial_path: '.*fig08a\.nc' is not a spatial dataset "
                                        r"\(hipdyn wear or hipdyn spatial-case writes one\): it lacks 'time'"):
        wear.load_spatial(short_wear["wear"], cfg, "fig08a", "wear")
    with pytest.raises(FileNotFoundError, match=r"spatial_path: '.*none\.nc' does not exist \(make it with: "
                                                r"hipdyn wear fig08a"):
        wear.load_spatial(str(tmp_path / "none.nc"), cfg, "fig08a", "wear")
    with pytest.raises(ValueError, match=r"source: 'planar' must be one of wear, spatial_case"):
        wear.load_spatial(short_wear["spatial"], cfg, "fig08a", "planar")


def test_the_spatial_notebook_draws_a_spatial_case_and_refuses_another_case(small, tmp_path):
    """source "spatial_case": the small config's fig08a run by `hipdyn spatial-case` is drawn;
    read as fig08d, the file is refused (another case's configuration)."""
    from hipdyn.cli import main

    sp = tmp_path / "fig08a.nc"
    assert main(["spatial-case", "fig08a", "--config", small["config"], "--out", str(sp)]) == 0
    png, pdf = tmp_path / "spatial_case_fig08a.png", tmp_path / "spatial_case_fig08a.pdf"
    run("spatial", tmp_path / "ok.ipynb", config_path=small["config"], case="fig08a", source="spatial_case",
        spatial_path=str(sp), png_path=str(png), pdf_path=str(pdf))
    _figure_files(png, pdf)
    from hipdyn.figures import wear

    with pytest.raises(ProvenanceError, match=r"spatial_path: .* holds case 'fig08a'.*expected case 'fig08d'"):
        wear.load_spatial(str(sp), small["cfg"], "fig08d", "spatial_case")


def test_the_wear_study_notebook_draws_its_study_and_refuses_another(tmp_path, config_data):
    """notebooks/wear_study.ipynb on a wear study of the configuration (made-up summaries):
    drawn; with a configuration whose wear study runs other cycles, refused (its fingerprint)."""
    cfg_path = tmp_path / "config.yaml"
    cfg_path.write_text(yaml.safe_dump(config_data))
    from hipdyn.config import load_config

    study = _fake_wear_study(load_config(cfg_path), tmp_path / "wear_study.nc")
    png, pdf = tmp_path / "wear_study.png", tmp_path / "wear_study.pdf"
    run("wear_study", tmp_path / "ok.ipynb", config_path=str(cfg_path), study_path=str(study), png_path=str(png),
        pdf_path=str(pdf))
    _figure_files(png, pdf)
    other = copy.deepcopy(config_data)
    other["wear_study"]["cycles"] = 3
    cfg_other = tmp_path / "other.yaml"
    cfg_other.write_text(yaml.safe_dump(other))
    from hipdyn.figures import wear

    with pytest.raises(ProvenanceError, match=r"study_path: .* records wear_study_sha256 \w{12}, but the "
                                        r"configuration's wear study has \w{12}"):
        wear.load_wear_study(str(study), load_config(cfg_other))


def test_the_hipdyn_engine_starts_kernels_on_private_unix_sockets(tmp_path):
    """`papermill --engine hipdyn` (used by every notebook rule) connects to its kernel over
    ZeroMQ ipc in a temporary folder of its own, which it removes afterwards: no TCP port
    that a kernel started at the same moment by another job could take; and the kernel
    keeps no IPython history (one SQLite file shared by all kernels otherwise)."""
    import nbformat
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(
        "import json\nfrom ipykernel import get_connection_info\ninfo = json.loads(get_connection_info())"),
        nbformat.v4.new_code_cell("print(info['transport'], info['ip'], get_ipython().history_manager.enabled)")]
    nbformat.write(nb, tmp_path / "in.ipynb")
    out = tmp_path / "out.ipynb"
    res = subprocess.run([str(Path(sys.executable).parent / "papermill"), str(tmp_path / "in.ipynb"), str(out),
                          "-k", "hipdyn", "--engine", "hipdyn", "--no-progress-bar"],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    printed = "".join(o.get("text", "") for o in nbformat.read(out, as_version=4).cells[1].outputs)
    transport, ip, history = printed.split()
    assert transport == "ipc"
    assert history == "False"  # no shared ~/.ipython history database between kernels
    assert Path(ip).name == "kernel" and Path(ip).parent.name.startswith("hipdyn-kernel-")
    assert not Path(ip).parent.exists()  # the socket folder is gone with the kernel


def test_a_kernel_that_hangs_at_exit_is_terminated_with_the_notebook_complete(tmp_path):
    """ipykernel 7 can hang at its shutdown (its control thread waits up to 10 s on a flush
    that the stopped IOPub thread never does): the engine's kernels get SIGTERM
    SHUTDOWN_WAIT_S / 2 after the shutdown request, not jupyter_client's 2.5 s.  A kernel made
    to hang at exit for a minute is terminated, and the executed notebook and the file its
    last cell wrote are complete."""
    import nbformat

    from hipdyn.papermill_engine import SHUTDOWN_WAIT_S, ipc_config

    assert ipc_config(tmp_path).KernelManager.shutdown_wait_time == SHUTDOWN_WAIT_S < 5.0
    written = tmp_path / "written.txt"
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell("import atexit, os, time\natexit.register(time.sleep, 60)\nprint(os.getpid())"),
                nbformat.v4.new_code_cell(f"with open({str(written)!r}, 'w') as fh:\n    fh.write('done')\nprint('last')")]
    nbformat.write(nb, tmp_path / "in.ipynb")
    out = tmp_path / "out.ipynb"
    t = time.monotonic()
    res = subprocess.run([str(Path(sys.executable).parent / "papermill"), str(tmp_path / "in.ipynb"), str(out),
                          "-k", "hipdyn", "--engine", "hipdyn", "--no-progress-bar", "--log-level", "DEBUG"],
                         capture_output=True, text=True, timeout=120)
    elapsed = time.monotonic() - t
    assert res.returncode == 0, res.stderr[-2000:]
    assert "Kernel is taking too long to finish, terminating" in res.stderr
    assert elapsed < 40, elapsed  # terminated, not waited for: its exit would take 60 s
    cells = nbformat.read(out, as_version=4).cells
    pid = int(cells[0].outputs[0]["text"])
    assert cells[1].outputs[0]["text"] == "last\n" and written.read_text() == "done"
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)


def test_the_engine_module_imports_before_papermill():
    """`import hipdyn.papermill_engine` in a fresh process, before papermill: papermill loads
    the engine's entry point while it is imported, which must not end in an import cycle;
    the class imported and the one papermill registers are the same."""
    code = ("from hipdyn.papermill_engine import IPCEngine\n"
            "import papermill.engines as e\n"
            "assert e.papermill_engines.get_engine('hipdyn') is IPCEngine, e.papermill_engines.get_engine('hipdyn')\n"
            "assert issubclass(IPCEngine, e.NBClientEngine) and IPCEngine.__module__ == 'hipdyn.papermill_engine'\n")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
