"""Inputs that pass their own checks but would make a run meaningless or harmful: an
interpolant that swings outside its samples (gait CSV spline, ISO load PCHIP), an output
path that is not a regular file, a name with a final newline, YAML merge keys, a gait CSV
with a byte-order mark, and SIGTERM / SIGHUP during a run."""

from __future__ import annotations

import copy
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from hipdyn.cli import main
from hipdyn.config import ConfigError, load_config
from hipdyn.config.gait import GaitError, read_gait_csv
from hipdyn.io.atomic import OutputError, atomic_path
from hipdyn.model.interpolation import overshoot
from hipdyn.model.iso14242 import CycleError, WalkingCycle

from helpers import CONFIG, ROOT

SMALL = ROOT / "tests" / "data" / "config-small.yaml"
HEADER = "time_s,fe_deg,aa_deg,ie_deg,fx_N,fy_N,fz_N"


def _one_line(capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    return err


# -- interpolated inputs ------------------------------------------------------------------
def _gait_rows(n=20, extra=None):
    """A smooth cycle of n + 1 rows; ``extra`` = (after row k, dt, column, value): one more
    sample dt after row k, equal to row k but for ``column``."""
    t = np.linspace(0.0, 1.0, n + 1)
    rows = [[ti, 25 * math.cos(2 * math.pi * ti), 1.0, -2.0, 0.0, 1000.0 + 500 * math.cos(2 * math.pi * ti), 0.0]
            for ti in t]
    if extra:
        k, dt, col, value = extra
        row = list(rows[k])
        row[0] += dt
        row[HEADER.split(",").index(col)] = value
        rows.insert(k + 1, row)
    return rows


def _gait_file(path: Path, rows, prefix="", newline="\n") -> Path:
    path.write_bytes((prefix + newline.join([HEADER] + [",".join(repr(float(x)) for x in r) for r in rows])
                      + newline).encode("utf-8"))
    return path


# (id, extra sample, the column refused)
SWINGS = [
    ("force-samples-1us-apart", (4, 1e-6, "fy_N", 3000.0), "fy_N"),
    ("angle-samples-100us-apart", (7, 1e-4, "fe_deg", 35.0), "fe_deg"),
    ("lateral-force-step-over-1ms", (12, 1e-3, "fx_N", 2000.0), "fx_N"),
]


@pytest.mark.parametrize("extra, column", [s[1:] for s in SWINGS], ids=[s[0] for s in SWINGS])
def test_a_gait_whose_spline_swings_outside_its_samples_is_refused(tmp_path, capsys, extra, column):
    """Through `hipdyn wear --gait-csv`: status 2 and one line naming the file, the column,
    the swing and the two close samples; nothing is simulated or written."""
    path = _gait_file(tmp_path / "gait.csv", _gait_rows(extra=extra))
    rc = main(["wear", "fig08a", "--config", str(CONFIG), "--couple", "ceramic_on_polyethylene", "--gait-csv", str(path),
               "--results", str(tmp_path / "out")])
    err = _one_line(capsys)
    k = extra[0]
    assert rc == 2 and f"{path}, column {column}: the periodic cubic spline" in err, err
    assert f"(lines {k + 2} and {k + 3})" in err and "outside the samples' range" in err, err
    assert not (tmp_path / "out").exists()


def test_an_evenly_sampled_gait_passes_the_range_check(tmp_path):
    """The control: the same cycle without the close sample, and with a sample 10 ms after a
    row (an uneven but sound sampling)."""
    for extra in (None, (4, 1e-2, "fy_N", 1000.0 + 500 * math.cos(2 * math.pi * 0.21))):
        read_gait_csv(_gait_file(tmp_path / "g.csv", _gait_rows(extra=extra)), 1.0)


ISO_POINTS = [
    ("peak-and-trough-1us-apart", (0.0, 0.11, 0.110001, 0.3, 0.5, 0.62, 0.8), (300, 3000, 300, 1500, 3000, 300, 300)),
    ("rise-over-1us", (0.0, 0.1, 0.100001, 0.5, 0.62, 0.8), (300, 300, 3000, 3000, 300, 300)),
    ("the-configured-points", None, None),
]


@pytest.mark.parametrize("times, forces", [p[1:] for p in ISO_POINTS], ids=[p[0] for p in ISO_POINTS])
def test_the_iso_load_interpolant_stays_within_its_control_values(times, forces):
    """The PCHIP of the ISO load passes the same range check (on a grid 10x finer than the
    check's); a periodic cubic spline through the same points would be refused."""
    from scipy.interpolate import CubicSpline

    if times is None:
        cyc = load_config(CONFIG).cycle
        times, forces = tuple(cyc.load_times), tuple(cyc.load_forces)
    cyc = WalkingCycle(1.0, times, forces, 0.06, 0.37)
    load = cyc.load_array(np.linspace(0.0, 1.0, 2_000_001))
    assert min(forces) - 1e-9 <= load.min() and load.max() <= max(forces) + 1e-9
    if len(set(np.diff(times).round(9))) and min(np.diff(times)) < 1e-5:  # the close points
        t = np.array([*times, 1.0])
        f = np.array([*forces, forces[0]], float)
        assert overshoot(t, CubicSpline(t, f, bc_type="periodic").c.T, f, 1.0) is not None


def test_the_iso_load_check_refuses_a_swing(monkeypatch):
    """Were the load interpolant to swing (here: a periodic cubic spline in place of PCHIP),
    the configuration check refuses it in one line naming both keys."""
    from scipy.interpolate import CubicSpline

    from hipdyn.model import iso14242

    def spline(times, values, period):
        t = np.concatenate([times, [period]])
        return t, CubicSpline(t, np.concatenate([values, values[:1]]), bc_type="periodic").c

    monkeypatch.setattr(iso14242, "_periodic_pchip", spline)
    with pytest.raises(CycleError, match=r"^iso14242.load_time_s / load_force_N: the load interpolated .* reaches"):
        WalkingCycle(1.0, ISO_POINTS[0][1], ISO_POINTS[0][2], 0.06, 0.37)


# -- outputs that are not regular files ----------------------------------------------------
def _symlink_to_file(tmp_path):
    (tmp_path / "real.csv").write_text("keep\n")
    (tmp_path / "out").symlink_to(tmp_path / "real.csv")
    return tmp_path / "out", "a symbolic link"


def _dangling_symlink(tmp_path):
    (tmp_path / "out").symlink_to(tmp_path / "nowhere.csv")
    return tmp_path / "out", "a symbolic link"


def _fifo(tmp_path):
    os.mkfifo(tmp_path / "out")
    return tmp_path / "out", "a FIFO"


def _device(_tmp_path):
    return Path("/dev/null"), "a device node"


def _symlink_to_folder(tmp_path):
    (tmp_path / "d").mkdir()
    (tmp_path / "out").symlink_to(tmp_path / "d")
    return tmp_path / "out", "a symbolic link"


NOT_REGULAR = [_symlink_to_file, _dangling_symlink, _fifo, _device, _symlink_to_folder]


@pytest.mark.parametrize("command", [["table1"], ["inputs", "--step-s", "0.01"]], ids=["table1", "inputs"])
@pytest.mark.parametrize("make", NOT_REGULAR, ids=[m.__name__.strip("_") for m in NOT_REGULAR])
def test_an_output_that_is_not_a_regular_file_is_refused(tmp_path, capsys, command, make):
    path, kind = make(tmp_path)
    before = os.lstat(path)
    rc = main([*command, "--config", str(SMALL), "--out", str(path)])
    err = _one_line(capsys)
    assert rc == 1 and f"'{path}' is {kind}" in err, err
    after = os.lstat(path)
    assert (after.st_mode, after.st_ino) == (before.st_mode, before.st_ino)
    if make is _symlink_to_file:
        assert (tmp_path / "real.csv").read_text() == "keep\n"
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


def test_the_atomic_writer_refuses_a_link_made_during_the_write(tmp_path):
    """Every writer goes through atomic_path, which checks again before the rename; a figure
    (save_figure) is refused the same way."""
    import matplotlib.pyplot as plt

    from hipdyn.figures.style import save_figure

    target = tmp_path / "a.nc"
    with pytest.raises(OutputError, match="is a symbolic link"):
        with atomic_path(target) as tmp:
            tmp.write_text("x")
            target.symlink_to(tmp_path / "elsewhere")
    assert target.is_symlink() and sorted(p.name for p in tmp_path.iterdir()) == ["a.nc"]
    fig = plt.figure()
    (tmp_path / "f.png").symlink_to(tmp_path / "a.nc")
    with pytest.raises(OutputError, match="f.png' is a symbolic link"):
        save_figure(fig, tmp_path / "f.png")
    plt.close(fig)


# -- names with a final newline -------------------------------------------------------------
def _renamed(data, section, old, new=None):
    d = copy.deepcopy(data)
    d[section] = {(new if k == old else k): v for k, v in d[section].items()}
    return d


def _variant_renamed(data):
    d = copy.deepcopy(data)
    st = d["studies"]["model_variants"]
    st["variants"]["printed_damping\n"] = st["variants"].pop("printed_damping")
    return d


NEWLINE_NAMES = [
    ("case", lambda d: _renamed(d, "cases", "fig08d", "fig08d\n"), "'fig08d\\n' must match"),
    ("study", lambda d: _renamed(d, "studies", "model_variants", "model_variants\n"), "'model_variants\\n' must match"),
    ("variant", _variant_renamed, "'printed_damping\\n' must match"),
    ("wear-run", lambda d: _renamed(d, "wear", "fig08a", "fig08a\n"), "'fig08a\\n' must match"),
]


@pytest.mark.parametrize("edit, fragment", [n[1:] for n in NEWLINE_NAMES], ids=[n[0] for n in NEWLINE_NAMES])
def test_a_name_with_a_final_newline_is_refused(tmp_path, capsys, edit, fragment):
    data = yaml.safe_load(SMALL.read_text())
    data["wear"] = copy.deepcopy(yaml.safe_load(CONFIG.read_text())["wear"])
    data["figures"] = {k: [c for c in v if c != "fig08d"] or ["fig08a"] for k, v in data["figures"].items()}
    data["studies"]["model_variants"]["cases"] = ["fig08a"]
    good = tmp_path / "good.yaml"
    good.write_text(yaml.safe_dump(data))
    assert main(["list", "--config", str(good)]) == 0, capsys.readouterr().err
    capsys.readouterr()
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(edit(data)))
    rc = main(["list", "--config", str(bad)])
    err = _one_line(capsys)
    assert rc == 2 and fragment in err, err


