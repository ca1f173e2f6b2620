# hipdyn configuration: every case of Askari et al., Tribology International 69 (2014),
# doi 10.1016/j.triboint.2013.09.006.  The unit of every quantity is in its key name;
# the schema (`hipdyn path config.schema.yaml` prints where it is) describes every key.  A case is
# `defaults` deep-merged with the case's own entries (config/README.md).  The docs/*.md and
# benchmarks/RESULTS.md named below are installed with hipdyn: `hipdyn path docs/model.md`.

defaults:
  model: planar                    # the article's planar model; spatial: the 3-D model (target spatial)
  geometry:
    cup_radius_mm: 20.0            # R_b
    radial_clearance_um: 50.0      # c; ball radius R_j = R_b - c
  material:                        # ceramic on ceramic (alumina), both bodies
    youngs_modulus_Pa: 3.58e+11    # the article's table prints "GPa" by mistake
    poisson_ratio: 0.23
    density_kg_per_m3: 4370.0
  contact:
    restitution_coefficient: 0.9   # c_e
    # hysteresis damping of F_n = K delta^1.5 (1 + h delta_dot / v_imp): lankarani_nikravesh
    # (3 (1 - c_e^2) / 4); printed (the article's 3 (1 - c_e) / 4); hertz (none); hunt_crossley;
    # flores; gonthier (docs/model.md, section 4.1)
    damping_law: lankarani_nikravesh
    impact_velocity_floor_m_per_s: 1.0e-4  # v_imp below this is raised to it (damping guard)
    impact_velocity: entry         # v_imp: delta_dot at each contact's entry | first_impact | fixed
    impact_velocity_fixed_m_per_s: 0.01   # v_imp of `impact_velocity: fixed`
    stiffness_law: hertz           # Eq. 16 with the square root | printed (bracket squared)
  friction:
    static_coefficient: 0.15       # c_f
    dynamic_coefficient: 0.10      # c_d
    stribeck_velocity_m_per_s: 1.0e-3   # v0 (not stated in the article)
    decay_s_per_m: 100.0           # xi (not stated in the article)
    law: stribeck                  # Eq. 20 with sgn | stribeck_printed (times v_t) | coulomb_tanh
    acts_on: translation_and_moment   # | moment_only
    sign: once                     # Eq. 19: sign applied once | twice (as printed)
  kinematics:
    spin_sign: 1                   # Eq. 7: v_t = r alpha_dot + spin_sign R_j omega
    alpha_dot: corrected           # Eq. 13: corrected | printed (extra factor x^2)
  equations:
    motion: corrected              # Eq. 10: m z'' = forces | printed (no division by m)
    moment_friction_sign: 1        # Eqs. 1/29: M = I theta'' + sign R_j mu F_n
  gravity_m_per_s2: 9.81
  load_scale: 1.0                  # multiplies the ISO 14242-1 axial load
  initial:                         # ball centre relative to the cup centre, at rest
    x_mm: 0.0
    y_mm: 0.0499
    vx_m_per_s: 0.0
    vy_m_per_s: 0.0
  time:
    start_s: 0.0
    end_s: 1.0
    output_step_s: 1.0e-5
  solver:
    engine: solve_ivp              # scipy.integrate.solve_ivp | compiled (the numba twin of RK45)
    method: RK45                   # solve_ivp's method: RK45 | RKF45 (the article's Fehlberg with step halving) | DOP853
    arithmetic: fast               # compiled engines' sums: fast (plain loops) | scipy (bit for bit with solve_ivp)
    free:                          # free flight
      rtol: 1.0e-6
      atol_position_m: 1.0e-12
      atol_velocity_m_per_s: 1.0e-9
      max_step_s: 1.0e-5
    contact:
      rtol: 1.0e-6
      atol_position_m: 1.0e-12
      atol_velocity_m_per_s: 1.0e-9
      max_step_s: 1.0e-5
    max_steps: 20000000            # step budget of one case
    max_wall_time_s: 3600.0        # wall-clock budget of one case
    max_penetration_fraction: 0.1  # fail if delta > this * c

iso14242:
  period_s: 1.0
  # Paul's double-peak axial load; the standard's tables are not public.  A periodic
  # monotone cubic (PCHIP) goes through these points, so each peak is exactly 3 kN.
  load_time_s:  [0.0,   0.11,   0.30,   0.50,   0.62,  0.80]
  load_force_N: [300.0, 3000.0, 1500.0, 3000.0, 300.0, 300.0]
  # flexion/extension theta(t) = mean + amplitude cos(2 pi t / period)
  flexion_mean_deg: 3.5
  flexion_amplitude_deg: 21.5

