"""The pipeline that ships inside the package, and ``hipdyn init DIR``: a project folder
that runs it.

The wheel holds the repository's Snakefile, ``workflow/``, ``notebooks/``, ``config/`` and
``profiles/`` under ``hipdyn/pipeline/`` (in the repository, ``src/hipdyn/pipeline/`` links to
them).  :func:`init_project` writes a folder with a copy of the article's configuration,
the default profiles, a Snakefile that uses the installed workflow as a Snakemake module
(:func:`snakefile`, looked up each time Snakemake runs, so an upgrade of hipdyn needs no
new project), a ``.gitignore`` and a README saying what to type.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

from . import __version__

#: the pipeline's files inside the installed package
PIPELINE = Path(__file__).resolve().parent / "pipeline"

#: files copied from the pipeline into a new project: the article's configuration, the
#: description of its keys, and the Snakemake profiles (profiles/default is applied by
#: Snakemake itself when it runs in the project folder)
COPIED = ("config/config.yaml", "config/README.md", "profiles/default/config.yaml", "profiles/slurm/config.yaml")

SNAKEFILE_TEXT = '''\
# A hipdyn project: the reproduction of Askari et al., Tribology International 69 (2014),
# doi 10.1016/j.triboint.2013.09.006, and your own cases (written by hipdyn init, hipdyn {version}).
#
#   snakemake -j2                 every table, figure and the report of config/config.yaml
#   snakemake -j2 fig10           one figure (and only the cases it needs)
#   snakemake -n                  what would be built, and why
#
# The rules and notebooks are those of the hipdyn installed where snakemake runs
# (hipdyn.project.snakefile()); this folder holds the configuration and results/.

from hipdyn.project import snakefile


module hipdyn:
    snakefile:
        str(snakefile())
    config:
        config


use rule * from hipdyn
'''

README_TEXT = '''\
# hipdyn project

Written by `hipdyn init` (hipdyn {version}). It runs the workflow of the installed hipdyn
package, which reproduces Askari et al., *Study of the friction-induced vibration and
contact mechanics of artificial hip joints*, Tribology International 69 (2014) 1-10,
doi:10.1016/j.triboint.2013.09.006, on the cases of `config/config.yaml`.

Once per environment (the pipeline's tools, the notebooks' Jupyter kernel, numba's cache):

```sh
pip wheel --no-deps -w dist .                                     # in a checkout of hipdyn: builds dist/hipdyn-{version}-py3-none-any.whl
pip install 'dist/hipdyn-{version}-py3-none-any.whl[pipeline,compiled]'
python -m ipykernel install --sys-prefix --name hipdyn
hipdyn jit
```

(hipdyn is not on the package index: the wheel is built from its source.)

Then, in this folder:

```sh
snakemake -j2                 # every table, figure and the report -> results/
snakemake -j2 fig10           # one figure (targets: table1 table2 fig04 fig06-fig12 report archive studies)
snakemake -n                  # dry run: what would be built, and why
hipdyn list                   # the cases of config/config.yaml
```

`config/config.yaml` is the article's configuration: edit it, or add your own cases under
`cases:` (each lists only what it changes from `defaults:`) and name them in `figures:`.
`config/README.md` says how the keys fit together; `hipdyn path config.schema.yaml` prints
where the schema that describes every key is, `hipdyn path docs/model.md` the model's
description (and so for `docs/claims.md`, `docs/spatial.md`, `benchmarks/RESULTS.md`). A copy elsewhere runs with
`snakemake -j2 --configfile my.yaml` (put the targets before `--configfile`); a wrong key
stops the run before any job with one line naming it.

Results land in `results/`: `cases/*.nc`, `tables/`, `figures/`, `report/reproduction.html`.
`profiles/default` makes Snakemake keep going past a failed case and rebuild interrupted
outputs; `profiles/slurm` runs the jobs on a SLURM cluster
(`snakemake --profile profiles/slurm`, with your account and partition in its config.yaml).
'''

GITIGNORE_TEXT = "results/\n.snakemake/\n"


class ProjectError(RuntimeError):
    """A project folder that cannot be written, or an installation without the pipeline;
    the message names the path and the reason."""


def snakefile() -> Path:
    """The installed pipeline's Snakefile (``hipdyn/pipeline/Snakefile``), for a project's
    ``module hipdyn: snakefile:``."""
    path = PIPELINE / "Snakefile"
    if not path.is_file():
        raise ProjectError(f"{str(path)!r} does not exist: this hipdyn installation has no pipeline "
                           f"(reinstall hipdyn {__version__})")
    return path


#: where ``hipdyn path`` finds a file that is not in the pipeline folder
PACKAGE_FILES = {"config.schema.yaml": Path(__file__).resolve().parent / "config" / "config.schema.yaml"}


def installed_file(rel: str = "") -> Path:
    """The installed copy of ``rel``: a file of the pipeline folder (``docs/model.md``,
    ``benchmarks/RESULTS.md``, ``notebooks/fig10.ipynb``, ...) or of :data:`PACKAGE_FILES`;
    the pipeline folder itself for ``""``."""
    path = PACKAGE_FILES.get(rel, PIPELINE / rel)
    if not path.exists() or ".." in Path(rel).parts:
        raise ProjectError(f"{rel!r} is not a file of this hipdyn installation ({str(PIPELINE)!r}; "
                           f"for example docs/model.md, config.schema.yaml)")
    return path


def project_files() -> dict[str, str]:
    """Relative path -> text of every file of a new project folder."""
    snakefile()  # an installation without the pipeline is refused before anything is written
    files = {rel: (PIPELINE / rel).read_text() for rel in COPIED}
    files["Snakefile"] = SNAKEFILE_TEXT.format(version=__version__)
    files["README.md"] = README_TEXT.format(version=__version__)
    files[".gitignore"] = GITIGNORE_TEXT
    return files


def init_project(dest) -> list[Path]:
    """Write a project folder at ``dest`` (:func:`project_files`); returns the files written.

    ``dest`` must not exist, or be an empty folder (``.`` and the current folder included):
    nothing is ever overwritten.  The files are written into a temporary folder beside
    ``dest``; a new ``dest`` is that folder renamed into place, an existing empty one stays
    where it is (a shell standing in it keeps its folder) and receives the staged entries
    one by one.  A failure removes the staging folder and whatever had been moved into
    ``dest``, so it leaves no half-written project.
    """
    dest = Path(dest)
    target = Path(os.path.abspath(dest))  # '.' and 'a/..' have no name to stage beside
    if target.exists() or target.is_symlink():
        if not target.is_dir():
            raise ProjectError(f"{str(dest)!r} exists and is not a folder; give a new or empty folder")
        entries = sorted(p.name for p in target.iterdir())
        if entries:
            shown = ", ".join(entries[:3]) + (", ..." if len(entries) > 3 else "")
            raise ProjectError(f"{str(dest)!r} is not empty ({len(entries)} entries: {shown}); "
                               "give a new or empty folder (nothing is overwritten)")
    files = project_files()
    parent = target.parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
        stage = Path(tempfile.mkdtemp(prefix=f".{target.name or 'project'}.hipdyn-init-", dir=parent))
    except OSError as exc:
        raise ProjectError(f"cannot make the folder {str(dest)!r}: {exc.strerror or exc}") from None
    moved: list[Path] = []
    try:
        for rel, text in files.items():
            path = stage / rel
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
        if target.is_dir():
            for entry in sorted(stage.iterdir()):
                into = target / entry.name
                if into.exists() or into.is_symlink():  # appeared since the check above
                    raise FileExistsError(17, f"{entry.name!r} appeared in the folder meanwhile")
                entry.rename(into)
                moved.append(into)
            stage.rmdir()
        else:
            umask = os.umask(0)
            os.umask(umask)
            stage.chmod(0o777 & ~umask)  # mkdtemp makes 0700
            stage.rename(target)
    except BaseException as exc:
        for path in moved:
            shutil.rmtree(path) if path.is_dir() and not path.is_symlink() else path.unlink(missing_ok=True)
        shutil.rmtree(stage, ignore_errors=True)
        if isinstance(exc, OSError):
            raise ProjectError(f"cannot write the project folder {str(dest)!r}: {exc.strerror or exc}") from None
        raise
    return [dest / rel for rel in files]


def kernel_installed(name: str = "hipdyn") -> bool | None:
    """Whether a Jupyter kernel ``name`` (the one papermill runs the notebooks with) is
    installed where this Python finds kernels; None when jupyter_client is not installed."""
    try:
        from jupyter_client.kernelspec import KernelSpecManager
    except ImportError:
        return None
    return name in KernelSpecManager().find_kernel_specs()
