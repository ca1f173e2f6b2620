"""Several case datasets as one, along a new ``case`` dimension (:func:`open_cases`).

Each case dataset carries its name as a scalar coordinate ``case`` and its event index as
the coordinate ``event``, so ``xr.concat(datasets, dim="case", join="outer")`` labels the cases
and pads the event logs with NaN (``event_kind`` then as floats), keeping the first dataset's
global attributes unless given ``combine_attrs="drop_conflicts"``.  :func:`open_cases` pads
the event log of every case to the longest one (``event_kind`` 0, the other ``event_*`` NaN
past a case's events), records the count in ``n_events``; the time series are joined on ``time`` (by default the union of the time
grids, NaN where a case has no sample, ``in_contact`` then as floats).  The attributes common to all the cases stay global
attributes; those that tell the cases apart (configuration, its fingerprint, engine, wall
time, physics checks, ...) become variables along ``case``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path

import numpy as np
import xarray as xr

from .provenance import ProvenanceError, sha256

#: global attributes of a case dataset that always become variables along ``case`` (their
#: long names); any other that differs between the cases does too
PER_CASE_ATTRIBUTES = {
    "case_config_yaml": "the case's configuration (YAML)",
    "case_config_sha256": "SHA-256 of the case's configuration",
    "engine": "integration engine",
    "arithmetic": "arithmetic of the integrator's sums",
    "wall_time_s": "wall time of the simulation [s]",
    "n_segments": "integration segments (free flight and contact)",
    "source": "software and integration method",
    "git_revision": "git revision of hipdyn",
    "id": "ACDD id of the case dataset",
    "history": "history of the case dataset",
    "date_created": "when the case dataset was made",
}
#: ``event_kind`` past the last event of a case
NO_EVENT = 0


def checked_case(path, cfg, name: str, lazy: bool = False) -> xr.Dataset:
    """The case dataset at ``path``, after checking that it is case ``name`` of ``cfg``.

    Every reader of a case dataset (Table 2, the figures, the report, a study gathered from
    point datasets, the archive) takes it from here: a file written by ``hipdyn run`` with
    another configuration, or holding another case, under the name of the case it serves
    is refused instead of being used.

    Parameters
    ----------
    path : path
        The NetCDF file.
    cfg : hipdyn.config.Config
        The configuration the dataset serves (for a study point: ``cfg.study_config(study)``).
    name : str
        The case (or study point) of ``cfg`` it must be.
    lazy : bool
        Open it lazily (``xr.open_dataset``: the caller reads what it needs) instead of
        loading it into memory.

    The dataset must record the case name (``case``) and the case's configuration
    (``case_config_yaml``) whose SHA-256 is ``sha256(cfg.case(name).config_yaml)``; a
    ``case_config_sha256`` it records must be that text's SHA-256.

    Raises
    ------
    ProvenanceError
        One line: the file, the recorded case and fingerprint, the expected ones.
    """
    p = Path(path)
    expected = sha256(cfg.case(name).config_yaml)
    try:
        ds = xr.open_dataset(p) if lazy else xr.load_dataset(p)
    except (OSError, ValueError, RuntimeError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else (str(exc).splitlines() or [""])[0]
        raise ProvenanceError(f"cannot read {str(p)!r} as NetCDF: {reason}") from None
    case = ds.attrs.get("case")
    text = ds.attrs.get("case_config_yaml")
    recorded = sha256(text) if isinstance(text, str) else None
    stored = ds.attrs.get("case_config_sha256", recorded)
    problem = None
    if case is None or recorded is None:
        problem = "records no case name and configuration (not a hipdyn case dataset)"
    elif stored != recorded:
        problem = f"records case_config_sha256 {str(stored)[:12]}, not the SHA-256 of its case_config_yaml"
    elif case != name or recorded != expected:
        problem = f"holds case {case!r} with configuration SHA-256 {recorded[:12]}"
    if problem is not None:
        ds.close()
        raise ProvenanceError(
            f"{str(p)!r} {problem}; expected case {name!r} with configuration SHA-256 {expected[:12]} "
            "(rerun the case with this configuration, e.g. snakemake, or give the file of this case)"
        )
    return ds


def _paths(source) -> dict[str, Path | xr.Dataset]:
    """Case name (for now: the file name) -> path or dataset, in the caller's order (a
    folder: its ``*.nc`` files by name)."""
    if isinstance(source, (str, Path)):
        p = Path(source)
        if p.is_dir():
            files = sorted(p.glob("*.nc"))
            if not files:
                raise ValueError(f"paths_or_folder: {str(p)!r} holds no .nc file")
            return {f.stem: f for f in files}
        return {p.stem: p}
    if isinstance(source, xr.Dataset):
        return {"0": source}
    if isinstance(source, Mapping):
        return dict(source)
    if isinstance(source, Iterable):
        out = {}
        for i, item in enumerate(source):
            key = Path(item).stem if isinstance(item, (str, Path)) else str(i)
            out[key if key not in out else f"{key}#{i}"] = item
        if not out:
            raise ValueError("paths_or_folder: the list of case datasets is empty")
        return out
    raise TypeError(f"paths_or_folder: {source!r} is not a folder, a path, a list of them or a mapping")


def _load(key: str, item) -> xr.Dataset:
    if isinstance(item, xr.Dataset):
        ds = item
    else:
        p = Path(item)
        if not p.is_file():
            raise FileNotFoundError(f"paths_or_folder[{key!r}]: {str(p)!r} does not exist")
        ds = xr.load_dataset(p)
    if "case" not in ds.attrs or "event_kind" not in ds:
        raise ValueError(f"paths_or_folder[{key!r}]: {item if isinstance(item, xr.Dataset) else str(item)!r} "
                         "is not a hipdyn case dataset (no case attribute or event log)")
    # the scalar ``case`` and the ``event`` index are made anew for the whole along ``case``
    return ds.drop_vars([c for c in ("case", "event") if c in ds.coords])


def _pad_events(ds: xr.Dataset, n: int) -> xr.Dataset:
    """``ds`` with its event log padded to ``n`` events, and ``n_events``."""
    k = ds.sizes.get("event", 0)
    out = ds.drop_vars([v for v in ds.data_vars if "event" in ds[v].dims])
    for name in (v for v in ds.data_vars if "event" in ds[v].dims):
        var = ds[name]
        fill = NO_EVENT if name == "event_kind" else np.nan
        dtype = var.dtype if name == "event_kind" else np.result_type(var.dtype, np.float64)
        values = np.full(n, fill, dtype=dtype)
        values[:k] = var.values
        attrs = dict(var.attrs)
        if name == "event_kind":
            attrs["flag_values"] = np.array([NO_EVENT, *attrs["flag_values"]], dtype=var.dtype)
            attrs["flag_meanings"] = "none " + attrs["flag_meanings"]
        out[name] = ("event", values, attrs)
    out.coords["event"] = ("event", np.arange(n, dtype=np.int32),
                           {"units": "1", "long_name": "index of the contact event in the case's event log",
                            "coverage_content_type": "coordinate"})
    out["n_events"] = ((), np.int32(k), {"units": "1", "long_name": "number of contact events of the case "
                                                                     "(event_* past it: padding)"})
    return out


def _same(a, b) -> bool:
    return bool(np.array_equal(a, b)) if isinstance(a, np.ndarray) or isinstance(b, np.ndarray) else a == b


def open_cases(paths_or_folder, join: str = "outer") -> xr.Dataset:
    """Load hipdyn case datasets into one Dataset along a new dimension ``case``.

    Parameters
    ----------
    paths_or_folder : folder, path, list of paths or datasets, or mapping
        A folder (its ``*.nc`` files, by name, for example ``results/cases``), one file, a
        list of files or of case Datasets, or a mapping of anything to files or Datasets.
        The ``case`` coordinate is each dataset's ``case`` attribute, in this order.
    join : {"outer", "inner", "exact", "left", "right", "override"}
        How the ``time`` grids (and ``alpha_bin``) of the cases are joined (``xr.concat``):
        "outer" (default) takes the union of the grids, NaN where a case has no sample;
        "exact" refuses cases whose grids differ.

    Returns
    -------
    xr.Dataset
        The variables of the cases along ``case`` (the time series along ``case`` and
        ``time``, the event log along ``case`` and ``event``, padded: see ``n_events``);
        the attributes that differ between cases, and those of :data:`PER_CASE_ATTRIBUTES`,
        as variables along ``case``; the others as global attributes.

    Examples
    --------
    >>> import hipdyn
    >>> ds = hipdyn.open_cases(["results/cases/fig08a.nc", "results/cases/fig08b.nc"])  # doctest: +SKIP
    >>> ds["peak_p_max_dyn"].sel(case="fig08b")  # doctest: +SKIP
    """
    items = _paths(paths_or_folder)
    datasets = [_load(key, item) for key, item in items.items()]
    names = [str(ds.attrs["case"]) for ds in datasets]
    seen = set()
    for key, name in zip(items, names):
        if name in seen:
            raise ValueError(f"paths_or_folder[{key!r}]: case {name!r} is given twice")
        seen.add(name)
    n = max(ds.sizes.get("event", 0) for ds in datasets)
    keys = dict.fromkeys(k for ds in datasets for k in ds.attrs if k not in ("case", "title"))
    per_case = [k for k in keys if k in PER_CASE_ATTRIBUTES
                or any(k not in ds.attrs or not _same(ds.attrs[k], datasets[0].attrs.get(k)) for ds in datasets)]
    padded = []
    for ds in datasets:
        ds = _pad_events(ds, n)
        for attr in per_case:
            value = ds.attrs.pop(attr, "")
            ds[attr] = ((), np.array(value, dtype=object) if isinstance(value, str) else value,
                        {"long_name": PER_CASE_ATTRIBUTES.get(attr, f"global attribute {attr} of the case dataset")})
        padded.append(ds)
    try:
        out = xr.concat(padded, dim=xr.Variable("case", np.array(names, dtype=object), {"long_name": "hipdyn case"}),
                        data_vars="all", coords="different", compat="equals", join=join, combine_attrs="drop_conflicts")
    except ValueError as exc:
        raise ValueError(f"join: {join!r}: {str(exc).splitlines()[0]}") from None
    out.attrs["title"] = f"hipdyn simulations of cases {', '.join(names)}"
    out.attrs.pop("case", None)
    return out

