"""Every dataset type passes the IOOS compliance-checker for CF 1.10 and ACDD 1.3 with no high-
or medium-priority failure, but for the checks that cannot apply to a hip joint simulated in
its own frame (:data:`NOT_APPLICABLE`, each with its reason).

The datasets are small ones made here by the writers of the pipeline: a case (5 ms), the
inputs, Table 2 (its case on 0.105-0.111 s), a grid study and a model-variants study
(2-3 ms points), a wear study gathered from made-up point summaries, and a wear run, its
trajectory, a planar case run in the spatial model and a worn cup (3 ms cycles)."""

from __future__ import annotations

import copy
import dataclasses
import re

import numpy as np
import pytest
import xarray as xr
import yaml

from hipdyn.analysis.studies import summarize_items
from hipdyn.config import Config
from hipdyn.engines import simulate
from hipdyn.runs.case import to_dataset
from hipdyn.io.inputs import write_inputs
from hipdyn.io.netcdf import write_netcdf
from hipdyn.runs.gather import study_dataset, wear_study_dataset
from hipdyn.runs.tables import write_table2

from helpers import SMALL

checker_runner = pytest.importorskip("compliance_checker.runner")
pytestmark = [pytest.mark.filterwarnings("ignore:The ioos_sos checker is deprecated:DeprecationWarning"),
              pytest.mark.filterwarnings("ignore:Passing the dataset to every single check:DeprecationWarning")]

CHECKERS = ("cf:1.10", "acdd:1.3")

#: (checker, result name, message, reason): failures that are not applicable, matched by
#: regular expressions on the checker's result name and message
NOT_APPLICABLE = (
    ("cf", r"§5\.1 ", r"Coordinate variable 'time' should have standard_name='time', found: 'None'",
     "time is the time since heel strike in s: CF's time coordinate (standard_name time) needs units "
     "'s since <date>', a calendar date the walking cycle has not, which readers would decode as dates"),
    ("acdd", r'variable ".+" missing the following attributes:', r"standard_name",
     "the CF Standard Name Table (the only vocabulary CF allows) names earth-science quantities; it has "
     "no name for the forces, pressures, positions and angles of a hip joint"),
    ("acdd", r"Global Attributes",
     r"(geospatial_\w+|time_coverage_(start|end)) not present",
     "no place on Earth, and no calendar time: the model is a hip joint in its own frame over a time "
     "since heel strike (time_coverage_duration and _resolution are given)"),
    ("acdd", r"geospatial_(lat|lon)_extents_match", r".*", "no latitude nor longitude (as above)"),
    ("acdd", r"Global Attributes", r"(creator|publisher)_(url|email) not present",
     "the project has no web address nor e-mail address to name"),
)


def _excused(checker: str, name: str, msg: str) -> bool:
    return any(checker.startswith(c) and re.search(n, name) and re.fullmatch(m, msg)
               for c, n, m, _ in NOT_APPLICABLE)


def failures(path, checker: str) -> list[str]:
    """The high- and medium-priority failures of ``checker`` on the NetCDF file ``path``
    that :data:`NOT_APPLICABLE` does not excuse, one line each; a check that crashes is one
    too."""
    suite = checker_runner.CheckSuite()
    suite.load_all_available_checkers()
    nc = suite.load_dataset(str(path))
    try:
        results = suite.run_all(nc, [checker], skip_checks=[])
    finally:
        nc.close()
    (groups, errors), = results.values()
    out = [f"{checker}: check {name} crashed: {err}" for name, err in errors.items()]
    for res in groups:
        scored, possible = res.value if isinstance(res.value, tuple) else (int(bool(res.value)), 1)
        if res.weight < 2 or scored >= possible:
            continue
        msgs = [m for m in res.msgs if not _excused(checker, res.name, m)] if res.msgs else [""]
        out += [f"{checker} {'high' if res.weight == 3 else 'medium'}: {res.name}: {m}" for m in msgs]
    return out


