"""The Snakemake workflow: DAG of every target, a smoke run on the small config (into a
temporary folder, never the repository's results/), config errors that stop the run before
any job, per-case rebuilds, and reuse of the dataset archive.  (The one schema it validates
with is tested in test_config.py.)
"""

from __future__ import annotations

import copy
import csv
import json
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from hipdyn import __version__
from hipdyn.config import Config
from hipdyn.io.provenance import sha256

from helpers import BIN, CONFIG, FIGURES, ROOT, SMALL, SNAKEFILE, planned, simulated_cases, snakemake, snakemake_env


def _set(data, dotted, value):
    node = data
    parts = dotted.split(".")
    for p in parts[:-1]:
        node = node.setdefault(p, {}) if not isinstance(node, list) else node[int(p)]
    node[parts[-1]] = value


# ---------------------------------------------------------------------------------------
# config errors stop the run before any job (the table of bad configurations, through
# `snakemake -n` and the CLI, is test_bad_configs.py)
# ---------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "dotted, value, expected",
    [
        ("defaults.load_scale", float("inf"), "hipdyn: config error: bad.yaml: defaults.load_scale: inf must be finite"),
        ("figures.fig99", ["fig08a"], "hipdyn: config error: bad.yaml: figures.fig99: unknown name (value ['fig08a']); "
                                      "allowed: fig04, fig06, fig07, fig08, fig09, fig10, fig11, fig12"),
    ],
    ids=["inf", "figure-without-notebook"],
)
def test_config_error_stops_a_real_run_before_any_job(tmp_path, config_data, dotted, value, expected):
    """Not a dry run: `snakemake -j1 all` ends with status 2 and the one line, and no job ran."""
    data = copy.deepcopy(config_data)
    _set(data, dotted, value)
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(data))
    proc = snakemake(tmp_path, "-j1", "all", config=bad)
    assert proc.returncode == 2, proc.stderr[-2000:]
    assert expected in proc.stderr.splitlines(), proc.stderr[-2000:]
    assert not (tmp_path / "results").exists(), "a job ran despite the config error"


def test_duplicate_yaml_key_stops_before_any_job(tmp_path):
    """The workflow reads the --configfile with the library's loader: a key given twice
    stops the run naming the file, the line and the key, as `hipdyn run` does."""
    text = CONFIG.read_text().replace("  fig11: {", "  fig08a: {initial: {x_mm: 0.0, y_mm: 0.02}}\n  fig11: {", 1)
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    proc = snakemake(tmp_path, "-n", "all", config=bad)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 2
    assert re.search(r"^hipdyn: config error: bad\.yaml, line \d+: key 'fig08a' appears twice", out, flags=re.M), out[-2000:]


def test_command_line_config_overrides_are_refused(tmp_path):
    proc = snakemake(tmp_path, "-n", "--config", "cases=x")
    assert proc.returncode != 0
    assert "--config: cases: command-line overrides are not supported" in proc.stdout + proc.stderr


# ---------------------------------------------------------------------------------------
# the DAG on the real configuration
# ---------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def cfg_real():
    return Config.from_file(CONFIG)


def test_dry_run_all_lists_every_expected_job(tmp_path, cfg_real):
    jobs = planned(snakemake(tmp_path, "-n", check=True))
    counts = {rule: len(v) for rule, v in jobs.items()}
    # beyond the article: the first Fig. 8 case in 3-D, each wear run with its two figures, and
    # the like-for-like comparisons of every simulator with their table (neither the wear study
    # nor a worn cup is in `all`: their in_report is false)
    runs = len(cfg_real.wear_runs)
    assert counts == {
        "inputs": 1, "simulate": len(cfg_real.case_names), "table1": 1, "table2": 1,
        "figure": len(FIGURES), "report": 1, "all": 1,
        "spatial_case": 1, "wear_run": runs, "wear_figure": runs, "spatial_figure": runs,
        "wear_compare_run": len(cfg_real.simulators), "wear_compare_table": 1,
    }
    assert len(cfg_real.simulators) == 4 and not any(wc.in_report for wc in cfg_real.worn_cups.values())
    assert jobs["spatial_case"] == ["results/spatial_cases/fig08a.nc"] and runs == 1
    assert simulated_cases(jobs) == set(cfg_real.case_names)
    # the article's 11 cases, and those of Figs. 10 and 11 under the printed Eq. 13 for the report
    assert len(cfg_real.case_names) == 13
    assert sorted(Path(p).stem for p in jobs["figure"]) == FIGURES
    assert jobs["report"] == ["results/report/reproduction.html"]


