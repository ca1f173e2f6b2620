"""Read a walking cycle from a CSV file (``gait_csv`` of a wear run, ``hipdyn wear --gait-csv``),
checked like every other input: each error is one line naming the file, the line and column,
and the value.

The file: a header line with the columns ``time_s, fe_deg, aa_deg, ie_deg, fx_N, fy_N, fz_N``
(in any order, no others), then one row per sample of one walking cycle: time [s] from 0 to
the period T (``iso14242.period_s``), strictly increasing; flexion/extension, abduction/
adduction, internal/external rotation [deg] of R = Rz(FE) Rx(AA) Ry(IE); the load on the head
in the pelvis frame (x anterior, y superior, z lateral) [N].  The last row, at T, repeats the
first (the cycle is periodic).  UTF-8, with or without a byte-order mark.  Interpolation:
:mod:`hipdyn.model.gait`; samples whose spline swings outside their range (samples too close
in time) are refused (:func:`hipdyn.model.interpolation.overshoot`).
"""

from __future__ import annotations

import csv
import math

from ..model.gait import Gait
from ..model.interpolation import OVERSHOOT_RELATIVE, overshoot
from .limits import MAX_GAIT_BYTES, InputTooLarge, read_bounded

COLUMNS = ("time_s", "fe_deg", "aa_deg", "ie_deg", "fx_N", "fy_N", "fz_N")
#: plausible bounds: |angle| <= 90 deg, |load component| <= 20 kN (the ISO peak is 3 kN)
MAX_ANGLE_DEG = 90.0
MAX_FORCE_N = 20000.0
MIN_ROWS = 8
#: the last row repeats the first to within this (deg or N)
CLOSURE = 1e-6
#: the spline may leave the samples' range by OVERSHOOT_RELATIVE of it plus this (per unit)
OVERSHOOT_FLOOR = {"deg": 0.1, "N": 1.0}


class GaitError(ValueError):
    """A gait CSV file that cannot be used; the message is one line naming file, line, column, value."""


