"""Configuration checks: bad input is refused before any integration, naming key and value;
and the one schema (src/hipdyn/config/config.schema.yaml) that both the workflow and the
library apply."""

import copy
import re
import subprocess
import sys

import jsonschema
import pytest
import yaml

from hipdyn.config import Config, ConfigError, load_config
from hipdyn.config.schema import SCHEMA, SCHEMA_PATH, check, resolve

from helpers import CONFIG, ROOT, SMALL, SNAKEFILE, make_config


def _with_default(data, path, value):
    d = copy.deepcopy(data)
    node = d["defaults"]
    *parents, last = path
    for p in parents:
        node = node[p]
    node[last] = value
    return d


@pytest.mark.parametrize(
    "path, value, key_in_message",
    [
        (("geometry", "radial_clearance_um"), -50.0, "radial_clearance_um"),
        (("geometry", "radial_clearance_um"), 0.0, "radial_clearance_um"),
        (("geometry", "cup_radius_mm"), -20.0, "cup_radius_mm"),
        (("geometry", "radial_clearance_um"), 25000.0, "radial_clearance_um"),  # ball larger than cup
        (("contact", "restitution_coefficient"), 1.5, "restitution_coefficient"),
        (("friction", "static_coefficient"), -0.1, "static_coefficient"),
        (("friction", "dynamic_coefficient"), 0.2, "dynamic_coefficient"),  # c_d > c_f
        (("friction", "stribeck_velocity_m_per_s"), 0.0, "stribeck_velocity_m_per_s"),
        (("friction", "decay_s_per_m"), -1.0, "decay_s_per_m"),
        (("geometry", "cup_radius_mm"), "twenty", "cup_radius_mm"),
        (("geometry", "radius_mm"), 20.0, "radius_mm"),  # unknown key (typo)
    ],
)
def test_bad_defaults_are_refused_with_key_and_value(config_data, path, value, key_in_message):
    with pytest.raises(ConfigError) as err:
        Config(_with_default(config_data, path, value))
    msg = str(err.value)
    assert key_in_message in msg
    assert repr(value) in msg or str(value) in msg
    assert "\n" not in msg


def test_initial_position_outside_clearance(config_data):
    with pytest.raises(ConfigError, match=r"cases\.far\.initial.*0\.06.*inside the clearance"):
        make_config(config_data, far={"initial": {"x_mm": 0.0, "y_mm": 0.06}})


def test_unknown_case_key(config_data):
    with pytest.raises(ConfigError, match=r"cases\.typo\.geometry\.cup_radus_mm: unknown key.*14"):
        make_config(config_data, typo={"geometry": {"cup_radus_mm": 14.0}})


def test_unknown_top_level_key(config_data):
    d = copy.deepcopy(config_data)
    d["casess"] = {}
    with pytest.raises(ConfigError, match="casess: unknown top-level key"):
        Config(d)


def test_figure_naming_missing_case(config_data):
    d = copy.deepcopy(config_data)
    d["figures"]["fig08"] = ["fig08a", "nope"]
    with pytest.raises(ConfigError, match=r"figures\.fig08: case 'nope' is not in cases"):
        Config(d)


def test_yaml_exponent_hint(config_data):
    d = _with_default(config_data, ("material", "youngs_modulus_Pa"), "3.58e11")
    with pytest.raises(ConfigError, match=r"youngs_modulus_Pa: '3.58e11' must be a number \(YAML"):
        Config(d)


def test_cli_refuses_bad_config_before_running(tmp_path, config_data):
    bad = _with_default(config_data, ("geometry", "radial_clearance_um"), -5.0)
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(bad))
    out = tmp_path / "out.nc"
    res = subprocess.run(
        [sys.executable, "-m", "hipdyn", "run", "fig08a", "--config", str(p), "--out", str(out)],
        capture_output=True, text=True, timeout=120,
    )
    assert res.returncode == 2
    assert "defaults.geometry.radial_clearance_um: -5.0 must be > 0" in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1
    assert not out.exists()


def test_case_fingerprint_is_canonical_safe_dump_yaml():
    """The fingerprint text (stored in every dataset, hashed into the Snakemake params) is
    exactly yaml.safe_dump(sort_keys=True) of the merged case, whichever emitter wrote it,
    for every case and every study point of the shipped configuration."""
    cfg = load_config(CONFIG)
    configs = [cfg] + [cfg.study_config(name) for name in cfg.studies]
    n = 0
    for c in configs:
        for name in c.case_names:
            assert c.case_yaml(name) == yaml.safe_dump(c.case_config(name), sort_keys=True), name
            n += 1
    assert n > 60