@pytest.fixture(scope="module")
def datasets(tmp_path_factory, config_data) -> dict:
    """Path of one small dataset of each type."""
    tmp = tmp_path_factory.mktemp("compliance")
    cfg = Config(copy.deepcopy(config_data))
    paths = {}
    case = dataclasses.replace(cfg.case("fig08b"), t_end=0.005)
    paths["case"] = write_netcdf(to_dataset(simulate(case), cfg.analysis), tmp / "case.nc")
    paths["inputs"] = write_inputs(cfg, tmp / "inputs.nc")

    small = yaml.safe_load(SMALL.read_text())
    t2 = copy.deepcopy(small)
    t2["cases"]["fig08a"]["time"] = {"start_s": 0.105, "end_s": 0.111}
    t2cfg = Config(t2)
    write_table2(t2cfg, {"fig08a": to_dataset(simulate(t2cfg.case("fig08a")), t2cfg.analysis)},
                 nc_path=tmp / "table2.nc")
    paths["table2"] = tmp / "table2.nc"

    grid = copy.deepcopy(config_data)
    grid["studies"] = {"mini": {"base": "fig08a", "initial_gap_um": 0.1,
                                "overrides": {"time": {"end_s": 0.002, "output_step_s": 1.0e-5}},
                                "parameters": {"geometry.radial_clearance_um": [30.0, 50.0],
                                               "friction.static_coefficient": [0.15, 0.3]}}}
    paths["study"] = _study(Config(grid), "mini", tmp)

    variants = copy.deepcopy(small)
    variants["studies"]["model_variants"]["overrides"]["time"] = {"end_s": 0.003}
    paths["variants_study"] = _study(Config(variants), "model_variants", tmp)
    paths["wear_study"] = write_netcdf(wear_study_dataset(cfg, _fake_wear_summaries(cfg)), tmp / "wear_study.nc")
    paths.update(_spatial_and_wear(config_data, tmp))
    return paths


def _spatial_and_wear(config_data, tmp) -> dict:
    """The spatial datasets: `hipdyn wear` on a walking cycle shortened to 3 ms (two cycles) and
    `hipdyn spatial-case` of fig08a cut to 3 ms."""
    from hipdyn.cli import main

    d = copy.deepcopy(config_data)
    iso = d["iso14242"]
    iso["load_time_s"] = [t * 0.003 / iso["period_s"] for t in iso["load_time_s"]]
    iso["period_s"] = 0.003
    d["cases"]["fig08a"]["time"] = {"end_s": 0.003}
    d.pop("table2")  # its rows read the cases at 0.11 s
    d["worn_cup"] = {"fig08a": {**d["worn_cup"]["fig08a"], "million_cycles": 0.5, "update_every_million_cycles": 0.25,
                                "polar_cells": 10, "azimuth_cells": 20}}
    cfg = tmp / "short.yaml"
    cfg.write_text(yaml.safe_dump(d))
    out = {"wear": tmp / "wear.nc", "spatial": tmp / "spatial.nc", "spatial_case": tmp / "spatial_case.nc",
           "worn_cup": tmp / "worn_cup.nc"}
    assert main(["wear", "fig08a", "--config", str(cfg), "--couple", "ceramic_on_polyethylene", "--head-diameter-mm", "32",
                 "--cycles", "2", "--output-step-s", "1e-5", "--wear-out", str(out["wear"]),
                 "--spatial-out", str(out["spatial"])]) == 0
    assert main(["spatial-case", "fig08a", "--config", str(cfg), "--out", str(out["spatial_case"])]) == 0
    assert main(["worn-cup", "fig08a", "--config", str(cfg), "--out", str(out["worn_cup"])]) == 0
    return out