def read_gait_csv(path, period: float, name: str | None = None) -> Gait:
    """Read and check a gait CSV file (module notes) for a cycle of ``period`` [s].

    Raises
    ------
    GaitError
    """
    name = str(path) if name is None else name
    try:
        # a byte-order mark (spreadsheet export) is skipped
        text = read_bounded(path, MAX_GAIT_BYTES, "gait file", "MAX_GAIT_BYTES").decode("utf-8-sig")
    except FileNotFoundError:
        raise GaitError(f"{name}: no such file") from None
    except OSError as exc:
        raise GaitError(f"{name}: cannot read the gait file: {exc.strerror}") from None
    except InputTooLarge as exc:
        raise GaitError(f"{name}: {exc}") from None
    except UnicodeDecodeError:
        raise GaitError(f"{name}: not UTF-8 text") from None
    rows = list(csv.reader(text.splitlines()))
    if not rows:
        raise GaitError(f"{name}: the file is empty (a header line {','.join(COLUMNS)} and one row per sample)")
    header = [h.strip() for h in rows[0]]
    for col in COLUMNS:
        if col not in header:
            raise GaitError(f"{name}, line 1: column {col!r} is missing (the columns are {', '.join(COLUMNS)})")
    for col in header:
        if col not in COLUMNS:
            raise GaitError(f"{name}, line 1: unknown column {col!r} (the columns are {', '.join(COLUMNS)})")
    if len(set(header)) != len(header):
        dup = next(h for h in header if header.count(h) > 1)
        raise GaitError(f"{name}, line 1: column {dup!r} is given twice")
    index = {c: header.index(c) for c in COLUMNS}
    data = {c: [] for c in COLUMNS}
    lines = []
    for line, row in enumerate(rows[1:], start=2):
        if not row or all(not v.strip() for v in row):
            continue  # a blank line
        if len(row) != len(header):
            raise GaitError(f"{name}, line {line}: {len(row)} values, the header has {len(header)} columns")
        for c in COLUMNS:
            raw = row[index[c]].strip()
            try:
                v = float(raw)
            except ValueError:
                raise GaitError(f"{name}, line {line}, column {c}: {raw!r} is not a number") from None
            if not math.isfinite(v):
                raise GaitError(f"{name}, line {line}, column {c}: {raw} must be finite")
            bound = MAX_ANGLE_DEG if c.endswith("_deg") else MAX_FORCE_N if c.endswith("_N") else None
            if bound is not None and abs(v) > bound:
                unit = "deg" if c.endswith("_deg") else "N"
                raise GaitError(f"{name}, line {line}, column {c}: {v:g} is implausible (|value| <= {bound:g} {unit})")
            data[c].append(v)
        lines.append(line)
    if len(lines) < MIN_ROWS:
        raise GaitError(f"{name}: {len(lines)} rows, a cycle needs at least {MIN_ROWS}")
    t = data["time_s"]
    if t[0] != 0.0:
        raise GaitError(f"{name}, line {lines[0]}, column time_s: {t[0]:g} must be 0 (the cycle starts at heel strike)")
    for k in range(1, len(t)):
        if not t[k] > t[k - 1]:
            raise GaitError(f"{name}, line {lines[k]}, column time_s: {t[k]:g} does not increase "
                            f"(line {lines[k - 1]} has {t[k - 1]:g})")
    if abs(t[-1] - period) > 1e-9 * period:
        raise GaitError(f"{name}, line {lines[-1]}, column time_s: the cycle ends at {t[-1]:g} s, "
                        f"the period (iso14242.period_s) is {period:g} s")
    for c in COLUMNS[1:]:
        first, last = data[c][0], data[c][-1]
        if abs(last - first) > CLOSURE:
            raise GaitError(f"{name}, line {lines[-1]}, column {c}: {last:g} must repeat line {lines[0]}'s {first:g} "
                            "(the cycle is periodic)")
    values = [tuple(math.radians(v) for v in data[c]) for c in COLUMNS[1:4]]
    values += [tuple(data[c]) for c in COLUMNS[4:]]
    values = [v[:-1] + (v[0],) for v in values]  # closed exactly, as the periodic spline needs
    gait = Gait(time=tuple(t), values=tuple(values), source=name)
    _check_spline(gait, name, lines)
    return gait


def _check_spline(gait: Gait, name: str, lines: list) -> None:
    """Refuse samples whose periodic cubic spline leaves their range by more than
    :data:`~hipdyn.model.interpolation.OVERSHOOT_RELATIVE` of it plus :data:`OVERSHOOT_FLOOR`
    (:func:`~hipdyn.model.interpolation.overshoot`): the model would be driven by the swing,
    not by the data."""
    for k, col in enumerate(COLUMNS[1:]):
        angle = col.endswith("_deg")
        unit, scale = ("deg", math.degrees(1.0)) if angle else ("N", 1.0)
        floor = OVERSHOOT_FLOOR[unit] / scale
        worst = overshoot(gait.breaks, gait.coefficients[k], gait.values[k], floor)
        if worst is None:
            continue
        value, at, lo, hi, tol = (x * scale if i != 1 else x for i, x in enumerate(worst))
        gaps = [gait.time[i + 1] - gait.time[i] for i in range(len(gait.time) - 1)]
        i = min(range(len(gaps)), key=gaps.__getitem__)
        raise GaitError(
            f"{name}, column {col}: the periodic cubic spline through the samples reaches {value:.4g} {unit} at "
            f"t = {at:.6g} s, outside the samples' range [{lo:g}, {hi:g}] {unit} by more than {tol:.4g} {unit} "
            f"({OVERSHOOT_RELATIVE:.0%} of the range + {OVERSHOOT_FLOOR[unit]:g} {unit}); the closest samples "
            f"(lines {lines[i]} and {lines[i + 1]}) are {gaps[i]:.3g} s apart: resample the cycle more evenly"
        )
