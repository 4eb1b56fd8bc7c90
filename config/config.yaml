# The experiment: Klejment's four numerical sandstones, in SI units.
# Threads, resources and cluster settings live in profiles/, not here.
# Every key is described (with its default) in workflow/schemas/config.schema.yaml.

rocks:
  rock1:
    name: "Sandstone 1, Brenna (Godula sandstone)"
    geometry: {radius: 5.0e-3, height: 20.0e-3, r_min: 0.25e-3, r_max: 2.0e-3, density: 2429.0}
    micro: {E_b: 5.8e+9, nu_b: 0.25, c_b: 15.0e+6, tan_phi_b: 1.0}
    significant_change: {c_b: 1.3}     # rock1_test2 (the paper's test12): UCS clearly higher
    laboratory:
      youngs_modulus: [20.2e+9, 21.8e+9]
      ucs: [99.0e+6, 107.0e+6]
      poisson_ratio: [0.21, 0.25]
      critical_strain: [0.0052, 0.0052]
      density: [2391.0, 2444.0]
    paper:
      number: 1
      particles: 1643
      time_step: 1.17068e-8
      computational_time: 225.0
      E_b: [5.79e+9, 5.81e+9]
      c_b: [14.9e+6, 15.1e+6]
      youngs_modulus: [20.94e+9, 21.14e+9]
      ucs: [97.44e+6, 103.13e+6]
      poisson_ratio: [0.21, 0.22]
      critical_strain: [0.0048, 0.0053]
  rock2:
    name: "Sandstone 2, Mucharz (Krosno sandstone)"
    geometry: {radius: 5.0e-3, height: 20.0e-3, r_min: 0.25e-3, r_max: 0.5e-3, density: 2655.0}
    micro: {E_b: 64.57e+9, nu_b: 0.25, c_b: 300.0e+6, tan_phi_b: 1.0}
    significant_change: {E_b: 0.75}    # rock2_test2 (the paper's test22): E clearly lower
    laboratory:
      youngs_modulus: [26.6e+9, 31.8e+9]
      ucs: [138.0e+6, 153.0e+6]
      poisson_ratio: [0.18, 0.23]
      critical_strain: [0.0049, 0.0049]
      density: [2627.0, 2668.0]
    paper:
      number: 2
      particles: 5037
      time_step: 7.33645e-9
      computational_time: 619.0
      E_b: [64.56e+9, 64.58e+9]
      c_b: [299.9e+6, 300.1e+6]
      youngs_modulus: [28.90e+9, 29.09e+9]
      ucs: [143.83e+6, 149.93e+6]
      poisson_ratio: [0.26, 0.26]
      critical_strain: [0.0052, 0.0054]
  rock3:
    name: "Sandstone 3, Radkow (joint sandstone)"
    geometry: {radius: 5.0e-3, height: 20.0e-3, r_min: 0.25e-3, r_max: 1.0e-3, density: 2142.0}
    micro: {E_b: 12.571e+9, nu_b: 0.25, c_b: 19.95e+6, tan_phi_b: 1.0}
    significant_change: {c_b: 0.75}    # rock3_test2 (the paper's test32): UCS clearly lower
    laboratory:
      youngs_modulus: [22.5e+9, 24.9e+9]
      ucs: [55.0e+6, 60.0e+6]
      poisson_ratio: [0.20, 0.29]
      critical_strain: [0.0029, 0.0029]
      density: [2119.0, 2172.0]
    paper:
      number: 3
      particles: 2636
      time_step: 1.05604e-8
      computational_time: 180.0
      E_b: [12.561e+9, 12.581e+9]
      c_b: [19.9e+6, 20.01e+6]
      youngs_modulus: [23.46e+9, 23.58e+9]
      ucs: [56.93e+6, 59.10e+6]
      poisson_ratio: [0.16, 0.16]
      critical_strain: [0.0025, 0.0026]
  rock4:
    name: "Sandstone 4, Tumlin (Bunter sandstone)"
    geometry: {radius: 3.0e-3, height: 12.0e-3, r_min: 0.125e-3, r_max: 0.5e-3, density: 2448.0}
    micro: {E_b: 15.2e+9, nu_b: 0.25, c_b: 58.0e+6, tan_phi_b: 1.0}
    significant_change: {E_b: 1.3}     # rock4_test2 (the paper's test42): E clearly higher
    laboratory:
      youngs_modulus: [26.2e+9, 29.4e+9]
      ucs: [115.0e+6, 128.0e+6]
      poisson_ratio: [0.22, 0.28]
      critical_strain: [0.0051, 0.0051]
      density: [2355.0, 2480.0]
    paper:
      number: 4
      particles: 4394
      time_step: 5.13344e-9
      computational_time: 698.0
      E_b: [15.19e+9, 15.21e+9]
      c_b: [57.9e+6, 58.1e+6]
      youngs_modulus: [27.05e+9, 27.28e+9]
      ucs: [118.78e+6, 123.86e+6]
      poisson_ratio: [0.17, 0.19]
      critical_strain: [0.0044, 0.0050]