# ---------------------------------------------------------------------------------------
# one schema: the workflow and the library check with the same file
# ---------------------------------------------------------------------------------------
def _workflow_text() -> str:
    """The Snakefile and every rule file it includes."""
    text = SNAKEFILE.read_text()
    for inc in re.findall(r'^include:\s*"([^"]+)"', text, flags=re.M):
        text += "\n" + (ROOT / inc).read_text()
    return text


def test_snakemake_validates_with_the_package_schema():
    """The workflow's validate() is given hipdyn.config.schema.SCHEMA_PATH, not a path of its
    own, and no other schema file is left in the repository."""
    text = _workflow_text()
    calls = re.findall(r"validate\(\s*config\s*,\s*([^,)]+)", text)
    assert calls, "the workflow no longer validates its configuration with a schema"
    for arg in calls:
        assert "SCHEMA_PATH" in arg and not re.search(r"[\"']", arg), f"validate(config, {arg.strip()}): not SCHEMA_PATH"
    assert re.search(r"^from hipdyn\.config\.schema import [^\n]*\bSCHEMA_PATH\b", text, flags=re.M), \
        "SCHEMA_PATH is not imported from hipdyn.config.schema"
    literal = re.search(r"[\"'][^\"'\n]*schema[^\"'\n]*\.(?:ya?ml|json)[\"']", text)
    assert literal is None, f"the workflow names a schema file of its own: {literal.group(0)}"
    others = [p for d in ("workflow", "config", "src") for p in (ROOT / d).rglob("*schema*")
              if p.is_file() and p.suffix in (".yaml", ".yml", ".json") and p != SCHEMA_PATH]
    assert others == [], f"a second schema file: {others}"
    assert SCHEMA_PATH.is_relative_to(ROOT / "src" / "hipdyn"), "the schema must ship with the package"


@pytest.mark.parametrize("path", [CONFIG, SMALL], ids=["config.yaml", "config-small.yaml"])
def test_schema_and_library_accept_the_project_configs(path):
    data = yaml.safe_load(path.read_text())
    jsonschema.Draft202012Validator(SCHEMA).validate(data)
    check(data)
    Config(data)


DELETE = object()


def _set(data, path, value):
    node = data
    for p in path[:-1]:
        node = node.setdefault(p, {}) if isinstance(node, dict) else node[p]
    if value is DELETE:
        del node[path[-1]]
    else:
        node[path[-1]] = value


