"""Solver faults, physics checks, atomic writes and repeatability (library side)."""

import copy
import dataclasses
import math
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from hipdyn.analysis.checks import PhysicsCheckError, run_checks
from hipdyn.engines import SimulationError, simulate
from hipdyn.engines import scipy_rk45
from hipdyn.runs.case import to_dataset
from hipdyn.io.netcdf import write_netcdf

from helpers import ROOT, SMALL, conservative_case, make_config


def _short(cfg, name="fig08a", t_end=0.01, **solver):
    case = dataclasses.replace(cfg.case(name), t_end=t_end)
    if solver:
        case = dataclasses.replace(case, solver=dataclasses.replace(case.solver, **solver))
    return case


def test_step_budget_names_case_time_and_reason(cfg):
    with pytest.raises(SimulationError) as err:
        simulate(_short(cfg, max_steps=500))
    e = err.value
    assert e.kind == "steps" and e.case == "fig08a" and 0 < e.t < 0.01
    assert str(e).startswith("case 'fig08a' failed at t = ")
    # the count at the check (every 1024 steps) and the configured limit, each where it belongs
    assert "step budget exceeded: 1024 steps taken, solver.max_steps = 500" in str(e)


@pytest.mark.parametrize("engine", ["solve_ivp", "compiled"])
def test_wall_clock_budget(cfg, engine):
    with pytest.raises(SimulationError, match=r"case 'fig08a' failed at t = .* wall-clock budget exceeded: "
                                              r"[0-9.]+ s elapsed, solver\.max_wall_time_s = 0\.0001 s"):
        simulate(_short(cfg, max_wall_time=1e-4, engine=engine))


def test_runaway_case_fails_at_its_first_step_beyond_the_bound(config_data):
    """load_scale 1e9 drives the head through the cup within nanoseconds of the first
    contact: both engines stop at the first accepted step beyond the penetration bound
    (t = 5.1 ns), with the same message, instead of grinding on until a budget (the wall
    budget here bounds what a regression would cost)."""
    messages = {}
    for engine in ("solve_ivp", "compiled"):
        cfg = make_config(config_data, runaway={"load_scale": 1.0e9, "time": {"end_s": 0.01},
                                                "solver": {"engine": engine, "max_wall_time_s": 20.0}})
        with pytest.raises(SimulationError) as err:
            simulate(cfg.case("runaway"))
        assert err.value.kind == "penetration", str(err.value)
        assert err.value.t < 1e-8, str(err.value)
        messages[engine] = str(err.value)
    assert re.match(r"case 'runaway' failed at t = 5\.1\d*e-09 s: penetration \d\.\d{3}e-05 m exceeds 5\.000e-06 m "
                    r"\(solver\.max_penetration_fraction = 0\.1 ", messages["compiled"]), messages
    assert messages["solve_ivp"] == messages["compiled"]


def test_a_step_out_of_bounds_fails_as_non_finite_or_penetration(cfg):
    """The failure of an accepted step that an engine found out of bounds: non-finite when
    any state component is NaN or infinite, else penetration with delta = r - c."""
    from hipdyn.engines import base

    assert base.state_failure(cfg.case("fig08a"), 0.5, [math.nan, 0.0, 0.0, 0.0], 5e-6).kind == "nan"
    assert base.state_failure(cfg.case("fig08a"), 0.5, [0.0, 0.0, 0.0, math.inf], 5e-6).kind == "nan"
    err = base.state_failure(cfg.case("fig08a"), 0.5, [0.0, 60e-6, 0.0, 0.0], 5e-6)
    assert err.kind == "penetration" and "penetration 1.000e-05 m exceeds 5.000e-06 m" in str(err)


def test_penetration_beyond_bound(config_data):
    """A soft material sinks the ball deep into the cup: refused at 10 % of the clearance."""
    cfg = make_config(config_data, soft={"material": {"youngs_modulus_Pa": 1.0e+7}, "time": {"end_s": 0.01}})
    with pytest.raises(SimulationError, match=r"case 'soft' failed at t = .* s: penetration .* m exceeds 5\.000e-06 m \(solver\.max_penetration_fraction = 0\.1 "):
        simulate(cfg.case("soft"))


