$schema: "https://json-schema.org/draft/2020-12/schema"
title: hipdyn configuration (config/config.yaml)
description: >
  Keys, types, ranges and the meaning of each key of the hipdyn configuration (the docs site's
  configuration reference is written from this file; config/README.md says how the parts fit).
  This file is the one schema: the workflow validates with it (snakemake.utils.validate)
  and the library applies it too (hipdyn.config.schema.check), then adds the cross-checks a
  schema cannot express (initial position inside the clearance circle, c < R_b,
  c_d <= c_f, time span, Table 2 rows matching their cases, figures naming existing cases).
type: object
additionalProperties: false
required: [defaults, cases, iso14242]

$defs:
  name:
    pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]*$"
    description: "letters, digits, '_', '.', '-'; the name becomes part of file paths"
  positive: {type: number, exclusiveMinimum: 0}
  non_negative: {type: number, minimum: 0}
  mode:
    description: solver settings of one contact mode
    type: object
    additionalProperties: false
    properties:
      rtol: {$ref: "#/$defs/positive", description: "relative tolerance [-]"}
      atol_position_m: {$ref: "#/$defs/positive", description: "absolute tolerance of x, y [m]"}
      atol_velocity_m_per_s: {$ref: "#/$defs/positive", description: "absolute tolerance of vx, vy [m s-1]"}
      max_step_s: {$ref: "#/$defs/positive", description: "largest step [s]"}
  case:
    description: >
      parameters of a case; in `cases` every key is optional (merged onto `defaults`).
      No `type` here: the places that use it say object (defaults) or object-or-null (cases).
    additionalProperties: false
    properties:
      model:
        description: >-
          planar (the article's model: the simulate rule, figures, tables and studies) or spatial (the 3-D model
          under the full ISO 14242-1 motion, run by hipdyn spatial-case into results/spatial_cases/<case>.nc, with
          its figure, by the target spatial; a spatial case is not one of the article's cases)
        enum: [planar, spatial]
      geometry:
        description: "cup and ball geometry"
        type: object
        additionalProperties: false
        properties:
          cup_radius_mm: {$ref: "#/$defs/positive", description: "cup radius R_b [mm]"}
          radial_clearance_um:
            description: "radial clearance c [um]; ball radius R_j = R_b - c. Cross-check: c < R_b"
            $ref: "#/$defs/positive"
      material:
        description: "one material for ball and cup alike (the article's is ceramic on ceramic)"
        type: object
        additionalProperties: false
        properties:
          youngs_modulus_Pa:
            description: >-
              Young's modulus E [Pa] (3.58e+11 for the article's alumina: its table prints GPa by mistake)
            $ref: "#/$defs/positive"
          poisson_ratio:
            description: "Poisson ratio nu [-]"
            type: number
            exclusiveMinimum: -1
            exclusiveMaximum: 0.5
          density_kg_per_m3:
            description: "density rho [kg m-3]; ball mass m = rho 4/3 pi R_j^3"
            $ref: "#/$defs/positive"
      contact:
        description: >-
          normal force F_n = K delta^1.5 (1 + h delta_dot / v_imp), never negative (Eqs. 15-17); the laws differ in
          the hysteresis factor h (docs/model.md, section 4.1)
        type: object
        additionalProperties: false
        properties:
          restitution_coefficient:
            description: "coefficient of restitution c_e [-]"
            type: number
            exclusiveMinimum: 0
            maximum: 1
          damping_law:
            description: >-
              the hysteresis factor h: 3(1 - c_e^2)/4 (lankarani_nikravesh, Lankarani-Nikravesh 1990, the default),
              3(1 - c_e)/4 (printed, Eq. 17 as the article prints it), 0 (hertz, elastic), 3(1 - c_e)/2
              (hunt_crossley, Hunt-Crossley 1975), 8(1 - c_e)/(5 c_e) (flores, Flores et al. 2011), (1 - c_e^2)/c_e
              (gonthier, Gonthier et al. 2004)
            type: string
            enum: [lankarani_nikravesh, printed, hertz, hunt_crossley, flores, gonthier]
          impact_velocity_floor_m_per_s:
            description: >-
              lower bound of the impact velocity v_imp [m s-1]; keeps the damping term finite for grazing contacts
            $ref: "#/$defs/positive"
          impact_velocity:
            description: >-
              v_imp is delta_dot at the event that starts each contact (entry, the default), at the first impact of
              the run (first_impact), or impact_velocity_fixed_m_per_s (fixed)
            type: string
            enum: [entry, first_impact, fixed]
          impact_velocity_fixed_m_per_s:
            description: "v_imp of impact_velocity fixed [m s-1]"
            $ref: "#/$defs/positive"
          stiffness_law:
            description: >-
              Eq. 16 with the square root of R_b R_j / (R_b - R_j) (hertz, the Hertz result, the default), or with
              that bracket squared as printed (printed)
            type: string
            enum: [hertz, printed]
      friction:
        description: "Stribeck friction (Eqs. 19-20)"
        type: object
        additionalProperties: false
        properties:
          static_coefficient: {$ref: "#/$defs/non_negative", description: "c_f [-], the peak at |v_t| = v0"}
          dynamic_coefficient:
            description: "c_d [-], the limit for fast sliding. Cross-check: c_d <= c_f"
            $ref: "#/$defs/non_negative"
          stribeck_velocity_m_per_s:
            description: "Stribeck velocity v0 [m s-1] (not given in the article)"
            $ref: "#/$defs/positive"
          decay_s_per_m:
            description: "Stribeck decay rate xi [s m-1] (not given in the article)"
            $ref: "#/$defs/positive"
          law:
            description: >-
              Eq. 20 with sgn(v_t) (stribeck, the default); Eq. 20 as printed, the low-velocity branch multiplied by
              v_t (stribeck_printed); mu = c_d tanh(v_t / v0) (coulomb_tanh)
            type: string
            enum: [stribeck, stribeck_printed, coulomb_tanh]
          acts_on:
            description: >-
              the friction force enters the equations of motion and the moment (translation_and_moment) or only the
              moment of Eq. 29 (moment_only)
            type: string
            enum: [translation_and_moment, moment_only]
          sign:
            description: >-
              Eq. 19: F_t = -mu(v_t) F_n with mu odd (once, the default), or the sign applied twice as printed, F_t =
              -|mu| F_n (twice)
            type: string
            enum: [once, twice]
      kinematics:
        description: "readings of Eqs. 7 and 13"
        type: object
        additionalProperties: false
        properties:
          spin_sign: {type: number, enum: [1, -1], description: "v_t = r alpha_dot + spin_sign R_j omega (Eq. 7)"}
          alpha_dot:
            description: >-
              alpha_dot = (x vy - y vx) / r^2 (corrected), or with the printed Eq. 13's extra factor x^2 (printed)
            type: string
            enum: [corrected, printed]
      equations:
        description: "readings of Eqs. 1, 10 and 29"
        type: object
        additionalProperties: false
        properties:
          motion:
            description: >-
              m z'' = sum of forces, Eqs. 8-10 (corrected), or z'' = sum of forces as Eq. 10 prints it (printed)
            type: string
            enum: [corrected, printed]
          moment_friction_sign:
            description: "the sign in M = I theta'' + sign R_j mu F_n (Eqs. 1, 29)"
            type: number
            enum: [1, -1]
      gravity_m_per_s2: {$ref: "#/$defs/non_negative", description: "gravity g [m s-2], along -y"}
      load_scale: {$ref: "#/$defs/non_negative", description: "factor on the ISO 14242-1 axial load [-]"}
      initial:
        description: "initial state of the ball centre, relative to the cup centre"
        type: object
        additionalProperties: false
        properties:
          x_mm:
            description: >-
              initial position x [mm] (anterior). Cross-check: inside the clearance circle, sqrt(x^2 + y^2) < c
            type: number
          y_mm: {type: number, description: "initial position y [mm] (superior). Cross-check: as x_mm"}
          vx_m_per_s: {type: number, description: "initial velocity vx [m s-1]"}
          vy_m_per_s: {type: number, description: "initial velocity vy [m s-1]"}
      time:
        description: "the simulated span and its output grid"
        type: object
        additionalProperties: false
        properties:
          start_s: {$ref: "#/$defs/non_negative", description: "start [s] (t = 0 is heel strike)"}
          end_s: {$ref: "#/$defs/positive", description: "end [s]. Cross-check: end_s > start_s"}
          output_step_s:
            description: >-
              step of the stored time series [s]. Cross-check: not longer than the span. Peaks (peak_*) are taken over
              every solver step, not only this grid
            $ref: "#/$defs/positive"
      solver:
        description: "the integrator, its tolerances per contact mode and its budgets"
        type: object
        additionalProperties: false
        properties:
          engine:
            description: >-
              scipy solve_ivp with events (solve_ivp), or the compiled twin of its Dormand-Prince 5(4) scheme
              (compiled)
            type: string
            enum: [solve_ivp, compiled]
          method:
            description: >-
              the solve_ivp engine's method: scipy's RK45, Runge-Kutta-Fehlberg 4(5) with the article's step
              halving (RKF45, hipdyn.engines.rkf45), or scipy's DOP853 (Dormand-Prince 8(5,3)). Cross-check: RKF45
              and DOP853 need engine solve_ivp
            type: string
            enum: [RK45, RKF45, DOP853]
          arithmetic:
            description: >-
              the compiled engines' sums: fast (the default: plain loops in a fixed order and the right-hand side with
              hoisted divisions: the same method, other roundings, no BLAS) or scipy (the twin of scipy's RK45
              arithmetic, bit for bit with the solve_ivp engine where numba's loops or BLAS reproduce numpy's np.dot).
              The solve_ivp engine always computes scipy's
            type: string
            enum: [scipy, fast]
          free: {$ref: "#/$defs/mode", description: "settings of free flight"}
          contact: {$ref: "#/$defs/mode", description: "settings of contact"}
          max_steps:
            description: >-
              step budget of one case; a case that needs more fails with a one-line error. Cross-check: at least the
              time span over the larger max_step_s (the fewest steps that cover the span), and within the resource
              estimates (config/README.md)
            type: integer
            exclusiveMinimum: 0
          max_wall_time_s: {$ref: "#/$defs/positive", description: "wall-clock budget of one case [s]"}
          max_penetration_fraction:
            description: >-
              fail at the first accepted step whose penetration exceeds this fraction of c (checked at every step, in
              both engines)
            type: number
            exclusiveMinimum: 0
            exclusiveMaximum: 1
  simulator_axis:
    description: "one rotation of a simulator: mean + amplitude cos(2 pi f t - phase) [deg]"
    type: object
    additionalProperties: false
    required: [mean_deg, amplitude_deg]
    properties:
      mean_deg: {type: number, minimum: -90, maximum: 90, description: "mean angle [deg]"}
      amplitude_deg: {type: number, minimum: 0, maximum: 90, description: "amplitude [deg]"}
      phase_deg: {type: number, minimum: -360, maximum: 360, description: "phase [deg]; default 0 (first extreme at t = 0)"}
  mode_complete:
    required: [rtol, atol_position_m, atol_velocity_m_per_s, max_step_s]