# (path, value, where jsonschema reports it, how hipdyn's message starts)
BAD = [
    (("defaults", "geometry", "cup_radius_mm"), "20", "defaults.geometry.cup_radius_mm", "defaults.geometry.cup_radius_mm: '20' must be a number"),
    (("defaults", "geometry", "cup_radius_mm"), True, "defaults.geometry.cup_radius_mm", "defaults.geometry.cup_radius_mm: True must be a number"),
    (("defaults", "solver", "max_steps"), 1.5, "defaults.solver.max_steps", "defaults.solver.max_steps: 1.5 must be an integer"),
    (("defaults", "solver", "max_steps"), 0, "defaults.solver.max_steps", "defaults.solver.max_steps: 0 must be > 0"),
    (("defaults", "material", "poisson_ratio"), 0.6, "defaults.material.poisson_ratio", "defaults.material.poisson_ratio: 0.6 must be in (-1, 0.5)"),
    (("defaults", "contact", "restitution_coefficient"), 0.0, "defaults.contact.restitution_coefficient", "defaults.contact.restitution_coefficient: 0.0 must be in (0, 1]"),
    (("defaults", "contact", "damping_law"), "kelvin_voigt", "defaults.contact.damping_law", "defaults.contact.damping_law: 'kelvin_voigt' must be one of"),
    (("defaults", "solver", "engine"), "euler", "defaults.solver.engine", "defaults.solver.engine: 'euler' must be one of"),
    (("defaults", "solver", "free", "rtol"), -1e-8, "defaults.solver.free.rtol", "defaults.solver.free.rtol: -1e-08 must be > 0"),
    (("defaults", "material", "density_kg_per_m3"), DELETE, "defaults.material", "defaults.material.density_kg_per_m3: missing key"),
    (("defaults", "solver", "contact", "max_step_s"), DELETE, "defaults.solver.contact", "defaults.solver.contact.max_step_s: missing key"),
    (("defaults", "initial"), DELETE, "defaults", "defaults.initial: missing key"),
    (("cases", "fig08a", "initial", "z_mm"), 0.0, "cases.fig08a.initial", "cases.fig08a.initial.z_mm: unknown key"),
    (("cases", "fig08a", "time", "end_s"), -1.0, "cases.fig08a.time.end_s", "cases.fig08a.time.end_s: -1.0 must be > 0"),
    (("cases", "fig08a"), 5, "cases.fig08a", "cases.fig08a: 5 must be a mapping or empty"),
    (("cases", "a/b"), {}, "cases", "cases: the name 'a/b' must match"),
    (("cases",), {}, "cases", "cases: {} must have at least 1 entries"),
    (("iso14242", "load_time_s"), [0.0], "iso14242.load_time_s", "iso14242.load_time_s: [0.0] must have at least 2 items"),
    (("iso14242", "load_force_N", 1), -5.0, "iso14242.load_force_N.1", "iso14242.load_force_N[1]: -5.0 must be >= 0"),
    (("iso14242", "period_s"), DELETE, "iso14242", "iso14242.period_s: missing key"),
    (("analysis", "bins"), [1, 2], "analysis", "analysis.bins: unknown key"),
    (("table2", 0, "p_dyn_MPa"), DELETE, "table2.0", "table2[0].p_dyn_MPa: missing key"),
    (("figures", "table3"), ["fig08a"], "figures", "figures.table3: unknown name"),
    (("figures", "fig99"), ["fig08a"], "figures", "figures.fig99: unknown name (value ['fig08a']); allowed: fig04, fig06"),
    (("studies", "../x"), {}, "studies", "studies: the name '../x' must match"),
    (("analysis", "alpha_bins_deg", 0), -200.0, "analysis.alpha_bins_deg.0", "analysis.alpha_bins_deg[0]: -200.0 must be in [-180, 180]"),
    (("figures", "fig08"), [], "figures.fig08", "figures.fig08: [] must have at least 1 items"),
    (("archive",), {"title": ""}, "archive.title", "archive.title: '' must not be empty"),
    (("colour",), "blue", "(top level)", "colour: unknown top-level key"),
    (("wear", "fig08a", "couple"), "teflon_on_steel", "wear.fig08a.couple", "wear.fig08a.couple: 'teflon_on_steel' must be one of"),
    (("wear", "fig08a", "cycles"), 1, "wear.fig08a.cycles", "wear.fig08a.cycles: 1 must be >= 2"),
    (("wear", "fig08a", "cycles"), 2.5, "wear.fig08a.cycles", "wear.fig08a.cycles: 2.5 must be an integer"),
    (("wear", "fig08a", "head_diameter_mm"), 0.0, "wear.fig08a.head_diameter_mm", "wear.fig08a.head_diameter_mm: 0.0 must be > 0"),
    (("wear", "fig08a", "wear_factor_mm3_per_Nm"), -8e-8, "wear.fig08a.wear_factor_mm3_per_Nm", "wear.fig08a.wear_factor_mm3_per_Nm: -8e-08 must be > 0"),
    (("wear", "fig08a", "cycles"), DELETE, "wear.fig08a", "wear.fig08a.cycles: missing key"),
    (("wear", "fig08a", "colour"), "red", "wear.fig08a", "wear.fig08a.colour: unknown key"),
    (("wear", "fig08a", "engine"), "rk4", "wear.fig08a.engine", "wear.fig08a.engine: 'rk4' must be one of"),
    (("wear", "fig08a", "cup_inclination_deg"), 90.0, "wear.fig08a.cup_inclination_deg", "wear.fig08a.cup_inclination_deg: 90.0 must be in [0, 80]"),
    (("wear", "fig08a", "cup_anteversion_deg"), -31, "wear.fig08a.cup_anteversion_deg", "wear.fig08a.cup_anteversion_deg: -31 must be in [-30, 60]"),
    (("wear", "a/b"), {"couple": "ceramic_on_polyethylene", "head_diameter_mm": 32.0, "cycles": 3}, "wear", "wear: the name 'a/b' must match"),
    (("simulators", "saikko_1994", "radial_clearance_um"), -150.0, "simulators.saikko_1994.radial_clearance_um",
     "simulators.saikko_1994.radial_clearance_um: -150.0 must be in (0, 1000]"),
    (("simulators", "saikko_1994", "frequency_Hz"), 0.0, "simulators.saikko_1994.frequency_Hz",
     "simulators.saikko_1994.frequency_Hz: 0.0 must be in (0, 10]"),
    (("simulators", "saikko_1994", "load", "axis"), "medial", "simulators.saikko_1994.load.axis",
     "simulators.saikko_1994.load.axis: 'medial' must be one of"),
    (("simulators", "saikko_1994", "lubricant"), DELETE, "simulators.saikko_1994",
     "simulators.saikko_1994.lubricant: missing key"),
    (("simulators", "head_size_series", "motion", "internal_external"), {"mean_deg": 0.0},
     "simulators.head_size_series.motion.internal_external",
     "simulators.head_size_series.motion.internal_external.amplitude_deg: missing key"),
    (("simulators", "head_size_series", "load", "minimum_N"), -300.0, "simulators.head_size_series.load.minimum_N",
     "simulators.head_size_series.load.minimum_N: -300.0 must be in [0, 20000]"),
    (("simulators", "a/b"), {}, "simulators", "simulators: the name 'a/b' must match"),
]