analysis:
  table2_time_s: 0.11
  # sub-intervals of the contact angle for Figs. 10c-d / 11c-d: 5 deg wide over 0..180 deg,
  # so that every contact sample (the load keeps the ball in the upper half) is counted
  alpha_bins_deg: [0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0, 55.0, 60.0, 65.0, 70.0,
                   75.0, 80.0, 85.0, 90.0, 95.0, 100.0, 105.0, 110.0, 115.0, 120.0, 125.0, 130.0, 135.0,
                   140.0, 145.0, 150.0, 155.0, 160.0, 165.0, 170.0, 175.0, 180.0]

# Archard wear runs of the spatial model (hipdyn wear; `snakemake -j2 wear`, and part of `all` for the report):
# case -> bearing couple (hipdyn.model.materials), head diameter, whole walking cycles (the
# last is the steady one).  Only ceramic-on-polyethylene has a wear factor of checked
# source (Saikko, Wear 176 (1994) 207-212: 8e-8 mm3 N-1 m-1, 32 mm zirconia heads on UHMWPE);
# a run of another couple must give wear_factor_mm3_per_Nm.
wear:
  fig08a: {couple: ceramic_on_polyethylene, head_diameter_mm: 32.0, cycles: 5}

# The wear study (hipdyn.config.wear_study; `snakemake -j2 wear_study`, not in `all`): bearing
# couple x head diameter x radial clearance, each couple with clearances of its kind (the
# article's 30/50/100 um for hard-on-hard; 0.1-0.2 mm, our choice, for polyethylene). Only
# ceramic-on-polyethylene has a wear factor of checked source; the other couples get the
# load-sliding integral sum F_n |v_t| dt and no wear volume.
wear_study:
  base: fig08a
  cycles: 2
  head_diameters_mm: [22.0, 26.0, 28.0, 32.0]
  couples:
    ceramic_on_polyethylene: {radial_clearances_um: [100.0, 150.0, 200.0]}
    metal_on_polyethylene: {radial_clearances_um: [100.0, 150.0, 200.0]}
    ceramic_on_ceramic: {radial_clearances_um: [30.0, 50.0, 100.0]}
    metal_on_metal: {radial_clearances_um: [30.0, 50.0, 100.0]}
  chunk_size: 6
  in_report: false