def _fake_wear_summaries(cfg: Config) -> dict:
    """Made-up summaries of every point of the configuration's wear study (the dataset's
    form, not its numbers, is checked here; tests/test_wear_study.py runs real points)."""
    from hipdyn.analysis.wear_study import VARIABLES

    out = {}
    for i, p in enumerate(cfg.wear_study.points):
        s = {key: float(i + 1) for key in VARIABLES}
        s["volume_per_million"] = float("nan") if p.couple != "ceramic_on_polyethylene" else 1e-9
        out[p.name] = {"point": p.name, **s}
    return out


def _study(cfg: Config, name: str, tmp):
    spec, scfg = cfg.studies[name], cfg.study_config(name)
    points = {p: to_dataset(simulate(scfg.case(p)), scfg.analysis) for p in scfg.case_names}
    summaries = summarize_items(spec, points, cfg.figures, cfg.table2_rows)
    return write_netcdf(study_dataset(cfg, name, summaries), tmp / f"{name}.nc")


KINDS = ("case", "inputs", "table2", "study", "variants_study", "wear_study", "wear", "spatial", "spatial_case",
         "worn_cup")
#: the ACDD id of each: its type, its name, and the start of its configuration's SHA-256
PREFIX = {"case": "case-fig08b", "inputs": "inputs-iso14242_1", "table2": "table2", "study": "study-mini",
          "variants_study": "study-model_variants", "wear_study": "wear_study", "wear": "wear-fig08a",
          "spatial": "spatial-fig08a", "spatial_case": "spatial-fig08a", "worn_cup": "worn_cup-fig08a"}


@pytest.mark.parametrize("checker", CHECKERS)
@pytest.mark.parametrize("kind", KINDS)
def test_dataset_passes_the_compliance_checker(datasets, kind, checker):
    bad = failures(datasets[kind], checker)
    assert not bad, f"{kind} dataset:\n" + "\n".join(bad)


def test_the_check_finds_a_missing_attribute(datasets, tmp_path):
    """The check is not vacuous: without its licence, keywords, a variable's units and its
    coverage_content_type, the case dataset fails, and each omission is named."""
    ds = xr.load_dataset(datasets["case"])
    del ds.attrs["license"], ds.attrs["keywords"]
    del ds["p_max_dyn"].attrs["units"], ds["f_n"].attrs["coverage_content_type"]
    path = write_netcdf(ds, tmp_path / "bad.nc")
    bad = "\n".join(failures(path, "acdd:1.3"))
    assert "license not present" in bad and "keywords not present" in bad
    assert re.search(r'"p_max_dyn" missing .*: units', bad) and re.search(r'"f_n" missing .*: coverage_content_type', bad)
    assert "standard_name" not in bad and "geospatial" not in bad  # the excused ones stay excused


def test_excuses_are_narrow():
    """Each excuse matches only what its reason covers."""
    section = "§5.1 Independent Latitude, Longitude, Vertical, and Time Axes"
    assert _excused("cf:1.10", section, "Coordinate variable 'time' should have standard_name='time', found: 'None'")
    assert not _excused("cf:1.10", section, "Coordinate variable 'time' should have standard_name='time', found: 'Time'")
    assert not _excused("cf:1.10", section, "Coordinate variable 'lat' should have standard_name='latitude', found: 'None'")
    assert not _excused("acdd:1.3", 'variable "x" missing the following attributes:', "units")
    assert not _excused("acdd:1.3", "Global Attributes", "license not present")
    assert not _excused("cf:1.10", "Global Attributes", "geospatial_lat_min not present")


