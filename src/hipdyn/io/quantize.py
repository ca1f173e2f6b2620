"""Quantisation of case datasets for smaller archives (``hipdyn archive --significant-digits N``).

:func:`quantize_case` writes a case dataset again with its float time series rounded to N
significant decimal digits by netCDF-C's BitRound (through xarray's ``significant_digits`` and
``quantize_mode`` encoding) and records it with the attributes of CF 1.11 section 8.4.
:func:`check_digits` ties N to the integration: at least ``ceil(-log10(rtol)) + 1`` digits
for the tightest solver rtol a case recorded (:func:`required_digits`).  The time coordinate,
the event log, the integer flags and the scalars are written bit for bit.
"""

from __future__ import annotations

import datetime as _dt
import math
from pathlib import Path

import yaml

from .. import __version__


class QuantizationError(ValueError):
    """A number of digits refused, or a case file that cannot be quantised; one line."""


#: netCDF-C's quantisation of the archived time series.  BitRound rounds the mantissa to the
#: nearest value with ``nsb`` explicit bits, so its error has a bound that holds for every
#: value, ``|q - v| <= 2**-(nsb + 1) * |v|``, and it keeps no bit more than that bound needs:
#: of the three modes it gives the smallest files at the same number of digits, BitGroom
#: (which keeps spare bits) the largest (benchmarks/RESULTS.md, "Archive quantisation").
QUANTIZE_MODE = "BitRound"
#: the CF 1.11 name of :data:`QUANTIZE_MODE` (the container's ``algorithm``)
CF_ALGORITHM = "bitround"
#: the container variable every quantised variable names in its ``quantization`` attribute
QUANTIZATION_VARIABLE = "quantization_info"
#: most significant digits asked for: a double holds 15 decimal digits (DBL_DIG); more would
#: keep everything, which the lossless default does
MAX_SIGNIFICANT_DIGITS = 15
#: the Conventions of a quantised case file (CF 1.11 defines the quantization attributes)
QUANTIZED_CONVENTIONS = "CF-1.11, ACDD-1.3"


def significant_bits(digits: int) -> int:
    """Explicit mantissa bits BitRound keeps for ``digits`` significant decimal digits:
    ``ceil((digits - 1) * log2(10))``, the fewest for which its bound ``2**-(nsb + 1)``
    is at most ``0.5 * 10**(1 - digits)`` (half a unit in the last of ``digits`` digits)."""
    return math.ceil((digits - 1) * math.log2(10))


def max_relative_error(digits: int) -> float:
    """BitRound's bound on ``|q - v| / |v|`` at ``digits`` significant digits, ``2**-(nsb + 1)``."""
    return 2.0 ** -(significant_bits(digits) + 1)


def required_digits(rtol: float) -> int:
    """The fewest significant digits the archive keeps for a solver of relative tolerance
    ``rtol``: ``ceil(-log10(rtol)) + 1``.  With them the quantisation error,
    ``<= 0.5 * 10**(1 - N) * |v|``, is at most half of ``rtol * |v|``, the error the solver
    is allowed in one step, so no digit the integration resolves is thrown away."""
    return math.ceil(-math.log10(rtol) - 1e-9) + 1


def case_rtol(attrs: dict) -> float:
    """The tightest relative tolerance (free flight or contact) in a case dataset's recorded
    configuration (``case_config_yaml``), or :class:`QuantizationError`."""
    member = f"cases/{attrs.get('case', '?')}.nc"
    try:
        solver = yaml.safe_load(attrs.get("case_config_yaml", ""))["parameters"]["solver"]
        return min(float(solver[phase]["rtol"]) for phase in ("free", "contact"))
    except (yaml.YAMLError, KeyError, TypeError, ValueError):
        raise QuantizationError(f"{member}: records no solver rtol (parameters.solver.free/contact.rtol "
                           f"in case_config_yaml), so no number of digits can be checked against it") from None


def quantized_variables(ds) -> list[str]:
    """The variables quantised: the float time series (floats along ``time``), not the time
    coordinate, the event log (along ``event``), the integer flags or the scalars."""
    return [n for n, v in ds.data_vars.items() if "time" in v.dims and v.dtype.kind == "f"]