# Hip simulators as their published tests ran them (hipdyn.config.simulators; the wear-law
# comparisons of hipdyn.analysis.wear_compare, docs/spatial.md).  Each value quotes its source;
# a value the source does not state is marked "our choice".  A simulator runs the spatial model
# of case `base` (its friction, contact law and solver) with the couple, the heads, the motion
# (an axis left out is not moved) and the load along `load.axis`.
simulators:
  saikko_1994:
    # V. Saikko, Wear 176 (1994) 207-212, abstract: "Five zirconia (ZrO2) femoral heads 32 mm in
    # diameter were articulated against ultra-high molecular weight polyethylene (UHMWPE)
    # acetabular cups for five million walking cycles in a five-head hip joint simulator"
    source: "V. Saikko, Wear 176 (1994) 207-212; simulator: V. Saikko et al., Proc. IMechE H 206 (1992)"
    # abstract: "The test environment was at body temperature and distilled water was used as lubricant"
    lubricant: distilled water at body temperature
    base: fig08a
    couple: ceramic_on_polyethylene     # abstract: zirconia heads on UHMWPE cups
    head_diameters_mm: [32.0]           # abstract: "32 mm in diameter"
    radial_clearance_um: 150.0          # our choice (not in the abstract)
    cycles: 3                           # our choice (the last is the steady one)
    frequency_Hz: 1.0                   # our choice (not in the abstracts at hand)
    motion:
      # Proc. IMechE H 206 (1992), abstract: "The flexion-extension motion and the
      # superior-inferior component of the joint contact force are incorporated ... The angle
      # and load waveforms are fixed and simulate level" (the copy at hand ends there); so
      # abduction-adduction and internal-external rotation are not moved.  The amplitude is
      # not in the abstracts: our choice (the ISO flexion of iso14242, +25/-18 deg)
      flexion_extension: {mean_deg: 3.5, amplitude_deg: 21.5}
    load:
      axis: superior_inferior           # 1992 abstract: "the superior-inferior component"
      # shape and peak: our choice (Paul's double peak of iso14242 above; not in the abstracts)
      shape: points
      time_s:  [0.0,   0.11,   0.30,   0.50,   0.62,  0.80]
      force_N: [300.0, 3000.0, 1500.0, 3000.0, 300.0, 300.0]
  head_size_series:
    # "Hip-simulator ranking of polyethylene wear: comparisons between ceramic heads of different
    # sizes", abstract (https://scilit.com/publications/64289e6e6b72826d39a6324680edadad): "We
    # carried out simulator studies on ceramic-polyethylene total-hip combinations to determine
    # the volumetric wear-rates of 22 mm, 26 mm and 28 mm femoral-head sizes"
    source: "Hip-simulator ranking of polyethylene wear: comparisons between ceramic heads of different sizes (abstract)"
    lubricant: bovine serum             # abstract: "Bovine-serum lubrication"
    base: fig08a
    couple: ceramic_on_polyethylene     # abstract: ceramic heads, UHMWPE cups; zirconia: our choice
    head_diameters_mm: [22.0, 26.0, 28.0]   # abstract
    radial_clearance_um: 150.0          # our choice (not in the abstract)
    cycles: 2                           # our choice
    frequency_Hz: 1.0                   # our choice (not in the abstract)
    motion:
      # the abstract does not state the simulator's motion: flexion-extension alone, +25/-18 deg,
      # is our choice (head_size_series_iso_motion runs the three ISO rotations instead)
      flexion_extension: {mean_deg: 3.5, amplitude_deg: 21.5}
    load:
      axis: superior_inferior           # our choice (the abstract gives a load profile, no axis)
      # abstract: "2 kN peak sinusoidal load-profile"; minimum 300 N and the peak at 0.3 s: our choice
      shape: sinusoidal
      peak_N: 2000.0
      minimum_N: 300.0
      peak_time_s: 0.3
  head_size_series_iso_motion:
    # the head-size series with the three ISO 14242-1 rotations as assumed in docs/spatial.md,
    # section 1 (our choice, for the motion the abstract does not state); all else as above
    source: "Hip-simulator ranking of polyethylene wear: comparisons between ceramic heads of different sizes (abstract)"
    lubricant: bovine serum
    base: fig08a
    couple: ceramic_on_polyethylene
    head_diameters_mm: [22.0, 26.0, 28.0]
    radial_clearance_um: 150.0          # our choice
    cycles: 2                           # our choice
    frequency_Hz: 1.0                   # our choice
    motion:                             # our choice: the ISO set of docs/spatial.md, section 1
      flexion_extension: {mean_deg: 3.5, amplitude_deg: 21.5}
      abduction_adduction: {mean_deg: 1.5, amplitude_deg: 5.5}
      internal_external: {mean_deg: -4.0, amplitude_deg: 6.0}
    load: {axis: superior_inferior, shape: sinusoidal, peak_N: 2000.0, minimum_N: 300.0, peak_time_s: 0.3}
  head_size_series_open_paths:
    # the head-size series under the ISO rotations with abduction-adduction and internal-external
    # rotation a quarter cycle behind flexion-extension (our choice, not a published motion): the
    # sliding paths open into loops, so the cross-shear law is tested where cross-shear is not
    # near zero; all else as head_size_series
    source: "Hip-simulator ranking of polyethylene wear: comparisons between ceramic heads of different sizes (abstract)"
    lubricant: bovine serum
    base: fig08a
    couple: ceramic_on_polyethylene
    head_diameters_mm: [22.0, 26.0, 28.0]
    radial_clearance_um: 150.0          # our choice
    cycles: 2                           # our choice
    frequency_Hz: 1.0                   # our choice
    motion:                             # our choice: the ISO amplitudes, phases 90 deg
      flexion_extension: {mean_deg: 3.5, amplitude_deg: 21.5}
      abduction_adduction: {mean_deg: 1.5, amplitude_deg: 5.5, phase_deg: 90.0}
      internal_external: {mean_deg: -4.0, amplitude_deg: 6.0, phase_deg: 90.0}
    load: {axis: superior_inferior, shape: sinusoidal, peak_N: 2000.0, minimum_N: 300.0, peak_time_s: 0.3}

