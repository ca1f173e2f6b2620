"""The simulators section: the published tests' inputs as data (hipdyn.config.simulators), their
checks, the spatial cases they drive (hipdyn.analysis.wear_compare.simulator_case), their runs
and the comparison table (hipdyn wear-compare, hipdyn wear-compare-table)."""

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from hipdyn.config.loading import Config, load_config
from hipdyn.config.schema import ConfigError

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "config" / "config.yaml"


@pytest.fixture(scope="module")
def cfg():
    return load_config(CONFIG)


@pytest.fixture(scope="module")
def data():
    return yaml.safe_load(CONFIG.read_text())


def test_saikko_moves_flexion_only_and_loads_superior_inferior(cfg):
    """Saikko's simulator (1992 abstract): flexion-extension and the superior-inferior force only."""
    from hipdyn.analysis.wear_compare import simulator_case
    from hipdyn.model.spatial import SpatialModel

    sim = cfg.simulator("saikko_1994")
    assert sim.moved_axes == ("flexion_extension",)
    assert sim.load_direction == (0.0, 1.0, 0.0)
    assert sim.head_diameters == (0.032,)
    assert sim.couple == "ceramic_on_polyethylene"
    case, _ = simulator_case(cfg, sim, 0.032)
    model = SpatialModel(case)
    t = np.linspace(0.0, 1.0, 20001)
    fe, aa, ie = model.angles(t)
    assert np.all(aa == 0.0) and np.all(ie == 0.0)
    assert math.degrees(fe.max()) == pytest.approx(25.0, abs=1e-9)
    assert math.degrees(fe.min()) == pytest.approx(-18.0, abs=1e-6)
    om, _ = model.omega_array(t)
    assert np.all(om[0] == 0.0) and np.all(om[1] == 0.0)  # flexion only: omega along the lateral axis
    load = model.load_magnitude_array(t)
    assert load.max() == pytest.approx(3000.0, abs=1e-9)
    assert load.min() == pytest.approx(300.0, abs=1e-9)
    lx, ly, lz = model.load_vector(0.11)
    assert lx == 0.0 and lz == 0.0 and ly == pytest.approx(3000.0)


@pytest.mark.parametrize("name", ["head_size_series", "head_size_series_iso_motion"])
def test_head_size_series_has_its_stated_2_kN_sinusoid(cfg, name):
    """The abstract's 2 kN peak sinusoidal load: the peak exactly at the peak time, the minimum
    half a cycle later, and the raised cosine followed to 0.5 % of the swing in between."""
    from hipdyn.analysis.wear_compare import simulator_case
    from hipdyn.model.spatial import SpatialModel

    sim = cfg.simulator(name)
    assert sim.head_diameters == pytest.approx((0.022, 0.026, 0.028), rel=1e-15)
    case, _ = simulator_case(cfg, sim, 0.028)
    model = SpatialModel(case)
    t = np.linspace(0.0, 1.0, 20001)
    load = model.load_magnitude_array(t)
    assert load.max() == pytest.approx(2000.0, abs=1e-9)
    assert model.load_magnitude_array(np.array([0.3]))[0] == pytest.approx(2000.0, abs=1e-9)
    assert model.load_magnitude_array(np.array([0.8]))[0] == pytest.approx(300.0, abs=1e-9)
    exact = 300.0 + 1700.0 * 0.5 * (1.0 + np.cos(2.0 * np.pi * (t - 0.3)))
    assert np.max(np.abs(load - exact)) < 0.005 * 1700.0
    fe, aa, ie = model.angles(t)
    if name == "head_size_series":
        assert np.all(aa == 0.0) and np.all(ie == 0.0)
    else:  # the ISO rotations of docs/spatial.md, section 1
        assert math.degrees(aa.max()) == pytest.approx(7.0) and math.degrees(aa.min()) == pytest.approx(-4.0)
        assert math.degrees(ie.max()) == pytest.approx(2.0) and math.degrees(ie.min()) == pytest.approx(-10.0)