# -- YAML merge keys ------------------------------------------------------------------------
def _merge_config(tmp_path, cases_text: str) -> Path:
    data = yaml.safe_load(SMALL.read_text())
    for key in ("cases", "table2", "figures", "studies"):
        data.pop(key, None)
    p = tmp_path / "merge.yaml"
    p.write_text(yaml.safe_dump(data) + cases_text)
    return p


MERGES = [
    ("one-anchor", "cases:\n  base: &base {time: {end_s: 0.01}, geometry: {radial_clearance_um: 60.0}}\n"
     "  a: {<<: *base}\n", ["c = 60 um", "t = 0..0.01 s"]),
    ("list-of-anchors", "cases:\n  x: &x {geometry: {radial_clearance_um: 60.0}}\n"
     "  y: &y {time: {end_s: 0.02}}\n  a: {<<: [*x, *y]}\n", ["c = 60 um", "t = 0..0.02 s"]),
    ("written-key-overrides-merged", "cases:\n  x: &x {geometry: {radial_clearance_um: 60.0}, time: {end_s: 0.02}}\n"
     "  a:\n    <<: *x\n    time: {end_s: 0.03}\n", ["c = 60 um", "t = 0..0.03 s"]),
]


@pytest.mark.parametrize("text, shown", [m[1:] for m in MERGES], ids=[m[0] for m in MERGES])
def test_yaml_merge_keys_have_their_standard_meaning(tmp_path, capsys, text, shown):
    """`hipdyn list` of cases written with merge keys: a merged case has the values of the
    anchored one(s), a key written in the case overrides a merged one; the configuration
    parses as PyYAML's own safe loader parses it."""
    from hipdyn.config.loading import read_yaml

    assert read_yaml(text) == yaml.safe_load(text)
    rc = main(["list", "--config", str(_merge_config(tmp_path, text))])
    out = capsys.readouterr()
    assert rc == 0, out.err
    line = next(x for x in out.out.splitlines() if x.startswith("a "))
    assert all(s in line for s in shown), line


