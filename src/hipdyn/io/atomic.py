"""Atomic file writes: a temporary file in the target folder, then a rename; and the
checks and messages of output paths.

An interrupted or failed write leaves either the old complete file or none (the
temporary file is removed on any error, including KeyboardInterrupt and the SIGTERM and
SIGHUP that :func:`hipdyn.cli.main` turns into an exception).  Only a regular file is
replaced, or a new one made: a symbolic link, device node, FIFO or folder at the output
path is refused (:func:`check_target`).  A process killed
outright (SIGKILL, power loss) cannot remove its temporary file; its name carries the
writer's process id and host, so the next write of the same target removes those of
writers on this host that no longer run.  :func:`write_json` writes JSON that way (the
study summaries and chunk files).

:func:`check_output` refuses an output path that cannot be written before any work is
done; :func:`writing` turns a failed write into one :class:`OutputError` line naming the
path and the reason.
"""

from __future__ import annotations

import contextlib
import errno
import glob
import hashlib
import json
import os
import resource
import shutil
import socket
import stat
import tempfile
from pathlib import Path


class OutputError(RuntimeError):
    """An output path that cannot be written; the message names the path and the reason."""


def check_target(path) -> Path:
    """Refuse an output ``path`` that exists and is not a regular file: a folder, a symbolic
    link (even to a regular file: the rename would replace the link, not its target), a
    device node (``/dev/null``), a FIFO or a socket.  A write replaces only a regular file,
    or makes a new one."""
    path = Path(path)
    try:
        mode = os.lstat(path).st_mode
    except (FileNotFoundError, NotADirectoryError):  # a new path (a parent that is a file: check_output says so)
        return path
    except OSError as exc:
        raise OutputError(f"cannot write {str(path)!r}: {exc.strerror}") from None
    if stat.S_ISREG(mode):
        return path
    if stat.S_ISDIR(mode):
        raise OutputError(f"{str(path)!r} is a folder; give the path of the file to write")
    kind = ("a symbolic link" if stat.S_ISLNK(mode) else "a FIFO" if stat.S_ISFIFO(mode)
            else "a socket" if stat.S_ISSOCK(mode) else "a device node" if stat.S_ISCHR(mode) or stat.S_ISBLK(mode)
            else "not a regular file")
    raise OutputError(f"{str(path)!r} is {kind}; an output replaces only a regular file: give a new path "
                      "or that of a regular file")


def check_output(path) -> Path:
    """Refuse, before any work, an output ``path`` that cannot be written: one that exists and
    is not a regular file (:func:`check_target`), a parent that is a file or cannot be made, a
    folder without write access."""
    path = check_target(path)
    parent = path.parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot make the folder {str(parent)!r} for {str(path)!r}: {exc.strerror}") from None
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OutputError(f"cannot write into {str(parent)!r} (permission denied) for {str(path)!r}")
    return path


def free_space(folder) -> str:
    """``"; N MB free on its file system"`` for ``folder``, or ``""`` when unknown."""
    try:
        free = shutil.disk_usage(folder).free
    except OSError:
        return ""
    return f"; {free / 1e6:.1f} MB free on its file system"


#: characters of a temporary name after its stem: the writer's pid (up to 7 digits) and a
#: dot, mkstemp's 8 random characters, ``.tmp``
_TEMP_TAIL = 8 + 8 + 4


def _name_max(folder) -> int:
    """The longest file name (bytes) of ``folder``'s file system (255 when unknown)."""
    try:
        return os.pathconf(folder, "PC_NAME_MAX")
    except (OSError, ValueError):
        return 255


def temp_stem(path) -> str:
    """The start of the temporary names of ``path``'s writes, ``.<name>.<host>.``; for a name
    near the file-name limit the name is cut, with 8 hex digits of its hash, so that the
    whole temporary name stays within NAME_MAX."""
    path = Path(path)
    host = socket.gethostname()
    stem = f".{path.name}.{host}."
    budget = _name_max(path.parent if path.parent.exists() else ".") - _TEMP_TAIL
    if len(os.fsencode(stem)) <= budget:
        return stem
    digest = hashlib.sha256(os.fsencode(path.name)).hexdigest()[:8]
    host = host[:32]
    room = max(budget - len(os.fsencode(f"..~{digest}.{host}.")), 1)
    cut = os.fsencode(path.name)[:room].decode("utf-8", "ignore")  # without a character cut in two
    return f".{cut}~{digest}.{host}."


