# A small configuration for the CI smoke run of the pipeline: two cases on short spans.
# Same structure as config/config.yaml; fig08a reaches t = 0.111 s so that Table 2's row exists.
defaults:
  model: planar
  geometry: {cup_radius_mm: 20.0, radial_clearance_um: 50.0}
  material: {youngs_modulus_Pa: 358000000000.0, poisson_ratio: 0.23, density_kg_per_m3: 4370.0}
  contact: {restitution_coefficient: 0.9, damping_law: lankarani_nikravesh, impact_velocity_floor_m_per_s: 0.0001,
            impact_velocity: entry, impact_velocity_fixed_m_per_s: 0.01, stiffness_law: hertz}
  friction: {static_coefficient: 0.15, dynamic_coefficient: 0.1, stribeck_velocity_m_per_s: 0.001, decay_s_per_m: 100.0,
             law: stribeck, acts_on: translation_and_moment, sign: once}
  kinematics: {spin_sign: 1, alpha_dot: corrected}
  equations: {motion: corrected, moment_friction_sign: 1}
  gravity_m_per_s2: 9.81
  load_scale: 1.0
  initial: {x_mm: 0.0, y_mm: 0.0499, vx_m_per_s: 0.0, vy_m_per_s: 0.0}
  time: {start_s: 0.0, end_s: 0.01, output_step_s: 5.0e-05}
  solver:
    engine: solve_ivp
    method: RK45
    arithmetic: scipy
    free: {rtol: 1.0e-06, atol_position_m: 1.0e-12, atol_velocity_m_per_s: 1.0e-09, max_step_s: 1.0e-05}
    contact: {rtol: 1.0e-06, atol_position_m: 1.0e-12, atol_velocity_m_per_s: 1.0e-09, max_step_s: 1.0e-05}
    max_steps: 20000000
    max_wall_time_s: 3600.0
    max_penetration_fraction: 0.1
iso14242:
  period_s: 1.0
  load_time_s: [0.0, 0.11, 0.3, 0.5, 0.62, 0.8]
  load_force_N: [300.0, 3000.0, 1500.0, 3000.0, 300.0, 300.0]
  flexion_mean_deg: 3.5
  flexion_amplitude_deg: 21.5
analysis:
  table2_time_s: 0.11
  alpha_bins_deg: [80.0, 82.0, 84.0, 86.0, 88.0, 90.0, 92.0, 94.0, 96.0, 98.0, 100.0]
cases:
  fig08a:
    initial: {x_mm: 0.0, y_mm: 0.0499}
    time: {end_s: 0.111}
  fig08d:
    initial: {x_mm: 0.0489, y_mm: 0.01}
table2:
- {case: fig08a, cup_radius_mm: 20, radial_clearance_um: 50, p_dyn_MPa: 68.5, p_qs_MPa: 68.8, area_dyn_mm2: 64.87,
  area_qs_mm2: 65.41}
figures:
  fig08: [fig08a, fig08d]
  fig09: [fig08a, fig08d]
  fig10: [fig08d]
  fig11: [fig08a]
  fig12: [fig08a, fig08d]
studies:
  model_variants:
    description: two variants of the two cases, on their short spans (the CI run of the variants study)
    cases: [fig08a, fig08d]
    keep_timeseries: true   # its figure draws the point datasets of the Fig. 10 case
    overrides: {solver: {engine: compiled}}
    variants:
      default: {}
      printed_damping: {contact: {damping_law: printed}}
