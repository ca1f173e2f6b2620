"""Resource estimates of a case, made when the configuration is loaded (before any job).

A case holds in memory its uniform output grid, every accepted solver step and its contact
events.  The grid's size is known from the configuration (span / output step); the steps
and events are known only after the run, but the step budget ``solver.max_steps`` bounds
them (each event ends a segment, and every segment takes at least one accepted step).  A
case whose output grid exceeds :data:`MAX_OUTPUT_SAMPLES`, whose memory at the step budget
exceeds :data:`MAX_MEMORY_BYTES`, or whose step budget cannot cover its span at the largest
allowed step, is refused with a message naming the bound.
"""

from __future__ import annotations

from ..model.params import Case
from .schema import ConfigError

#: bound of the output grid of one case [samples]: 200 walking cycles at the default
#: output step of 10 us; about 8 GB in memory at :data:`BYTES_PER_OUTPUT_SAMPLE`
MAX_OUTPUT_SAMPLES = 20_000_000

#: bound of the memory estimate of one case [bytes]: output grid, and step record and event
#: log at the step budget (:func:`memory_estimate`)
MAX_MEMORY_BYTES = 16.0e9

#: memory per output sample [bytes]: the dataset's 24 time series (193 B) and the
#: trajectory's grid arrays and derived quantities while the dataset is built
BYTES_PER_OUTPUT_SAMPLE = 400

#: memory per accepted step [bytes]: t, x, y, vx, vy, mode and v_imp (49 B), held up to
#: three times (the growing record, its spare capacity and the trajectory's copy)
BYTES_PER_STEP = 160

#: memory per contact event [bytes]: time, kind, delta_dot and alpha as Python objects in
#: lists, and their arrays in the dataset
BYTES_PER_EVENT = 160


def memory_estimate(case: Case) -> float:
    """Bytes a run of ``case`` can hold at most: the output grid, and ``solver.max_steps``
    steps each with a contact event (the budget bounds both)."""
    steps = case.solver.max_steps
    return case.n_output * BYTES_PER_OUTPUT_SAMPLE + steps * (BYTES_PER_STEP + BYTES_PER_EVENT)


def _gb(n_bytes: float) -> str:
    return f"{n_bytes / 1e9:.3g} GB"


def check_resources(case: Case, where: str) -> None:
    """Refuse a case whose output grid or memory estimate exceeds its bound, or whose step
    budget cannot cover the span; ``where`` is the case's dotted key (``cases.NAME``).

    Raises
    ------
    ConfigError
        Naming the key, the estimate and the bound.
    """
    span = case.t_end - case.t_start
    n_out = case.n_output
    if n_out > MAX_OUTPUT_SAMPLES:
        raise ConfigError(
            f"{where}.time.output_step_s: an output grid of {n_out:.3g} samples (time span {span:g} s / output step "
            f"{case.output_step:g} s) exceeds the bound of {MAX_OUTPUT_SAMPLES:.3g} samples (about "
            f"{_gb(MAX_OUTPUT_SAMPLES * BYTES_PER_OUTPUT_SAMPLE)}, hipdyn.config.resources.MAX_OUTPUT_SAMPLES)"
        )
    largest = max(case.solver.free.max_step, case.solver.contact.max_step)
    fewest = span / largest
    if fewest > case.solver.max_steps:
        raise ConfigError(
            f"{where}.solver.max_steps: {case.solver.max_steps} steps cannot cover the time span: {span:g} s at the "
            f"largest max_step_s ({largest:g} s) takes at least {fewest:.3g} steps"
        )
    mem = memory_estimate(case)
    if mem > MAX_MEMORY_BYTES:
        raise ConfigError(
            f"{where}.solver.max_steps: {case.solver.max_steps} steps need up to {_gb(mem)} of memory (step record "
            f"and event log at the step budget, {case.solver.max_steps:.3g} x {BYTES_PER_STEP + BYTES_PER_EVENT} B, "
            f"and {n_out:.3g} output samples x {BYTES_PER_OUTPUT_SAMPLE} B), more than the bound of "
            f"{_gb(MAX_MEMORY_BYTES)} (hipdyn.config.resources.MAX_MEMORY_BYTES)"
        )


