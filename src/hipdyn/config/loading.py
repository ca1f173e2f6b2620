"""Configuration: read the YAML file, check every key and value, build :class:`Case` objects.

The file has ``defaults`` (the parameters of every case), ``cases`` (per-case overrides,
deep-merged onto the defaults), ``iso14242`` (the walking cycle), ``analysis``,
``table2`` and ``figures``.  Units are in the key names (``_mm``, ``_um``, ``_Pa``, ...);
inside the code everything is SI.

Every problem is reported as a :class:`ConfigError` whose one-line message names the key
(as a dotted path), the value and what is allowed, before any integration starts.
"""

from __future__ import annotations

import dataclasses
import math
import os
from pathlib import Path

import numpy as np
import yaml

from ..model.iso14242 import CycleError, WalkingCycle
from ..model.params import Case, ContactLaw, Equations, Friction, Geometry, Kinematics, Material, ModeSettings, Solver
from .limits import MAX_CONFIG_BYTES, MAX_YAML_DEPTH, MAX_YAML_NODES, InputTooLarge, quote, read_bounded
from .resources import WEAR_CONTACT_MAX_STEP_S, WEAR_OUTPUT_STEP_S, check_resources, check_wear_resources
from .schema import YAML_LOADER, ConfigError, check, deep_merge
from .studies import study_config_data, study_point_error, studies_of
from .simulators import simulators_of
from .wear_study import wear_study_of
from .worn_cup import worn_cups_of

#: YAML emitter of the case fingerprints: libyaml's when available, same text as yaml.SafeDumper
_YAML_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


