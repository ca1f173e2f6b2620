"""Which source files of the hipdyn package a piece of work runs, read from the imports.

The workflow uses :func:`code_of` to make each job depend on exactly the code it runs (a
change to one of those files reruns the job, a change to any other file does not).  The
imports are read from the source with :mod:`ast`, including imports deferred into
functions, so a new module is counted where it is imported.  Nothing of hipdyn is imported
here.
"""

from __future__ import annotations

import ast
import functools
import json
import os
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
#: data files the package reads beside its modules (the configuration schema)
DATA_SUFFIXES = (".yaml",)


@functools.cache
def module_file(name: str) -> Path | None:
    """The source file of hipdyn module ``name`` (dotted, ``hipdyn.model.params``), or None
    when ``name`` is not a module of the package (a class or constant imported by name).
    Looked up once per process (the workflow's code lists ask for the same names thousands of
    times at start-up)."""
    parts = name.split(".")
    if parts[0] != "hipdyn":
        return None
    path = PACKAGE_DIR.joinpath(*parts[1:])
    if path.is_dir() and (path / "__init__.py").is_file():
        return path / "__init__.py"
    return path.with_suffix(".py") if path.with_suffix(".py").is_file() else None


#: the imports read from each module, kept between processes as Python keeps bytecode:
#: (modification time in ns, size) -> the names; a file that cannot be written is no cache
IMPORTS_CACHE = PACKAGE_DIR / "__pycache__" / "hipdyn-imports.json"
_disk = {"entries": None, "dirty": False}


def _cached_entries() -> dict:
    if _disk["entries"] is None:
        try:
            data = json.loads(IMPORTS_CACHE.read_text())
            _disk["entries"] = data if isinstance(data, dict) else {}
        except (OSError, ValueError):
            _disk["entries"] = {}
    return _disk["entries"]


def _save_entries() -> None:
    """Write the cache if it changed (atomically: concurrent jobs may write it too)."""
    if not _disk["dirty"]:
        return
    _disk["dirty"] = False
    try:
        tmp = IMPORTS_CACHE.with_name(f"{IMPORTS_CACHE.name}.{os.getpid()}.tmp")
        tmp.write_text(json.dumps(_disk["entries"], sort_keys=True))
        os.replace(tmp, IMPORTS_CACHE)
    except OSError:
        pass


@functools.cache
def imported_modules(name: str) -> frozenset[str]:
    """The hipdyn names that module ``name`` imports, relative imports resolved; ``from P
    import x`` gives both ``P`` and ``P.x`` (x may be a module).  Read once per process (the
    workflow asks for several jobs' code at start-up) and kept in :data:`IMPORTS_CACHE`
    while the file's modification time and size stay the same (parsing the package takes
    0.2-0.3 s, a cost every chunk job of a study would pay)."""
    path = module_file(name)
    st = path.stat()
    key = [st.st_mtime_ns, st.st_size]
    entries = _cached_entries()
    hit = entries.get(name)
    if isinstance(hit, list) and len(hit) == 2 and hit[0] == key:
        return frozenset(hit[1])
    found = _parse_imports(name, path)
    entries[name] = [key, sorted(found)]
    _disk["dirty"] = True
    return found


def _parse_imports(name: str, path: Path) -> frozenset[str]:
    """:func:`imported_modules` read from the source with :mod:`ast`."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[: len(parts) - node.level + 1])
                base = f"{base}.{node.module}" if node.module else base
            else:
                base = node.module or ""
            out.add(base)
            out.update(f"{base}.{alias.name}" for alias in node.names)
    return frozenset(m for m in out if m == "hipdyn" or m.startswith("hipdyn."))


def code_of(*entry_modules: str) -> list[Path]:
    """The files a job that imports ``entry_modules`` runs: those modules, every hipdyn module
    they import (transitively), the ``__init__.py`` of every package on the way, and the data
    files beside any of them, sorted."""
    seen: dict[str, Path] = {}
    todo = list(entry_modules)
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        path = module_file(name)
        if path is None:
            continue
        seen[name] = path
        todo += [".".join(name.split(".")[:k]) for k in range(1, name.count(".") + 1)]
        todo += sorted(imported_modules(name))
    _save_entries()
    files = set(seen.values())
    for folder in {p.parent for p in seen.values()}:
        files.update(p for p in folder.iterdir() if p.suffix in DATA_SUFFIXES)
    return sorted(files)