#: the output step and largest contact step of a wear run [s] (``hipdyn wear``'s defaults:
#: the workflow's runs, the config's ``wear`` section, use them)
WEAR_OUTPUT_STEP_S = 1e-4
WEAR_CONTACT_MAX_STEP_S = 1e-5

#: memory per output sample of a spatial run [bytes]: the 6-component state on the grid and
#: its copy, the about 40 derived series (x, n, f_n, v_t, omega, moment, ...) and the datasets
#: built from them
BYTES_PER_SPATIAL_SAMPLE = 800

#: disk per output sample of a spatial run [bytes]: the trajectory's and the wear dataset's
#: float64 series, before compression (an upper estimate of the files written)
DISK_BYTES_PER_SPATIAL_SAMPLE = 320


def wear_estimate(cycles: int, period: float, output_step: float, contact_max_step: float) -> dict:
    """Output samples, memory and disk of a wear run of ``cycles`` cycles of ``period`` [s]:
    the grid at ``output_step``, and the steps it takes at least in contact at
    ``contact_max_step`` (:data:`BYTES_PER_STEP` each)."""
    span = cycles * period
    samples = span / output_step + 1
    steps = span / contact_max_step
    return {"span": span, "samples": samples, "steps": steps,
            "memory": samples * BYTES_PER_SPATIAL_SAMPLE + steps * BYTES_PER_STEP,
            "disk": samples * DISK_BYTES_PER_SPATIAL_SAMPLE}


def check_wear_resources(cycles: int, period: float, output_step: float, contact_max_step: float,
                         keys: tuple[str, str, str], free_bytes: float | None = None) -> None:
    """Refuse, before the run, a wear run whose output grid exceeds :data:`MAX_OUTPUT_SAMPLES`,
    whose memory estimate exceeds :data:`MAX_MEMORY_BYTES`, or whose files would not fit in
    ``free_bytes`` (when given); ``keys`` names the cycles, the output step and the contact
    step as the user gave them (``--cycles``, ... or ``wear.NAME.cycles``, ...).

    Raises
    ------
    ConfigError
        Naming the key, the estimate and the bound.
    """
    k_cycles, k_output, k_contact = keys
    e = wear_estimate(cycles, period, output_step, contact_max_step)
    if e["samples"] > MAX_OUTPUT_SAMPLES:
        key, value = (k_cycles, cycles) if cycles > 200 else (k_output, output_step)
        raise ConfigError(
            f"{key}: {value!r} gives an output grid of {e['samples']:.3g} samples ({cycles} cycles of {period:g} s at "
            f"{output_step:g} s), more than the bound of {MAX_OUTPUT_SAMPLES:.3g} (hipdyn.config.resources."
            "MAX_OUTPUT_SAMPLES)")
    if e["memory"] > MAX_MEMORY_BYTES:
        key, value = (k_contact, contact_max_step) if e["steps"] * BYTES_PER_STEP > e["memory"] / 2 else (k_cycles, cycles)
        raise ConfigError(
            f"{key}: {value!r} needs about {_gb(e['memory'])} of memory ({e['samples']:.3g} output samples x "
            f"{BYTES_PER_SPATIAL_SAMPLE} B and at least {e['steps']:.3g} steps at {contact_max_step:g} s x "
            f"{BYTES_PER_STEP} B), more than the bound of {_gb(MAX_MEMORY_BYTES)} "
            "(hipdyn.config.resources.MAX_MEMORY_BYTES)")
    if free_bytes is not None and e["disk"] > free_bytes:
        raise ConfigError(
            f"{k_cycles}: {cycles!r} writes up to {_gb(e['disk'])} ({e['samples']:.3g} samples x "
            f"{DISK_BYTES_PER_SPATIAL_SAMPLE} B), more than the {_gb(free_bytes)} free for the results")
