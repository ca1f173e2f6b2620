"""The one schema of the configuration file, and the checker that applies it.

``config.schema.yaml`` (beside this module, shipped with the package) is a JSON Schema
(draft 2020-12).  The workflow validates the configuration with it through
``snakemake.utils.validate``; the library applies the same file with :func:`check`, a small
interpreter of the keywords the schema uses, so that every entry point refuses the same
keys and values with a one-line message that names the key (as a dotted path), the value
and what is allowed.  In addition to the schema, :func:`check` refuses non-finite numbers
(NaN, infinity), which JSON cannot hold but YAML can.

Cross-checks that a schema cannot express (initial position inside the clearance circle,
c < R_b, c_d <= c_f, Table 2 rows matching their cases, ...) are made by
:class:`hipdyn.config.loading.Config`.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import yaml

from .limits import quote

#: YAML safe loader: libyaml's when PyYAML has it (the same documents as the pure-Python
#: parser, faster; benchmarks/RESULTS.md gives the parse times of the schema and config.yaml)
YAML_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

SCHEMA_PATH = Path(__file__).resolve().with_name("config.schema.yaml")
SCHEMA: dict = yaml.load(SCHEMA_PATH.read_text(), Loader=YAML_LOADER)

#: the keywords :func:`check` understands; a schema using another one is refused at import
KEYWORDS = {
    "$schema", "$defs", "$ref", "title", "description", "type", "enum", "properties", "required",
    "additionalProperties", "propertyNames", "minProperties", "items", "minItems", "allOf", "oneOf", "pattern",
    "minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum", "minLength",
}


#: the sections that name cases of the configuration (Table 2's rows, the figures' panels, the
#: studies' and wear runs' bases, the simulators' base cases, and the worn cups, which name wear
#: runs and simulators): configuration data given other cases leaves them out
SECTIONS_NAMING_CASES = ("figures", "table2", "studies", "wear", "wear_study", "simulators", "worn_cup")


class ConfigError(ValueError):
    """A configuration key or value that cannot be used; the message names it."""


def _keywords(node, where="schema"):
    """Every keyword used in the schema, to refuse one :func:`check` does not implement."""
    if isinstance(node, dict):
        for key, value in node.items():
            if where.endswith(("properties", "$defs")):
                _keywords(value, f"{where}.{key}")  # names, not keywords
                continue
            if key not in KEYWORDS:
                raise RuntimeError(f"{SCHEMA_PATH}: {where}.{key}: keyword not implemented by hipdyn.config.schema")
            _keywords(value, f"{where}.{key}")
    elif isinstance(node, list):
        for item in node:
            _keywords(item, where)


_keywords(SCHEMA)


def resolve(node: dict) -> dict:
    """``node`` with a ``$ref`` (``#/$defs/NAME``) replaced by its target, merged with the
    node's other keywords."""
    while "$ref" in node:
        ref = node["$ref"]
        if not ref.startswith("#/$defs/"):
            raise RuntimeError(f"{SCHEMA_PATH}: $ref {ref!r}: only #/$defs/NAME is supported")
        rest = {k: v for k, v in node.items() if k != "$ref"}
        node = {**SCHEMA["$defs"][ref[len("#/$defs/"):]], **rest}
    return node


def case_leaf(dotted: str) -> dict | None:
    """The schema of one case parameter given as a dotted key (``geometry.cup_radius_mm``),
    or None when the key is not a case parameter (or names a section)."""
    node = SCHEMA["$defs"]["case"]
    for part in dotted.split("."):
        props = node.get("properties", {})
        if part not in props:
            return None
        node = resolve(props[part])
    return None if "properties" in node else node


def _join(path: str, key) -> str:
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{key}" if path else str(key)


_TYPES = {
    "number": "a number",
    "integer": "an integer",
    "string": "a string",
    "object": "a mapping",
    "array": "a list",
    "null": "empty",
    "boolean": "true or false",
}


def _is(value, typ: str) -> bool:
    if typ == "null":
        return value is None
    if typ == "boolean":
        return isinstance(value, bool)
    if isinstance(value, bool):  # YAML true/false is no number
        return False
    if typ == "number":
        return isinstance(value, (int, float))
    if typ == "integer":
        return isinstance(value, int) or isinstance(value, float) and value.is_integer()
    return isinstance(value, {"string": str, "object": dict, "array": list}[typ])


def _num(v) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def allowed_range(node: dict) -> str:
    """The range keywords of a schema node as text: ``> 0``, ``>= 0``, ``in (0, 1]``, ..."""
    lo = ("(", node["exclusiveMinimum"]) if "exclusiveMinimum" in node else ("[", node.get("minimum"))
    hi = (")", node["exclusiveMaximum"]) if "exclusiveMaximum" in node else ("]", node.get("maximum"))
    if lo[1] is not None and hi[1] is not None:
        return f"in {lo[0]}{_num(lo[1])}, {_num(hi[1])}{hi[0]}"
    if lo[1] is not None:
        return f"{'>' if lo[0] == '(' else '>='} {_num(lo[1])}"
    if hi[1] is not None:
        return f"{'<' if hi[0] == ')' else '<='} {_num(hi[1])}"
    return ""


def _in_range(value, node: dict) -> bool:
    return not (
        ("minimum" in node and value < node["minimum"])
        or ("exclusiveMinimum" in node and value <= node["exclusiveMinimum"])
        or ("maximum" in node and value > node["maximum"])
        or ("exclusiveMaximum" in node and value >= node["exclusiveMaximum"])
    )


def _number_hint(value) -> str:
    if isinstance(value, str):
        try:
            float(value)
            return " (YAML reads 1e5 as text: write 1.0e+5)"
        except ValueError:
            pass
    return ""


def check(value, node: dict | None = None, path: str = "") -> None:
    """Check ``value`` against the schema ``node`` (default: the whole configuration file).

    Raises
    ------
    ConfigError
        At the first violation, naming the dotted key, the value and what is allowed.
    """
    node = resolve(SCHEMA if node is None else node)
    for sub in node.get("allOf", ()):
        check(value, sub, path)
    where = path or "config"
    if "type" in node:
        types = node["type"] if isinstance(node["type"], list) else [node["type"]]
        if not any(_is(value, t) for t in types):
            want = " or ".join(_TYPES[t] for t in types)
            raise ConfigError(f"{where}: {quote(value)} must be {want}{_number_hint(value)}")
    if isinstance(value, float) and not math.isfinite(value):
        raise ConfigError(f"{where}: {quote(value)} must be finite")
    if "enum" in node and value not in node["enum"]:
        raise ConfigError(f"{where}: {quote(value)} must be one of {', '.join(map(str, node['enum']))}")
    if _is(value, "number") and not _in_range(value, node):
        raise ConfigError(f"{where}: {quote(value)} must be {allowed_range(node)}")
    if isinstance(value, str):
        if len(value) < node.get("minLength", 0):
            raise ConfigError(f"{where}: {quote(value)} must not be empty")
        if "pattern" in node and not matches(node["pattern"], value):
            raise ConfigError(f"{where}: {quote(value)} must match {node['pattern']}")
    if isinstance(value, list):
        if len(value) < node.get("minItems", 0):
            raise ConfigError(f"{where}: {quote(value)} must have at least {node['minItems']} items")
        if "items" in node:
            for i, item in enumerate(value):
                check(item, node["items"], _join(path, i))
    if isinstance(value, dict):
        _check_mapping(value, node, path)
    if "oneOf" in node:
        _check_one_of(value, node["oneOf"], path)


def _passes(value, node: dict, path: str) -> bool:
    try:
        check(value, node, path)
    except ConfigError:
        return False
    return True


def _check_one_of(value, alternatives: list, path: str) -> None:
    """``value`` matches exactly one of ``alternatives`` (``oneOf``); else one line naming
    ``path``: for alternatives that each require one key (give exactly one of these keys),
    the keys given and their values, otherwise the alternatives' descriptions."""
    where = path or "config"
    matched = sum(_passes(value, alt, path) for alt in alternatives)
    if matched == 1:
        return
    nodes = [resolve(alt) for alt in alternatives]
    keys = [n.get("required", []) for n in nodes]
    if isinstance(value, dict) and all(len(k) == 1 and set(n) <= {"required", "description"} for k, n in zip(keys, nodes)):
        names = [k[0] for k in keys]
        given = [f"{k} {quote(value[k])}" for k in names if k in value]
        gives = " and ".join(given) if given else f"none of them (value {quote(value)})"
        raise ConfigError(f"{where}: give exactly one of {' or '.join(names)}; it gives {gives}")
    alts = "; ".join(n.get("description", "an alternative without a description") for n in nodes)
    raise ConfigError(f"{where}: {quote(value)} must match exactly one of: {alts} (it matches {matched})")


def matches(pattern: str, text: str) -> bool:
    """Whether ``text`` matches the schema ``pattern`` as JSON Schema (ECMA-262) reads it: a
    search, with ``$`` the end of the text only (Python's ``$`` also matches before a final
    newline, which would let ``"fig08a\\n"`` pass ``^[A-Za-z0-9_]+$``)."""
    return re.search(re.sub(r"(?<!\\)\$$", r"\\Z", pattern), text) is not None


def _check_mapping(value: dict, node: dict, path: str) -> None:
    where = path or "config"
    props = node.get("properties", {})
    extra = node.get("additionalProperties", True)
    if len(value) < node.get("minProperties", 0):
        raise ConfigError(f"{where}: {quote(value)} must have at least {node['minProperties']} entries")
    for key, item in value.items():
        here = _join(path, key)
        if "propertyNames" in node:
            names = resolve(node["propertyNames"])
            if not isinstance(key, str):
                raise ConfigError(f"{here}: the name {quote(key)} must be text")
            if "enum" in names and key not in names["enum"]:
                raise ConfigError(f"{here}: unknown name (value {quote(item)}); allowed: {', '.join(names['enum'])}")
            if "pattern" in names and not matches(names["pattern"], key):
                why = f" ({names['description']})" if "description" in names else ""
                raise ConfigError(f"{where}: the name {quote(key)} must match {names['pattern']}{why}")
        if key in props:
            check(item, props[key], here)
        elif extra is False:
            allowed = ", ".join(sorted(props))
            what = "unknown top-level key" if not path else "unknown key"
            raise ConfigError(f"{here}: {what} (value {quote(item)}); allowed{' here' if path else ''}: {allowed}")
        elif isinstance(extra, dict):
            check(item, extra, here)
    for key in node.get("required", ()):
        if key not in value:
            raise ConfigError(f"{_join(path, key)}: missing key")


def plain_copy(value):
    """A deep copy of parsed YAML (mappings, lists and immutable scalars), several times
    faster than :func:`copy.deepcopy`: a study of 10,000 points merges 10,000 cases."""
    if isinstance(value, dict):
        return {k: plain_copy(v) for k, v in value.items()}
    if isinstance(value, list):
        return [plain_copy(v) for v in value]
    return value


def deep_merge(base: dict, override: dict) -> dict:
    """A copy of ``base`` with ``override`` merged in, mappings recursively."""
    out = plain_copy(base)
    _merge_into(out, override)
    return out


def _merge_into(out: dict, override: dict) -> None:
    for key, value in (override or {}).items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            _merge_into(out[key], value)
        else:
            out[key] = plain_copy(value)