def test_sinusoid_points_hold_the_peak_and_the_minimum():
    from hipdyn.config.simulators import sinusoid_points

    t, f = sinusoid_points(2000.0, 300.0, 0.95, 1.0, 8)
    assert list(t) == sorted(t) and all(0.0 <= x < 1.0 for x in t)
    at = {round(x, 12): y for x, y in zip(t, f)}
    assert len(at) == 8
    assert at[0.95] == 2000.0
    assert at[0.45] == 300.0  # half a cycle from the peak: the minimum, exactly
    assert at[0.2] == pytest.approx(1150.0, rel=1e-12)  # a quarter cycle later: the mean


def _with(data, name, edit):
    d = copy.deepcopy(data)
    edit(d["simulators"][name])
    return d


@pytest.mark.parametrize("edit, key", [
    (lambda s: s.update(frequency_Hz=math.nan), "simulators.saikko_1994.frequency_Hz: nan must be finite"),
    (lambda s: s.update(radial_clearance_um=-150.0), "simulators.saikko_1994.radial_clearance_um: -150"),
    (lambda s: s.update(wear_factor_mm3_per_Nm=-8e-8), "simulators.saikko_1994.wear_factor_mm3_per_Nm: -8e-08"),
    (lambda s: s.update(cycles=1), "simulators.saikko_1994.cycles: 1 must be in [2, 20]"),
    (lambda s: s.update(base="fig99"), "simulators.saikko_1994.base: 'fig99' is not in cases"),
    (lambda s: s.update(couple="ceramic_on_wood"), "simulators.saikko_1994.couple: 'ceramic_on_wood' must be one of"),
    (lambda s: s.update(head_diameters_mm=[32.0, 32.0]), "simulators.saikko_1994.head_diameters_mm: [32.0, 32.0] gives"),
    (lambda s: s.update(speed=3), "simulators.saikko_1994.speed: unknown key"),
    (lambda s: s["motion"]["flexion_extension"].update(amplitude_deg=-5.0),
     "simulators.saikko_1994.motion.flexion_extension.amplitude_deg: -5"),
    (lambda s: s["motion"]["flexion_extension"].update(phase_deg=30.0),
     "simulators.saikko_1994.motion.flexion_extension.phase_deg: 30.0 must be 0"),
    (lambda s: s["motion"].update(circumduction={"mean_deg": 0.0, "amplitude_deg": 1.0}),
     "simulators.saikko_1994.motion.circumduction: unknown key"),
    (lambda s: s["load"].update(axis="anterior_posterior"), "simulators.saikko_1994.load.axis: 'anterior_posterior'"),
    (lambda s: s["load"].update(force_N=[300.0, math.nan, 1500.0, 3000.0, 300.0, 300.0]),
     "simulators.saikko_1994.load.force_N[1]: nan must be finite"),
    (lambda s: s["load"].update(force_N=[300.0, -3000.0, 1500.0, 3000.0, 300.0, 300.0]),
     "simulators.saikko_1994.load.force_N[1]: -3000"),
    (lambda s: s["load"].update(time_s=[0.0, 0.3, 0.11, 0.5, 0.62, 0.8]),
     "simulators.saikko_1994.load: load_time_s: [0.0, 0.3, 0.11, 0.5, 0.62, 0.8] must be strictly increasing"),
    (lambda s: s["load"].pop("time_s"), "simulators.saikko_1994.load.time_s: missing key (shape: points)"),
    (lambda s: s["load"].pop("shape"), "simulators.saikko_1994.load: "),
])
def test_bad_simulator_keys_are_refused_in_one_line(data, edit, key):
    with pytest.raises(ConfigError) as exc:
        Config(_with(data, "saikko_1994", edit))
    msg = str(exc.value)
    assert msg.startswith(key), msg
    assert "\n" not in msg


