"""Installed use: the wheel holds the pipeline (Snakefile, workflow/, notebooks/, config/,
profiles/ under hipdyn/pipeline/), and ``hipdyn init DIR`` writes a project folder whose
Snakefile runs that installed copy as a Snakemake module, not the repository's."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from hipdyn import __version__, project
from hipdyn.cli import build_parser, main

from helpers import BIN, CONFIG, ROOT, planned

#: what the wheel must hold under hipdyn/pipeline/: every tracked file of these places
PIPELINE_PLACES = ["Snakefile", "workflow", "notebooks", "config", "profiles"]
#: what a build from a checkout reads
BUILD_INPUTS = ["pyproject.toml", "README.md", "LICENSE", "src", *PIPELINE_PLACES,
                "docs", "benchmarks/RESULTS.md", "tests/data/config-small.yaml"]


def tracked_pipeline_files() -> list[str]:
    out = subprocess.run(["git", "ls-files", "--", *PIPELINE_PLACES], cwd=ROOT, capture_output=True, text=True,
                         check=True).stdout
    return sorted(out.split())


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    """A wheel built as `pip wheel .` builds it, from a copy of the checkout's build inputs
    (so that the build's build/ and egg-info folders stay out of the repository)."""
    work = tmp_path_factory.mktemp("wheel")
    src = work / "checkout"
    src.mkdir()
    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info", ".ipynb_checkpoints")
    for name in BUILD_INPUTS:
        path = ROOT / name
        (src / name).parent.mkdir(parents=True, exist_ok=True)
        if path.is_dir():
            shutil.copytree(path, src / name, symlinks=True, ignore=ignore)
        else:
            shutil.copy2(path, src / name)
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "--quiet",
                    "--disable-pip-version-check", "-w", str(work / "dist"), str(src)],
                   check=True, capture_output=True, text=True, timeout=300)
    (whl,) = (work / "dist").glob("hipdyn-*.whl")
    return whl


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory) -> Path:
    """The wheel's files unpacked into a folder put first on PYTHONPATH (what pip does with a
    pure-Python wheel); the dependencies are this venv's."""
    site = tmp_path_factory.mktemp("site")
    with zipfile.ZipFile(wheel) as zf:
        zf.extractall(site)
    return site


def _env(site: Path) -> dict:
    return dict(os.environ, PYTHONPATH=str(site), PATH=os.pathsep.join([str(BIN), os.environ.get("PATH", "")]))


def test_the_wheel_holds_the_pipeline_as_files(wheel):
    with zipfile.ZipFile(wheel) as zf:
        names = set(zf.namelist())
        missing = [f for f in tracked_pipeline_files() if f"hipdyn/pipeline/{f}" not in names]
        assert not missing, f"not in {wheel.name}: {missing}"
        # the links of src/hipdyn/pipeline are followed: the members are the files' contents
        assert zf.read("hipdyn/pipeline/Snakefile") == (ROOT / "Snakefile").read_bytes()
        assert zf.read("hipdyn/pipeline/config/config.yaml") == CONFIG.read_bytes()
        assert "hipdyn/pipeline/notebooks/fig09.ipynb" in names and "hipdyn/pipeline/workflow/rules/common.smk" in names
        assert not [n for n in names if "__pycache__" in n or n.endswith(".pyc")]
        assert "hipdyn/config/config.schema.yaml" in names


