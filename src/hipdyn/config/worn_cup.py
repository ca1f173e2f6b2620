"""Cups that wear (configuration section ``worn_cup``, ``docs/spatial.md``, section 14): the
steady cycle of a wear run (section ``wear``) or of a hip simulator (section ``simulators``)
worn into the cup for ``million_cycles`` with the surface updated every
``update_every_million_cycles`` (:func:`hipdyn.analysis.worn_cup.wear_cup`, the job of
``hipdyn worn-cup NAME``, :func:`hipdyn.runs.worn_cup.run_worn_cup`).

The schema checks types, ranges, unknown keys and that an entry gives exactly one of
``wear_run`` and ``simulator``; :func:`worn_cups_of` checks what it cannot, each error one line
naming the key and the value: the wear run or simulator exists, the simulator's head, a couple
with a polyethylene liner and a wear factor (the elastic foundation needs the liner, Archard's
law the factor), the update interval against the total, the number of updates against
:data:`MAX_UPDATES`, and the liner's thickness against the cup radius.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .schema import ConfigError

#: cells of the cup grid over the polar angle and the azimuth when an entry gives none
#: (:class:`hipdyn.analysis.wear.CupGrid`'s default: 1 x 2 deg)
DEFAULT_GRID_CELLS = (90, 180)
#: the most surface updates of one entry: each solves the contact for every sample of the
#: steady cycle (about 8 s for 10 000 samples on the default grid, docs/spatial.md)
MAX_UPDATES = 1000
#: relative departure at which the linear extrapolation is said to stop holding
LINEAR_TOLERANCE = 0.05


@dataclass(frozen=True)
class WornCup:
    """A checked ``worn_cup`` entry, SI inside (cycles as counts).

    ``source`` is ``"wear_run"`` or ``"simulator"``, ``source_name`` the run's or simulator's
    name; ``case`` the base case; ``head_diameter`` 2 R_j [m]; ``clearance`` c [m] (the cup
    radius R_b = R_j + c); ``cycles`` and ``update_every`` [cycles]; ``liner_thickness`` h [m]
    and where it comes from (``liner_thickness_origin``: configured, the simulator's or the
    couple's); ``wear_factor_mm3_per_Nm`` the couple's k [mm3 N-1 m-1]; ``grid_cells``
    (polar, azimuth) of the cup grid; ``in_report``: the reproduction report shows the entry
    (and ``all`` builds it).
    """

    name: str
    source: str
    source_name: str
    case: str
    couple: str
    head_diameter: float
    clearance: float
    million_cycles: float
    update_every_million_cycles: float
    liner_thickness: float
    liner_thickness_origin: str
    wear_factor_mm3_per_Nm: float
    grid_cells: tuple = DEFAULT_GRID_CELLS
    in_report: bool = False

    @property
    def cycles(self) -> float:
        """The cycles to wear [-]."""
        return self.million_cycles * 1e6

    @property
    def update_every(self) -> float:
        """The cycles between two surface updates [-]."""
        return self.update_every_million_cycles * 1e6

    @property
    def updates(self) -> int:
        """How many times the surface is updated (the last interval may be shorter)."""
        return updates(self.million_cycles, self.update_every_million_cycles)

    @property
    def cup_radius(self) -> float:
        """R_b = R_j + c [m]."""
        return 0.5 * self.head_diameter + self.clearance

    @property
    def source_label(self) -> str:
        """``wear run NAME`` or ``simulator NAME, D mm head``."""
        if self.source == "wear_run":
            return f"wear run {self.source_name}"
        return f"simulator {self.source_name}, {self.head_diameter * 1e3:g} mm head"


def updates(million_cycles: float, update_every_million_cycles: float) -> int:
    """The number of surface updates of ``million_cycles`` in steps of
    ``update_every_million_cycles`` (the last one shorter when it does not divide)."""
    return max(1, math.ceil(million_cycles / update_every_million_cycles - 1e-9))


def worn_cups_of(data: dict, wear_runs: dict, simulators: dict) -> dict:
    """The ``worn_cup`` section of the configuration ``data`` (already checked against the
    schema): name -> :class:`WornCup`; ``wear_runs`` the ``wear`` section, ``simulators`` the
    checked simulators (:func:`hipdyn.config.simulators.simulators_of`)."""
    from ..model.materials import COUPLES

    out = {}
    for name, spec in (data.get("worn_cup") or {}).items():
        where = f"worn_cup.{name}"
        if "wear_run" in spec:
            run = spec["wear_run"]
            if run not in wear_runs:
                raise ConfigError(f"{where}.wear_run: {run!r} is not a run of wear (its runs: "
                                  f"{', '.join(wear_runs) or 'none'})")
            if "head_diameter_mm" in spec:
                raise ConfigError(f"{where}.head_diameter_mm: {spec['head_diameter_mm']!r} is for a simulator; the wear "
                                  f"run has its own head (wear.{run}.head_diameter_mm: "
                                  f"{wear_runs[run]['head_diameter_mm']!r})")
            couple, case, source_key, source_name = wear_runs[run]["couple"], run, "wear_run", run
            head = float(wear_runs[run]["head_diameter_mm"]) * 1e-3
            clearance = COUPLES[couple].clearance
            sim_liner = None
        else:
            sim_name = spec["simulator"]
            if sim_name not in simulators:
                raise ConfigError(f"{where}.simulator: {sim_name!r} is not in simulators (known: "
                                  f"{', '.join(simulators) or 'none'})")
            sim = simulators[sim_name]
            heads_mm = [round(d * 1e3, 9) for d in sim.head_diameters]
            if "head_diameter_mm" in spec:
                head_mm = spec["head_diameter_mm"]
                if not any(math.isclose(head_mm, h, rel_tol=1e-9) for h in heads_mm):
                    raise ConfigError(f"{where}.head_diameter_mm: {head_mm!r} is not a head of simulators.{sim_name} "
                                      f"(its head_diameters_mm: {heads_mm!r})")
            elif len(heads_mm) > 1:
                raise ConfigError(f"{where}.head_diameter_mm: missing key: simulators.{sim_name} has "
                                  f"{len(heads_mm)} heads ({heads_mm!r}); give one of them")
            else:
                head_mm = heads_mm[0]
            couple, case, source_key, source_name = sim.couple, sim.base, "simulator", sim_name
            head = min(sim.head_diameters, key=lambda d: abs(d - head_mm * 1e-3))  # the simulator's own value
            clearance = COUPLES[couple].clearance if sim.clearance is None else sim.clearance
            sim_liner = sim.liner_thickness
        cp = COUPLES[couple]
        if cp.liner_thickness is None or cp.wear_factor_mm3_per_Nm is None:
            lacks = " and no ".join(w for w, v in (("polyethylene liner", cp.liner_thickness),
                                                   ("wear factor of checked source", cp.wear_factor_mm3_per_Nm))
                                    if v is None)
            raise ConfigError(f"{where}.{source_key}: {source_name!r} runs couple {couple!r}, which has no {lacks} "
                              "(only ceramic_on_polyethylene has both)")
        total, every = float(spec["million_cycles"]), float(spec["update_every_million_cycles"])
        if every > total:
            raise ConfigError(f"{where}.update_every_million_cycles: {spec['update_every_million_cycles']!r} must not "
                              f"be above million_cycles ({spec['million_cycles']!r})")
        n_updates = updates(total, every)
        if n_updates > MAX_UPDATES:
            raise ConfigError(f"{where}.update_every_million_cycles: {spec['update_every_million_cycles']!r} makes "
                              f"{n_updates:,} updates of {spec['million_cycles']!r} million cycles, more than the bound "
                              f"of {MAX_UPDATES} (hipdyn.config.worn_cup.MAX_UPDATES)")
        r_b = 0.5 * head + clearance
        if "liner_thickness_mm" in spec:
            h, origin = float(spec["liner_thickness_mm"]) * 1e-3, "configured"
            if not h < r_b:
                raise ConfigError(f"{where}.liner_thickness_mm: {spec['liner_thickness_mm']!r} must be below the cup "
                                  f"radius {r_b * 1e3:g} mm")
        elif sim_liner is not None:
            h, origin = sim_liner, f"simulators.{source_name}.liner_thickness_mm"
        else:
            h, origin = cp.liner_thickness, f"the couple's ({couple}, hipdyn.model.materials.COUPLES)"
        cells = (int(spec.get("polar_cells", DEFAULT_GRID_CELLS[0])), int(spec.get("azimuth_cells", DEFAULT_GRID_CELLS[1])))
        out[name] = WornCup(name=name, source=source_key, source_name=source_name, case=case, couple=couple,
                            head_diameter=head, clearance=clearance, million_cycles=total,
                            update_every_million_cycles=every, liner_thickness=h, liner_thickness_origin=origin,
                            wear_factor_mm3_per_Nm=cp.wear_factor_mm3_per_Nm, grid_cells=cells,
                            in_report=bool(spec.get("in_report", False)))
    return out