class Config:
    """A checked configuration file.

    Parameters
    ----------
    data : dict
        The parsed YAML.
    """

    def __init__(self, data: dict, root=None):
        # the folder that paths in the file are relative to (its own; None: no file to read)
        self.root = None if root is None else Path(root)
        if not isinstance(data, dict):
            raise ConfigError(f"config: the file must hold a mapping, got {type(data).__name__}")
        check(data)  # keys, types and ranges: the one schema (hipdyn.config.schema)
        self.data = data
        self._check_analysis()
        self.cycle_data = data["iso14242"]
        self._cycle = self._build_cycle(1.0)
        self._check_references()
        # build every case now: every value error surfaces before any integration
        self._cases = {name: self._build_case(name) for name in data["cases"]}
        for name, case in self._cases.items():
            check_resources(case, f"cases.{name}")  # output grid, memory, step budget
        self._check_table2()
        self._check_studies()
        self.wear_study = wear_study_of(data, self._cases)  # None without a wear_study section
        self.simulators = simulators_of(data, self._cases, self.root)  # {} without a simulators section
        self.worn_cups = worn_cups_of(data, self.wear_runs, self.simulators)  # {} without a worn_cup section

    # -- public --------------------------------------------------------------------------
    @classmethod
    def from_file(cls, path) -> "Config":
        """Read and check a YAML configuration file (:func:`load_config`)."""
        return load_config(path)

    @property
    def case_names(self) -> list[str]:
        """The planar cases (``model: planar``, the default), in the file's order: the cases
        of the simulate rule, the figures, the tables and the studies."""
        return [n for n in self.data["cases"] if self.case_model(n) == "planar"]

    @property
    def spatial_case_names(self) -> list[str]:
        """The cases with ``model: spatial``, in the file's order (the target ``spatial``)."""
        return [n for n in self.data["cases"] if self.case_model(n) == "spatial"]

    def case_model(self, name: str) -> str:
        """``planar`` or ``spatial``: the ``model`` key of case ``name`` (or of the defaults)."""
        own = self.data["cases"].get(name) or {}
        return own.get("model", self.data["defaults"]["model"])

    def case(self, name: str) -> Case:
        """The :class:`Case` called ``name``, with its merged configuration as YAML
        (``config_yaml``, written when first asked for: a study of 10,000 points is checked
        without emitting 10,000 YAML texts)."""
        if name not in self._cases:
            raise ConfigError(f"case: {name!r} is not in cases (known: {', '.join(self.case_names)})")
        case = self._cases[name]
        if not case.config_yaml:
            case = self._cases[name] = dataclasses.replace(case, config_yaml=self.case_yaml(name))
        return case

    def case_config(self, name: str) -> dict:
        """The merged configuration of one case (what the case's dataset records)."""
        merged = deep_merge(self.data["defaults"], self.data["cases"][name] or {})
        # the analysis settings shape the stored alpha-bin statistics: part of the fingerprint
        return {"case": name, "parameters": merged, "iso14242": self.cycle_data, "analysis": self.analysis}

    def case_yaml(self, name: str) -> str:
        """The merged configuration of one case as canonical YAML (sorted keys): the text of
        ``yaml.safe_dump(..., sort_keys=True)``, written by libyaml's emitter when PyYAML has
        it (3x faster; loading a config fingerprints every case and study point)."""
        return yaml.dump(self.case_config(name), Dumper=_YAML_DUMPER, sort_keys=True)

    @property
    def figures(self) -> dict:
        return self.data.get("figures", {}) or {}

    @property
    def table2_rows(self) -> list:
        return self.data.get("table2", []) or []

    @property
    def wear_runs(self) -> dict:
        """case -> its wear run (``wear`` section): couple, head_diameter_mm, cycles and optional keys."""
        return self.data.get("wear", {}) or {}

    def simulator(self, name: str):
        """The :class:`hipdyn.config.simulators.Simulator` called ``name`` (section ``simulators``)."""
        if name not in self.simulators:
            raise ConfigError(f"simulator: {name!r} is not in simulators (known: {', '.join(self.simulators) or 'none'})")
        return self.simulators[name]

    def worn_cup(self, name: str):
        """The :class:`hipdyn.config.worn_cup.WornCup` called ``name`` (section ``worn_cup``)."""
        if name in self.worn_cups:
            return self.worn_cups[name]
        raise ConfigError(f"worn_cup: {name!r} is not in worn_cup (known: {', '.join(self.worn_cups) or 'none'})")

    @property
    def analysis(self) -> dict:
        return self.data.get("analysis", {}) or {}

    @property
    def cycle(self) -> WalkingCycle:
        return self._cycle

    # -- building ------------------------------------------------------------------------
    def _build_cycle(self, load_scale) -> WalkingCycle:
        c = self.cycle_data
        try:
            return WalkingCycle(
                period=float(c["period_s"]),
                load_times=tuple(float(v) for v in c["load_time_s"]),
                load_forces=tuple(float(v) for v in c["load_force_N"]),
                flexion_mean=math.radians(c["flexion_mean_deg"]),
                flexion_amplitude=math.radians(c["flexion_amplitude_deg"]),
                load_scale=float(load_scale),
            )
        except CycleError as exc:
            raise ConfigError(str(exc)) from None

    def _check_references(self):
        cases = self.data["cases"]
        spatial = set(self.spatial_case_names)

        def planar(where, n):
            if n not in cases:
                raise ConfigError(f"{where}: case {n!r} is not in cases")
            if n in spatial:
                raise ConfigError(f"{where}: case {n!r} has model: spatial; the article's figures, tables and "
                                  "studies take planar cases")

        for fig, names in self.figures.items():
            for n in names:
                planar(f"figures.{fig}", n)
        for i, row in enumerate(self.table2_rows):
            planar(f"table2[{i}].case", row["case"])
        for name, spec in (self.data.get("studies") or {}).items():
            if isinstance(spec, dict) and spec.get("base") in spatial:
                planar(f"studies.{name}.base", spec["base"])
        from ..model.materials import COUPLES

        for name, run in self.wear_runs.items():
            if name not in cases:
                raise ConfigError(f"wear.{name}: case {name!r} is not in cases")
            if COUPLES[run["couple"]].wear_factor_mm3_per_Nm is None and "wear_factor_mm3_per_Nm" not in run:
                raise ConfigError(f"wear.{name}.couple: {run['couple']!r} has no wear factor of checked source; "
                                  "give wear_factor_mm3_per_Nm")
            check_wear_resources(run["cycles"], self._cycle.period, WEAR_OUTPUT_STEP_S, WEAR_CONTACT_MAX_STEP_S,
                                 (f"wear.{name}.cycles",) * 3)
            if "gait_csv" in run and self.root is not None:
                from .gait import GaitError, read_gait_csv

                try:
                    read_gait_csv(self.gait_path(name), self._cycle.period, name=run["gait_csv"])
                except GaitError as exc:
                    raise ConfigError(f"wear.{name}.gait_csv: {exc}") from None

    def gait_path(self, run: str):
        """The gait CSV file of wear run ``run`` (its ``gait_csv``, relative to the
        configuration file's folder), or None."""
        g = self.wear_runs.get(run, {}).get("gait_csv")
        if g is None:
            return None
        return Path(g) if self.root is None else self.root / g

    def _check_studies(self):
        """Every point of every study is a valid case (checked now, before any job); an
        error in a point names the study, the point's values and the key as written
        (:func:`hipdyn.config.studies.study_point_error`)."""
        self.studies = studies_of(self.data)
        self._study_configs = {}
        for name, study in self.studies.items():
            try:
                self._study_configs[name] = Config(study_config_data(self.data, name))
            except ConfigError as exc:
                raise study_point_error(study, self.data, exc) from None

    def study_config(self, name: str) -> "Config":
        """The configuration whose cases are the points of study ``name`` (the one checked
        when this configuration was loaded)."""
        if name not in self._study_configs:
            raise ConfigError(f"study: {name!r} is not in studies (known: {', '.join(self.studies) or 'none'})")
        return self._study_configs[name]

    def _check_analysis(self):
        """The alpha sub-intervals' edges increase (the schema bounds each to -180..180 deg)."""
        edges = self.analysis.get("alpha_bins_deg") or []
        for i in range(1, len(edges)):
            if not edges[i] > edges[i - 1]:
                raise ConfigError(
                    f"analysis.alpha_bins_deg[{i}]: {edges[i]!r} must be greater than the edge before it "
                    f"({edges[i - 1]!r}): the edges of the alpha sub-intervals increase"
                )

    def _check_table2(self):
        t = float(self.analysis.get("table2_time_s", 0.11))
        for i, row in enumerate(self.table2_rows):
            case = self._cases[row["case"]]
            if not case.t_start <= t <= case.t_end:
                raise ConfigError(
                    f"analysis.table2_time_s: {t!r} s is outside the span of case {row['case']!r} of table2[{i}] "
                    f"({case.t_start:g}..{case.t_end:g} s): Table 2 reads the case at that time"
                )
            g = case.geometry
            for key, ours in (("cup_radius_mm", g.cup_radius * 1e3), ("radial_clearance_um", g.clearance * 1e6)):
                if not math.isclose(row[key], ours, rel_tol=1e-9):
                    raise ConfigError(
                        f"table2[{i}].{key}: {row[key]!r} does not match case {row['case']!r} ({ours:.6g})"
                    )

    def _build_case(self, name) -> Case:
        p = deep_merge(self.data["defaults"], self.data["cases"][name] or {})
        where = f"cases.{name}"
        g = p["geometry"]
        r_b = g["cup_radius_mm"] * 1e-3
        c = g["radial_clearance_um"] * 1e-6
        if c >= r_b:
            raise ConfigError(
                f"{where}.geometry.radial_clearance_um: {g['radial_clearance_um']!r} um must be smaller "
                f"than the cup radius ({g['cup_radius_mm']!r} mm): the ball radius R_b - c must be > 0"
            )
        fr = p["friction"]
        if fr["dynamic_coefficient"] > fr["static_coefficient"]:
            raise ConfigError(
                f"{where}.friction.dynamic_coefficient: {fr['dynamic_coefficient']!r} must be <= "
                f"static_coefficient ({fr['static_coefficient']!r})"
            )
        ini = p["initial"]
        x0, y0 = ini["x_mm"] * 1e-3, ini["y_mm"] * 1e-3
        r0 = math.hypot(x0, y0)
        if r0 >= c:
            raise ConfigError(
                f"{where}.initial: (x_mm, y_mm) = ({ini['x_mm']!r}, {ini['y_mm']!r}) is {r0 * 1e3:.6g} mm from "
                f"the cup centre, must be inside the clearance circle (< {c * 1e3:.6g} mm)"
            )
        tm = p["time"]
        if tm["end_s"] <= tm["start_s"]:
            raise ConfigError(f"{where}.time.end_s: {tm['end_s']!r} must be > time.start_s ({tm['start_s']!r})")
        if tm["output_step_s"] > tm["end_s"] - tm["start_s"]:
            raise ConfigError(f"{where}.time.output_step_s: {tm['output_step_s']!r} must be <= the time span")
        if p["solver"]["method"] != "RK45" and p["solver"]["engine"] == "compiled":
            raise ConfigError(
                f"{where}.solver.method: {p['solver']['method']!r} needs solver.engine: solve_ivp "
                "(the compiled engine integrates with RK45 only)"
            )
        cycle = self._cycle if p["load_scale"] == 1.0 else self._build_cycle(p["load_scale"])
        mat = p["material"]
        con = p["contact"]
        sol = p["solver"]

        def mode(d):
            return ModeSettings(
                rtol=float(d["rtol"]),
                atol_position=float(d["atol_position_m"]),
                atol_velocity=float(d["atol_velocity_m_per_s"]),
                max_step=float(d["max_step_s"]),
            )

        case = Case(
            name=name,
            geometry=Geometry(cup_radius=r_b, clearance=c),
            material=Material(
                youngs_modulus=float(mat["youngs_modulus_Pa"]),
                poisson_ratio=float(mat["poisson_ratio"]),
                density=float(mat["density_kg_per_m3"]),
            ),
            contact=ContactLaw(
                restitution=float(con["restitution_coefficient"]),
                damping_law=con["damping_law"],
                impact_velocity_floor=float(con["impact_velocity_floor_m_per_s"]),
                impact_velocity=con["impact_velocity"],
                impact_velocity_fixed=float(con["impact_velocity_fixed_m_per_s"]),
                stiffness_law=con["stiffness_law"],
            ),
            friction=Friction(
                static=float(fr["static_coefficient"]),
                dynamic=float(fr["dynamic_coefficient"]),
                stribeck_velocity=float(fr["stribeck_velocity_m_per_s"]),
                decay=float(fr["decay_s_per_m"]),
                law=fr["law"],
                acts_on=fr["acts_on"],
                sign=fr["sign"],
            ),
            kinematics=Kinematics(
                spin_sign=float(p["kinematics"]["spin_sign"]),
                alpha_dot=p["kinematics"]["alpha_dot"],
            ),
            equations=Equations(
                motion=p["equations"]["motion"],
                moment_friction_sign=float(p["equations"]["moment_friction_sign"]),
            ),
            cycle=cycle,
            gravity=float(p["gravity_m_per_s2"]),
            initial_state=(x0, y0, float(ini["vx_m_per_s"]), float(ini["vy_m_per_s"])),
            t_start=float(tm["start_s"]),
            t_end=float(tm["end_s"]),
            output_step=float(tm["output_step_s"]),
            solver=Solver(
                engine=sol["engine"],
                method=sol["method"],
                free=mode(sol["free"]),
                contact=mode(sol["contact"]),
                max_steps=int(sol["max_steps"]),
                max_wall_time=float(sol["max_wall_time_s"]),
                max_penetration_fraction=float(sol["max_penetration_fraction"]),
                arithmetic=sol["arithmetic"],
            ),
        )
        _check_derived(case, p, where)
        return case


