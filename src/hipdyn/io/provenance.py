"""Where a dataset comes from: the git revision of the source tree, SHA-256 fingerprints,
the CF/ACDD global attributes every hipdyn dataset carries, and the attributes of the time
coordinate and contact flag shared by the planar and spatial datasets."""

from __future__ import annotations

import datetime as _dt
import hashlib
import math
import subprocess
from decimal import Decimal
from pathlib import Path

import numpy as np

from .. import DOI, REFERENCE, __version__

CONVENTIONS = "CF-1.10, ACDD-1.3"

#: the time coordinate of the time series: an elapsed time in seconds, without the reference
#: date of a CF calendar time (standard_name time, axis T), which readers would decode as dates
TIME_ATTRS = {"units": "s", "long_name": "time since heel strike"}
#: CF flag attributes of the contact flag ``in_contact`` (0 free flight, 1 contact)
CONTACT_FLAGS = {"flag_values": np.array([0, 1], np.int8), "flag_meanings": "free_flight contact"}

#: the ACDD ``keywords`` of every hipdyn dataset (more are added per dataset type)
KEYWORDS = ("hip implant", "artificial hip joint", "ceramic-on-ceramic", "contact mechanics",
            "friction-induced vibration", "Hertz contact", "Stribeck friction", "ISO 14242-1",
            "tribology", "simulation")
#: the licence of the datasets hipdyn writes (SPDX identifier; the ACDD ``license``): data and
#: figures are free to reuse with attribution; the software itself is BSD-3-Clause (LICENSE)
LICENSE = "CC-BY-4.0"
#: who makes the datasets: the authors of the software, as in pyproject.toml and CITATION.cff
CREATOR = "hipdyn developers"
#: the vocabulary of the ``standard_name`` attributes (only CF names are used)
STANDARD_NAME_VOCABULARY = "CF Standard Name Table v93"


class ProvenanceError(ValueError):
    """A dataset that is not the one the configuration asks for (another case, another
    configuration of the case, no record of either, or not a NetCDF file): one line naming
    the file, what it records and what was expected (:func:`hipdyn.io.cases.checked_case`)."""


def sha256(text: str) -> str:
    """SHA-256 hex digest of a text (the case configuration's fingerprint)."""
    return hashlib.sha256(text.encode()).hexdigest()


def git_revision() -> str:
    """The git revision of the source tree ("unknown" outside a checkout of hipdyn; "+dirty"
    marks uncommitted changes).  A package installed inside some other git repository (a
    virtual environment in a user's project) is not part of that repository's history: the
    revision counts only when this file is tracked by the repository around it."""
    here = Path(__file__).resolve().parent
    try:
        tracked = subprocess.run(
            ["git", "ls-files", "--error-unmatch", Path(__file__).name], cwd=here, capture_output=True, text=True,
            timeout=10,
        )
        if tracked.returncode != 0:
            return "unknown"
        rev = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True, timeout=10
        )
        if rev.returncode != 0:
            return "unknown"
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no", "--", "."],
            cwd=here.parent, capture_output=True, text=True, timeout=10,
        )
        return rev.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def global_attributes(title: str, summary: str, command: str, ident: str, source_detail: str = "",
                      rev: str | None = None, keywords: tuple[str, ...] = ()) -> dict:
    """The global attributes of a hipdyn dataset (CF 1.10, ACDD 1.3).

    Parameters
    ----------
    title, summary : str
        What the dataset holds.
    command : str
        The hipdyn command that made it (recorded in ``history`` with the UTC time).
    ident : str
        The ACDD ``id``: names the dataset among those of hipdyn (naming authority
        ``hipdyn``), without blanks, for example ``case-fig08a-<config sha256 prefix>``.
    source_detail : str
        Appended to ``source`` (for example the integration method).
    rev : str, optional
        The git revision (default: :func:`git_revision`).
    keywords : tuple of str
        Added to :data:`KEYWORDS`.

    The attributes an earth-science dataset would add (``geospatial_*``, calendar
    ``time_coverage_start`` / ``_end``) have no meaning for a hip joint simulated in its own
    frame over a time since heel strike, and are left out; so are ``creator_url``,
    ``creator_email`` and the ``publisher_*`` addresses, which the project does not have.
    """
    if not ident or any(c.isspace() for c in ident):
        raise ValueError(f"ident: {ident!r} must be a non-empty name without blanks")
    rev = git_revision() if rev is None else rev
    now = _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0)
    stamp = now.strftime("%Y-%m-%dT%H:%M:%SZ")
    return {
        "Conventions": CONVENTIONS,
        "title": title,
        "summary": summary,
        "keywords": ", ".join(dict.fromkeys((*KEYWORDS, *keywords))),
        "id": ident,
        "naming_authority": "hipdyn",
        "source": f"hipdyn {__version__} (git {rev})" + (f", {source_detail}" if source_detail else ""),
        "references": f"{REFERENCE}; https://doi.org/{DOI}",
        "history": f"{stamp} hipdyn {command}",
        "date_created": stamp,
        "creator_name": CREATOR,
        "creator_type": "group",
        "institution": CREATOR,
        "publisher_name": CREATOR,
        "publisher_type": "group",
        "project": "hipdyn: a reproduction of Askari et al. (2014), Tribology International 69, 1-10",
        "processing_level": "model output: numerical simulation, no measured data",
        "acknowledgment": "The model, its inputs and the published values compared with are those of "
                          "E. Askari, P. Flores, D. Dabirrahmani and R. Appleyard (2014)",
        "comment": "Made by the open-source hipdyn software: source names its version and git revision, "
                   "history the command that wrote this file",
        "license": LICENSE,
        "standard_name_vocabulary": STANDARD_NAME_VOCABULARY,
        "product_version": __version__,
        "hipdyn_version": __version__,
        "git_revision": rev,
        "article_doi": DOI,
    }


def iso_duration(seconds: float) -> str:
    """An ISO 8601 duration of ``seconds`` to 12 significant digits, in positional notation
    (``PT0.005S``, ``PT0.00001S``): the ACDD ``time_coverage_duration`` and
    ``time_coverage_resolution`` of a time series."""
    if not (math.isfinite(seconds) and seconds >= 0):
        raise ValueError(f"seconds: {seconds!r} must be a finite duration >= 0")
    return f"PT{format(Decimal(f'{float(seconds):.12g}'), 'f')}S"


#: the ISO 19115-1 codes an ACDD ``coverage_content_type`` may take
CONTENT_TYPES = ("image", "thematicClassification", "physicalMeasurement", "auxiliaryInformation",
                 "qualityInformation", "referenceInformation", "modelResult", "coordinate")


def set_content_types(ds, default: str = "modelResult", **by_name: str):
    """Give every variable of ``ds`` its ACDD ``coverage_content_type``, in place: ``coordinate``
    for the coordinates, ``by_name[name]`` where given, else ``default``; returns ``ds``."""
    for code in (default, *by_name.values()):
        if code not in CONTENT_TYPES:
            raise ValueError(f"coverage_content_type: {code!r} is not one of {', '.join(CONTENT_TYPES)}")
    unknown = sorted(set(by_name) - set(ds.variables))
    if unknown:
        raise KeyError(f"coverage_content_type: no variable {unknown[0]!r} in the dataset")
    for name, var in ds.variables.items():
        var.attrs["coverage_content_type"] = "coordinate" if name in ds.coords else by_name.get(name, default)
    return ds
