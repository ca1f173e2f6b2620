"""The commands on files and the installation: ``archive``, ``unpack``, ``html``, ``init``,
``path`` and ``jit``."""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

from ..config import load_config
from ..io.atomic import check_output, writing


def _cmd_archive(args):
    from ..io.archive import ArchiveError, archive_digits, archive_name, build_archive
    from ..io.quantize import max_relative_error
    from ..io.provenance import git_revision

    cfg = load_config(args.config)
    out = check_output(Path(args.out or Path(args.results) / "archive" / archive_name()))
    digits, label = args.significant_digits, "--significant-digits"
    if digits is None and archive_digits(cfg) is not None:
        digits, label = archive_digits(cfg), "archive.significant_digits"
    try:
        with writing(out):
            build_archive(cfg, args.config, args.results, out, git_revision=git_revision(),
                          significant_digits=digits, digits_label=label)
    except ArchiveError as exc:
        print(f"hipdyn: archive error: {exc}", file=sys.stderr)
        return 1
    kept = ("lossless" if digits is None else
            f"time series to {digits} significant digits, relative error <= {max_relative_error(digits):.2g}")
    print(f"{len(cfg.case_names)} cases -> {out} ({out.stat().st_size / 1e6:.1f} MB, {kept})")
    return 0


def _cmd_unpack(args):
    from ..io.unpack import ArchiveError, unpack

    cfg = load_config(args.config) if args.config else None
    try:
        placed = unpack(args.archive, args.dest, cfg=cfg, config_label=args.config or "")
    except ArchiveError as exc:
        print(f"hipdyn: archive refused: {exc}", file=sys.stderr)
        return 1
    print(f"{len(placed)} datasets checked and restored below {args.dest}/ "
          f"(checksums and configuration fingerprints match {args.config})")
    return 0


def _cmd_html(args):
    from ..report import notebook_html

    src = Path(args.notebook)
    if not src.is_file():
        print(f"hipdyn: error: notebook: {str(src)!r} does not exist", file=sys.stderr)
        return 1
    out = check_output(Path(args.out))
    try:
        notebook_html(src, out, args.title)
    except ValueError as exc:
        print(f"hipdyn: error: {exc}", file=sys.stderr)
        return 1
    print(f"{src} -> {out} ({out.stat().st_size / 1e6:.1f} MB, self-contained)")
    return 0


def _cmd_init(args):
    from ..project import ProjectError, init_project, kernel_installed

    try:
        written = init_project(args.dir)
    except ProjectError as exc:
        print(f"hipdyn: error: init: {exc}", file=sys.stderr)
        return 1
    print(f"{len(written)} files -> {args.dir}/ ({', '.join(str(p.relative_to(args.dir)) for p in written)})")
    here = os.path.abspath(args.dir) == os.path.abspath(os.curdir)
    print(f"next: {'' if here else f'cd {args.dir} && '}snakemake -j2   (README.md there says more)")
    if kernel_installed() is False:
        print("the notebooks need the Jupyter kernel 'hipdyn', not installed here: "
              "python -m ipykernel install --sys-prefix --name hipdyn")
    return 0


def _cmd_path(args):
    from ..project import ProjectError, installed_file

    try:
        print(installed_file(args.file))
    except ProjectError as exc:
        print(f"hipdyn: error: path: {exc}", file=sys.stderr)
        return 1
    return 0


def _cmd_jit(args):
    """Compile (or load from numba's cache) the kernels of both engines with a 1 ms run of
    one case per engine (the compiled ones in both arithmetics, ``solver.arithmetic``), the
    wear map's loop, the elastic-foundation contact's and the wear laws' cell integrals, so
    that no pipeline job pays the compilation (``make venv`` runs it)."""
    import dataclasses

    import numba
    import numpy as np

    from ..engines import simulate

    cfg = load_config(args.config)
    case = cfg.case(args.case or cfg.case_names[0])
    case = dataclasses.replace(case, t_end=case.t_start + 1e-3, output_step=min(case.output_step, 1e-4))
    for engine in ("solve_ivp", "compiled"):
        t = time.perf_counter()
        for arithmetic in ("scipy", "fast") if engine == "compiled" else ("scipy",):
            simulate(dataclasses.replace(case, solver=dataclasses.replace(case.solver, engine=engine,
                                                                          arithmetic=arithmetic)))
        if engine == "compiled":
            from ..engines import peak_kernels  # noqa: F401  (compiled, or loaded, at import)
        print(f"{engine:9s} kernels ready in {time.perf_counter() - t:5.2f} s")
    from ..engines.spatial import simulate_spatial_with
    from ..model.spatial import ISO_MOTION, SpatialCase

    from ..analysis.wear import CupGrid, wear_map

    t = time.perf_counter()
    for engine, arithmetic in (("solve_ivp", "scipy"), ("compiled", "scipy"), ("compiled", "fast")):
        base = dataclasses.replace(case, solver=dataclasses.replace(case.solver, arithmetic=arithmetic))
        simulate_spatial_with(SpatialCase(base=base, motion=ISO_MOTION), engine)
    wear_map(CupGrid(0.016, 2, 2), np.array([[0.0], [1.0], [0.0]]), np.ones(1), np.ones(1), 1e-4, 1e-4, 1e-16)
    from ..analysis.cup_contact import ElasticFoundation
    from ..model.materials import COUPLES

    from ..analysis.cup_contact import HertzPatch
    from ..analysis.wear_laws import cell_integrals

    couple = "ceramic_on_polyethylene"
    cup = CupGrid(0.016 + COUPLES[couple].clearance, 6, 12)
    pole, load, spin = np.array([[0.0], [1.0], [0.0]]), np.array([100.0]), np.array([[0.0], [0.0], [1.0]])
    ef = ElasticFoundation.for_couple(couple, 0.016)
    ef.pressure(cup, pole, load)
    for model in (ef, HertzPatch(2.5e-4)):
        for slip in (None, np.ones(1)):
            cell_integrals(cup, model, pole, load, spin, 1e-4, 0.016, slip=slip)
    print(f"{'spatial':9s} kernels ready in {time.perf_counter() - t:5.2f} s "
          "(both spatial engines, the wear map, the elastic-foundation contact and the wear laws' cell integrals)")
    from ..engines.kernels import arithmetic_mode, blas_core, rhs_contact_into

    print(f"numba {numba.__version__}, cache {rhs_contact_into.stats.cache_path}, BLAS {blas_core()}, "
          f"solver.arithmetic fast: plain-loops, scipy: dot products: {arithmetic_mode()}")
    return 0
