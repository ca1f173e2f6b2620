"""The dataset of a parameter study as written by ``hipdyn study``: the gathered summaries of
:mod:`hipdyn.analysis.studies` with the CF/ACDD attributes of every hipdyn dataset."""

from __future__ import annotations

import xarray as xr

from ..analysis.studies import gather, gather_ensemble, gather_variants
from ..config import Config
from .provenance import global_attributes, iso_duration, set_content_types, sha256

#: variables of a study dataset that are not simulation results (ACDD coverage_content_type)
CONTENT_TYPES = {
    "point": "auxiliaryInformation",
    "failure": "qualityInformation",
    "claim_verdict_counts": "qualityInformation",
    "claim_value_spread": "qualityInformation",
    "variant_override": "auxiliaryInformation",
    "claim_verdict": "qualityInformation",
    "claim_value": "qualityInformation",
    "claim_numbers": "qualityInformation",
    "p_dyn_over_p_qs_published": "referenceInformation",
}


def study_fingerprint(cfg: Config, study: str) -> str:
    """SHA-256 of the YAML of every point of ``study`` (in point order): it changes with any
    setting of any point."""
    scfg = cfg.study_config(study)
    return sha256("".join(scfg.case_yaml(name) for name in scfg.case_names))


def study_dataset(cfg: Config, study: str, summaries: dict[str, dict], rev: str | None = None) -> xr.Dataset:
    """The dataset of ``study`` from the summaries of its items
    (:func:`hipdyn.analysis.studies.gather`, :func:`~hipdyn.analysis.studies.gather_variants`
    for a model-variants study, :func:`~hipdyn.analysis.studies.gather_ensemble` for an
    ensemble), with the global attributes of :func:`global_attributes`.

    Parameters
    ----------
    cfg : Config
        The configuration that defines the study.
    study : str
        Its name.
    summaries : dict
        Item name -> item summary, for every item of the study.
    rev : str, optional
        The git revision recorded (default: asked of git).
    """
    scfg = cfg.study_config(study)  # ConfigError for an unknown study
    spec = cfg.studies[study]
    probe = float(cfg.analysis.get("table2_time_s", 0.11))
    if spec.kind == "ensemble":
        ds = gather_ensemble(spec, summaries, cfg.table2_rows, probe)
        summary = (f"the spread over {spec.members} members with the initial position perturbed by "
                   f"{', '.join(f'{e:g}' for e in spec.epsilons)} (relative) of the summary quantities and "
                   f"the article's claims on cases {', '.join(spec.cases)} under {len(spec.variants)} readings of the model")
    elif spec.kind == "variants":
        ds = gather_variants(spec, summaries, cfg.table2_rows, probe)
        summary = (f"the article's claims and the summary quantities of cases {', '.join(spec.cases)} under "
                   f"{len(spec.variants)} readings of the model")
    else:
        ds = gather(spec, summaries, probe)
        summary = f"summary quantities of case {spec.base} over a grid of {', '.join(spec.parameters)}"
    if spec.description:
        summary += f": {spec.description}"
    fingerprint = study_fingerprint(cfg, study)
    own = dict(ds.attrs)
    ds.attrs = global_attributes(own.pop("title"), summary, f"study {study}", ident=f"study-{study}-{fingerprint[:12]}",
                                 rev=rev, keywords=("parameter study",))
    ds.attrs.update(own)
    # every point is summarized over its own span: the longest, at the finest output step
    points = [scfg.case(name) for name in scfg.case_names]
    ds.attrs["time_coverage_duration"] = iso_duration(max(c.t_end - c.t_start for c in points))
    ds.attrs["time_coverage_resolution"] = iso_duration(min(c.output_step for c in points))
    ds.attrs["study_config_sha256"] = fingerprint
    set_content_types(ds, **{name: t for name, t in CONTENT_TYPES.items() if name in ds.variables})
    return ds