study:
  training_runs: 10
  designs:   # relative half-widths of the draws (failcast.study)
    paper: {spread: from_paper}                # each rock's ranges in its paper section
    generalise: {spread: {E_b: 0.01, c_b: 0.02}}
  seed: 2024

calibration:
  enabled: true
  max_runs: 8
  relative_tolerance: 0.02   # E and UCS within 2 % of the middle of the lab range
  poisson_tolerance: 0.01
  poisson: closest   # a target beyond the stiffness ratio's bound is reported, not failed

sample:
  seed: 1
  gap_tolerance: 0.05
  # GenGeo, the paper's packer, at settings whose counts come within a few per cent
  # of the paper's; the project's own packer makes 12-17 % fewer, larger grains
  # (docs/packing.md; `failcast-bench packing`)
  packer: gengeo
  gengeo: {insert_fails: 10000, max_iterations: 1000, tolerance_mm: 1.0e-6, old_seeding: true}

loading:
  platen_speed: 0.1
  ramp_steps: 2000
  dt_fraction: 0.7   # 1.0 is faster but not robustly within the 2 % tolerance (docs/tradeoff.md)
  dt_safety: 1.0     # runs stayed stable to 1.4x the critical estimate, broke down at 2x
  checkpoint_every: 1000
  skin_fraction: 0.5 # neighbor skin / r_min
  contact_delay: 1   # steps from a break to its pair's contact: the next one, as in ESyS-Particle
  stop_fraction: 0.6
  # the physics is ESyS-Particle's by the schema's defaults (platen_spring radius,
  # platen_friction 0, lever_arm esys, breaking_step loaded, bond_damping 0,
  # restitution 1, viscosity 0); docs/esys-validation.md measures each switch

learning:
  test_fraction: 0.2
  folds: 5
  # one search per feature set and target, under folds grouped by run; each parameter
  # keeps a plain and a regularised value (docs/learning.md, `failcast-bench grid`)
  grid: {n_estimators: [100, 300], max_depth: [null, 10], min_samples_leaf: [1, 4]}
  seed: 0
  shap_samples: 1000
  repeats: 10             # seeded 80/20 splits: mean ± std of the test-set scores
  failure: stress_below_80  # the rule of results/paper/tables/failure_definitions.md picks it (docs/learning.md)
  rows: until_failure     # the paper predicts until failure
  coverage: 0.9           # nominal coverage of the prediction intervals

# `snakemake --cores 2 tradeoff`: run time against error (not part of the study)
tradeoff:
  rock: rock1
  tolerance: 0.02
  # E and UCS against this run; features against its knobs at the point's platen speed
  reference: {dt_fraction: 0.2, platen_speed: 0.05, checkpoint_every: 1000}
  # values besides the study's own (the "study" point stands for those)
  knobs:
    dt_fraction: [0.35, 0.5, 1.0]
    platen_speed: [0.05, 0.2]
    skin_fraction: [0.2, 1.0]
    contact_delay: [10, 50]
    checkpoint_every: [500, 2000]
    radius_scale: [0.8, 1.25]
    sort_every: [0, 100]  # round-off twins of the study's settings: the features' noise floor
  seeds: [1, 2, 3]   # packings; each point's error is its mean over them
  runs_per_rock: [2, 4, 6, 8, 10]
  checkpoint_strides: [1, 2, 4]

# `snakemake --cores 2 size_effect`: rock 1 at 1x, 1.5x, 2x and 3.75x its linear size
# (not part of the study); section `size_effect` keeps the schema's defaults here.

# `snakemake --cores 2 esys_validation`: samples in failcast's LIGGGHTS (the study's own
# settings) and in ESyS-Particle side by side, and `esys_switches`, the switches from
# the former study's physics to ESyS-Particle's one at a time (not part of the study;
# installs ESyS with apt-get). Their settings, section `validation`, keep the schema's
# defaults here.