T_POISON = 5e-4  # from here on the poisoned contact right-hand side returns NaN [s]


def _poison_contact_rhs(monkeypatch):
    """Make the contact right-hand sides the solve_ivp engine integrates return NaN after
    T_POISON (the engine takes them from scipy_rk45.rhs_functions); returns a list that
    counts the poisoned calls."""
    original = scipy_rk45.rhs_functions
    poisoned_calls = []

    def rhs_functions(case, compiled=None):
        rhs_free, make_rhs_contact = original(case, compiled)

        def make_poisoned(v_imp):
            f = make_rhs_contact(v_imp)

            def rhs(t, z):
                if t > T_POISON:
                    poisoned_calls.append(t)
                    return np.full(4, np.nan)
                return f(t, z)

            return rhs

        return rhs_free, make_poisoned

    monkeypatch.setattr(scipy_rk45, "rhs_functions", rhs_functions)
    return poisoned_calls


def test_nan_right_hand_side_fails_the_case(cfg, monkeypatch):
    """A right-hand side that returns NaN collapses the step size: the case fails, naming the time."""
    case = _short(cfg, engine="solve_ivp")
    assert simulate(case).grid_t[-1] == pytest.approx(0.01)  # unpoisoned, the span completes
    poisoned_calls = _poison_contact_rhs(monkeypatch)
    with pytest.raises(SimulationError) as err:
        simulate(case)
    assert poisoned_calls, "the poison was never called: the engine no longer uses rhs_functions"
    assert err.value.kind in ("solver", "nan")
    assert err.value.t == pytest.approx(T_POISON, abs=1e-4)