# Cups that wear (hipdyn.config.worn_cup; `snakemake -j2 worn_cup`; an entry with in_report: true
# joins `all` and the report; docs/spatial.md, section 14): the steady cycle of a wear run or of a simulator, its
# elastic-foundation wear map laid into the cup's surface every update_every_million_cycles,
# beside the linear extrapolation.  The couple needs a polyethylene liner and a wear factor
# (ceramic_on_polyethylene); the liner is the couple's 5 mm (Plank et al. 2007) unless an entry
# gives liner_thickness_mm.
worn_cup:
  fig08a:
    wear_run: fig08a                    # the wear run of section 8 (32 mm zirconia head on UHMWPE)
    million_cycles: 10.0                # docs/spatial.md, section 14 (our choice there)
    update_every_million_cycles: 0.25   # docs/spatial.md, section 14 (our choice there)
    in_report: false                    # 40 updates, 5-6 min of one core: snakemake -j2 worn_cup
  saikko_1994:
    simulator: saikko_1994              # its one head, 32 mm
    # Saikko, Wear 176 (1994) 207-212, abstract: "for five million walking cycles"
    million_cycles: 5.0
    update_every_million_cycles: 0.25   # our choice (as fig08a)
    in_report: false                    # 20 updates, about 3 min of one core: snakemake -j2 worn_cup

cases:
  # Figs. 8-9 (R_b = 20 mm, four initial conditions); fig08a is also Table 2's R_b 20 / c 50 row
  fig08a: {initial: {x_mm: 0.0, y_mm: 0.0499}}
  fig08b: {initial: {x_mm: 0.01, y_mm: 0.0489}}
  fig08c: {initial: {x_mm: 0.0, y_mm: 0.02}}
  fig08d: {initial: {x_mm: 0.0489, y_mm: 0.01}}
  # Fig. 11: R_b = 14 mm
  fig11: {geometry: {cup_radius_mm: 14.0}, initial: {x_mm: 0.0, y_mm: 0.0499}}
  # Fig. 12 (b, d): low friction
  fig12_low_friction:
    friction: {static_coefficient: 0.00015, dynamic_coefficient: 0.0001}
  # Figs. 8d, 10 and 11 under the printed Eq. 13 (friction sees the spin R_j omega alone), shown
  # in the report beside the corrected equations (docs/model.md, section 10)
  fig08d_eq13_printed:
    initial: {x_mm: 0.0489, y_mm: 0.01}
    kinematics: {alpha_dot: printed}
    solver: {engine: compiled}
  fig11_eq13_printed:
    geometry: {cup_radius_mm: 14.0}
    initial: {x_mm: 0.0, y_mm: 0.0499}
    kinematics: {alpha_dot: printed}
    solver: {engine: compiled}
  # Table 2: initial gap 0.0001 mm, up to just past the first load peak
  table2_R14_c50:
    geometry: {cup_radius_mm: 14.0, radial_clearance_um: 50.0}
    initial: {x_mm: 0.0, y_mm: 0.0499}
    time: {end_s: 0.12}
  table2_R16_c50:
    geometry: {cup_radius_mm: 16.0, radial_clearance_um: 50.0}
    initial: {x_mm: 0.0, y_mm: 0.0499}
    time: {end_s: 0.12}
  table2_R20_c30:
    geometry: {cup_radius_mm: 20.0, radial_clearance_um: 30.0}
    initial: {x_mm: 0.0, y_mm: 0.0299}
    time: {end_s: 0.12}
  table2_R20_c100:
    geometry: {cup_radius_mm: 20.0, radial_clearance_um: 100.0}
    initial: {x_mm: 0.0, y_mm: 0.0999}
    time: {end_s: 0.12}
  table2_R25_c50:
    geometry: {cup_radius_mm: 25.0, radial_clearance_um: 50.0}
    initial: {x_mm: 0.0, y_mm: 0.0499}
    time: {end_s: 0.12}