def test_init_from_the_installed_package_plans_the_article_with_the_installed_workflow(installed, tmp_path):
    env = _env(installed)
    where = subprocess.run([sys.executable, "-c", "import hipdyn.project as p; print(p.snakefile())"], env=env,
                           capture_output=True, text=True, check=True, cwd=tmp_path).stdout.strip()
    assert where == str(installed / "hipdyn" / "pipeline" / "Snakefile")

    proc = subprocess.run([sys.executable, "-m", "hipdyn", "init", "proj"], env=env, capture_output=True, text=True,
                          cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    proj = tmp_path / "proj"
    assert sorted(str(p.relative_to(proj)) for p in proj.rglob("*") if p.is_file()) == [
        ".gitignore", "README.md", "Snakefile", "config/README.md", "config/config.yaml",
        "profiles/default/config.yaml", "profiles/slurm/config.yaml"]
    assert (proj / "config" / "config.yaml").read_bytes() == CONFIG.read_bytes()

    proc = subprocess.run([str(BIN / "snakemake"), "-n"], cwd=proj, env=env, capture_output=True, text=True, timeout=300)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-3000:]
    # the article's jobs and those beyond it, as test_workflow's dry run of the repository plans them
    counts = {rule: len(jobs) for rule, jobs in planned(proc).items()}
    # the article's 11 cases and those of Figs. 10 and 11 under the printed Eq. 13
    assert counts == {"inputs": 1, "simulate": 13, "table1": 1, "table2": 1, "figure": 8, "report": 1, "all": 1,
                      "spatial_case": 1, "wear_run": 1, "wear_figure": 1, "spatial_figure": 1,
                      "wear_compare_run": 4, "wear_compare_table": 1}, out[-2000:]
    # the notebooks are the installed package's, not the repository's
    assert str(installed / "hipdyn" / "pipeline" / "notebooks" / "fig09.ipynb") in out
    assert str(ROOT / "notebooks") not in out
    assert not (proj / "results").exists()


def test_the_installed_package_holds_what_the_configuration_points_to(installed, tmp_path):
    env = _env(installed)
    for rel, src in [("docs/model.md", "docs/model.md"), ("docs/claims.md", "docs/claims.md"),
                     ("docs/spatial.md", "docs/spatial.md"), ("benchmarks/RESULTS.md", "benchmarks/RESULTS.md"),
                     ("tests/data/config-small.yaml", "tests/data/config-small.yaml"),
                     ("config.schema.yaml", "src/hipdyn/config/config.schema.yaml")]:
        proc = subprocess.run([sys.executable, "-m", "hipdyn", "path", rel], env=env, capture_output=True, text=True,
                              cwd=tmp_path)
        assert proc.returncode == 0, proc.stderr
        where = Path(proc.stdout.strip())
        assert str(where).startswith(str(installed)) and where.read_bytes() == (ROOT / src).read_bytes(), rel
    proc = subprocess.run([sys.executable, "-m", "hipdyn", "path", "docs/nope.md"], env=env, capture_output=True,
                          text=True, cwd=tmp_path)
    assert proc.returncode == 1 and proc.stderr.startswith("hipdyn: error: path: 'docs/nope.md' is not a file")
    # the files a project gets name no file of a checkout but through `hipdyn path`
    for rel in ("config/README.md", "config/config.yaml"):
        text = (installed / "hipdyn" / "pipeline" / rel).read_text()
        assert "src/hipdyn/config/config.schema.yaml" not in text.replace("in a checkout, `src/hipdyn/config/", "")
        assert "hipdyn path" in text, rel


def test_the_project_readme_says_how_to_build_and_install_the_wheel(tmp_path):
    text = project.project_files()["README.md"]
    assert "pip wheel --no-deps -w dist ." in text
    assert f"pip install 'dist/hipdyn-{__version__}-py3-none-any.whl[pipeline,compiled]'" in text
    assert "pip install 'hipdyn[" not in text