def test_cli_failure_leaves_no_file(tmp_path, config_data):
    d = dict(config_data)
    d["defaults"] = {**config_data["defaults"], "load_scale": 1.0e9}  # a runaway: fails at its first deep step
    p = tmp_path / "c.yaml"
    p.write_text(yaml.safe_dump(d))
    out = tmp_path / "o.nc"
    res = subprocess.run([sys.executable, "-m", "hipdyn", "run", "fig08c", "--config", str(p), "--out", str(out)],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 1
    assert res.stderr.strip().startswith("hipdyn: error: case 'fig08c' failed at t = ")
    assert not out.exists() and not list(tmp_path.glob("*.tmp"))


def test_physics_checks_are_stored(cfg):
    ds = to_dataset(simulate(_short(cfg, t_end=0.002)))
    assert ds.attrs["check_finite"] == "pass"
    assert ds.attrs["check_penetration"] == "pass"
    assert 0 < ds.attrs["check_max_penetration_fraction"] < 0.1
    assert ds.attrs["check_normal_force_nonnegative"] == "pass"
    assert ds.attrs["check_energy"].startswith("not applicable")


def test_energy_check_on_conservative_case(config_data):
    case = dataclasses.replace(conservative_case(config_data), t_end=0.002)
    traj = simulate(case)
    ds = to_dataset(traj)
    assert ds.attrs["check_energy"] == "pass" and ds.attrs["check_energy_drift"] < 1e-6
    # the same trajectory with a fault injected in the energy: the check must fail loudly
    traj.step_z[2, -1] *= 1.01
    with pytest.raises(PhysicsCheckError, match="physics check energy failed"):
        run_checks(ds, traj)


def test_negative_normal_force_fails_check(cfg):
    traj = simulate(_short(cfg, t_end=0.002))
    ds = to_dataset(traj)
    ds["f_n"][5] = -1.0
    with pytest.raises(PhysicsCheckError, match="normal_force_nonnegative failed: min F_n = -1 N"):
        run_checks(ds, traj)


def test_finite_check_names_the_non_finite_variable(cfg):
    """A NaN or an infinity in one variable fails the finite check by its name; finite values
    whose sum overflows do not."""
    traj = simulate(_short(cfg, t_end=0.002))
    ds = to_dataset(traj)
    big = ds.copy(deep=True)
    big["f_y"][:] = 1e308  # finite, the sum is not
    assert run_checks(big, traj)["check_finite"] == "pass"
    for bad in (np.nan, np.inf):
        broken = ds.copy(deep=True)
        broken["moment"][7] = bad
        with pytest.raises(PhysicsCheckError, match="physics check finite failed: non-finite values in moment$"):
            run_checks(broken, traj)


def test_atomic_write_keeps_old_file_on_failure(tmp_path, cfg):
    ds = to_dataset(simulate(_short(cfg, t_end=0.001)))
    p = write_netcdf(ds, tmp_path / "case.nc")
    before = p.read_bytes()
    bad = ds.copy()
    bad.attrs["not_allowed"] = {"a": 1}  # netCDF refuses a dict attribute mid-write
    with pytest.raises(Exception):
        write_netcdf(bad, p)
    assert p.read_bytes() == before
    assert sorted(x.name for x in tmp_path.iterdir()) == ["case.nc"]


# The child of the kill tests: `hipdyn run`, with xarray's to_netcdf slowed down after it has
# written its file (it then signals the test through a marker file and sleeps), so that the
# SIGKILL lands while write_netcdf is still writing. HIPDYN_TEST_NONATOMIC=1 replaces the atomic
# temporary-file-and-rename by a direct write (the control: then the kill must leave a file).
_SLOW_WRITE_CHILD = """
import contextlib, os, sys, time
from pathlib import Path
import xarray as xr
from hipdyn import cli
from hipdyn.io import netcdf

marker = sys.argv[1]
write = xr.Dataset.to_netcdf

def slow_to_netcdf(self, path, *args, **kwargs):
    result = write(self, path, *args, **kwargs)
    Path(marker).write_text(str(path))
    time.sleep(120)
    return result

xr.Dataset.to_netcdf = slow_to_netcdf
if os.environ.get("HIPDYN_TEST_NONATOMIC"):
    @contextlib.contextmanager
    def direct(path):
        yield Path(path)
    netcdf.atomic_path = direct
sys.exit(cli.main(sys.argv[2:]))
"""


def _short_config(tmp_path, config_data, case, t_end):
    d = copy.deepcopy(config_data)
    d["cases"][case] = {**d["cases"][case], "time": {"end_s": t_end}}
    d.pop("table2")  # a case cut short of 0.11 s cannot be a Table 2 row
    p = tmp_path / "config.yaml"
    p.write_text(yaml.safe_dump(d))
    return p


def _start_writer(folder, config, env_extra=None):
    """Start `hipdyn run fig08a --out folder/fig08a.nc` with the slowed write; returns the
    process and the marker file it creates once the dataset is on disk."""
    marker = folder.parent / f"{folder.name}.marker"
    env = dict(os.environ, **(env_extra or {}))
    proc = subprocess.Popen([sys.executable, "-c", _SLOW_WRITE_CHILD, str(marker), "run", "fig08a", "--config", str(config),
                             "--out", str(folder / "fig08a.nc"), "--quiet"], cwd=ROOT, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    return proc, marker


def _kill_during_write(proc, marker):
    """SIGKILL the child once the dataset has been written to disk, before write_netcdf
    returns; returns the path the child was writing."""
    deadline = time.monotonic() + 120
    while not marker.exists():
        if proc.poll() is not None:
            raise AssertionError(f"the child ended before writing: {proc.stderr.read().decode()[-2000:]}")
        assert time.monotonic() < deadline, "the child never reached the write"
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    return Path(marker.read_text())


def test_killed_run_leaves_no_partial_file(tmp_path, config_data):
    """SIGKILL while the dataset is being written: no file under the target name (a fresh
    run), or the old complete file unchanged (a rerun). Only the hidden temporary file
    remains, which a kill cannot remove (ignored by git as *.nc.tmp). The control run
    without the atomic rename shows the kill does land during the write: there it leaves
    the new file under the target name."""
    config = _short_config(tmp_path, config_data, "fig08a", 0.002)
    fresh, rerun, control = (tmp_path / n for n in ("fresh", "rerun", "control"))
    for d in (fresh, rerun, control):
        d.mkdir()
    old = b"the old, complete dataset"
    (rerun / "fig08a.nc").write_bytes(old)
    children = [_start_writer(fresh, config), _start_writer(rerun, config),
                _start_writer(control, config, {"HIPDYN_TEST_NONATOMIC": "1"})]
    written_fresh, _, written_control = (_kill_during_write(*child) for child in children)

    assert written_fresh.parent == fresh and written_fresh.name != "fig08a.nc"
    assert not (fresh / "fig08a.nc").exists()
    assert all(p.name.startswith(".fig08a.nc.") and p.name.endswith(".tmp") for p in fresh.iterdir())
    assert (rerun / "fig08a.nc").read_bytes() == old
    assert written_control == control / "fig08a.nc" and written_control.exists(), "the control kill did not land during the write"

    # the next run of the same target removes the killed writer's temporary file
    leftovers = [p for p in fresh.iterdir() if p.name.endswith(".tmp")]
    assert leftovers
    proc = subprocess.run([sys.executable, "-m", "hipdyn", "run", "fig08a", "--config", str(config),
                           "--out", str(fresh / "fig08a.nc"), "--quiet"], cwd=ROOT, capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert sorted(p.name for p in fresh.iterdir()) == ["fig08a.nc"], "a killed run's .tmp file was left behind"


def test_repeatable_across_processes(tmp_path, config_data):
    """The same case run by two separate processes (different hash seeds, so different set
    and dict-of-object orders, addresses and numba cache loads) gives identical datasets. A
    second run inside the same process, as this test used to do, would share all of that."""
    config = _short_config(tmp_path, config_data, "fig08b", 0.002)
    procs = []
    for seed in ("1", "2"):
        out = tmp_path / f"run{seed}.nc"
        env = dict(os.environ, PYTHONHASHSEED=seed)
        procs.append((out, subprocess.Popen([sys.executable, "-m", "hipdyn", "run", "fig08b", "--config", str(config),
                                             "--out", str(out), "--quiet"], cwd=ROOT, env=env,
                                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)))
    for out, proc in procs:
        _, err = proc.communicate(timeout=300)
        assert proc.returncode == 0, err.decode()[-2000:]
    a, b = (xr.load_dataset(out) for out, _ in procs)
    assert a.sizes["time"] == 201 and int(a.n_steps) > 0
    xr.testing.assert_identical(a.drop_attrs(), b.drop_attrs())
    different = {k for k in a.attrs if a.attrs[k] != b.attrs.get(k)}
    assert different <= {"wall_time_s", "date_created", "history"}, different


#: the child of the Ctrl-C test: says "started" once its modules are loaded, then runs the
#: command as ``hipdyn`` does
_STARTED_THEN_RUN = ("import sys; from hipdyn.cli import main; print('started', file=sys.stderr, flush=True); "
                     "sys.exit(main(sys.argv[1:]))")


def test_ctrl_c_ends_with_one_line_and_status_130(tmp_path):
    """SIGINT during `hipdyn run`: one line on stderr, exit status 130, no file written.  The
    signal is sent only after the child said it started (its imports can take many seconds on
    a loaded machine), and 1 s later, while the case integrates (a full cycle takes 15-30 s)."""
    out = tmp_path / "a.nc"
    proc = subprocess.Popen(
        [sys.executable, "-c", _STARTED_THEN_RUN, "run", "fig08a", "--out", str(out), "--quiet"], cwd=ROOT,
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),  # a background runner may ignore SIGINT
    )
    try:
        assert proc.stderr.readline() == "started\n"
        time.sleep(1.0)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=300)
    finally:
        proc.kill()
    assert proc.returncode == 130, err
    assert err.strip().splitlines() == ["hipdyn: interrupted (run)"]
    assert not out.exists() and not list(tmp_path.glob(".a.nc.*"))


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_lost_in_a_finalizer_is_raised_again(signum):
    """A handler's exception raised inside a finalizer (where a SIGINT can land: the import
    system's module-lock callback, a ``__del__``) is ignored by Python; the command line sends
    the signal again, so that the command still ends instead of running on to status 0."""
    from hipdyn.cli.signals import Terminated, _Interrupts, _redelivered_signals, _terminating_signals

    interrupts = _Interrupts()

    class Finalized:
        def __del__(self):  # the handler of the signal, run where the signal landed
            signal.getsignal(signum)(signum, None)

    expected = KeyboardInterrupt if signum == signal.SIGINT else Terminated
    # a runner that starts the suite in the background hands it SIGINT ignored, which the
    # command keeps ignored (test_sigint_ignored_by_the_parent_stays_ignored): here it starts
    # at its default, as in a terminal
    previous = signal.signal(signum, signal.SIG_DFL)
    try:
        with pytest.raises(expected):
            with interrupts.installed(), _terminating_signals(), _redelivered_signals(interrupts):
                assert callable(signal.getsignal(signum))
                obj = Finalized()
                del obj  # the handler's exception is raised in __del__, where Python drops it
                for _ in range(200):
                    time.sleep(0.01)
    finally:
        signal.signal(signum, previous)


def test_sigint_ignored_by_the_parent_stays_ignored(tmp_path, config_data):
    """A background job whose parent ignores SIGINT (a non-interactive shell's ``cmd &``) keeps
    ignoring it once the command runs, as Python leaves it: the run completes and writes its
    dataset.  The signal is sent 0.5 s after the child said it started, inside the 0.1 s of
    fig08a that solve_ivp integrates in several seconds."""
    config = _short_config(tmp_path, config_data, "fig08a", 0.1)
    out = tmp_path / "a.nc"
    proc = subprocess.Popen(
        [sys.executable, "-c", _STARTED_THEN_RUN, "run", "fig08a", "--config", str(config), "--out", str(out), "--quiet"],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN),
    )
    try:
        assert proc.stderr.readline() == "started\n"
        time.sleep(0.5)
        assert proc.poll() is None, "the run ended before the signal: the test needs a longer case"
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=300)
    finally:
        proc.kill()
    assert proc.returncode == 0, err
    assert out.exists() and not list(tmp_path.glob(".a.nc.*"))


