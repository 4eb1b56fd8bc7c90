$schema: "https://json-schema.org/draft/2020-12/schema"
title: failcast experiment configuration
description: The study's rocks, how samples are built and loaded. SI units throughout.
type: object
additionalProperties: false
required: [rocks]

definitions:
  range:
    description: A closed interval [low, high].
    type: array
    items: {type: number}
    minItems: 2
    maxItems: 2
  spread:
    description: "relative half-width of the uniform draw of each varied micro-parameter, or from_paper: each rock's E_b and c_b ranges as its paper section reports them"
    oneOf:
      - {const: from_paper}
      - type: object
        additionalProperties: false
        properties:
          E_b: {type: number, minimum: 0, maximum: 0.5}
          nu_b: {type: number, minimum: 0, maximum: 0.5}
          c_b: {type: number, minimum: 0, maximum: 0.5}
          tan_phi_b: {type: number, minimum: 0, maximum: 0.5}
  geometry:
    type: object
    additionalProperties: false
    required: [radius, height, r_min, r_max, density]
    properties:
      radius: {type: number, exclusiveMinimum: 0, description: "cylinder radius (m)"}
      height: {type: number, exclusiveMinimum: 0, description: "cylinder height (m)"}
      r_min: {type: number, exclusiveMinimum: 0, description: "smallest particle radius (m)"}
      r_max: {type: number, exclusiveMinimum: 0, description: "largest particle radius (m)"}
      density: {type: number, exclusiveMinimum: 0, description: "particle density (kg/m^3)"}
  micro:
    type: object
    additionalProperties: false
    required: [E_b, nu_b, c_b, tan_phi_b]
    properties:
      E_b: {type: number, exclusiveMinimum: 0, description: "bond Young's modulus (Pa)"}
      nu_b: {type: number, minimum: 0, exclusiveMaximum: 0.5, description: "bond Poisson's ratio (also the contact model's)"}
      c_b: {type: number, exclusiveMinimum: 0, description: "bond cohesion (Pa)"}
      tan_phi_b: {type: number, exclusiveMinimum: 0, description: "tangent of the bond's internal friction angle"}
      radius_multiplier: {type: number, exclusiveMinimum: 0, default: 1.0, description: "bond radius / half the bond's initial centre distance (ESyS-Particle's convention)"}
      stiffness_ratio: {type: number, exclusiveMinimum: 0, description: "k_n/k_s = E_b/G_b of the bond; left out, 2(1 + nu_b) (ESyS-Particle's relation). The rock's Poisson's ratio grows with it: calibration's third knob"}
  properties_ranges:
    type: object
    additionalProperties: false
    properties:
      youngs_modulus: {$ref: "#/definitions/range", description: "E (Pa)"}
      ucs: {$ref: "#/definitions/range", description: "unconfined compressive strength (Pa)"}
      poisson_ratio: {$ref: "#/definitions/range"}
      critical_strain: {$ref: "#/definitions/range", description: "axial strain at the peak"}
      density: {$ref: "#/definitions/range", description: "kg/m^3"}
  rock:
    type: object
    additionalProperties: false
    required: [name, geometry, micro, significant_change, laboratory]
    properties:
      name: {type: string, description: "the sandstone's name"}
      geometry: {$ref: "#/definitions/geometry"}
      micro: {$ref: "#/definitions/micro", description: "bond micro-parameters (the paper's, or calibrated)"}
      significant_change:
        description: "verification run <rock>_test2: micro-parameters multiplied by these factors"
        type: object
        minProperties: 1
        additionalProperties: false
        properties:
          E_b: {type: number, exclusiveMinimum: 0}
          nu_b: {type: number, exclusiveMinimum: 0}
          c_b: {type: number, exclusiveMinimum: 0}
          tan_phi_b: {type: number, exclusiveMinimum: 0}
          radius_multiplier: {type: number, exclusiveMinimum: 0}
          stiffness_ratio: {type: number, exclusiveMinimum: 0}
      laboratory: {$ref: "#/definitions/properties_ranges", description: "laboratory macro-properties (paper Tables 1-4)"}
      paper:
        description: "what the paper reports for its numerical rock, for side-by-side tables"
        type: object
        additionalProperties: false
        properties:
          number: {type: integer, minimum: 1, description: "the paper's number of this rock: its verification runs are the paper's test<number>1 and test<number>2"}
          particles: {type: integer}
          time_step: {type: number, description: "the paper's time step converted to seconds"}
          computational_time: {type: number, description: "the paper's wall time per run (s)"}
          E_b: {$ref: "#/definitions/range"}
          c_b: {$ref: "#/definitions/range"}
          youngs_modulus: {$ref: "#/definitions/range"}
          ucs: {$ref: "#/definitions/range"}
          poisson_ratio: {$ref: "#/definitions/range"}
          critical_strain: {$ref: "#/definitions/range"}