@pytest.mark.parametrize("edit, key", [
    (lambda s: s["load"].update(minimum_N=2500.0), "simulators.head_size_series.load.minimum_N: 2500.0 must be below"),
    (lambda s: s["load"].update(peak_time_s=1.2), "simulators.head_size_series.load.peak_time_s: 1.2 must be within"),
    (lambda s: s["load"].update(peak_N=math.nan), "simulators.head_size_series.load.peak_N: nan must be finite"),
    (lambda s: s["load"].pop("peak_N"), "simulators.head_size_series.load.peak_N: missing key (shape: sinusoidal)"),
    (lambda s: s["load"].update(gait_csv="x.csv"), "simulators.head_size_series.load.shape: 'sinusoidal' and gait_csv"),
])
def test_bad_sinusoid_keys_are_refused_in_one_line(data, edit, key):
    with pytest.raises(ConfigError) as exc:
        Config(_with(data, "head_size_series", edit))
    assert str(exc.value).startswith(key), str(exc.value)


def test_an_unknown_simulator_is_refused(cfg):
    with pytest.raises(ConfigError, match=r"^simulator: 'stanmore' is not in simulators \(known: saikko_1994, "):
        cfg.simulator("stanmore")


def _gait_csv(path, times):
    rows = ["time_s,fe_deg,aa_deg,ie_deg,fx_N,fy_N,fz_N"]
    for t in times:
        w = 2.0 * math.pi * t
        rows.append(f"{t!r},{3.5 + 21.5 * math.cos(w)!r},0,0,0,{1150.0 + 850.0 * math.cos(w)!r},0")
    path.write_text("\n".join(rows) + "\n")


def _csv_config(tmp_path, data, times):
    d = _with(data, "saikko_1994", lambda s: s.update(load={"axis": "superior_inferior", "gait_csv": "sim.csv"}))
    _gait_csv(tmp_path / "sim.csv", times)
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(d))
    return tmp_path / "config.yaml"


def test_an_evenly_sampled_gait_csv_drives_the_simulator(tmp_path, data):
    from hipdyn.analysis.wear_compare import simulator_case
    from hipdyn.model.spatial import SpatialModel

    cfg = load_config(_csv_config(tmp_path, data, [k / 50 for k in range(51)]))
    sim = cfg.simulator("saikko_1994")
    assert sim.gait is not None
    assert sim.moved_axes == ("flexion_extension",)
    case, _ = simulator_case(cfg, sim, 0.032)
    load = SpatialModel(case).load_magnitude_array(np.linspace(0.0, 1.0, 1001))
    assert load.max() == pytest.approx(2000.0, rel=1e-3)


def test_a_gait_csv_with_a_gap_in_time_is_refused(tmp_path, data):
    times = [k / 50 for k in range(51) if k not in (20, 21)]  # 0.38 s -> 0.44 s: a gap
    with pytest.raises(ConfigError) as exc:
        load_config(_csv_config(tmp_path, data, times))
    msg = str(exc.value)
    assert "simulators.saikko_1994.load.gait_csv: sim.csv: a gap in time: samples 20 and 21" in msg, msg
    assert "0.06 s apart, the file's step is 0.02 s" in msg and "\n" not in msg


def test_the_simulators_do_not_change_the_cases(data):
    """The section adds inputs; the cases' recorded configuration (the datasets' fingerprint) is
    the same with and without it."""
    with_sims = Config(copy.deepcopy(data))
    without = copy.deepcopy(data)
    without.pop("simulators")
    without.pop("worn_cup")  # its entries name simulators
    without = Config(without)
    for name in with_sims.case_names:
        assert with_sims.case_yaml(name) == without.case_yaml(name)


def _run(sim, head, cm="hertz", **kw):
    row = {"simulator": sim, "head_diameter_mm": head, "contact_model": cm, "cycles": 2.0, "settling": 0.0,
           "load_sliding_Nm": 20.0, "work_volume_Nm": 18.0, "cs_work_volume_Nm": 0.0, "area_sliding_m3": 4e-6,
           "cs_mean": 0.0, "peak_load_N": 2000.0, "n_steps": 1.0, "wall_time_s": 1.0, "integrals_time_s": 1.0}
    row.update(kw)
    return row