properties:
  defaults:
    description: the parameters of every case; every key is required
    type: object
    allOf:
      - $ref: "#/$defs/case"
      - required: [model, geometry, material, contact, friction, kinematics, equations, gravity_m_per_s2, load_scale,
                   initial, time, solver]
        properties:
          geometry: {required: [cup_radius_mm, radial_clearance_um]}
          material: {required: [youngs_modulus_Pa, poisson_ratio, density_kg_per_m3]}
          contact:
            required: [restitution_coefficient, damping_law, impact_velocity_floor_m_per_s, impact_velocity,
                       impact_velocity_fixed_m_per_s, stiffness_law]
          friction:
            required: [static_coefficient, dynamic_coefficient, stribeck_velocity_m_per_s, decay_s_per_m, law, acts_on,
                       sign]
          kinematics: {required: [spin_sign, alpha_dot]}
          equations: {required: [motion, moment_friction_sign]}
          initial: {required: [x_mm, y_mm, vx_m_per_s, vy_m_per_s]}
          time: {required: [start_s, end_s, output_step_s]}
          solver:
            required: [engine, method, arithmetic, free, contact, max_steps, max_wall_time_s, max_penetration_fraction]
            properties:
              free: {$ref: "#/$defs/mode_complete"}
              contact: {$ref: "#/$defs/mode_complete"}

  cases:
    description: case name -> overrides of `defaults` (a case name is also its file name)
    type: object
    minProperties: 1
    propertyNames: {$ref: "#/$defs/name"}
    additionalProperties:
      type: [object, "null"]
      $ref: "#/$defs/case"

  iso14242:
    description: the ISO 14242-1 walking cycle
    type: object
    additionalProperties: false
    required: [period_s, load_time_s, load_force_N, flexion_mean_deg, flexion_amplitude_deg]
    properties:
      period_s: {$ref: "#/$defs/positive", description: "cycle period T [s]"}
      load_time_s:
        description: "control-point times in [0, T], strictly increasing [s]; a point at T must repeat the force at 0"
        type: array
        minItems: 2
        items: {$ref: "#/$defs/non_negative"}
      load_force_N:
        description: >-
          axial load at the control points [N], one per time; a periodic monotone cubic (PCHIP) passes through them,
          so the peaks are exactly these values
        type: array
        minItems: 2
        items: {$ref: "#/$defs/non_negative"}
      flexion_mean_deg: {type: number, description: "theta_m [deg] of theta(t) = theta_m + theta_a cos(2 pi t / T)"}
      flexion_amplitude_deg: {type: number, description: "theta_a [deg]"}

  analysis:
    description: >-
      post-processing settings; part of each case's fingerprint (the stored statistics depend on them), so a change
      reruns the cases
    type: object
    additionalProperties: false
    properties:
      table2_time_s:
        description: >-
          time of Table 2's probe, the first load peak [s]. Cross-check: inside the time span of every Table 2 case
        $ref: "#/$defs/non_negative"
      alpha_bins_deg:
        description: >-
          edges of the contact-angle sub-intervals of Figs. 10c-d and 11c-d [deg], within the range of atan2.
          Cross-check: strictly increasing
        type: array
        minItems: 2
        items: {type: number, minimum: -180, maximum: 180}

  table2:
    description: rows of Table 2 in the article's order, with the published values
    type: array
    items:
      type: object
      additionalProperties: false
      required: [case, cup_radius_mm, radial_clearance_um, p_dyn_MPa, p_qs_MPa, area_dyn_mm2, area_qs_mm2]
      properties:
        case: {type: string, description: "the case that gives the dynamic values. Cross-check: a case of cases"}
        cup_radius_mm:
          description: "the row's R_b [mm]. Cross-check: equal to the case's geometry"
          $ref: "#/$defs/positive"
        radial_clearance_um:
          description: "the row's c [um]. Cross-check: equal to the case's geometry"
          $ref: "#/$defs/positive"
        p_dyn_MPa: {$ref: "#/$defs/positive", description: "published maximum contact pressure, dynamic [MPa]"}
        p_qs_MPa: {$ref: "#/$defs/positive", description: "published maximum contact pressure, quasi-static [MPa]"}
        area_dyn_mm2: {$ref: "#/$defs/positive", description: "published contact area, dynamic [mm2]"}
        area_qs_mm2: {$ref: "#/$defs/positive", description: "published contact area, quasi-static [mm2]"}

  figures:
    description: >-
      figure -> the cases it shows, in the order the notebook receives them (case_paths); Figs. 4, 6 and 7 show inputs
      only and need no entry. Cross-check: every name is a case of cases; snakemake figNN simulates exactly these
      cases
    type: object
    propertyNames:
      description: "a figure is named after its notebook notebooks/figNN.ipynb"
      enum: [fig04, fig06, fig07, fig08, fig09, fig10, fig11, fig12]
    additionalProperties:
      type: array
      minItems: 1
      items: {type: string}

  studies:
    description: >-
      parameter studies (convergence, sensitivity, readings, ensembles), three kinds, each point a case checked as
      one: a grid (base, parameters: dotted case key -> values, overrides, initial_gap_um); a variants study (cases,
      variants: name -> case override, optional parameters, overrides); an ensemble (cases, optional variants,
      overrides, ensemble: {members: N from 1 to 1000, perturbation: {initial_position_relative: [eps, ...], each
      0 < eps < 1}}: member j of N starts at r0 + eps |r0| (cos 2 pi j/N, sin 2 pi j/N), and the dataset gives every
      summary and claim number per member and its spread, min/max/mean/std/count, over the members). Every kind
      takes description, chunk_size and keep_timeseries. Their keys are checked by the study code
      (hipdyn.config.studies), whose errors name the key and value
    type: object
    propertyNames: {$ref: "#/$defs/name"}

  wear:
    description: >
      Archard wear runs of the spatial model under the full ISO 14242-1 motion (hipdyn wear;
      workflow targets `spatial` and `wear`, and part of `all`: the report shows them): case -> bearing couple,
      head diameter, cycles and,
      for a couple without a wear factor of checked source, the wear factor
    type: object
    propertyNames:
      pattern: "^[A-Za-z0-9_]+$"
      description: "a run is named after the case it runs (results/wear/<case>.nc)"
    additionalProperties:
      type: object
      additionalProperties: false
      required: [couple, head_diameter_mm, cycles]
      properties:
        couple:
          description: "bearing couple (hipdyn.model.materials): materials and radial clearance"
          enum: [ceramic_on_ceramic, metal_on_metal, metal_on_polyethylene, ceramic_on_polyethylene]
        head_diameter_mm: {$ref: "#/$defs/positive", description: "head diameter [mm]"}
        cycles: {type: integer, minimum: 2, description: "whole walking cycles; the last is the steady one"}
        wear_factor_mm3_per_Nm:
          description: >-
            Archard wear factor k [mm3 N-1 m-1]; required for a couple without one of checked source (all but
            ceramic_on_polyethylene)
          $ref: "#/$defs/positive"
        engine:
          description: >-
            spatial engine (hipdyn wear --engine): the numba twin (compiled) or scipy's solve_ivp with compiled
            right-hand sides; the same trajectory bit for bit on the machines measured. Default compiled when numba
            is installed, else solve_ivp
          type: string
          enum: [solve_ivp, compiled]
        gait_csv:
          description: >-
            a walking cycle as data in place of the ISO 14242-1 rotations and load (hipdyn wear --gait-csv), a path
            relative to the configuration file's folder; format in config/README.md (gait CSV files)
          type: string
          minLength: 1
        cup_inclination_deg:
          description: "cup inclination [deg]: the cup pole tilts laterally; default 0 (the article's cup, pole vertical)"
          type: number
          minimum: 0
          maximum: 80
        cup_anteversion_deg:
          description: "cup anteversion [deg]: then posteriorly (the opening faces anterior); default 0"
          type: number
          minimum: -30
          maximum: 60

  wear_study:
    description: >
      A wear study of the spatial model (workflow target `wear_study`, not in `all` unless `in_report`): Archard wear of the cup, peak
      contact pressure, peak |M| and the load-sliding integral sum F_n |v_t| dt per cycle over bearing couple x head
      diameter x radial clearance, one spatial run of `cycles` walking cycles per point under the full ISO 14242-1
      motion; gathered into results/wear_study.nc and drawn into results/figures/wear_study.png
      (docs/spatial.md). Cross-check: every couple lists the same number of clearances
    type: object
    additionalProperties: false
    required: [base, couples, head_diameters_mm, cycles]
    properties:
      base:
        description: >-
          the case whose friction, contact law, load cycle and solver settings every point keeps (its geometry and
          material are replaced by the point's couple, head and clearance). Cross-check: a case of `cases`
        type: string
      cycles: {type: integer, minimum: 2, maximum: 20, description: "whole walking cycles per point; the last is the steady one"}
      head_diameters_mm:
        description: "head diameters 2 R_j [mm]; cross-check: no value twice"
        type: array
        minItems: 1
        items: {type: number, minimum: 10, maximum: 60}
      couples:
        description: >-
          bearing couple (hipdyn.model.materials) -> its radial clearances. Clearances are per couple because
          hard-on-hard and polyethylene bearings use clearances an order of magnitude apart
        type: object
        minProperties: 1
        propertyNames:
          enum: [ceramic_on_ceramic, metal_on_metal, metal_on_polyethylene, ceramic_on_polyethylene]
          description: "a couple of hipdyn.model.materials.COUPLES"
        additionalProperties:
          type: object
          additionalProperties: false
          required: [radial_clearances_um]
          properties:
            radial_clearances_um:
              description: >-
                radial clearances c [um], the study's clearance levels in order. Cross-check: every couple lists the
                same number, no value twice
              type: array
              minItems: 1
              items: {type: number, exclusiveMinimum: 0, maximum: 1000}
            wear_factor_mm3_per_Nm:
              description: >-
                Archard wear factor k [mm3 N-1 m-1] given by the user (the dataset marks it as the user's, not
                sourced); without it the couple's own (ceramic_on_polyethylene: Saikko 1994) or, for a couple without
                one of checked source, no wear volume (NaN) but the load-sliding integral
              $ref: "#/$defs/positive"
      chunk_size:
        description: "wear-study points per chunk job (one process runs them one after another); default 6, as each point runs several cycles (the parameter studies' chunk_size defaults to 50)"
        type: integer
        minimum: 1
        maximum: 1000
      engine:
        description: "spatial engine of every point (as wear runs' engine); default compiled when numba is installed"
        type: string
        enum: [solve_ivp, compiled]
      contact_max_step_s:
        description: "largest solver step in contact [s] (hipdyn wear --contact-max-step-s); default 1e-5"
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e-3
      output_step_s:
        description: >-
          step of each point's output grid [s], on which the peaks and the integrals are taken; default 1e-4.
          Cross-check: not longer than the walking cycle
        $ref: "#/$defs/positive"
      in_report:
        description: >-
          true: the reproduction report (and so the default target `all`) shows the study, which then runs with
          `snakemake -j2`; false (default): the report says how to build it (snakemake -j2 wear_study)
        type: boolean

  simulators:
    description: >
      Hip simulators as their published tests ran them (hipdyn.config.simulators, docs/spatial.md): the couple,
      heads, motion and load waveform of each, for the like-for-like wear comparisons
      (hipdyn wear-compare SIMULATOR, the workflow's target wear_compare). Cross-checks: `base` is a case; with
      gait_csv the file is a gait CSV whose samples are evenly spaced in time (no gap)
    type: object
    propertyNames: {$ref: "#/$defs/name"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [source, lubricant, base, couple, head_diameters_mm, cycles, frequency_Hz, motion, load]
      properties:
        source: {type: string, minLength: 1, description: "the published test (quoted in the config's comments)"}
        lubricant: {type: string, minLength: 1, description: "the test's lubricant, a note (the model has no lubricant)"}
        base:
          type: string
          description: "the case whose friction, contact law and solver settings the runs keep"
        couple:
          description: "bearing couple (hipdyn.model.materials)"
          enum: [ceramic_on_ceramic, metal_on_metal, metal_on_polyethylene, ceramic_on_polyethylene]
        head_diameters_mm:
          type: array
          minItems: 1
          items: {type: number, minimum: 10, maximum: 60}
          description: "head diameters 2 R_j [mm], one run each"
        radial_clearance_um:
          type: number
          exclusiveMinimum: 0
          maximum: 1000
          description: "radial clearance c [um]; default the couple's"
        cycles: {type: integer, minimum: 2, maximum: 20, description: "whole cycles per run; the last is the steady one"}
        frequency_Hz:
          type: number
          exclusiveMinimum: 0
          maximum: 10
          description: "cycles per second; the period of the motion and the load is its inverse"
        wear_factor_mm3_per_Nm:
          $ref: "#/$defs/positive"
          description: "the test's own Archard wear factor k [mm3 N-1 m-1], when the source gives one"
        liner_thickness_mm:
          $ref: "#/$defs/positive"
          description: >-
            the polyethylene liner's thickness h [mm] of the elastic-foundation contact (hipdyn.analysis.cup_contact);
            default the couple's (hipdyn.model.materials.COUPLES: 5 mm, Plank et al. 2007). Cross-checks: the couple
            has a polyethylene liner; h is below the cup radius of every head
        motion:
          description: >-
            the head's rotations, each mean + amplitude cos(2 pi f t - phase) [deg]; an axis left out is not moved
          type: object
          additionalProperties: false
          properties:
            flexion_extension: {$ref: "#/$defs/simulator_axis", description: "FE, about the lateral axis"}
            abduction_adduction: {$ref: "#/$defs/simulator_axis", description: "AA, about the rotated anterior axis"}
            internal_external: {$ref: "#/$defs/simulator_axis", description: "IE, about the rotated superior axis"}
        load:
          description: >-
            the load on the head along `axis`: `shape: points` (time_s, force_N: a periodic monotone cubic
            through them, as iso14242's) or `shape: sinusoidal` (minimum_N + (peak_N - minimum_N) (1 +
            cos(2 pi f (t - peak_time_s))) / 2); or `gait_csv`, a gait CSV file (config/README.md) of the whole
            cycle, evenly sampled, in place of motion and load
          type: object
          additionalProperties: false
          required: [axis]
          properties:
            axis: {enum: [superior_inferior], description: "the load's axis: superior_inferior, the pelvis +y"}
            shape: {enum: [points, sinusoidal], description: "the waveform: through control points, or a raised cosine"}
            time_s:
              description: "control-point times over [0, 1/f) [s], strictly increasing (shape points)"
              type: array
              minItems: 2
              items: {type: number, minimum: 0}
            force_N:
              description: "the load at the control points [N] (shape points)"
              type: array
              minItems: 2
              items: {type: number, minimum: 0, maximum: 20000}
            peak_N: {type: number, exclusiveMinimum: 0, maximum: 20000, description: "the sinusoid's peak [N]"}
            minimum_N: {type: number, minimum: 0, maximum: 20000, description: "the sinusoid's minimum [N], below peak_N"}
            peak_time_s: {type: number, minimum: 0, description: "when the sinusoid peaks [s], within the cycle"}
            gait_csv: {type: string, minLength: 1, description: "path relative to the configuration file's folder"}

  worn_cup:
    description: >
      Cups that wear (hipdyn worn-cup NAME -> results/worn_cup/NAME.nc and results/figures/worn_cup_NAME.png;
      workflow target `worn_cup`; an entry with in_report true is part of `all` and the report; docs/spatial.md,
      section 14): the
      steady cycle of a wear run or of a hip simulator, its elastic-foundation wear map laid into the cup's surface
      every update_every_million_cycles, the contact solved again on the worn surface at each update, beside the
      linear extrapolation without the update. Each entry gives exactly one of wear_run and simulator.
      Cross-checks: wear_run is a run of `wear`, simulator one of `simulators` (head_diameter_mm one of its heads,
      required when it has more than one); the couple has a polyethylene liner and a wear factor (only
      ceramic_on_polyethylene has both); update_every_million_cycles is not above million_cycles, and they make at
      most 1000 updates; liner_thickness_mm is below the cup radius
    type: object
    propertyNames: {$ref: "#/$defs/name"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [million_cycles, update_every_million_cycles]
      oneOf:
        - {required: [wear_run], description: "wear_run: a run of the wear section (its couple, head, cycles, base case)"}
        - {required: [simulator], description: "simulator: a simulator of the simulators section (its inputs)"}
      properties:
        wear_run:
          type: string
          minLength: 1
          description: >-
            the wear run (a key of `wear`) whose steady cycle wears the cup: its case, couple, head, cycles, engine,
            gait CSV and cup angles, as hipdyn wear runs it
        simulator:
          type: string
          minLength: 1
          description: >-
            the hip simulator (a key of `simulators`) whose steady cycle wears the cup: its base case, couple,
            clearance, cycles, rotations and load, as hipdyn wear-compare runs it
        head_diameter_mm:
          type: number
          minimum: 10
          maximum: 60
          description: >-
            the simulator's head 2 R_j [mm], one of its head_diameters_mm; required when it has more than one (a wear
            run has its own head)
        million_cycles:
          $ref: "#/$defs/positive"
          description: "the walking cycles to wear [10^6 cycles]"
        in_report:
          type: boolean
          description: >-
            the reproduction report shows the entry's figure and numbers, and `snakemake -j2` (rule all) builds them;
            default false (`snakemake -j2 worn_cup` builds every entry)
        update_every_million_cycles:
          $ref: "#/$defs/positive"
          description: >-
            the cycles between two updates of the cup's surface [10^6 cycles]; the last interval is shorter when
            million_cycles is not a multiple. Cross-check: not above million_cycles
        liner_thickness_mm:
          $ref: "#/$defs/positive"
          description: >-
            the polyethylene liner's thickness h [mm] (the foundation's springs; a recession reaching it stops the
            job: worn through); default the simulator's liner_thickness_mm, else the couple's
            (hipdyn.model.materials.COUPLES: 5 mm, Plank et al. 2007). Cross-check: below the cup radius
        polar_cells:
          type: integer
          minimum: 1
          maximum: 180
          description: "cells of the cup grid over the polar angle 0-90 deg; default 90 (1 deg)"
        azimuth_cells:
          type: integer
          minimum: 1
          maximum: 360
          description: "cells of the cup grid over the azimuth 0-360 deg; default 180 (2 deg)"

  archive:
    description: metadata of the dataset archive (results/archive/hipdyn-datasets-<version>.zip)
    type: object
    additionalProperties: false
    properties:
      title: {type: string, minLength: 1, description: "title of the deposit (default: a descriptive hipdyn title)"}
      authors:
        description: "creators (default: hipdyn developers)"
        type: array
        minItems: 1
        items: {type: string, minLength: 1}
      significant_digits:
        description: >-
          quantise the float time series of the archived case files to this many significant decimal digits
          (BitRound; relative error at most 0.5 * 10^(1-N)); at least ceil(-log10(rtol)) + 1 for the tightest solver
          rtol of every case, else the archive is refused; hipdyn archive --significant-digits overrides it
          (default: none, the files are packed lossless, byte for byte)
        type: integer
        minimum: 1
        maximum: 15
