"""Hip simulators as their published tests ran them (configuration section ``simulators``,
``docs/spatial.md``): the couple, the heads, the rotations and the load waveform of each test,
for the like-for-like wear comparisons of :mod:`hipdyn.analysis.wear_compare`.

A simulator's rotations are mean + amplitude cos(2 pi f t - phase) [deg] about the axes of
``docs/spatial.md``, section 1 (flexion-extension FE, abduction-adduction AA, internal-external
rotation IE); an axis the section leaves out is not moved.  Its load acts along ``load.axis``
(superior-inferior: the pelvis +y, the only axis the sources at hand name) with one of:

- ``shape: points``: a periodic monotone cubic (PCHIP) through ``time_s`` / ``force_N``, as the
  ISO 14242-1 load of ``iso14242``;
- ``shape: sinusoidal``: F(t) = F_min + (F_peak - F_min) (1 + cos(2 pi f (t - t_peak))) / 2 [N],
  laid down as the same periodic PCHIP through :data:`SINE_POINTS` samples of one period, one of
  them at the peak t_peak and one at the minimum t_peak + T / 2, so that both are exact;
- ``gait_csv``: a gait CSV file (:mod:`hipdyn.config.gait`) of the whole cycle in place of the
  motion and the load; a simulator's controller samples its waveform evenly, so a row whose
  time step differs from the file's first step (a gap in time) is refused.

The schema checks types and ranges; :func:`simulators_of` checks what it cannot, each error one
line naming the key and the value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from .schema import ConfigError

#: samples per period through which the sinusoidal load's PCHIP is laid
SINE_POINTS = 48
#: a gait CSV step may differ from the file's first step by this fraction of it
STEP_TOLERANCE = 1e-6
#: the load axes a simulator may name: unit vector in the pelvis frame (x anterior, y superior, z lateral)
AXES = {"superior_inferior": (0.0, 1.0, 0.0)}
#: motion keys -> index in (FE, AA, IE)
ROTATIONS = ("flexion_extension", "abduction_adduction", "internal_external")


@dataclass(frozen=True)
class Simulator:
    """A checked ``simulators`` entry, SI inside.

    ``rotations``: per axis of :data:`ROTATIONS` (mean, amplitude, phase) [rad];
    ``load_times`` [s], ``load_forces`` [N]: the control points of the periodic PCHIP (None
    with a gait CSV); ``gait``: a :class:`hipdyn.model.gait.Gait` or None;
    ``liner_thickness``: the polyethylene liner's thickness h [m] of the elastic-foundation
    contact, or None for the couple's (:data:`hipdyn.model.materials.COUPLES`).
    """

    name: str
    source: str
    lubricant: str
    base: str
    couple: str
    head_diameters: tuple  # m
    clearance: float | None  # m
    cycles: int
    period: float  # s
    wear_factor_mm3_per_Nm: float | None
    rotations: tuple
    load_direction: tuple
    load_times: tuple | None
    load_forces: tuple | None
    gait: object = None
    liner_thickness: float | None = None  # m

    @property
    def moved_axes(self) -> tuple:
        """The rotations the simulator moves: non-zero amplitude, or with a gait CSV the
        channels whose samples are not all equal."""
        if self.gait is not None:
            return tuple(k for k, v in zip(ROTATIONS, self.gait.values[:3]) if max(v) != min(v))
        return tuple(k for k, (_, a, _) in zip(ROTATIONS, self.rotations) if a != 0.0)

    def cycle(self, base_cycle):
        """The walking cycle of this simulator: ``base_cycle`` (a
        :class:`hipdyn.model.iso14242.WalkingCycle`) with this period, flexion and load."""
        from ..model.iso14242 import WalkingCycle

        fe_mean, fe_amp, _ = self.rotations[0]
        times, forces = (self.load_times, self.load_forces) if self.gait is None else \
            (base_cycle.load_times, base_cycle.load_forces)
        period = self.period
        if self.gait is not None:  # the gait replaces the cycle's load and flexion; keep its points inside the period
            times = tuple(t * period / base_cycle.period for t in times)
        return WalkingCycle(period=period, load_times=tuple(times), load_forces=tuple(forces),
                            flexion_mean=fe_mean, flexion_amplitude=fe_amp)

    def motion(self):
        """Abduction-adduction and internal-external rotation as a
        :class:`hipdyn.model.spatial.Motion` (flexion comes from :meth:`cycle`)."""
        from ..model.spatial import Angle, Motion

        (_, _, _), aa, ie = self.rotations
        return Motion(abduction=Angle(*aa), rotation=Angle(*ie))


def sinusoid_points(peak: float, minimum: float, peak_time: float, period: float, n: int = SINE_POINTS):
    """Control points (times in [0, T), forces [N]) of the raised-cosine load
    F = F_min + (F_peak - F_min) (1 + cos(2 pi (t - t_peak) / T)) / 2, ``n`` (even) evenly spaced
    samples starting at the peak, sorted by time; the peak and the minimum are samples exactly."""
    pts = []
    for j in range(n):
        t = (peak_time + j * period / n) % period
        f = peak if j == 0 else minimum if 2 * j == n else \
            minimum + (peak - minimum) * 0.5 * (1.0 + math.cos(2.0 * math.pi * j / n))
        pts.append((t, f))
    pts.sort()
    return tuple(p[0] for p in pts), tuple(p[1] for p in pts)


def check_even_steps(gait, name: str) -> None:
    """Refuse a gait whose sample times are not evenly spaced (a gap in time): one line naming
    the file, the samples and the step."""
    t = gait.time
    step = t[1] - t[0]
    for k in range(1, len(t) - 1):
        d = t[k + 1] - t[k]
        if abs(d - step) > STEP_TOLERANCE * step:
            raise ConfigError(f"{name}: a gap in time: samples {k + 1} and {k + 2} (t = {t[k]:g} s and {t[k + 1]:g} s) "
                              f"are {d:g} s apart, the file's step is {step:g} s (a simulator's waveform is sampled "
                              "evenly)")


def simulators_of(data: dict, cases: dict, root=None) -> dict:
    """The ``simulators`` section of the configuration ``data`` (already checked against the
    schema): name -> :class:`Simulator`; ``cases`` the configuration's case names; ``root`` the
    folder gait CSV paths are relative to (None: the files are not read)."""
    from ..model.iso14242 import CycleError, WalkingCycle

    out = {}
    for name, spec in (data.get("simulators") or {}).items():
        where = f"simulators.{name}"
        if spec["base"] not in cases:
            raise ConfigError(f"{where}.base: {spec['base']!r} is not in cases")
        heads = spec["head_diameters_mm"]
        if len(set(heads)) != len(heads):
            raise ConfigError(f"{where}.head_diameters_mm: {heads!r} gives a diameter twice")
        period = 1.0 / float(spec["frequency_Hz"])
        rot = []
        for axis in ROTATIONS:
            a = spec["motion"].get(axis)
            rot.append((0.0, 0.0, 0.0) if a is None else
                       (math.radians(a["mean_deg"]), math.radians(a["amplitude_deg"]), math.radians(a.get("phase_deg", 0.0))))
        if rot[0][2] != 0.0:
            raise ConfigError(f"{where}.motion.flexion_extension.phase_deg: {spec['motion']['flexion_extension']['phase_deg']!r} "
                              "must be 0 (t = 0 is the flexion's first extreme; shift the load and the other axes instead)")
        load = spec["load"]
        lw = f"{where}.load"
        times = forces = gait = None
        if "gait_csv" in load:
            if "shape" in load:
                raise ConfigError(f"{lw}.shape: {load['shape']!r} and gait_csv {load['gait_csv']!r}: give one of them")
            if root is not None:
                from .gait import GaitError, read_gait_csv

                try:
                    gait = read_gait_csv(Path(root) / load["gait_csv"], period, name=load["gait_csv"])
                except GaitError as exc:
                    raise ConfigError(f"{lw}.gait_csv: {exc}") from None
                check_even_steps(gait, f"{lw}.gait_csv: {load['gait_csv']}")
        elif "shape" not in load:
            raise ConfigError(f"{lw}: {load!r} needs shape (points or sinusoidal) or gait_csv")
        elif load["shape"] == "points":
            for key in ("time_s", "force_N"):
                if key not in load:
                    raise ConfigError(f"{lw}.{key}: missing key (shape: points)")
            times, forces = tuple(float(v) for v in load["time_s"]), tuple(float(v) for v in load["force_N"])
        else:
            for key in ("peak_N", "minimum_N", "peak_time_s"):
                if key not in load:
                    raise ConfigError(f"{lw}.{key}: missing key (shape: sinusoidal)")
            if not load["minimum_N"] < load["peak_N"]:
                raise ConfigError(f"{lw}.minimum_N: {load['minimum_N']!r} must be below peak_N ({load['peak_N']!r})")
            if not load["peak_time_s"] < period:
                raise ConfigError(f"{lw}.peak_time_s: {load['peak_time_s']!r} must be within the cycle [0, {period:g}) s")
            times, forces = sinusoid_points(float(load["peak_N"]), float(load["minimum_N"]), float(load["peak_time_s"]),
                                            period)
        if times is not None:
            try:
                WalkingCycle(period=period, load_times=times, load_forces=forces, flexion_mean=0.0, flexion_amplitude=0.0)
            except CycleError as exc:
                raise ConfigError(f"{lw}: {str(exc).replace('iso14242.', '')}") from None
        c = spec.get("radial_clearance_um")
        liner = _liner_thickness(spec, where, None if c is None else float(c) * 1e-6)
        out[name] = Simulator(
            name=name, source=spec["source"], lubricant=spec["lubricant"], base=spec["base"], couple=spec["couple"],
            head_diameters=tuple(float(d) * 1e-3 for d in heads), clearance=None if c is None else float(c) * 1e-6,
            cycles=int(spec["cycles"]), period=period, wear_factor_mm3_per_Nm=spec.get("wear_factor_mm3_per_Nm"),
            rotations=tuple(rot), load_direction=AXES[load["axis"]], load_times=times, load_forces=forces, gait=gait,
            liner_thickness=liner)
    return out


def _liner_thickness(spec: dict, where: str, clearance: float | None) -> float | None:
    """The entry's ``liner_thickness_mm`` as h [m] (None when not given), refused with one line
    for a couple without a polyethylene liner or an h not below the cup radius R_b = R_j + c of
    its smallest head."""
    from ..model.materials import COUPLES

    h_mm = spec.get("liner_thickness_mm")
    if h_mm is None:
        return None
    cp = COUPLES[spec["couple"]]
    if cp.liner_thickness is None:
        raise ConfigError(f"{where}.liner_thickness_mm: {h_mm!r}: couple {spec['couple']!r} has no polyethylene liner "
                          "(only metal_on_polyethylene and ceramic_on_polyethylene have one)")
    c = cp.clearance if clearance is None else clearance
    r_b = 0.5 * min(spec["head_diameters_mm"]) * 1e-3 + c
    if not h_mm * 1e-3 < r_b:
        raise ConfigError(f"{where}.liner_thickness_mm: {h_mm!r} must be below the cup radius {r_b * 1e3:g} mm "
                          "of its smallest head")
    return float(h_mm) * 1e-3