@pytest.mark.parametrize(
    "target, cases",
    [
        ("fig10", {"fig08d"}),
        ("fig12", {"fig08a", "fig12_low_friction"}),
        ("fig04", set()),
        ("table2", {"table2_R14_c50", "table2_R16_c50", "table2_R20_c30", "fig08a", "table2_R20_c100", "table2_R25_c50"}),
    ],
)
def test_each_target_pulls_only_the_cases_it_needs(tmp_path, target, cases):
    jobs = planned(snakemake(tmp_path, "-n", target, check=True))
    assert simulated_cases(jobs) == cases
    if target.startswith("fig"):
        assert [Path(p).stem for p in jobs["figure"]] == [target]
        assert "report" not in jobs and "table2" not in jobs


def test_archive_target_needs_every_case(tmp_path, cfg_real):
    jobs = planned(snakemake(tmp_path, "-n", "archive", check=True))
    assert simulated_cases(jobs) == set(cfg_real.case_names)
    assert jobs["archive"] == [f"results/archive/hipdyn-datasets-{__version__}.zip"]
    assert "figure" not in jobs


# ---------------------------------------------------------------------------------------
# smoke run of the real pipeline on the small configuration
# ---------------------------------------------------------------------------------------
SMOKE_TARGETS = ["all", "archive", "study_model_variants"]


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    """A full build on tests/data/config-small.yaml in a temporary folder."""
    work = tmp_path_factory.mktemp("smoke")
    snakemake(work, "-j2", *SMOKE_TARGETS, config=SMALL, check=True)
    return work


def test_smoke_run_builds_inputs_cases_tables_and_archive(smoke):
    cfg = Config.from_file(SMALL)
    res = smoke / "results"
    with xr.open_dataset(res / "inputs" / "iso14242_1.nc") as ds:
        assert {"load", "theta", "omega", "theta_ddot"} <= set(ds.data_vars)
        assert all(ds[v].attrs.get("units") and ds[v].attrs.get("long_name") for v in ds.data_vars)
        assert float(ds["load"].max()) == pytest.approx(3000.0, rel=1e-9)
    for name in cfg.case_names:
        with xr.open_dataset(res / "cases" / f"{name}.nc") as ds:
            assert ds.attrs["case"] == name
            assert ds.attrs["case_config_sha256"] == sha256(cfg.case_yaml(name))
    with xr.open_dataset(res / "tables" / "table2.nc") as ds:
        assert list(ds["case"].values) == [r["case"] for r in cfg.table2_rows]
    rows = list(csv.DictReader((res / "tables" / "table2.csv").open()))
    assert [r["case"] for r in rows] == [r["case"] for r in cfg.table2_rows]
    assert float(rows[0]["p_qs_MPa_published"]) == 68.8
    table1 = list(csv.DictReader((res / "tables" / "table1.csv").open()))
    assert {r["symbol"] for r in table1} >= {"R_b", "c", "E", "nu", "c_e", "c_f", "c_d"}
    assert (res / "archive" / f"hipdyn-datasets-{__version__}.zip").stat().st_size > 0
    for log in ("inputs.log", "archive.log", "tables/table1.log", "tables/table2.log"):
        assert (res / "logs" / log).is_file()