@pytest.mark.parametrize("path, value, where, message", BAD, ids=[".".join(map(str, b[0])) + ("-del" if b[1] is DELETE else "") for b in BAD])
def test_schema_and_library_refuse_the_same_bad_values(config_data, path, value, where, message):
    """Each bad value is refused by jsonschema on the schema file (what Snakemake runs) and
    by hipdyn's own interpreter of the same file, each naming where it is."""
    data = copy.deepcopy(config_data)
    data.setdefault("archive", {})
    _set(data, path, value)
    errors = list(jsonschema.Draft202012Validator(SCHEMA).iter_errors(data))
    assert errors, f"{path} = {value!r} passed jsonschema"
    paths = {".".join(map(str, e.absolute_path)) or "(top level)" for e in errors}
    assert where in paths, paths
    with pytest.raises(ConfigError) as err:
        check(data)
    assert str(err.value).startswith(message), str(err.value)
    assert "\n" not in str(err.value)
    with pytest.raises(ConfigError, match=re.escape(message)):
        Config(data)


def test_figure_names_are_the_figure_notebooks():
    """The figures the configuration may name (the schema's list) are the notebooks
    notebooks/figNN.ipynb the workflow builds, so that the CLI and the workflow refuse the
    same figure names."""
    names = SCHEMA["properties"]["figures"]["propertyNames"]["enum"]
    assert names == sorted(p.stem for p in (ROOT / "notebooks").glob("fig[0-9]*.ipynb"))


def _uncovered(case_node, req_node, path="defaults"):
    """Properties of the case schema ``case_node`` that the requirements ``req_node`` (the
    ``defaults`` entry) do not require, as dotted paths (recursively)."""
    case_node = resolve(case_node)
    props = case_node.get("properties")
    if not props:
        return []
    req_node = resolve(req_node)
    missing = [f"{path}.{k}" for k in props if k not in req_node.get("required", ())]
    extra = [f"{path}.{k} (required, not a property)" for k in req_node.get("required", ()) if k not in props]
    for key, sub in props.items():
        missing += _uncovered(sub, req_node.get("properties", {}).get(key, {}), f"{path}.{key}")
    return missing + extra


def _defaults_requirements(schema):
    """The ``defaults`` entry without its ``$ref`` to the case: the required lists."""
    merged = {"required": [], "properties": {}}
    for part in schema["properties"]["defaults"]["allOf"]:
        if "$ref" not in part:
            merged["required"] += part.get("required", [])
            merged["properties"].update(part.get("properties", {}))
    return merged


def test_defaults_require_every_case_parameter():
    """`defaults` is complete: its required lists name every property of $defs/case, down
    to the solver modes, so that every case gets every parameter from defaults."""
    assert {"$ref": "#/$defs/case"} in SCHEMA["properties"]["defaults"]["allOf"]
    assert _uncovered(SCHEMA["$defs"]["case"], _defaults_requirements(SCHEMA)) == []
    # the check is not vacuous: a parameter left out of the required lists is found
    schema = copy.deepcopy(SCHEMA)
    for part in schema["properties"]["defaults"]["allOf"]:
        if "$ref" not in part:
            part["properties"]["material"]["required"].remove("density_kg_per_m3")
    assert _uncovered(schema["$defs"]["case"], _defaults_requirements(schema)) == ["defaults.material.density_kg_per_m3"]