#: the derived constants of a case that the engines use, each with the key that sets it:
#: (key, what, function of the case, whether it must be > 0); each must be finite
_DERIVED = (
    ("material.youngs_modulus_Pa", "the compliance (1 - nu^2) / E", lambda k: k.material.compliance, True),
    ("material.density_kg_per_m3", "the ball's mass m", lambda k: k.mass, True),
    ("material.density_kg_per_m3", "1 / m", lambda k: 1.0 / k.mass, True),
    ("material.density_kg_per_m3", "the ball's moment of inertia I", lambda k: k.inertia, True),
    ("material.density_kg_per_m3", "the ball's weight m g", lambda k: k.mass * k.gravity, False),
    ("material.youngs_modulus_Pa", "the Hertz stiffness K", lambda k: k.stiffness, True),
    ("material.youngs_modulus_Pa", "the contact radius coefficient K_a", lambda k: k.contact_radius_coefficient, True),
    ("contact.impact_velocity_floor_m_per_s", "1 / v_imp at the floor",
     lambda k: 1.0 / k.contact.impact_velocity_floor, True),
    ("contact.impact_velocity_fixed_m_per_s", "1 / v_imp fixed", lambda k: 1.0 / k.contact.impact_velocity_fixed, True),
    ("friction.stribeck_velocity_m_per_s", "1 / v0^2", lambda k: 1.0 / (k.friction.stribeck_velocity ** 2), True),
)