# Table 2 rows in the article's order: the case and the published values
table2:
  - {case: table2_R14_c50,  cup_radius_mm: 14, radial_clearance_um: 50,  p_dyn_MPa: 110.31, p_qs_MPa: 110.77, area_dyn_mm2: 40.29, area_qs_mm2: 40.63}
  - {case: table2_R16_c50,  cup_radius_mm: 16, radial_clearance_um: 50,  p_dyn_MPa: 92.29,  p_qs_MPa: 92.68,  area_dyn_mm2: 48.14, area_qs_mm2: 48.56}
  - {case: table2_R20_c30,  cup_radius_mm: 20, radial_clearance_um: 30,  p_dyn_MPa: 48.77,  p_qs_MPa: 48.97,  area_dyn_mm2: 91.12, area_qs_mm2: 91.89}
  - {case: fig08a,          cup_radius_mm: 20, radial_clearance_um: 50,  p_dyn_MPa: 68.50,  p_qs_MPa: 68.80,  area_dyn_mm2: 64.87, area_qs_mm2: 65.41}
  - {case: table2_R20_c100, cup_radius_mm: 20, radial_clearance_um: 100, p_dyn_MPa: 108.58, p_qs_MPa: 109.03, area_dyn_mm2: 40.94, area_qs_mm2: 41.27}
  - {case: table2_R25_c50,  cup_radius_mm: 25, radial_clearance_um: 50,  p_dyn_MPa: 50.87,  p_qs_MPa: 51.07,  area_dyn_mm2: 87.37, area_qs_mm2: 88.10}

figures:
  fig08: [fig08a, fig08b, fig08c, fig08d]
  fig09: [fig08a, fig08b, fig08c, fig08d]
  fig10: [fig08d]
  fig11: [fig11]
  fig12: [fig08a, fig12_low_friction]