properties:
  rocks:
    description: "the numerical sandstones, by identifier"
    type: object
    minProperties: 1
    additionalProperties: {$ref: "#/definitions/rock"}
  study:
    description: "the training and verification runs"
    type: object
    additionalProperties: false
    default: {}
    properties:
      training_runs: {type: integer, minimum: 2, default: 10, description: "training runs per rock"}
      designs:
        description: "how the runs of a rock differ, per study design (see failcast.study): paper, the paper's (one shared packing per rock, the default target), and generalise (a new packing per run, `snakemake generalise`)"
        type: object
        additionalProperties: false
        default: {}
        properties:
          paper:
            type: object
            additionalProperties: false
            default: {}
            properties:
              spread: {$ref: "#/definitions/spread", default: from_paper}
          generalise:
            type: object
            additionalProperties: false
            default: {}
            properties:
              spread: {$ref: "#/definitions/spread", default: {E_b: 0.01, c_b: 0.02}}
      seed: {type: integer, minimum: 0, default: 2024, description: "seed of the parameter draws"}
      shift:
        description: "`snakemake --cores 2 shift`: runs of the generalise design whose micro-parameters are shifted by graded factors, on packings of their own, predicted by forests trained on the design's training runs: how far from its training a model holds"
        type: object
        additionalProperties: false
        default: {}
        properties:
          parameters:
            description: "the micro-parameters shifted, one at a time"
            type: array
            minItems: 1
            items: {enum: [E_b, c_b, nu_b, tan_phi_b, stiffness_ratio]}
            default: [c_b, E_b]
          factors:
            description: "the factors each parameter is multiplied by (1.0: the rock's own value, one run set shared by every parameter)"
            type: array
            minItems: 1
            items: {type: number, exclusiveMinimum: 0}
            default: [0.7, 0.85, 1.0, 1.15, 1.3]
          packings: {type: integer, minimum: 1, default: 3, description: "packings per factor, the same for every factor and parameter of a rock (seeds clear of the design's other runs)"}
  calibration:
    description: "automatic calibration of each rock's E_b, c_b and bond stiffness ratio k_n/k_s to the middle of its laboratory E, UCS and Poisson's ratio"
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled: {type: boolean, default: true, description: "calibrate before the study; otherwise use the config's micro-parameters"}
      max_runs: {type: integer, minimum: 1, default: 8, description: "compressions allowed per rock"}
      relative_tolerance: {type: number, exclusiveMinimum: 0, default: 0.02, description: "E and UCS: allowed relative distance to the target"}
      poisson_tolerance: {type: number, exclusiveMinimum: 0, default: 0.01, description: "Poisson's ratio: allowed absolute distance"}
      poisson: {enum: [required, closest], default: closest, description: "required: fail when nu_b cannot reach the Poisson target; closest: settle at nu_b's bound and record the miss"}
  sample:
    description: "how samples are packed and bonded"
    type: object
    additionalProperties: false
    default: {}
    properties:
      seed: {type: integer, minimum: 0, default: 1, description: "packing seed of a rock's reference sample"}
      gap_tolerance: {type: number, minimum: 0, maximum: 0.5, default: 0.05, description: "bond partners: surface gap <= tolerance x smaller radius; at most half of it, since a bond is a cemented contact, not a bridge over an open pore"}
      max_particles: {type: integer, minimum: 1, default: 150000, description: "the largest sample the config may ask for, by the estimate made before packing (failcast.sample_size): a larger one is refused with its estimated memory and engine time; raise this to confirm it"}
      packer:
        description: "what packs the cylinders: 'failcast' (the project's packer, src/failcast/packing.py; seconds per rock) or 'gengeo' (GenGeo's InsertGenerator3D in a CylinderVol, the paper's packer, from Debian's python3-gengeo, installed on first use; about a minute per rock). Both give one packing per seed. See `failcast-bench packing` for their counts and radii side by side"
        type: string
        enum: [failcast, gengeo]
        default: failcast
      gengeo:
        description: "GenGeo's settings (packer 'gengeo'); the defaults give particle counts within a few per cent of the paper's (docs/packing.md)"
        type: object
        additionalProperties: false
        default: {}
        properties:
          insert_fails: {type: integer, minimum: 1, default: 10000, description: "failed insertions in a row that end the packing (GenGeo's insertFails)"}
          max_iterations: {type: integer, minimum: 1, default: 1000, description: "iterations of the sphere fit's simplex solver (GenGeo's maxIterations)"}
          tolerance_mm: {type: number, exclusiveMinimum: 0, default: 1.0e-6, description: "the sphere fit's precision and the overlap allowed (GenGeo's tolerance), in mm: GenGeo packs in millimetres"}
          old_seeding: {type: boolean, default: true, description: "GenGeo's older lattice seeding (setOldSeeding: seed radii over the whole range, unjittered) rather than the newer (lower half of the range, jittered); GenGeo leaves the switch uninitialised, so it is always set"}
      geometry_override:
        description: "if given, every rock uses this cylinder and radius range (keeping its density): tiny samples for smoke tests"
        type: object
        additionalProperties: false
        required: [radius, height, r_min, r_max]
        properties:
          radius: {type: number, exclusiveMinimum: 0}
          height: {type: number, exclusiveMinimum: 0}
          r_min: {type: number, exclusiveMinimum: 0}
          r_max: {type: number, exclusiveMinimum: 0}
  loading:
    description: "how samples are compressed and recorded"
    type: object
    additionalProperties: false
    default: {}
    properties:
      platen_speed: {type: number, exclusiveMinimum: 0, default: 0.1, description: "speed of each platen (m/s); the paper's 0.2 mm/ms stroke rate"}
      ramp_steps: {type: integer, minimum: 1, default: 2000, description: "steps over which the platen speed ramps up from zero"}
      dt_fraction: {type: number, exclusiveMinimum: 0, default: 0.7, description: "time step / engine's critical time step"}
      dt_safety: {type: number, exclusiveMinimum: 0, default: 1.0, description: "the engine refuses dt above this fraction of critical"}
      checkpoint_every: {type: integer, minimum: 1, default: 1000, description: "steps between checkpoint rows"}
      window_samples: {type: integer, minimum: 1, default: 100, description: "samples per checkpoint interval of the window statistics (the memory features, fix ave/time in the deck); every step when it does not divide checkpoint_every"}
      skin_fraction: {type: number, exclusiveMinimum: 0, default: 0.5, description: "neighbor skin as a fraction of r_min"}
      contact_delay: {type: integer, minimum: 1, default: 1, description: "steps from the first of a burst of bond breaks until the broken pairs join the contact model (1: at the next step, as in ESyS-Particle)"}
      sort_every: {type: integer, minimum: 0, default: 1000, description: "steps between LIGGGHTS' spatial sorts of the atoms in memory (0: never); a cache optimisation from about 10k particles that changes results by round-off only"}
      stop_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.6, description: "stop once the stress falls below this fraction of its peak"}
      min_stop_strain: {type: number, minimum: 0, default: 0.0, description: "... and only once the axial strain exceeds this"}
      max_steps: {type: integer, minimum: 1, default: 400000, description: "hard cap on a run's steps"}
      bond_damping: {type: number, minimum: 0, default: 0.0, description: "dashpots of each bond, a fraction of critical damping of each mode of the pair's relative motion; 0, as ESyS-Particle's BrittleBeam, which has none (the former study used 0.05)"}
      viscosity: {type: number, minimum: 0, default: 0.0, description: "global viscous damping of every particle's translation and rotation (1/s): a force -viscosity x mass x velocity and a torque -viscosity x inertia x spin, ESyS-Particle's LinDampingPrms and RotDampingPrms (BONDGRAN's fix damping/global); 0 leaves it out"}
      friction: {type: number, minimum: 0, default: 0.6, description: "Coulomb friction of unbonded contacts between particles (ESyS-Particle's tutorial: static 0.6)"}
      contact_model: {type: string, enum: [linear, hertz], default: linear, description: "contact of broken and never-bonded pairs: linear, ESyS-Particle's frictional contact (k_n = pi E_b (r_i+r_j)/4, k_t = pi G_b (r_i+r_j)/4), or hertz, Hertz-Mindlin with Young's modulus E_b (about 50 times softer at a rock's overlaps)"}
      platen_stiffness: {type: number, exclusiveMinimum: 0, default: 10.0, description: "platen contact spring of an r_max particle / an r_max bond's normal spring (pi/2 E_b r_max): the modulus K of the platen spring pi r K is platen_stiffness x E_b / 2"}
      platen_spring: {type: string, enum: [radius, uniform], default: radius, description: "radius: each particle meets a platen spring pi r K proportional to its radius, ESyS-Particle's elastic wall (NRotElasticWallPrms); uniform: every particle meets the r_max particle's spring (the former study)"}
      platen_friction: {type: number, minimum: 0, default: 0.0, description: "Coulomb friction of the platens, with a tangential spring of the normal one / 2(1 + nu_b); 0 leaves the tangential part out, ESyS-Particle's frictionless walls (the former study: 0.6); a value above 0 for a laboratory comparison"}
      lever_arm: {type: string, enum: [esys, proportional, radius, midpoint], default: esys, description: "how a bond's slip and torques follow the spins: esys, ESyS-Particle's BrittleBeam (slip from both spins with the arm L/2, torques with r_i L/(r_i+r_j); not symmetric, so not conservative); proportional, both with r_i L/(r_i+r_j) (symmetric, conserves energy; the former study); radius, the own radius; midpoint, L/2"}
      breaking_step: {type: string, enum: [loaded, unloaded], default: loaded, description: "loaded: a bond carries its full load in the step it breaks (ESyS-Particle tests bonds on the forces already applied); unloaded: neither bond nor contact acts in that step (the former study)"}
      restitution: {type: number, exclusiveMinimum: 0, maximum: 1, default: 1.0, description: "coefficient of restitution of unbonded contacts between particles: its dashpots; 1 leaves them out, as ESyS-Particle's frictional contact, a spring with Coulomb friction (the former study used 0.5)"}
      dump_every: {type: integer, minimum: 0, default: 0, description: "steps between particle frames of every run (gzipped LIGGGHTS dump custom files in runs/<run>/dumps/, read by OVITO; failcast-dumps converts them to VTU for ParaView; docs/events.md); 0 writes none"}
      bending_factor: {type: number, exclusiveMinimum: 0, default: 0.5, description: "applied bending moment / (k_b x bending angle); 0.5 is ESyS-Particle's convention, 1.0 the textbook beam"}
  events:
    description: "acoustic-emission events clustered from each run's bond breaks, their magnitudes and b-values (failcast.events, failcast.seismicity; docs/events.md)"
    type: object
    additionalProperties: false
    default: {}
    properties:
      radius: {type: number, exclusiveMinimum: 0, default: 2.0, description: "spatial window, in mean particle diameters of the run's sample: two breaks whose midpoints are this close, and close in time, belong to one event"}
      window: {type: number, exclusiveMinimum: 0, default: 1.0, description: "temporal window, in the times a bar wave (sqrt(E/rho), the run's own Young's modulus) takes to cross the spatial window"}
      sliding_events: {type: integer, minimum: 2, default: 100, description: "events in each sliding window of the b-value and the localisation"}
      min_events: {type: integer, minimum: 2, default: 30, description: "events at or above the window's completeness magnitude that a b-value needs (fewer: none); at most sliding_events"}
  learning:
    description: "the Random Forests, their grid search and SHAP"
    type: object
    additionalProperties: false
    default: {}
    properties:
      test_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.2, description: "hold-out share (the paper's 80/20 split)"}
      folds: {type: integer, minimum: 2, default: 5, description: "K of the K-fold cross validation"}
      grid:
        description: "the grid of the Random Forest's hyper-parameters, searched once per feature set and target under folds grouped by run"
        type: object
        additionalProperties: false
        default: {n_estimators: [100, 300], max_depth: [null, 10], min_samples_leaf: [1, 4]}
        properties:
          n_estimators: {type: array, minItems: 1, items: {type: integer, minimum: 1}}
          max_depth: {type: array, minItems: 1, items: {type: [integer, "null"], minimum: 1}}
          min_samples_leaf: {type: array, minItems: 1, items: {type: integer, minimum: 1}}
      seed: {type: integer, minimum: 0, default: 0, description: "seed of splits and forests"}
      shap_samples: {type: integer, minimum: 1, default: 1000, description: "checkpoints explained by SHAP"}
      repeats: {type: integer, minimum: 2, default: 10, description: "seeded 80/20 splits whose test-set scores give mean and standard deviation"}
      failure: {type: string, enum: [stress_below_90, stress_below_80, peak, largest_drop, most_breaks], default: stress_below_80, description: "what the time of the main crack is (failcast.macro.FAILURE_DEFINITIONS)"}
      rows: {type: string, enum: [until_failure, all], default: until_failure, description: "which checkpoints enter training and test-set scores"}
      coverage: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.9, description: "nominal coverage of the prediction intervals (cross-validation residuals of run-grouped folds, learning.intervals)"}
  tradeoff:
    description: "the run-time-versus-error sweep (`snakemake tradeoff`, results in results/tradeoff/), not part of the study; called `benchmark` before failcast 0.2.0"
    type: object
    additionalProperties: false
    default: {}
    properties:
      rock: {type: string, default: rock1, description: "the rock whose runs are swept"}
      tolerance: {type: number, exclusiveMinimum: 0, default: 0.02, description: "E and UCS error a recommended setting may have"}
      reference:
        description: "the converged reference run: loading knobs at their most accurate values (E, UCS, critical strain and failure time are compared with it; each point's features with these knobs at the point's own platen speed, a run of its own per speed)"
        type: object
        default: {dt_fraction: 0.2, platen_speed: 0.05, checkpoint_every: 1000}
      knobs:
        description: "knob -> values swept one at a time besides the study's own (loading keys, or radius_scale for the particle size)"
        type: object
        default: {dt_fraction: [0.2, 0.5, 1.0]}
        additionalProperties: {type: array, minItems: 1, items: {type: number}}
      seeds: {type: array, minItems: 1, items: {type: integer, minimum: 0}, default: [1, 2, 3], description: "packing seeds every point runs on (failure is chaotic: errors are averaged over packings)"}
      runs_per_rock: {type: array, items: {type: integer, minimum: 1}, default: [2, 4, 6, 8, 10]}
      checkpoint_strides: {type: array, items: {type: integer, minimum: 1}, default: [1, 2, 4]}
  validation:
    description: "`snakemake esys_validation`: samples compressed by failcast's LIGGGHTS at the study's own settings (config section loading, whose defaults are ESyS-Particle's conventions) and by ESyS-Particle 2.3.5 (Debian's, installed by the target), side by side; not part of the study"
    type: object
    additionalProperties: false
    default: {}
    properties:
      rock: {type: string, default: rock1, description: "the rock whose geometry and micro-parameters are used"}
      seed: {type: integer, minimum: 0, default: 1, description: "packing seed of the samples both engines compress"}
      samples:
        description: "the samples, each compressed by both engines: a name and, if given, its own radius range (m) in place of the rock's and its own packer in place of sample.packer. A narrow range (r_max/r_min about 1.2) makes the unequal-radius and platen-scaling terms vanish; GenGeo packs such a range loosely (1106 particles of 0.5-0.6 mm in rock 1's cylinder with 390 touching pairs, so most particles hang on no bond), the project's packer densely (930 particles, 2036 touching pairs). A sample may record its checkpoints more often than loading.checkpoint_every: the narrow one, with 4.4 bonds per particle, peaks at about 4000 steps"
        type: array
        minItems: 1
        default: [{name: rock1}, {name: narrow, r_min: 0.5e-3, r_max: 0.6e-3, packer: failcast, checkpoint_every: 200}]
        items:
          type: object
          additionalProperties: false
          required: [name]
          properties:
            name: {type: string, pattern: "^[A-Za-z0-9_-]+$"}
            r_min: {type: number, exclusiveMinimum: 0}
            r_max: {type: number, exclusiveMinimum: 0}
            packer: {type: string, enum: [failcast, gengeo]}
            checkpoint_every: {type: integer, minimum: 1}
      paper_micro: {type: boolean, default: true, description: "true: the rock's micro-parameters of this config (the paper's); false: its calibrated ones (results/calibration/<rock>.json)"}
      ranks: {type: integer, minimum: 1, default: 1, description: "MPI ranks of the LIGGGHTS runs and worker processes of the ESyS run (ESyS adds a master rank that steers them, so it runs on at least 2)"}
      gap_tolerance: {type: ["number", "null"], minimum: 0, default: 1.0e-5, description: "bond partners' largest surface gap / smaller radius; null: sample.gap_tolerance. The default bonds touching pairs only: ESyS's bond rest length is r_i + r_j, not the initial distance, so a bond across a gap starts in tension there and the strongest break at once. GenGeo's sphere fit leaves touching spheres up to about 5e-6 of the smaller radius apart (its tolerance_mm), so 1e-6 would leave most of them unbonded; the project's packer places them exactly"}
      timeout: {type: number, exclusiveMinimum: 0, default: 14400, description: "time limit of each ESyS run (s)"}
  size_effect:
    description: "`snakemake size_effect`: one rock at several linear sizes (radius and height times the scale, the grains kept) at the study's strain rate, to test the paper's size-independence claim (its reference [18]: 5 mm x 20 mm behaves like 18.75 mm x 75 mm); not part of the study (failcast.validation.size_effect)"
    type: object
    additionalProperties: false
    default: {}
    properties:
      rock: {type: string, default: rock1, description: "the rock whose geometry and (calibrated) micro-parameters are scaled"}
      sizes:
        description: "the linear scales and how many packing seeds (1 to seeds) each runs: a size's seed spread is what a change between sizes is measured against"
        type: array
        minItems: 1
        default: [{scale: 1.0, seeds: 3}, {scale: 1.5, seeds: 3}, {scale: 2.0, seeds: 3}, {scale: 3.75, seeds: 1}]
        items:
          type: object
          additionalProperties: false
          required: [scale, seeds]
          properties:
            scale: {type: number, exclusiveMinimum: 0}
            seeds: {type: integer, minimum: 1}
      ranks: {type: integer, minimum: 1, default: 2, description: "MPI ranks of each run (the rule's threads)"}