def test_a_command_outside_a_project_says_none_is_here(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    for argv in (["list"], ["run", "fig08a"], ["table2"]):
        assert main(argv) == 2
        err = capsys.readouterr().err.splitlines()
        assert err == [f"hipdyn: error: no configuration here (config/config.yaml not in {tmp_path}): run in a "
                       "project folder (hipdyn init DIR writes one) or give --config FILE"], argv
    assert main(["list", "--config", str(CONFIG)]) == 0


def test_init_refuses_a_folder_that_is_not_empty(tmp_path, capsys):
    (tmp_path / "proj").mkdir()
    (tmp_path / "proj" / "mine.txt").write_text("keep")
    assert main(["init", str(tmp_path / "proj")]) == 1
    err = capsys.readouterr().err.splitlines()
    assert err == [f"hipdyn: error: init: {str(tmp_path / 'proj')!r} is not empty (1 entries: mine.txt); "
                   "give a new or empty folder (nothing is overwritten)"]
    assert sorted(p.name for p in (tmp_path / "proj").iterdir()) == ["mine.txt"]
    (tmp_path / "file").write_text("x")
    with pytest.raises(project.ProjectError, match="exists and is not a folder"):
        project.init_project(tmp_path / "file")


def test_init_fills_an_empty_folder(tmp_path):
    (tmp_path / "proj").mkdir()
    written = project.init_project(tmp_path / "proj")
    assert (tmp_path / "proj" / "Snakefile") in written
    assert f"hipdyn {__version__}" in (tmp_path / "proj" / "Snakefile").read_text()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["proj"]  # no staging folder left
    # the Snakefile a user gets is formatted as the workflow's own files are
    proc = subprocess.run([str(BIN / "snakefmt"), "--check", "--line-length", "120", "Snakefile"],
                          cwd=tmp_path / "proj", capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr


@pytest.mark.parametrize("form", [".", "absolute"])
def test_init_fills_the_current_folder_in_place(tmp_path, monkeypatch, capsys, form):
    here = tmp_path / "my-hips"
    here.mkdir()
    inode = here.stat().st_ino
    monkeypatch.chdir(here)
    assert main(["init", "." if form == "." else str(here)]) == 0
    out = capsys.readouterr().out
    assert "next: snakemake -j2" in out
    # the very folder the shell stands in, filled, not replaced by a renamed one
    assert os.getcwd() == str(here) and here.stat().st_ino == inode
    assert Path("Snakefile").is_file() and Path("config/config.yaml").read_bytes() == CONFIG.read_bytes()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["my-hips"]  # no staging folder left
    # a second init in the now non-empty folder is refused and changes nothing
    before = sorted(str(p) for p in here.rglob("*"))
    assert main(["init", "."]) == 1
    assert "is not empty (5 entries: .gitignore, README.md, Snakefile, ...)" in capsys.readouterr().err
    assert sorted(str(p) for p in here.rglob("*")) == before


def test_a_failed_init_in_an_empty_folder_removes_what_it_moved(tmp_path, monkeypatch):
    (tmp_path / "proj").mkdir()
    moves = []
    real = Path.rename

    def failing(self, target):
        moves.append(self.name)
        if len(moves) == 3:
            raise OSError(28, "No space left on device")
        return real(self, target)

    monkeypatch.setattr(Path, "rename", failing)
    with pytest.raises(project.ProjectError, match=r"cannot write the project folder '.*proj': No space left on device"):
        project.init_project(tmp_path / "proj")
    assert len(moves) == 3
    assert sorted(p.name for p in tmp_path.iterdir()) == ["proj"] and list((tmp_path / "proj").iterdir()) == []


def test_a_failed_init_leaves_nothing(tmp_path, monkeypatch):
    calls = []
    real = Path.write_text

    def failing(self, text, *a, **k):
        calls.append(self)
        if len(calls) == 3:
            raise OSError(28, "No space left on device")
        return real(self, text, *a, **k)

    monkeypatch.setattr(Path, "write_text", failing)
    with pytest.raises(project.ProjectError, match=r"cannot write the project folder '.*proj': No space left on device"):
        project.init_project(tmp_path / "proj")
    assert len(calls) == 3
    assert list(tmp_path.iterdir()) == []


def test_help_and_version_name_init(capsys):
    with pytest.raises(SystemExit):
        build_parser().parse_args(["--help"])
    text = " ".join(capsys.readouterr().out.split())  # argparse wraps lines
    assert "hipdyn init DIR" in text and "init" in text.split("commands:")[1]
    with pytest.raises(SystemExit):
        build_parser().parse_args(["init", "--help"])
    assert "cd DIR && snakemake -j2" in " ".join(capsys.readouterr().out.split())
    with pytest.raises(SystemExit):
        build_parser().parse_args(["--version"])
    assert capsys.readouterr().out.strip() == f"hipdyn {__version__}"