def test_duplicate_yaml_key_is_refused_naming_file_line_and_key(tmp_path):
    """YAML keeps the last of two equal keys silently; the configuration refuses it."""
    from hipdyn.config import load_config

    text = (CONFIG.read_text()
            .replace("  fig08b: {initial: {x_mm: 0.01, y_mm: 0.0489}}\n",
                     "  fig08b: {initial: {x_mm: 0.01, y_mm: 0.0489}}\n  fig08b: {initial: {x_mm: 0.0, y_mm: 0.02}}\n"))
    p = tmp_path / "dup.yaml"
    p.write_text(text)
    line = text.splitlines().index("  fig08b: {initial: {x_mm: 0.0, y_mm: 0.02}}") + 1
    with pytest.raises(ConfigError) as err:
        load_config(p)
    msg = str(err.value)
    assert f"{p}, line {line}: key 'fig08b' appears twice" in msg and "\n" not in msg


def test_libyaml_and_python_parsers_read_the_same_documents():
    """Configurations are parsed by libyaml when PyYAML has it, by PyYAML's own parser when
    libyaml refuses the text (for its messages): both must build the same objects from every
    YAML file of the project, and both refuse a duplicate key at the same line."""
    from hipdyn.config import loading

    if loading._FastUniqueKeyLoader is loading._UniqueKeyLoader:
        pytest.skip("PyYAML without libyaml: one parser only")
    files = sorted({*ROOT.glob("config/**/*.yaml"), *ROOT.glob("profiles/**/*.yaml"), *ROOT.glob("src/**/*.yaml")})
    assert CONFIG in files and len(files) >= 3
    for f in files:
        text = f.read_text()
        assert loading._parse(loading._FastUniqueKeyLoader, text, f.name) == loading._parse(loading._UniqueKeyLoader, text, f.name), f
    dup = "a: 1\nb:\n  c: 2\n  c: 3\n"
    for cls in (loading._FastUniqueKeyLoader, loading._UniqueKeyLoader):
        with pytest.raises(ConfigError, match=r"^dup\.yaml, line 4: key 'c' appears twice in this mapping \(first at line 3\)"):
            loading._parse(cls, dup, "dup.yaml")


def test_table2_time_outside_a_case_span_is_refused(config_data):
    """Table 2 reads each of its cases at analysis.table2_time_s: a time outside a case's span
    would take the nearest sample silently."""
    d = copy.deepcopy(config_data)
    d["analysis"]["table2_time_s"] = 0.5  # the Table 2 cases end at 0.12 s
    with pytest.raises(ConfigError, match=r"analysis\.table2_time_s: 0\.5 s is outside the span of case 'table2_R14_c50' "
                                          r"of table2\[0\] \(0\.\.0\.12 s\)"):
        Config(d)


@pytest.mark.parametrize("run, message", [
    ({"no_such_case": {"couple": "ceramic_on_polyethylene", "head_diameter_mm": 32.0, "cycles": 3}},
     "wear.no_such_case: case 'no_such_case' is not in cases"),
    ({"fig08a": {"couple": "metal_on_polyethylene", "head_diameter_mm": 32.0, "cycles": 3}},
     "wear.fig08a.couple: 'metal_on_polyethylene' has no wear factor of checked source; give wear_factor_mm3_per_Nm"),
])
def test_wear_runs_are_cross_checked(config_data, run, message):
    data = copy.deepcopy(config_data)
    data["wear"] = run
    with pytest.raises(ConfigError) as err:
        Config(data)
    assert str(err.value) == message


def test_wear_couples_of_the_schema_are_the_models():
    from hipdyn.model.materials import COUPLES

    enum = SCHEMA["properties"]["wear"]["additionalProperties"]["properties"]["couple"]["enum"]
    assert sorted(enum) == sorted(COUPLES)
    data = {"couple": "metal_on_polyethylene", "head_diameter_mm": 32.0, "cycles": 3, "wear_factor_mm3_per_Nm": 1e-7}
    # the worn cups name the run of a couple with both a liner and a wear factor: left out here
    assert Config({**yaml.safe_load(CONFIG.read_text()), "wear": {"fig08a": data}, "worn_cup": {}}).wear_runs["fig08a"] == data