def test_a_key_written_twice_beside_a_merge_key_is_still_refused(tmp_path, capsys):
    body = "cases:\n  x: &x {time: {end_s: 0.01}}\n  a:\n    <<: *x\n    load_scale: 1.0\n    load_scale: 2.0\n"
    rc = main(["list", "--config", str(_merge_config(tmp_path, body))])
    err = _one_line(capsys)
    assert rc == 2 and "key 'load_scale' appears twice in this mapping" in err, err


# -- a byte-order mark --------------------------------------------------------------------------
BOM = "\ufeff"


@pytest.mark.parametrize("newline", ["\n", "\r\n"], ids=["lf", "crlf"])
def test_a_gait_csv_with_a_byte_order_mark_reads_as_without(tmp_path, newline):
    rows = _gait_rows()
    plain = read_gait_csv(_gait_file(tmp_path / "plain.csv", rows), 1.0)
    marked = read_gait_csv(_gait_file(tmp_path / "bom.csv", rows, prefix=BOM, newline=newline), 1.0)
    assert marked.time == plain.time and marked.values == plain.values


def test_a_gait_csv_with_a_byte_order_mark_in_the_configuration(tmp_path):
    """`wear.<run>.gait_csv` is checked when the configuration loads."""
    _gait_file(tmp_path / "gait.csv", _gait_rows(), prefix=BOM)
    data = yaml.safe_load(CONFIG.read_text())
    data["wear"]["fig08a"]["gait_csv"] = "gait.csv"
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(data))
    assert load_config(tmp_path / "c.yaml").gait_path("fig08a") == tmp_path / "gait.csv"
    with pytest.raises(GaitError, match="column 'time_s' is missing"):  # a BOM is not the only thing fixed
        read_gait_csv(_gait_file(tmp_path / "g2.csv", _gait_rows(), prefix=BOM + BOM), 1.0)


