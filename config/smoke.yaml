# Smoke profile: the whole DAG on tiny samples in a few minutes (CI).
# Merged over config/config.yaml by `--configfile config/smoke.yaml` (profiles/smoke);
# its keys are merged over the default config key by key, as Snakemake merges config files.
sample:
  seed: 1
  gap_tolerance: 0.05
  packer: failcast   # tiny samples: the project's packer, in-process and under a second
  geometry_override: {radius: 1.5e-3, height: 6.0e-3, r_min: 0.3e-3, r_max: 0.6e-3}
study:
  training_runs: 4
  designs:   # relative half-widths of the draws (failcast.study)
    paper: {spread: from_paper}                # each rock's ranges in its paper section
    generalise: {spread: {E_b: 0.01, c_b: 0.02}}
  seed: 2024
calibration:
  enabled: true
  max_runs: 4
  relative_tolerance: 0.5   # tiny samples: exercise the stage, not its precision
  poisson_tolerance: 0.5
  poisson: closest

loading:
  checkpoint_every: 200   # tiny samples fail within a few thousand steps

learning:
  test_fraction: 0.2
  folds: 3
  grid: {n_estimators: [20], max_depth: [null, 8], min_samples_leaf: [1]}
  seed: 0
  shap_samples: 200
  repeats: 3   # the study's 10 give the spread; 3 exercise it

# `snakemake --profile profiles/smoke tradeoff`: one value per knob on two
# packings, to exercise the target; far too small to recommend anything
tradeoff:
  rock: rock1
  tolerance: 0.02
  reference: {dt_fraction: 0.2, platen_speed: 0.05, checkpoint_every: 200}
  knobs:
    dt_fraction: [0.5]
    platen_speed: [0.2]
    skin_fraction: [1.0]
    contact_delay: [10]
    checkpoint_every: [100]
    radius_scale: [0.8]
    sort_every: [0]
  seeds: [1, 2]
  runs_per_rock: [2, 4]
  checkpoint_strides: [1, 2]

# `snakemake --profile profiles/smoke size_effect`: two sizes, two packings of the smaller
size_effect:
  rock: rock1
  sizes: [{scale: 1.0, seeds: 2}, {scale: 1.5, seeds: 1}]
  ranks: 2

# a tiny run's few dozen events: shorter sliding windows than the study's 100
events: {radius: 2.0, window: 1.0, sliding_events: 30, min_events: 10}