def test_comparison_table_ratios_and_saikko_mass():
    """The table's numbers from hand-made runs: Saikko's mass k x integral x 1e6 x density, the
    head-size ratios V(28) / V(22) per law beside 32 / 23, and no ratio for a law that gives no
    wear at either head (no cross-shear)."""
    from hipdyn.analysis.wear_compare import comparison_table
    from hipdyn.report import wear_compare_html

    runs = [_run("saikko_1994", 32.0, load_sliding_Nm=30.0, work_volume_Nm=27.0),
            _run("head_size_series", 22.0), _run("head_size_series", 26.0),
            _run("head_size_series", 28.0, load_sliding_Nm=25.0, work_volume_Nm=27.0, area_sliding_m3=7e-6)]
    table = {(r["test"], r["quantity"]): r for r in comparison_table(runs)}
    saikko = table[("saikko_1994", "Archard volume law, mg per 10^6 cycles")]
    assert saikko["ours"] == pytest.approx(8e-8 * 30.0 * 1e6 * 0.935, rel=1e-12)
    assert saikko["ratio"] == pytest.approx(saikko["ours"] / 4.1, rel=1e-12)
    r = table[("head_size_series", "V(28)/V(22), Archard volume law (any k)")]
    assert r["ours"] == pytest.approx(1.25) and r["published"] == pytest.approx(32.0 / 23.0)
    assert table[("head_size_series", "V(28)/V(22), Archard map (any k)")]["ours"] == pytest.approx(1.5)
    assert table[("head_size_series", "V(28)/V(22), area law V = C A S (any C)")]["ours"] == pytest.approx(1.75)
    assert math.isnan(table[("head_size_series", "V(28)/V(22), wear factor k_cs CS (any k_cs)")]["ours"])
    page = wear_compare_html(list(table.values()))
    assert page.startswith('<table class="hipdyn" id="wear-compare">') and page.count("<tr>") == len(table) + 1
    assert "V(28)/V(22), area law V = C A S (any C)" in page and "<td>1.75</td>" in page


def _runs_files(tmp_path, cfg) -> Path:
    """A runs folder with made-up runs of every simulator of ``cfg``, as hipdyn wear-compare writes them."""
    from hipdyn.analysis.wear_compare import RUN_FIELDS
    from hipdyn.io.tables import write_csv

    heads = {"saikko_1994": [(32.0, {"load_sliding_Nm": 30.0})]}
    for name in cfg.simulators:
        rows = [_run(name, d, **kw) for d, kw in heads.get(name, [(22.0, {}), (28.0, {"load_sliding_Nm": 26.0})])]
        write_csv(rows, RUN_FIELDS, tmp_path / "runs" / name / "runs.csv")
    return tmp_path / "runs"


def test_the_runs_files_read_back_bit_for_bit(tmp_path, cfg):
    from hipdyn.io.wear_compare import read_runs

    runs = _runs_files(tmp_path, cfg)
    rows = read_runs(runs / "head_size_series" / "runs.csv", simulator="head_size_series")
    assert rows == [_run("head_size_series", 22.0), _run("head_size_series", 28.0, load_sliding_Nm=26.0)]
    with pytest.raises(ValueError, match=r"runs\.csv', line 2: simulator 'head_size_series', not 'saikko_1994'"):
        read_runs(runs / "head_size_series" / "runs.csv", simulator="saikko_1994")


def test_the_table_job_needs_the_runs_of_every_simulator_and_no_other(tmp_path, cfg):
    """hipdyn.runs.wear_compare.wear_compare_table: a simulator of the configuration without runs
    is a KeyError naming it, runs of a simulator it does not have a ConfigError naming that."""
    from hipdyn.runs.wear_compare import wear_compare_table

    runs = _runs_files(tmp_path, cfg)
    files = {name: runs / name / "runs.csv" for name in cfg.simulators}
    assert {r["test"] for r in wear_compare_table(cfg, files)} == set(cfg.simulators)
    with pytest.raises(KeyError, match="saikko_1994"):
        wear_compare_table(cfg, {k: v for k, v in files.items() if k != "saikko_1994"})
    with pytest.raises(ConfigError, match=r"simulator: 'stanmore' is not in simulators"):
        wear_compare_table(cfg, {**files, "stanmore": files["saikko_1994"]})