def test_a_configuration_with_a_byte_order_mark_loads(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_bytes(b"\xef\xbb\xbf" + SMALL.read_bytes())
    assert load_config(p).case_names == load_config(SMALL).case_names
    with pytest.raises(ConfigError):
        load_config(tmp_path / "missing.yaml")


# -- SIGTERM and SIGHUP ---------------------------------------------------------------------------
# `hipdyn run` with xarray's to_netcdf slowed after it has written the temporary file: it then
# creates the marker file and sleeps, so that the signal lands inside the atomic write.
_SLOW_WRITE_CHILD = """
import sys, time
from pathlib import Path
import xarray as xr
from hipdyn import cli

marker = sys.argv[1]
write = xr.Dataset.to_netcdf

def slow_to_netcdf(self, path, *args, **kwargs):
    result = write(self, path, *args, **kwargs)
    Path(marker).write_text(str(path))
    time.sleep(120)
    return result

xr.Dataset.to_netcdf = slow_to_netcdf
sys.exit(cli.main(sys.argv[2:]))
"""


@pytest.fixture(scope="module")
def short_config(tmp_path_factory):
    d = yaml.safe_load(SMALL.read_text())
    d["cases"]["fig08d"]["time"] = {"end_s": 0.002}
    p = tmp_path_factory.mktemp("signals") / "config.yaml"
    p.write_text(yaml.safe_dump(d))
    return p


def _start(tmp_path, config, case="fig08d"):
    marker = tmp_path / "marker"
    folder = tmp_path / "out"
    folder.mkdir()
    proc = subprocess.Popen([sys.executable, "-c", _SLOW_WRITE_CHILD, str(marker), "run", case, "--config", str(config),
                             "--out", str(folder / "case.nc"), "--quiet"], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: [signal.signal(s, signal.SIG_DFL) for s in (signal.SIGTERM, signal.SIGHUP)])
    return proc, marker, folder


@pytest.mark.parametrize("sig, status", [(signal.SIGTERM, 143), (signal.SIGHUP, 129)], ids=["SIGTERM", "SIGHUP"])
def test_a_signal_during_the_write_ends_with_one_line_and_no_file(tmp_path, short_config, sig, status):
    proc, marker, folder = _start(tmp_path, short_config)
    deadline = time.monotonic() + 120
    while not marker.exists():
        assert proc.poll() is None, proc.stderr.read()[-2000:]
        assert time.monotonic() < deadline, "the child never reached the write"
        time.sleep(0.05)
    assert Path(marker.read_text()).parent == folder  # the temporary file exists now
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == status, err
    assert err.strip().splitlines() == [f"hipdyn: terminated by {sig.name} (run)"]
    assert list(folder.iterdir()) == []


def test_sigterm_during_the_integration_ends_with_one_line(tmp_path):
    """Before any file: fig08a's full span of config/config.yaml integrates for many seconds."""
    marker_free = [sys.executable, "-m", "hipdyn", "run", "fig08a", "--out", str(tmp_path / "a.nc"), "--quiet"]
    proc = subprocess.Popen(marker_free, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGTERM, signal.SIG_DFL))
    time.sleep(4.0)  # imports done, integrating
    assert proc.poll() is None
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert err.strip().splitlines() == ["hipdyn: terminated by SIGTERM (run)"]
    assert list(tmp_path.iterdir()) == []