def check_digits(digits, files: dict[str, Path], label: str = "--significant-digits") -> None:
    """Refuse ``digits`` (one line naming ``label`` and the value) unless it is an integer in
    ``1..MAX_SIGNIFICANT_DIGITS`` and at least :func:`required_digits` of every case's rtol."""
    import xarray as xr

    if isinstance(digits, bool) or not isinstance(digits, int) or not 1 <= digits <= MAX_SIGNIFICANT_DIGITS:
        raise QuantizationError(f"{label} {digits!r}: not a whole number of significant digits from 1 to "
                           f"{MAX_SIGNIFICANT_DIGITS} (leave it out for lossless files)")
    for m in sorted(files):
        if not m.startswith("cases/"):
            continue
        with xr.open_dataset(files[m]) as ds:
            attrs = dict(ds.attrs)
            quantized = [n for n, v in ds.data_vars.items() if "quantization" in v.attrs
                         or any(k.startswith("_Quantize") for k in v.attrs)]
        if quantized:
            raise QuantizationError(f"{m}: quantised already ({quantized[0]}), so it cannot be quantised to {label} "
                               f"{digits} within the stated error; archive it without {label} or simulate it again")
        rtol = case_rtol(attrs)
        need = required_digits(rtol)
        if digits < need:
            raise QuantizationError(f"{label} {digits}: fewer than the {need} digits that {m}'s solver rtol {rtol:g} "
                               f"justifies (at least ceil(-log10(rtol)) + 1); nothing written")


def quantize_case(src, dst, digits: int) -> Path:
    """Write the case dataset ``src`` to ``dst`` with its float time series quantised to
    ``digits`` significant decimal digits (:data:`QUANTIZE_MODE` with
    :func:`significant_bits` bits, through xarray's ``significant_digits``/``quantize_mode``
    encoding), everything else as it was.

    The file records the quantisation as CF 1.11 asks: a container variable
    ``quantization_info`` (``algorithm``, ``implementation``) and, on each quantised
    variable, ``quantization``, ``quantization_nsb`` and
    ``quantization_maximum_relative_error``; netCDF-C adds its own
    ``_QuantizeBitRoundNumberOfSignificantBits``.  ``Conventions`` becomes CF-1.11 and
    ``history`` gains a line.  The caller checks ``digits`` first (:func:`check_digits`).
    """
    import netCDF4
    import numpy as np
    import xarray as xr

    from .netcdf import encoding_for

    nsb = significant_bits(digits)
    ds = xr.load_dataset(src)
    names = quantized_variables(ds)
    ds[QUANTIZATION_VARIABLE] = ((), np.int8(0), {
        "algorithm": CF_ALGORITHM,
        "implementation": f"libnetcdf version {netCDF4.__netcdf4libversion__} "
                          f"(netCDF4-python {netCDF4.__version__}, hipdyn {__version__})",
        "long_name": "quantization of the float time series",
        "comment": f"{digits} significant decimal digits asked for (hipdyn archive); BitRound keeps "
                   f"ceil(({digits} - 1) * log2(10)) = {nsb} explicit mantissa bits, so every quantised value "
                   f"is within {max_relative_error(digits):.3g} of the simulated one, relative",
    })
    for n in names:
        ds[n].attrs.update({"quantization": QUANTIZATION_VARIABLE, "quantization_nsb": np.int32(nsb),
                            "quantization_maximum_relative_error": max_relative_error(digits)})
    ds.attrs["Conventions"] = QUANTIZED_CONVENTIONS
    stamp = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    ds.attrs["history"] = (f"{ds.attrs.get('history', '')}\n{stamp} hipdyn archive: {len(names)} float time series "
                           f"quantised to {digits} significant digits ({QUANTIZE_MODE}, {nsb} bits)").lstrip("\n")
    encoding = encoding_for(ds)
    for n in names:
        encoding[n] = dict(encoding.get(n, {}), significant_digits=nsb, quantize_mode=QUANTIZE_MODE)
    dst = Path(dst)
    ds.to_netcdf(dst, engine="netcdf4", format="NETCDF4", encoding=encoding)
    return dst


def quantization_note(digits: int) -> str:
    """What a quantised archive says about its case files (README and description)."""
    return (f"The float time series of the case files are quantised to {digits} significant digits "
            f"({QUANTIZE_MODE}, {significant_bits(digits)} mantissa bits: relative error at most "
            f"{max_relative_error(digits):.3g}; CF 1.11 attributes quantization_info, quantization_nsb); "
            f"time, the event log and the flags are exact.")