def test_closed_pipe_ends_quietly():
    """`hipdyn list --study ... | head -1`: the reader leaves early; no BrokenPipeError traceback."""
    proc = subprocess.Popen([sys.executable, "-m", "hipdyn", "list", "--study", "model_variants"], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.close()  # before the first line is written
    err = proc.stderr.read().decode()
    proc.wait(timeout=60)
    assert proc.returncode == 0 and "Traceback" not in err and err == "", err


def _short_run_config(tmp_path, config_data):
    return _short_config(tmp_path, config_data, "fig08a", 0.001)


def test_full_disk_is_one_line_naming_path_and_reason(tmp_path, config_data, monkeypatch, capsys):
    """A write that fails with ENOSPC (as netCDF's full-disk HDF error does underneath): one
    line naming the path, the reason and the free space; the old file stays."""
    import errno

    from hipdyn import cli
    from hipdyn.io import netcdf

    out = tmp_path / "out" / "fig08a.nc"
    out.parent.mkdir()
    out.write_bytes(b"old")

    def full(ds, path):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))

    monkeypatch.setattr(netcdf, "write_netcdf", full)
    rc = cli.main(["run", "fig08a", "--config", str(_short_run_config(tmp_path, config_data)), "--out", str(out), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 1 and len(err) == 1, err
    assert err[0].startswith(f"hipdyn: error: cannot write '{out}': No space left on device; ") and "MB free" in err[0]
    assert out.read_bytes() == b"old"


@pytest.mark.parametrize("kind", ["folder", "parent-is-a-file"])
def test_unwritable_output_is_refused_before_the_simulation(tmp_path, config_data, monkeypatch, capsys, kind):
    """--out naming a folder, or below a file: one line, before any integration."""
    import hipdyn.runs.case
    from hipdyn import cli

    def no_simulation(*a, **k):
        raise AssertionError("the simulation ran")

    monkeypatch.setattr(hipdyn.runs.case, "simulate", no_simulation)  # what `hipdyn run` calls
    if kind == "folder":
        out, expected = tmp_path, f"'{tmp_path}' is a folder"
    else:
        (tmp_path / "afile").write_text("x")
        out, expected = tmp_path / "afile" / "x.nc", f"cannot make the folder '{tmp_path / 'afile'}'"
    rc = cli.main(["run", "fig08a", "--config", str(_short_run_config(tmp_path, config_data)), "--out", str(out), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 1 and len(err) == 1 and expected in err[0], err


def test_version():
    from hipdyn import __version__

    proc = subprocess.run([sys.executable, "-m", "hipdyn", "--version"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0 and proc.stdout.strip() == f"hipdyn {__version__}"


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write into a read-only folder, so the permission check cannot "
                                              "refuse it; test_permission_denied_write_is_one_line covers the message")
def test_read_only_folder_is_refused_before_the_simulation(tmp_path, config_data, monkeypatch, capsys):
    import hipdyn.runs.case
    from hipdyn import cli

    def no_simulation(*a, **k):
        raise AssertionError("the simulation ran")

    monkeypatch.setattr(hipdyn.runs.case, "simulate", no_simulation)
    folder = tmp_path / "results"
    folder.mkdir()
    folder.chmod(0o555)
    try:
        rc = cli.main(["run", "fig08a", "--config", str(_short_run_config(tmp_path, config_data)),
                       "--out", str(folder / "fig08a.nc"), "--quiet"])
    finally:
        folder.chmod(0o755)
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 1 and len(err) == 1 and f"cannot write into '{folder}' (permission denied)" in err[0], err


def test_permission_denied_write_is_one_line(tmp_path, config_data, monkeypatch, capsys):
    """A write refused by the file system (EACCES from open, as on a read-only folder for a
    user that is not root): one line naming the output and the reason, no file left."""
    import errno

    from hipdyn import cli
    from hipdyn.io import netcdf

    out = tmp_path / "results" / "fig08a.nc"

    def denied(ds, path):
        raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), str(Path(path).parent / ".fig08a.nc.x.tmp"))

    monkeypatch.setattr(netcdf, "write_netcdf", denied)
    rc = cli.main(["run", "fig08a", "--config", str(_short_run_config(tmp_path, config_data)), "--out", str(out), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 1 and len(err) == 1, err
    assert err[0].startswith(f"hipdyn: error: cannot write '{out}': Permission denied"), err[0]
    assert not out.exists()


@pytest.mark.parametrize("command", ["table1", "inputs", "table2", "study", "archive"])
def test_every_output_naming_a_folder_is_one_line_before_any_work(tmp_path, command, capsys):
    """Each command that writes a file refuses an output path that is a folder with one
    line, before it reads or computes anything."""
    from hipdyn import cli


    option = {"table2": "--csv"}.get(command, "--out")
    extra = {"study": ["model_variants"]}.get(command, [])
    rc = cli.main([command, *extra, "--config", str(SMALL), option, str(tmp_path)])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 1 and len(err) == 1, err
    assert err[0] == f"hipdyn: error: '{tmp_path}' is a folder; give the path of the file to write", err[0]


def test_unreadable_input_dataset_is_one_line(tmp_path, capsys):
    """`hipdyn table2` given a case file that is not NetCDF: one line naming the file."""
    from hipdyn import cli


    (tmp_path / "fig08a.nc").write_bytes(b"not a netCDF file")
    rc = cli.main(["table2", "--config", str(SMALL), "--cases", str(tmp_path), "--csv", str(tmp_path / "t.csv")])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 1 and len(err) == 1, err
    assert err[0].startswith(f"hipdyn: error: cannot read '{tmp_path / 'fig08a.nc'}' as NetCDF: "), err[0]
    assert not (tmp_path / "t.csv").exists()


@pytest.mark.parametrize("step, expected", [
    ("nan", "argument --step-s: 'nan' is not a finite number"),  # refused by the option's type
    ("-0.001", "--step-s: -0.001 must be a finite step > 0"),
    ("1e-12", "--step-s: 1e-12 s gives 1e+12 samples over the period, more than the bound of 2e+07 samples"),
])
def test_inputs_step_is_checked(tmp_path, capsys, step, expected):
    from hipdyn import cli


    try:
        rc = cli.main(["inputs", "--config", str(SMALL), "--step-s", step, "--out", str(tmp_path / "i.nc")])
    except SystemExit as exc:  # argparse's refusal of the option's value
        rc = exc.code
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and expected in err[0], err
    assert not (tmp_path / "i.nc").exists()