# Parameter studies (beyond the article): `snakemake -j2 studies` runs them (not part of
# `rule all`).  Each study expands into the full grid of its parameters, one job per point,
# gathered into results/studies/<study>.nc and drawn by notebooks/study_<study>.ipynb.
# They use the compiled engine with the fast arithmetic (plain loops: the same method, other
# roundings; docs/model.md, section 7, and benchmarks/RESULTS.md).
studies:
  clearance_cup:
    description: peak and cycle-mean contact pressure and friction moment over radial clearance and cup radius
    base: fig08a
    initial_gap_um: 0.1
    # at c = 25 um the static Hertz penetration under the 3 kN peak is ~2.6 um, 10.5 % of c:
    # physics, not a blow-up, so the penetration bound is raised for this study
    overrides: {solver: {engine: compiled, arithmetic: fast, max_penetration_fraction: 0.2}}
    parameters:
      geometry.radial_clearance_um: [25.0, 50.0, 75.0, 100.0, 150.0]
      geometry.cup_radius_mm: [14.0, 16.0, 20.0, 25.0]
  friction_unstated:
    description: sensitivity to the Stribeck velocity v0 and decay xi, which the article does not state
    base: fig08a
    overrides: {solver: {engine: compiled, arithmetic: fast}}
    parameters:
      friction.stribeck_velocity_m_per_s: [1.0e-4, 3.0e-4, 1.0e-3, 3.0e-3, 1.0e-2]
      friction.decay_s_per_m: [10.0, 30.0, 100.0, 300.0, 1000.0]
  model_variants:
    description: >-
      the article's claims C1-C12 and Table 2's P_dyn/P_qs under each reading of its printed
      equations and each normal force law (docs/model.md, section 10; docs/claims.md)
    # the cases of Figs. 8-12 and Table 2, each under every variant
    cases: [fig08a, fig08b, fig08c, fig08d, fig11, fig12_low_friction,
            table2_R14_c50, table2_R16_c50, table2_R20_c30, table2_R20_c100, table2_R25_c50]
    # its figure draws Figs. 8d and 10a from the point datasets: keep every point's time series
    # (an item is one variant's 11 cases, so a chunk of 50 points holds 5 variants)
    keep_timeseries: true
    overrides: {solver: {engine: compiled, arithmetic: fast}}
    variants: &model_variants
      default: &reading_default {}
      printed_damping: {contact: {damping_law: printed}}          # Eq. 17 as printed
      hunt_crossley: {contact: {damping_law: hunt_crossley}}
      flores: {contact: {damping_law: flores}}
      gonthier: {contact: {damping_law: gonthier}}
      vimp_first_impact: {contact: {impact_velocity: first_impact}}
      stiffness_printed: {contact: {stiffness_law: printed}}      # Eq. 16 as printed
      friction_sign_twice: &reading_sign_twice {friction: {sign: twice}}   # Eq. 19 as printed
      friction_moment_only: {friction: {acts_on: moment_only}}
      coulomb_tanh: &reading_coulomb {friction: {law: coulomb_tanh}}
      spin_minus: &reading_spin_minus {kinematics: {spin_sign: -1}}       # Eq. 7, the other sign
      alpha_dot_printed: &reading_alpha_dot {kinematics: {alpha_dot: printed}}   # Eq. 13 as printed
      motion_printed: {equations: {motion: printed}}              # Eq. 10 as printed
      moment_minus: {equations: {moment_friction_sign: -1}}       # Eqs. 1/29, the other sign
  # The unstated Stribeck v0 and xi, log-spaced (v0 half a decade apart, xi two thirds of one),
  # under each reading that changes v_t (Eqs. 7, 13) or mu (Eq. 19, the law), on the cases of
  # the vibration claims C5, C8, C9 and C10.  The printed Eq. 20 (friction.law:
  # stribeck_printed) is not among them: it spends the step budget before 0.03 s.
  friction_unstated_readings:
    description: >-
      v0 (1e-4 to 1e-1 m/s) x xi (0.1 to 1000 s/m), 7 x 7 log-spaced, under the readings that
      change v_t or mu (default, Eq. 13 as printed, the spin sign of Eq. 7 reversed, the sign of
      Eq. 19 twice) on fig08a, fig08d and fig11: 588 points, 0.74 s of CPU each (measured): about
      4 min with -j2 on an idle 2-core machine, 16 min with -j1 on a shared one
    cases: [fig08a, fig08d, fig11]
    overrides: {solver: {engine: compiled, arithmetic: fast}}
    variants:
      default: *reading_default
      alpha_dot_printed: *reading_alpha_dot
      spin_minus: *reading_spin_minus
      friction_sign_twice: *reading_sign_twice
    parameters:
      friction.stribeck_velocity_m_per_s: [1.0e-4, 3.162e-4, 1.0e-3, 3.162e-3, 1.0e-2, 3.162e-2, 1.0e-1]
      friction.decay_s_per_m: [0.1, 0.4642, 2.154, 10.0, 46.42, 215.4, 1000.0]
  # the Coulomb law (tanh over v0) has no xi: v0 alone
  friction_unstated_coulomb:
    description: >-
      v0 (1e-4 to 1e-1 m/s, 7 log-spaced values) under the Coulomb law regularised over v0,
      which has no xi, on fig08a, fig08d and fig11: 21 points, 6 s of CPU in all (measured)
    cases: [fig08a, fig08d, fig11]
    overrides: {solver: {engine: compiled, arithmetic: fast}}
    variants:
      coulomb_tanh: *reading_coulomb
    parameters:
      friction.stribeck_velocity_m_per_s: [1.0e-4, 3.162e-4, 1.0e-3, 3.162e-3, 1.0e-2, 3.162e-2, 1.0e-1]
  # Ensembles: each case run from initial positions moved by eps |r0| in evenly spaced
  # directions (hipdyn.config.studies.EnsembleStudy); the spread over the members is how much
  # of a number the last digits of the initial state decide
  ensemble_table2:
    description: >-
      Table 2's P_dyn/P_qs and every summary of its six cases over the span 0-0.12 s, 4 members
      at each of eps = 1e-15, 1e-12, 1e-9: 72 points, 24 s of CPU in all (measured)
    cases: [table2_R14_c50, table2_R16_c50, table2_R20_c30, fig08a, table2_R20_c100, table2_R25_c50]
    overrides: {solver: {engine: compiled, arithmetic: fast}, time: {end_s: 0.12}}
    ensemble:
      members: 4
      perturbation: {initial_position_relative: [1.0e-15, 1.0e-12, 1.0e-9]}
  ensemble_readings:
    description: >-
      the claims C1-C12 and every summary of the cases of Figs. 8-12 under every reading of
      model_variants at the default v0 and xi, 4 members at each of eps = 1e-12, 1e-9: 672
      points, 0.65 s of CPU each (measured): about 4 min with -j2 on an idle 2-core machine, 19
      min with -j1 on a shared one
    cases: [fig08a, fig08b, fig08c, fig08d, fig11, fig12_low_friction]
    overrides: {solver: {engine: compiled, arithmetic: fast}}
    variants: *model_variants
    ensemble:
      members: 4
      perturbation: {initial_position_relative: [1.0e-12, 1.0e-9]}
  convergence:
    description: solver tolerance and maximum contact step, up to the article's 1e-8 / 1e-7 s, over the first load peak
    base: fig08a
    overrides: {time: {end_s: 0.12}, solver: {engine: compiled, arithmetic: fast}}
    parameters:
      solver.contact.rtol: [1.0e-4, 1.0e-5, 1.0e-6, 1.0e-7, 1.0e-8]
      solver.contact.max_step_s: [1.0e-5, 1.0e-6, 1.0e-7]