def _check_derived(case: Case, merged: dict, where: str) -> None:
    """Refuse a case whose derived constants (:data:`_DERIVED`) overflow, underflow to zero or
    divide by zero: values the schema allows one by one (``stribeck_velocity_m_per_s:
    1.0e-300``) whose products the engines cannot use; the message names the key."""
    for key, what, f, positive in _DERIVED:
        try:
            with np.errstate(all="ignore"):
                value = float(f(case))
        except (ArithmeticError, ValueError):
            value = math.inf
        if not math.isfinite(value) or positive and not value > 0.0:
            section, _, leaf = key.partition(".")
            given = merged.get(section, {}).get(leaf)
            raise ConfigError(
                f"{where}.{key}: {quote(given)} makes {what} {value:.3g}, not a finite number"
                f"{' > 0' if positive else ''} (the value is allowed, but a constant of the model derived from it "
                "overflows or divides by zero)"
            )


class _UniqueKeys:
    """Refuse a mapping that holds the same key twice (plain YAML keeps the last value
    silently); mixed into PyYAML's safe loaders.  YAML merge keys (``<<: *anchor``,
    ``<<: [*a, *b]``) keep their standard meaning: the keys written in the mapping override
    the merged ones, so only a key written twice in the mapping itself is refused."""

    def construct_mapping(self, node, deep=False):
        seen = {}
        for key_node, _value in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue  # merged by SafeConstructor.flatten_mapping in construct_mapping
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise ConfigError(
                    f"{self.name}, line {key_node.start_mark.line + 1}: key {key!r} appears twice in this mapping "
                    f"(first at line {seen[key] + 1}); YAML would keep the last value silently"
                )
            seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep=deep)