def test_global_attributes_of_every_type(datasets):
    """The ACDD discovery attributes every dataset carries, and its own id."""
    ids = set()
    for kind in KINDS:
        with xr.open_dataset(datasets[kind]) as ds:
            a = ds.attrs
            assert a["Conventions"] == "CF-1.10, ACDD-1.3" and a["license"] == "CC-BY-4.0", kind
            assert "friction-induced vibration" in a["keywords"] and a["creator_name"], kind
            assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", a["date_created"]), kind
            assert a["history"].startswith(a["date_created"] + " hipdyn "), kind
            assert re.fullmatch(PREFIX[kind] + r"-[0-9a-f]{12}", a["id"]), (kind, a["id"])
            ids.add(a["id"])
            for name, var in ds.variables.items():
                if var.dtype.kind in "biuf" and var.ndim:
                    assert "units" in var.attrs, (kind, name)
    assert len(ids) == len(KINDS)


#: the angles of each dataset type (docs/model.md, section 2: every angle in a dataset is in rad)
ANGLES = {
    "case": ("alpha", "theta", "event_alpha", "alpha_min", "alpha_max", "alpha_bin", "alpha_bin_lower",
             "alpha_bin_upper"),
    "inputs": ("theta",),
    "study": ("alpha_min", "alpha_max"),
    "variants_study": ("alpha_min", "alpha_max"),
    "wear": ("polar", "azimuth"),
    "worn_cup": ("polar", "azimuth"),
}


def test_every_angle_of_a_dataset_is_in_rad(datasets, config_data):
    """The angles of each dataset type are in rad, and no variable of any type is in degrees;
    the case's sub-interval edges are the configured ones (analysis.alpha_bins_deg) in rad."""
    for kind in KINDS:
        with xr.open_dataset(datasets[kind]) as ds:
            for name in ANGLES.get(kind, ()):
                assert ds[name].attrs["units"] == "rad", (kind, name)
            degrees = [n for n, v in ds.variables.items() if "deg" in str(v.attrs.get("units", ""))]
            assert not degrees, (kind, degrees)
    edges = np.array(config_data["analysis"]["alpha_bins_deg"])
    with xr.open_dataset(datasets["case"]) as ds:
        np.testing.assert_array_equal(ds["alpha_bin_lower"].values, np.deg2rad(edges[:-1]))
        np.testing.assert_array_equal(ds["alpha_bin_upper"].values, np.deg2rad(edges[1:]))
        np.testing.assert_array_equal(ds["alpha_bin"].values, np.deg2rad(0.5 * (edges[:-1] + edges[1:])))


def test_iso_durations_and_refused_values():
    from hipdyn.io.provenance import global_attributes, iso_duration, set_content_types

    assert [iso_duration(s) for s in (0.005, 1e-5, 1.0, 0.0)] == ["PT0.005S", "PT0.00001S", "PT1S", "PT0S"]
    with pytest.raises(ValueError, match=r"seconds: -1\.0 must be"):
        iso_duration(-1.0)
    with pytest.raises(ValueError, match=r"ident: 'case fig08a' must be a non-empty name without blanks"):
        global_attributes("t", "s", "run", ident="case fig08a", rev="abc")
    ds = xr.Dataset({"a": ("x", np.zeros(2))}, coords={"x": [0.0, 1.0]})
    set_content_types(ds, a="referenceInformation")
    assert ds["x"].attrs["coverage_content_type"] == "coordinate"
    assert ds["a"].attrs["coverage_content_type"] == "referenceInformation"
    with pytest.raises(ValueError, match=r"coverage_content_type: 'model' is not one of"):
        set_content_types(ds, a="model")
    with pytest.raises(KeyError, match=r"no variable 'b'"):
        set_content_types(ds, b="modelResult")


def test_text_coordinates_read_back_as_indexes(datasets):
    """Text labels are stored as CF character arrays and come back as the same index."""
    with xr.open_dataset(datasets["variants_study"]) as ds:
        assert list(ds.indexes["variant"]) == ["default", "printed_damping"]
        assert str(ds["claim_verdict"].sel(variant="default", claim="C1").values)
    import netCDF4

    with netCDF4.Dataset(datasets["variants_study"]) as nc:
        assert nc.variables["variant"].dtype == np.dtype("S1") and nc.variables["variant"].ndim == 2
