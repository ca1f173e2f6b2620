"""The figure notebooks and the report notebook run under papermill (kernel hipdyn) on
small datasets made here, write their figures, and the report's Table 2 shows the numbers
of the CSV it was given."""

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
from hipdyn.io.case_dataset import to_dataset
from hipdyn.io.netcdf import write_netcdf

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
    for ident in ("spatial-planar", "wear-saikko", "wear-study", "head-size"):
        assert f'id="{ident}"' in page, ident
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
    from hipdyn.io.wear_study_dataset import wear_study_dataset

    from helpers import CONFIG

    sp = tmp / "spatial_fig08a.nc"
    assert main(["spatial-case", "fig08a", "--config", small["config"], "--out", str(sp)]) == 0
    wear = tmp / "wear.nc"
    xr.Dataset({"volume_per_cycle": ("cycle", np.array([2.5e-15, 2.5e-15]), {"units": "m3"})},
               attrs={"couple": "ceramic_on_polyethylene", "head_diameter_mm": 32.0, "radial_clearance_um": 150.0,
                      "wear_factor_mm3_per_Nm": 8e-8, "volume_per_million_cycles_mm3": 2.5, "steady_cycle": 1}
               ).to_netcdf(wear)
    cfg = Config(yaml.safe_load(CONFIG.read_text()))
    scale = {0.022: 1.0, 0.026: 1.15, 0.028: 1.3, 0.032: 1.5}
    summaries = {}
    for p in cfg.wear_study.points:
        s = {"load_sliding": 20.0 * scale[round(p.head_diameter, 6)], "peak_p_max": 1e7, "peak_abs_moment": 5.0,
             "max_penetration": 1e-5, "contact_share": 1.0, "settling": 0.001, "n_steps": 1.0, "wall_time": 1.0}
        s["volume_per_million"] = 8e-17 * s["load_sliding"] * 1e6 if p.couple == "ceramic_on_polyethylene" else None
        summaries[p.name] = {"point": p.name, **s}
    study = tmp / "wear_study.nc"
    write_netcdf(wear_study_dataset(cfg, summaries), study)
    return {"spatial_case_paths": {"fig08a": str(sp)},
            "wear_run_paths": {"fig08a": {"wear": str(wear), "wear_png": png, "spatial_png": png}},
            "wear_study_path": str(study), "wear_study_png": png}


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