class _UniqueKeyLoader(_UniqueKeys, yaml.SafeLoader):
    """PyYAML's pure-Python safe loader with :class:`_UniqueKeys`: the one whose syntax
    errors say what it found (``expected ',' or ']', but got ':'``)."""


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _UniqueKeyLoader.construct_mapping)

if YAML_LOADER is not yaml.SafeLoader:

    class _FastUniqueKeyLoader(_UniqueKeys, YAML_LOADER):
        """libyaml's safe loader with :class:`_UniqueKeys`: the same documents and key marks
        as :class:`_UniqueKeyLoader`, faster (benchmarks/RESULTS.md gives the parse times)."""

    _FastUniqueKeyLoader.add_constructor(
        yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _FastUniqueKeyLoader.construct_mapping
    )
else:  # PyYAML built without libyaml
    _FastUniqueKeyLoader = _UniqueKeyLoader


def _check_size(node, name: str) -> None:
    """Refuse a document whose nodes, each alias counted as often as it is used, exceed
    :data:`MAX_YAML_NODES`, or that nests deeper than :data:`MAX_YAML_DEPTH` (an alias that
    holds itself nests without end); one pass over the node graph, every node sized once."""
    sizes: dict[int, int] = {}
    stack = [(node, 0, False)]
    while stack:
        here, depth, children_done = stack.pop()
        if id(here) in sizes:
            continue
        if isinstance(here, yaml.MappingNode):
            children = [n for pair in here.value for n in pair]
        elif isinstance(here, yaml.SequenceNode):
            children = list(here.value)
        else:
            sizes[id(here)] = 1
            continue
        if children_done:
            total = 1 + sum(sizes[id(c)] for c in children)
            if total > MAX_YAML_NODES:
                raise ConfigError(
                    f"{name}, line {here.start_mark.line + 1}: this value expands to more than "
                    f"{MAX_YAML_NODES:,} YAML nodes (aliases counted as often as used), the bound "
                    "(hipdyn.config.limits.MAX_YAML_NODES)")
            sizes[id(here)] = total
            continue
        if depth >= MAX_YAML_DEPTH:
            raise ConfigError(
                f"{name}, line {here.start_mark.line + 1}: mappings and lists nested deeper than "
                f"{MAX_YAML_DEPTH} levels (or an alias inside itself), the bound (hipdyn.config.limits.MAX_YAML_DEPTH)")
        stack.append((here, depth, True))
        stack.extend((c, depth + 1, False) for c in children if id(c) not in sizes)


def _parse(loader_class, text: str, name: str):
    loader = loader_class(text)
    loader.name = name
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        _check_size(node, name)
        return loader.construct_document(node)
    finally:
        loader.dispose()


def read_yaml(text: str, name: str = "config"):
    """Parse configuration text, refusing duplicate keys; one-line :class:`ConfigError`
    naming the file (``name``), the line and the problem.

    libyaml parses; text it refuses is parsed again by the pure-Python parser, whose
    messages name what it found where it expected something else."""
    try:
        return _parse(_FastUniqueKeyLoader, text, name)
    except yaml.YAMLError:
        pass
    try:
        return _parse(_UniqueKeyLoader, text, name)
    except RecursionError:
        raise ConfigError(f"{name}: mappings and lists nested deeper than the YAML parser can follow (the bound is "
                          f"{MAX_YAML_DEPTH} levels, hipdyn.config.limits.MAX_YAML_DEPTH)") from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"{name}, line {mark.line + 1}, column {mark.column + 1}" if mark else name
        problem = exc.problem or exc.context or "malformed"
        context = f" ({exc.context} at line {exc.context_mark.line + 1})" if exc.context and exc.context_mark and exc.problem else ""
        raise ConfigError(f"{where}: not valid YAML: {problem}{context}".replace("\n", " ")) from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{name}: not valid YAML: {exc}".replace("\n", " ")) from None