def _is_output(filename, paths) -> bool:
    """Whether ``filename`` is one of ``paths`` or a temporary file of one (:func:`atomic_path`)."""
    name = Path(os.fsdecode(filename)).name
    return any(name == Path(p).name or name.startswith(f".{Path(p).name}.") or name.startswith(temp_stem(p))
               for p in paths)


@contextlib.contextmanager
def writing(*paths):
    """Run a write of ``paths``; an OS or NetCDF (HDF) failure inside becomes one
    :class:`OutputError` naming the path(s), the reason and the free space left (the writes
    are atomic: the previous files, if any, stay)."""
    try:
        yield
    except (OSError, RuntimeError) as exc:
        if isinstance(exc, OutputError):
            raise
        names = ", ".join(repr(str(p)) for p in paths)
        limit = file_size_limit()
        hdf = isinstance(exc, RuntimeError) and "HDF error" in str(exc)
        if limit is not None and (hdf or isinstance(exc, OSError) and exc.errno == errno.EFBIG):
            # netCDF reports the EFBIG of its writes as an HDF error
            raise OutputError(f"cannot write {names}: the file size limit of this process (ulimit -f, "
                              f"{limit / 1e6:.3g} MB) was reached") from None
        if isinstance(exc, OSError) and exc.strerror:
            reason = exc.strerror
            if exc.filename is not None and not _is_output(exc.filename, paths):
                reason = f"{os.fsdecode(exc.filename)!r}: {reason}"  # a file the write reads
        else:
            reason = (str(exc).splitlines() or [type(exc).__name__])[0]
        raise OutputError(f"cannot write {names}: {reason}{free_space(Path(paths[0]).parent)}") from None


def file_size_limit() -> int | None:
    """The largest file this process may write (``ulimit -f``) [bytes], or None without a limit."""
    soft, _hard = resource.getrlimit(resource.RLIMIT_FSIZE)
    return None if soft == resource.RLIM_INFINITY else soft


def alive(pid: int) -> bool:
    """Whether process ``pid`` runs on this host."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's live process
        return True
    return True


def remove_orphans(path) -> list[Path]:
    """Remove the temporary files of earlier writes of ``path`` (``.<name>.<host>.<pid>.*.tmp``)
    whose writer on this host no longer runs; returns the removed paths."""
    path = Path(path)
    stem = temp_stem(path)
    removed = []
    for tmp in path.parent.glob(f"{glob.escape(stem)}*.tmp"):
        parts = tmp.name[len(stem):].split(".")
        if parts and parts[0].isdigit() and int(parts[0]) != os.getpid() and not alive(int(parts[0])):
            with contextlib.suppress(FileNotFoundError):
                tmp.unlink()
                removed.append(tmp)
    return removed


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path`` (refused, before and after the block, when it
    exists and is not a regular file: :func:`check_target`); when the block succeeds, give it the usual
    file mode (0666 less the umask: mkstemp makes 0600) and rename it to ``path``.  Orphaned
    temporary files of earlier, killed writes of ``path`` are removed first
    (:func:`remove_orphans`)."""
    path = check_target(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    remove_orphans(path)
    prefix = f"{temp_stem(path)}{os.getpid()}."
    fd, tmp = tempfile.mkstemp(prefix=prefix, suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        check_target(path)  # made while the block ran
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def write_json(data: dict, path) -> Path:
    """Write ``data`` as JSON atomically (NaN as ``NaN``, floats exactly as Python reprs them)."""
    with atomic_path(path) as tmp:
        Path(tmp).write_text(json.dumps(data, indent=1, allow_nan=True) + "\n")
    return Path(path)


def free_bytes(folder) -> float | None:
    """Free bytes on the file system where ``folder`` is (or would be made: its nearest
    existing parent), or None when ``folder`` is None or the space cannot be read."""
    if folder is None:
        return None
    for f in (Path(folder), *Path(folder).absolute().parents):
        if f.exists():
            try:
                return float(shutil.disk_usage(f).free)
            except OSError:
                return None
    return None
