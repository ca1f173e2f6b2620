"""NetCDF4 files written atomically, with lossless compression of the time series.

Every time series and the time coordinate are compressed with zlib level 4 and byte shuffle
(:data:`COMPRESSION`), chosen by measurement on the case of Fig. 8a: benchmarks/RESULTS.md
("Case files") gives the sizes and write times of the alternatives (other zlib levels, zstd,
bzip2, and blosc-zstd, which needs HDF5 filter plugins that other readers may lack).  The
state and its derived quantities are full-precision floats whose low mantissa bits carry no
pattern a lossless coder can use, so about two thirds of the raw size is what lossless
compression can reach.
"""

from __future__ import annotations

from pathlib import Path

import xarray as xr

from .atomic import atomic_path


#: the filter of every variable along ``time``
COMPRESSION = {"zlib": True, "complevel": 4, "shuffle": True}


def encoding_for(ds: xr.Dataset) -> dict:
    """zlib compression for every time series and the time coordinate; no ``_FillValue`` on
    coordinates (CF: a coordinate has no missing values); text coordinates as character
    arrays.

    A coordinate of text labels (``gait_phase``, ``case``, ``variant``) is stored as
    ``char name(name, stringN)``: CF 1.10 allows no ``string name(name)`` coordinate
    variable (coordinate variables are numeric), and xarray reads the character array back
    as the same text coordinate, index included.  A scalar text coordinate (a case
    dataset's ``case``) is a character array the same way."""
    enc = {}
    for name, var in ds.variables.items():
        e = dict(COMPRESSION) if "time" in var.dims else {}
        if name in ds.coords and var.dtype.kind == "f":
            e["_FillValue"] = None
        if name in ds.coords and var.dtype.kind in "OU" and var.ndim <= 1:
            e["dtype"] = "S1"
        if e:
            enc[name] = e
    return enc


def write_netcdf(ds: xr.Dataset, path) -> Path:
    """Write ``ds`` to ``path`` atomically (temporary file in the same folder, then rename).

    An interrupted write leaves either the old complete file or none.
    """
    path = Path(path)
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4", encoding=encoding_for(ds))
    return path