def test_wear_compare_table_gathers_the_runs_of_every_simulator(tmp_path, cfg, capsys):
    from hipdyn.cli import main

    runs = _runs_files(tmp_path, cfg)
    assert main(["wear-compare-table", "--config", str(CONFIG), "--runs", str(runs)]) == 0
    text = (runs / "table.csv").read_text()
    assert '"V(28)/V(22), Archard volume law (any k)",1.3,' in text
    assert {r.split(",")[0] for r in text.splitlines()[1:]} == {"saikko_1994", "head_size_series",
                                                               "head_size_series_iso_motion",
                                                               "head_size_series_open_paths"}
    assert capsys.readouterr().out.strip().endswith(f"-> {runs / 'table.csv'}")


def test_wear_compare_table_names_a_missing_runs_file(tmp_path, cfg, capsys):
    from hipdyn.cli import main

    runs = _runs_files(tmp_path, cfg)
    (runs / "head_size_series" / "runs.csv").unlink()
    assert main(["wear-compare-table", "--config", str(CONFIG), "--runs", str(runs)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"hipdyn: error: {str(runs / 'head_size_series' / 'runs.csv')!r}: no such runs file (1 of "
                   f"{len(cfg.simulators)} missing; run hipdyn wear-compare SIMULATOR)"]
    assert not (runs / "table.csv").exists()


def test_wear_compare_runs_a_simulator_and_writes_its_runs(tmp_path, data, capsys):
    """hipdyn wear-compare on one 28 mm head of the head-size series at 10 Hz (two 0.1 s cycles,
    a couple without a liner: the Hertz field only; a few seconds): one row, read back bit for
    bit, the peak of the 2 kN sinusoid, no cross-shear under flexion alone, and the Archard map
    within 20 % of Archard's volume law."""
    from hipdyn.cli import main
    from hipdyn.io.wear_compare import read_runs

    def small(s):
        s.update(head_diameters_mm=[28.0], frequency_Hz=10.0, couple="ceramic_on_ceramic")
        s["load"]["peak_time_s"] = 0.03

    d = _with(data, "head_size_series", small)
    d["simulators"] = {"head_size_series": d["simulators"]["head_size_series"]}
    d.pop("worn_cup")  # its entries name other simulators
    config = tmp_path / "config.yaml"
    config.write_text(yaml.safe_dump(d, sort_keys=False))
    out = tmp_path / "runs" / "head_size_series" / "runs.csv"
    assert main(["wear-compare", "head_size_series", "--config", str(config), "--out", str(out)]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == f"head_size_series: 1 runs -> {out}"
    (row,) = read_runs(out, simulator="head_size_series")
    assert row["contact_model"] == "hertz" and row["head_diameter_mm"] == 28.0 and row["cycles"] == 2.0
    assert row["peak_load_N"] == pytest.approx(2000.0) and row["cs_mean"] == 0.0
    assert 0.8 < row["work_volume_Nm"] / row["load_sliding_Nm"] < 1.2
    assert main(["wear-compare-table", "--config", str(config), "--runs", str(tmp_path / "runs")]) == 0
    assert (tmp_path / "runs" / "table.csv").read_text().splitlines() == [
        "test,contact_model,quantity,ours,published,ratio,what_differs"]  # no 22 mm head: no ratio


def test_wear_compare_refuses_an_unknown_simulator_in_one_line(tmp_path, capsys):
    from hipdyn.cli import main

    out = tmp_path / "runs.csv"
    assert main(["wear-compare", "stanmore", "--config", str(CONFIG), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["hipdyn: config error: simulator: 'stanmore' is not in simulators (known: saikko_1994, "
                   "head_size_series, head_size_series_iso_motion, head_size_series_open_paths)"]
    assert not out.exists()


def test_the_spatial_model_runs_under_saikkos_inputs_in_the_flexion_plane(cfg):
    """Flexion alone and the load along the superior axis: every out-of-plane term is an exact
    zero (docs/spatial.md, section 3), so 20 ms of the run stay in the x-y plane to the bit,
    in contact, loaded as the simulator's waveform says."""
    import dataclasses

    from hipdyn.analysis.wear_compare import simulator_case
    from hipdyn.engines.spatial import simulate_spatial_with
    from hipdyn.model.spatial import SpatialModel

    case, _ = simulator_case(cfg, cfg.simulator("saikko_1994"), 0.032)
    case = dataclasses.replace(case, base=dataclasses.replace(case.base, t_end=0.02))
    traj = simulate_spatial_with(case, None)
    assert traj.grid_t[-1] == pytest.approx(0.02, abs=1e-4)
    assert np.all(traj.grid_z[2] == 0.0) and np.all(traj.grid_z[5] == 0.0)
    d = SpatialModel(case).derived(traj.grid_t, traj.grid_z, traj.grid_contact, traj.grid_vimp)
    assert np.all(d["n"][2] == 0.0) and np.all(d["omega"][:2] == 0.0)
    assert d["in_contact"][-50:].all()
    assert d["load"][0] == pytest.approx(300.0) and d["load"].max() > 300.0


def test_the_table_reads_back_for_the_report(tmp_path):
    from hipdyn.analysis.wear_compare import TABLE_FIELDS, comparison_table
    from hipdyn.io.tables import write_csv
    from hipdyn.io.wear_compare import read_table
    from hipdyn.report import wear_compare_html

    runs = [_run("head_size_series", 22.0, cs_mean=0.01), _run("head_size_series", 28.0, load_sliding_Nm=26.0)]
    table = comparison_table(runs)
    write_csv(table, TABLE_FIELDS, tmp_path / "table.csv")
    back = read_table(tmp_path / "table.csv")
    assert wear_compare_html(back) == wear_compare_html(table)


def test_a_simulator_run_gives_each_law_its_integrals(data):
    """One head of the head-size series, 2 cycles, on a coarse grid: both contact models, no
    cross-shear under flexion alone, and each map's Archard volume within 20 % of Archard's
    volume law over the same cycle (they differ by the field laid on the sphere and each cell's
    own sliding speed)."""
    from hipdyn.analysis.wear_compare import run_simulator

    d = _with(data, "head_size_series", lambda s: s.update(head_diameters_mm=[28.0]))
    rows = run_simulator(Config(d), "head_size_series", grid_cells=(18, 36))
    assert [r["contact_model"] for r in rows] == ["hertz", "elastic_foundation"]
    for r in rows:
        assert r["head_diameter_mm"] == 28.0 and r["peak_load_N"] == pytest.approx(2000.0)
        assert r["cs_mean"] == 0.0 and r["cs_work_volume_Nm"] == 0.0
        assert 0.8 < r["work_volume_Nm"] / r["load_sliding_Nm"] < 1.2
        assert r["area_sliding_m3"] > 0.0
    assert rows[0]["load_sliding_Nm"] == rows[1]["load_sliding_Nm"]  # one run, two fields


def test_a_simulators_liner_thickness_reaches_its_elastic_foundation(data):
    """simulators.NAME.liner_thickness_mm is the thickness of the elastic foundation its runs
    use (the couple's 5 mm without it); Hertz's field has none."""
    from hipdyn.analysis.wear_compare import contact_models, simulator_case

    d = _with(data, "saikko_1994", lambda s: s.update(liner_thickness_mm=3.0))
    for cfg, h in ((Config(d), 3e-3), (Config(data), 5e-3)):
        sim = cfg.simulator("saikko_1994")
        case, _ = simulator_case(cfg, sim, sim.head_diameters[0])
        models = contact_models(case, sim.couple, sim.liner_thickness)
        assert models["elastic_foundation"].thickness == pytest.approx(h) and not hasattr(models["hertz"], "thickness")