#: configurations loaded ahead of the commands that read them (:func:`preload_config`; the
#: workflow's warm server, :mod:`hipdyn.warm`, fills it before it forks its commands):
#: (real path, path as given, working folder, bytes) -> (Config, the other files it read)
_PRELOADED: dict = {}


def preload_config(path) -> Config:
    """:func:`load_config` of ``path``, kept for the later :func:`load_config` calls of this
    process and of its forks that read the same file, from the same working folder, with
    the same bytes, while every other file it was built from (a gait CSV) has the same
    bytes too: those calls then return this :class:`Config` instead of checking it again
    (a configuration with every point of its studies takes 0.3-0.6 s to check)."""
    from . import limits

    limits.READS = reads = []
    try:
        cfg = load_config(path)
    finally:
        limits.READS = None
    raw = reads[0][1]
    _PRELOADED[_preload_key(path, raw)] = (cfg, tuple(reads[1:]))
    return cfg


def _preload_key(path, raw: bytes) -> tuple:
    return (os.path.realpath(path), str(path), os.getcwd(), raw)


def _preloaded(path, raw: bytes) -> Config | None:
    entry = _PRELOADED.get(_preload_key(path, raw))
    if entry is None:
        return None
    cfg, others = entry
    for other, data in others:
        try:
            if Path(other).read_bytes() != data:
                return None
        except OSError:
            return None
    return cfg


def load_config(path, name: str | None = None) -> Config:
    """Read and check a configuration file: the check every entry point makes (the
    ``hipdyn`` commands and the Snakemake workflow), before any work.

    Every message starts with the file's name (``name``, by default the path as given):
    ``NAME, line N, column M: ...`` for the file's text (unreadable, not UTF-8, not YAML, a
    key given twice, empty), ``NAME: KEY: ...`` for a key or value (:class:`Config`).

    Raises
    ------
    ConfigError
    """
    name = str(path) if name is None else name
    try:
        raw = read_bounded(path, MAX_CONFIG_BYTES, "configuration file", "MAX_CONFIG_BYTES")
        text = raw.decode("utf-8")
    except OSError as exc:
        raise ConfigError(f"{name}: cannot read the configuration file: {exc.strerror}") from None
    except InputTooLarge as exc:
        raise ConfigError(f"{name}: {exc}") from None
    except UnicodeDecodeError as exc:
        line = _line_of(raw, exc.start)
        raise ConfigError(f"{name}, line {line}: not UTF-8 text (byte {exc.object[exc.start]:#04x})") from None
    if _PRELOADED:
        cfg = _preloaded(path, raw)
        if cfg is not None:
            return cfg
    data = read_yaml(text, name)
    if data is None:
        raise ConfigError(f"{name}: the file holds no configuration (empty, or comments only)")
    if not isinstance(data, dict):
        what = {list: "a list", str: "text"}.get(type(data), type(data).__name__)
        raise ConfigError(f"{name}: the file must hold a mapping (defaults, cases, iso14242, ...), got {what}")
    try:
        return Config(data, root=Path(path).parent)
    except ConfigError as exc:
        raise ConfigError(f"{name}: {exc}") from None


def _line_of(data: bytes, offset: int) -> int:
    """The line number (from 1) of byte ``offset`` of ``data``."""
    return data.count(b"\n", 0, offset) + 1


def case_from_record(text: str) -> Case:
    """The :class:`Case` a dataset was computed from, rebuilt from the case configuration it
    records (``case_config_yaml``, see :meth:`Config.case_yaml`), so that mass, K_a, ... are
    those of the run."""
    cc = _parse(_FastUniqueKeyLoader, text, "case_config_yaml")  # bounded like a configuration file
    name = cc["case"]
    cfg = Config({"defaults": cc["parameters"], "cases": {name: {}}, "iso14242": cc["iso14242"]})
    return cfg.case(name)


def case_from_dataset(ds) -> Case:
    """:func:`case_from_record` of a case dataset's ``case_config_yaml`` attribute."""
    return case_from_record(ds.attrs["case_config_yaml"])
