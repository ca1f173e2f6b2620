"""Sizes of case files raw, lossless and quantised as ``hipdyn archive --significant-digits N``
packs them, with the largest relative error of the quantised float time series.

For each case file: its size uncompressed (the same variables without zlib), as written by
``hipdyn run`` (lossless, zlib 4 + shuffle) and after :func:`hipdyn.io.quantize.quantize_case`
at each number of digits; the smallest number the case's solver rtol allows is printed too.
The files are only read (the quantised copies go to a temporary folder).

    .venv/bin/python benchmarks/bench_quantize.py results/cases/fig08a.nc results/cases/fig11.nc [--digits 7 8 10]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
import xarray as xr

from hipdyn.io.quantize import case_rtol, max_relative_error, quantize_case, quantized_variables, required_digits
from hipdyn.io.netcdf import COMPRESSION, encoding_for


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cases", nargs="+", type=Path, help="case NetCDF files")
    ap.add_argument("--digits", nargs="+", type=int, default=[7, 8, 10])
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as scratch:
        raw_path, q_path = Path(scratch) / "raw.nc", Path(scratch) / "q.nc"
        for f in args.cases:
            ds = xr.load_dataset(f)
            enc = {k: {kk: vv for kk, vv in e.items() if kk not in COMPRESSION} for k, e in encoding_for(ds).items()}
            ds.to_netcdf(raw_path, engine="netcdf4", format="NETCDF4", encoding=enc)
            raw, lossless = raw_path.stat().st_size, f.stat().st_size
            names = quantized_variables(ds)
            rtol = case_rtol(ds.attrs)
            print(f"{f.name}: {ds.sizes['time']} samples of {len(names)} float series, rtol {rtol:g} "
                  f"(N >= {required_digits(rtol)}); raw {raw / 1e6:.2f} MB, lossless {lossless / 1e6:.2f} MB "
                  f"({lossless / raw:.0%} of raw)")
            for n in args.digits:
                t0 = time.perf_counter()
                quantize_case(f, q_path, n)
                dt = time.perf_counter() - t0
                q = xr.load_dataset(q_path)
                size = q_path.stat().st_size
                worst = max(float(np.nanmax(np.abs(q[v].values - ds[v].values)
                                            / np.where(ds[v].values == 0, 1.0, np.abs(ds[v].values)))) for v in names)
                print(f"  N={n}: {size / 1e6:.2f} MB ({size / raw:.0%} of raw, {size / lossless:.0%} of lossless), "
                      f"max relative error {worst:.3g} (bound {max_relative_error(n):.3g}), {dt:.1f} s")


if __name__ == "__main__":
    main()