def test_smoke_run_gathers_the_model_variants_study(smoke):
    """`snakemake study_model_variants` on the small config: every (variant, case) point, the
    claims per variant in results/studies/model_variants.nc, and its figure."""
    res = smoke / "results"
    ds = xr.load_dataset(res / "studies" / "model_variants.nc")
    assert list(ds["variant"].values) == ["default", "printed_damping"]
    assert list(ds["case"].values) == ["fig08a", "fig08d"]
    assert ds["claim_verdict"].dims == ("variant", "claim") and ds.sizes["claim"] == 12
    assert set(np.unique(ds["claim_verdict"].values)) <= {"supported", "partly supported", "contradicted", "not evaluated"}
    # the Table 2 row of the small config (fig08a at 0.11 s): P_dyn / P_qs near 1 for both variants
    ratio = ds["p_dyn_over_p_qs"].values
    assert ratio.shape == (2, 1) and np.all(np.abs(ratio - 1.0) < 0.05), ratio
    assert (res / "figures" / "study_model_variants.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_smoke_run_renders_figures_and_report(smoke):
    res = smoke / "results"
    for fig in FIGURES:
        png = (res / "figures" / f"{fig}.png").read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n", fig
        assert (res / "figures" / f"{fig}.pdf").read_bytes()[:5] == b"%PDF-", fig
        assert (res / "notebooks" / f"{fig}.ipynb").is_file()
    html = (res / "report" / "reproduction.html").read_text()
    assert "<html" in html.lower()
    assert (res / "notebooks" / "report.ipynb").is_file()
    # beyond the article: the small config's first Fig. 8 case in 3-D (no wear run, no study)
    assert (res / "spatial_cases" / "fig08a.nc").is_file()
    assert "<h2>Beyond the article</h2>" in html and 'id="spatial-planar"' in html
    assert "snakemake -j2 wear_study" in html and 'id="wear-study"' not in html


def test_snakemake_report_collects_figures_and_tables(smoke, tmp_path):
    out = tmp_path / "report.html"
    snakemake(smoke, "--report", out, config=SMALL, check=True)
    text = out.read_text(errors="replace")
    for name in ["fig10.png", "table2.csv", "table1.csv", "reproduction.html"]:
        assert name in text, name


def test_lint_reports_nothing_but_the_deployment_advice(tmp_path):
    """`snakemake --lint` on the workflow: every rule has a log, no hard-coded prefixes, no
    undeclared environment variables.  The one lint left asks for a conda environment or
    container per rule; hipdyn deploys through the hashed pip lock (make venv) instead."""
    proc = snakemake(tmp_path, "--lint")
    text = proc.stdout + proc.stderr
    lints = re.findall(r"^\s+\* (.+?):?$", text, flags=re.M)
    assert lints, "the lint output format changed: nothing parsed"
    other = [t for t in lints if not t.startswith("Specify a conda environment or container")]
    assert other == [], other


def test_changing_one_case_reruns_only_that_case(smoke, tmp_path):
    """A case's dataset depends on its own configuration only (its SHA-256 is a param)."""
    data = yaml.safe_load(SMALL.read_text())
    data["cases"]["fig08d"]["friction"] = {"static_coefficient": 0.2}
    edited = tmp_path / "edited.yaml"
    edited.write_text(yaml.safe_dump(data))
    assert simulated_cases(planned(snakemake(smoke, "-n", "table2", "fig10", config=SMALL, check=True))) == set()
    assert simulated_cases(planned(snakemake(smoke, "-n", "table2", "fig10", config=edited, check=True))) == {"fig08d"}


def test_editing_one_notebook_rebuilds_only_that_figure(tmp_path):
    """An edited notebooks/fig06.ipynb plans Fig. 6 again and nothing else: no simulation,
    no other figure.  (Run on a copy of the workflow, so that the edit stays in tmp_path;
    Snakemake compares input checksums, so the edit must change the content, not only the
    mtime.)"""
    tree = tmp_path / "tree"
    tree.mkdir()
    shutil.copy(SNAKEFILE, tree / "Snakefile")
    for sub in ("workflow", "notebooks", "profiles"):
        shutil.copytree(ROOT / sub, tree / sub)
    work = tmp_path / "work"
    env = snakemake_env()

    def run(*args):
        proc = subprocess.run([str(BIN / "snakemake"), "-s", str(tree / "Snakefile"), "--directory", str(work),
                               "--configfile", str(SMALL), *args], capture_output=True, text=True, env=env, timeout=600)
        assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
        return proc

    run("-j2", "fig06", "fig10")
    nb = tree / "notebooks" / "fig06.ipynb"
    data = json.loads(nb.read_text())
    data["cells"][0]["source"].append("\n(edited by the test)")
    nb.write_text(json.dumps(data, indent=1))
    jobs = planned(run("-n", "fig06", "fig10"))
    assert jobs.get("figure") == ["results/figures/fig06.png"], jobs
    assert set(jobs) <= {"figure", "fig06", "fig10"}, jobs


def test_archive_round_trip_plans_no_simulation(smoke, tmp_path):
    """Build, archive, delete results, reuse the archive: the figures need no simulation."""
    zip_path = tmp_path / f"hipdyn-datasets-{__version__}.zip"
    shutil.copy2(smoke / "results" / "archive" / zip_path.name, zip_path)
    targets = FIGURES
    work = tmp_path / "reuse"  # a checkout that never simulated: no Snakemake metadata
    work.mkdir()
    before = planned(snakemake(work, "-n", *targets, config=SMALL, check=True))
    assert simulated_cases(before), "the dry run should need simulations before the reuse"

    env = snakemake_env()
    proc = subprocess.run([str(BIN / "hipdyn"), "unpack", str(zip_path), "--dest", "results", "--config", str(SMALL)],
                          cwd=work, capture_output=True, text=True, env=env)
    assert proc.returncode == 0, proc.stderr
    after = planned(snakemake(work, "-n", *targets, config=SMALL, check=True))
    assert "simulate" not in after and "inputs" not in after, after

    # the same where the datasets were built (Snakemake metadata present): still none
    shutil.rmtree(smoke / "results" / "cases")
    shutil.rmtree(smoke / "results" / "inputs")
    proc = subprocess.run([str(BIN / "hipdyn"), "unpack", str(zip_path), "--dest", "results", "--config", str(SMALL)],
                          cwd=smoke, capture_output=True, text=True, env=env)
    assert proc.returncode == 0, proc.stderr
    again = planned(snakemake(smoke, "-n", *targets, config=SMALL, check=True))
    assert "simulate" not in again and "inputs" not in again, again


def test_tampered_archive_is_refused_and_nothing_restored(smoke, tmp_path):
    import zipfile

    src = smoke / "results" / "archive" / f"hipdyn-datasets-{__version__}.zip"
    bad = tmp_path / "tampered.zip"
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(bad, "w") as zout:
        for zi in zin.infolist():
            data = zin.read(zi)
            if zi.filename == "cases/fig08d.nc":
                data = data[:100] + bytes([data[100] ^ 0xFF]) + data[101:]
            zout.writestr(zi, data)
    env = snakemake_env()
    proc = subprocess.run([str(BIN / "hipdyn"), "unpack", str(bad), "--dest", "results", "--config", str(SMALL)],
                          cwd=tmp_path, capture_output=True, text=True, env=env)
    assert proc.returncode == 1
    assert "cases/fig08d.nc: checksum mismatch" in proc.stderr
    assert not (tmp_path / "results").exists()


def test_workflow_files_are_formatted_with_snakefmt():
    """snakefmt --check (line length 120, [tool.snakefmt] in pyproject.toml) on the Snakefile
    and every rule file: a change that breaks the format fails here."""
    files = [SNAKEFILE, *sorted((ROOT / "workflow" / "rules").glob("*.smk"))]
    proc = subprocess.run([str(BIN / "snakefmt"), "--check", *map(str, files)], capture_output=True, text=True,
                          cwd=ROOT, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr


#: the one lint the workflow keeps, and why: the deployment is the hashed pip lock
#: (environment-lock.txt, README), and no conda channel or container registry can be tested here
ACCEPTED_LINTS = {"Specify a conda environment or container for each rule."}


def test_snakemake_lint_gives_only_the_conda_container_advice(tmp_path):
    proc = subprocess.run([str(BIN / "snakemake"), "-s", str(SNAKEFILE), "--directory", str(tmp_path), "--lint",
                           "--configfile", str(SMALL)], capture_output=True, text=True, env=snakemake_env(),
                          timeout=300, cwd=ROOT)
    text = proc.stdout + proc.stderr
    lints = re.findall(r"^\s+\* (.+?):?$", text, flags=re.M)
    assert lints, f"no lint found: the parser of this test no longer matches snakemake's output:\n{text[-2000:]}"
    assert set(lints) <= ACCEPTED_LINTS, sorted(set(lints) - ACCEPTED_LINTS)
    assert "Traceback" not in text


def test_the_workflow_runs_as_a_module_of_another_workflow(tmp_path):
    """A Snakefile elsewhere that uses this workflow as a Snakemake module (``module ...:
    snakefile: .../Snakefile`` + ``use rule * from``): the notebooks are found beside the
    module's Snakefile, not in the using folder, and a figure target builds."""
    (tmp_path / "Snakefile").write_text(
        "module hipdyn:\n"
        f"    snakefile:\n        {str(SNAKEFILE)!r}\n"
        "    config:\n        config\n\n"
        "use rule * from hipdyn\n"
    )
    proc = subprocess.run([str(BIN / "snakemake"), "-j2", "fig04", "--configfile", str(SMALL)], cwd=tmp_path,
                          capture_output=True, text=True, env=snakemake_env(), timeout=300)
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-3000:]
    assert (tmp_path / "results" / "figures" / "fig04.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not (tmp_path / "notebooks").exists()


@pytest.mark.parametrize("target, rules", [
    ("wear", {"wear_run": ["results/wear/fig08a.nc"], "wear_figure": ["results/figures/wear_fig08a.png"],
              "spatial_figure": ["results/figures/spatial_fig08a.png"]}),
    ("spatial", {"wear_run": ["results/wear/fig08a.nc"]}),
    ("wear_study", {"wear_study_chunk": [f"results/wear_study/chunks/chunk-{i:03d}.json" for i in range(8)],
                    "wear_study_gather": ["results/wear_study.nc"], "wear_study_figure": ["results/figures/wear_study.png"]}),
    # a wear run's figure targets, generated from the `wear` section and named after the files
    ("wear_fig08a", {"wear_run": ["results/wear/fig08a.nc"], "wear_figure": ["results/figures/wear_fig08a.png"]}),
    ("spatial_fig08a", {"wear_run": ["results/wear/fig08a.nc"], "spatial_figure": ["results/figures/spatial_fig08a.png"]}),
    # a hipdyn wear-compare job per simulator of the `simulators` section, then the table
    # a hipdyn worn-cup job per entry of the `worn_cup` section, and its figure
    ("worn_cup", {"worn_cup_run": ["results/worn_cup/fig08a.nc", "results/worn_cup/saikko_1994.nc"],
                  "worn_cup_figure": ["results/figures/worn_cup_fig08a.png", "results/figures/worn_cup_saikko_1994.png"]}),
    ("worn_cup_fig08a", {"worn_cup_run": ["results/worn_cup/fig08a.nc"],
                         "worn_cup_figure": ["results/figures/worn_cup_fig08a.png"]}),
    ("wear_compare", {"wear_compare_run": [f"results/wear_compare/{s}/runs.csv" for s in
                                           ("head_size_series", "head_size_series_iso_motion",
                                            "head_size_series_open_paths", "saikko_1994")],
                      "wear_compare_table": ["results/wear_compare/table.csv"]}),
])
def test_spatial_and_wear_targets_plan_the_wear_runs_and_no_planar_case(tmp_path, target, rules):
    jobs = planned(snakemake(tmp_path, "-n", target, check=True))
    for rule, outputs in rules.items():
        assert sorted(jobs[rule]) == outputs  # the first output of each job
    assert "simulate" not in jobs and set(jobs) == set(rules) | {target}


def test_a_worn_cup_in_the_report_joins_the_default_target(tmp_path, config_data):
    """With in_report: true in one worn_cup entry, `all` plans that entry's job and figure (and
    the other entry's neither), and the report reads them."""
    data = copy.deepcopy(config_data)
    data["worn_cup"]["saikko_1994"]["in_report"] = True
    cfg = tmp_path / "in_report.yaml"
    cfg.write_text(yaml.safe_dump(data, sort_keys=False))
    out = snakemake(tmp_path, "-n", config=cfg, check=True)
    jobs = planned(out)
    assert jobs["worn_cup_run"] == ["results/worn_cup/saikko_1994.nc"]
    assert jobs["worn_cup_figure"] == ["results/figures/worn_cup_saikko_1994.png"] and "report" in jobs


def test_a_wear_study_in_the_report_joins_the_default_target(tmp_path, config_data):
    """With wear_study.in_report: true, `all` plans the study and the report reads it."""
    data = copy.deepcopy(config_data)
    data["wear_study"]["in_report"] = True
    cfg = tmp_path / "in_report.yaml"
    cfg.write_text(yaml.safe_dump(data, sort_keys=False))
    jobs = planned(snakemake(tmp_path, "-n", config=cfg, check=True))
    assert len(jobs["wear_study_chunk"]) == len(Config(data).wear_study.chunk_names())
    assert jobs["wear_study_gather"] == ["results/wear_study.nc"] and "report" in jobs


def test_the_figures_beyond_the_article_are_notebooks_with_report_captions(tmp_path):
    """The wear, spatial and wear-study figure jobs run their notebook with papermill (none a
    `hipdyn ...-figure` command), write the executed notebook as their log, and their PNG is
    in Snakemake's report with a caption file that exists."""
    proc = snakemake(tmp_path, "-n", "-p", "wear", "wear_study", "worn_cup", "results/figures/spatial_case_fig08a.png",
                     check=True)
    text = proc.stdout + proc.stderr
    for rule, notebook in (("wear_figure", "wear"), ("spatial_figure", "spatial"), ("spatial_case_figure", "spatial"),
                           ("wear_study_figure", "wear_study"), ("worn_cup_figure", "worn_cup")):
        block = re.search(rf"^(?:local)?rule {rule}:\n(.*?)\n\n", text, flags=re.M | re.S)
        assert block, rule
        assert re.search(rf"^Shell command: python -m hipdyn.warm papermill \S*notebooks/{notebook}\.ipynb results/notebooks/\S+\.ipynb -k hipdyn "
                         "--engine hipdyn ", block.group(1), flags=re.M), block.group(1)
    assert not re.search(r"hipdyn (wear|spatial|wear-study)-figure", text)
    rules = "\n".join(p.read_text() for p in sorted((ROOT / "workflow" / "rules").glob("*.smk")))
    captions = re.findall(r'caption="\.\./report/(\w+\.rst)"', rules)
    assert {"wear.rst", "spatial.rst", "spatial_case.rst", "wear_study.rst", "worn_cup.rst"} <= set(captions)
    assert all((ROOT / "workflow" / "report" / c).is_file() for c in captions), captions


def test_the_workflow_has_no_lambdas():
    """Input and param functions are named functions of common.smk (a lambda in a rule has no
    name in an error, nor a docstring)."""
    files = [SNAKEFILE, *sorted((ROOT / "workflow" / "rules").glob("*.smk"))]
    found = [f"{f.name}:{n}" for f in files for n, line in enumerate(f.read_text().splitlines(), 1)
             if re.search(r"\blambda\b", line)]
    assert found == []


def test_a_generated_target_that_would_be_an_existing_rule_stops_the_run(tmp_path, config_data):
    """A wear run of a case named `study` would generate the target wear_study, the wear
    study's: the workflow stops before any job, naming the run."""
    data = copy.deepcopy(config_data)
    data["cases"]["study"] = {}
    data["wear"]["study"] = dict(data["wear"]["fig08a"])
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(data, sort_keys=False))
    proc = snakemake(tmp_path, "-n", config=bad)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "wear.study: its target wear_study would be a rule the workflow already has; rename the run's case" in text, \
        text[-2000:]
