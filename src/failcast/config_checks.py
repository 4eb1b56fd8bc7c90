"""Cross-checks of a schema-valid config: what no single key's schema can say.

Each check returns messages that name the key's path and its value, so a
config that would fail minutes into the workflow (inside LIGGGHTS, at
packing, at training) is refused before any job starts:

- a key the schema types as an integer holds an integer, not ``4.0``;
- with calibration on, every rock gives the laboratory ranges it is
  calibrated to;
- every design's spread can be had (``from_paper`` needs the rock's paper ranges);
- every micro-parameter a run draws or changes stays inside its valid range;
- no two rocks claim the same ``paper.number``;
- the grouped protocol has at least as many training runs as folds;
- no time step fraction exceeds the engine's ``dt_safety`` guard, nor the
  largest at which runs stayed stable, whatever the guard;
- a run capped at ``max_steps`` gets its checkpoints and its platens' ramp;
- the largest particle fits the cylinder;
- no sample is estimated above ``sample.max_particles`` (``failcast.sample_size``);
- the tradeoff sweep's rock, reference keys and knobs exist;
- the ESyS validation's rock exists (with laboratory ranges when it is calibrated);
- a b-value's events fit its sliding window.
"""

from __future__ import annotations

import dataclasses
import math

from failcast import study
from failcast.calibration_steps import KNOBS
from failcast.parameters import STABLE_DT_FRACTION, Loading
from failcast.sample_size import cost_text, estimated_particles, estimated_rock_steps
from failcast.schema import schema
from failcast.validation import size_effect, tradeoff

# checkpoints a run capped at max_steps must have room for: E is fitted to those
# between 10 % and 50 % of the peak, and the failure needs the fall after it
MIN_CHECKPOINTS = 10


def cross_check(config: dict) -> str | None:
    """Every problem of a validated, default-filled ``config``, one per line; None if none."""
    # the other checks count runs and scale values: integers first
    problems = integers_are_integers(config)
    if not problems:
        problems = [message for check in CHECKS for message in check(config)]
    return "\n".join(problems) if problems else None


# ---- integers


def _resolved(node: dict) -> dict:
    """A schema node with its ``$ref`` (``#/definitions/NAME``) followed."""
    while "$ref" in node:
        node = {
            **schema()["definitions"][node["$ref"].rsplit("/", 1)[1]],
            **{k: v for k, v in node.items() if k != "$ref"},
        }
    return node


def _integer_values(node: dict, value, path: str):
    """(path, value) of every value in ``value`` that ``node`` types as an integer."""
    node = _resolved(node)
    types = node.get("type", [])
    types = [types] if isinstance(types, str) else types
    if "integer" in types and "number" not in types:
        yield path, value
    if isinstance(value, dict):
        extra = node.get("additionalProperties")
        for key, item in value.items():
            child = node.get("properties", {}).get(key, extra if isinstance(extra, dict) else None)
            if child is not None:
                yield from _integer_values(child, item, f"{path}.{key}" if path else key)
    elif isinstance(value, list) and isinstance(node.get("items"), dict):
        for index, item in enumerate(value):
            yield from _integer_values(node["items"], item, f"{path}[{index}]")


def integers_are_integers(config: dict) -> list[str]:
    # JSON Schema counts 4.0 as an integer; range(), LIGGGHTS' run counts and
    # scikit-learn do not
    return [
        f"{path}: {value!r} must be written as an integer ({int(value)})"
        for path, value in _integer_values(schema(), config, "")
        if isinstance(value, float)
    ]


# ---- rocks


def missing_laboratory_ranges(rock: dict) -> list[str]:
    """The laboratory ranges a calibration of ``rock`` aims at and its config lacks."""
    return [name for name in KNOBS if name not in rock["laboratory"]]


def laboratory_ranges_for_calibration(config: dict) -> list[str]:
    if not config["calibration"]["enabled"]:
        return []
    return [
        f"rocks.{rock_id}.laboratory.{name}: missing, and calibration.enabled is true "
        f"(the calibration aims at the middle of it); give the range or set "
        f"calibration.enabled: false"
        for rock_id, rock in config["rocks"].items()
        for name in missing_laboratory_ranges(rock)
    ]


def _outside(name: str, value: float) -> str | None:
    """How ``value`` breaks micro-parameter ``name``'s range in the schema, if it does."""
    bounds = schema()["definitions"]["micro"]["properties"][name]
    if "minimum" in bounds and value < bounds["minimum"]:
        return f"below its minimum {bounds['minimum']}"
    if "exclusiveMinimum" in bounds and value <= bounds["exclusiveMinimum"]:
        return f"not above {bounds['exclusiveMinimum']}"
    if "maximum" in bounds and value > bounds["maximum"]:
        return f"above its maximum {bounds['maximum']}"
    if "exclusiveMaximum" in bounds and value >= bounds["exclusiveMaximum"]:
        return f"not below {bounds['exclusiveMaximum']}"
    return None


def design_spreads_are_known(config: dict) -> list[str]:
    problems = []
    for design in study.DESIGNS:
        for rock_id, rock in config["rocks"].items():
            try:
                study.design_spread(config, design, rock)
            except ValueError as error:
                problems.append(f"study.designs.{design}.spread for rocks.{rock_id}: {error}")
    return problems


def changed_micro_parameters_stay_valid(config: dict) -> list[str]:
    # checked on the config's micro-parameters: a calibrated value is known
    # only once the calibration has run
    problems = []
    for rock_id, rock in config["rocks"].items():
        micro = rock["micro"]
        changed = [
            (f"rocks.{rock_id}.significant_change.{name}", factor, name, micro[name] * factor)
            for name, factor in rock["significant_change"].items()
        ]
        for design in study.DESIGNS:
            try:
                spread = study.design_spread(config, design, rock)
            except ValueError:
                continue  # design_spreads_are_known names it
            changed += [
                (
                    f"study.designs.{design}.spread.{name}",
                    width,
                    name,
                    micro[name] * (1 + sign * width),
                )
                for name, width in spread.items()
                for sign in (-1, 1)
            ]
        for key, setting, name, value in changed:
            broken = _outside(name, value)
            if broken:
                problems.append(
                    f"{key}: {setting!r} takes rocks.{rock_id}.micro.{name} "
                    f"{micro[name]!r} to {value:.6g}, {broken}"
                )
    return problems


def paper_numbers_are_unique(config: dict) -> list[str]:
    # the paper's test names (test<number>1, test<number>2) must name one rock's runs
    first = {}
    problems = []
    for rock_id, rock in config["rocks"].items():
        number = rock.get("paper", {}).get("number")
        if number is None:
            continue
        if number in first:
            problems.append(
                f"rocks.{rock_id}.paper.number: {number!r} is also "
                f"rocks.{first[number]}.paper.number"
            )
        first.setdefault(number, rock_id)
    return problems


def geometry_key(config: dict, rock_id: str, name: str | None = None) -> str:
    """Where a rock's geometry (or its key ``name``) is set: ``sample.geometry_override``
    when that gives it, which ``validate`` has merged into every rock, else the rock."""
    override = config["sample"].get("geometry_override") or {}
    if name is None:
        return "sample.geometry_override" if override else f"rocks.{rock_id}.geometry"
    if name in override:
        return f"sample.geometry_override.{name}"
    return f"rocks.{rock_id}.geometry.{name}"


def particles_fit_the_cylinder(config: dict) -> list[str]:
    problems = []
    scales = config["tradeoff"]["knobs"].get(tradeoff.RESOLUTION, [])
    for rock_id, rock in config["rocks"].items():
        geometry = rock["geometry"]
        r_max_key = geometry_key(config, rock_id, "r_max")
        biggest = [(r_max_key, geometry["r_max"])]
        if rock_id == config["tradeoff"]["rock"]:
            biggest += [
                (
                    f"tradeoff.knobs.{tradeoff.RESOLUTION} {scale!r} x {r_max_key}",
                    geometry["r_max"] * scale,
                )
                for scale in scales
            ]
        for key, r_max in biggest:
            if r_max > geometry["radius"] or 2 * r_max > geometry["height"]:
                problems.append(
                    f"{key}: {r_max!r} does not fit the cylinder (radius "
                    f"{geometry['radius']!r}, height {geometry['height']!r})"
                )
    return list(dict.fromkeys(problems))  # an override's problem once, not once per rock


def planned_samples(config: dict) -> list[tuple[str, str, dict]]:
    """(what sets it, rock, geometry) of every sample the config's targets pack: the
    rocks', the size effect's scaled cylinders and the tradeoff's scaled grains."""
    samples = [
        (geometry_key(config, rock_id), rock_id, rock["geometry"])
        for rock_id, rock in config["rocks"].items()
    ]
    sized, swept = config["size_effect"]["rock"], config["tradeoff"]["rock"]
    if sized in config["rocks"]:
        geometry = config["rocks"][sized]["geometry"]
        samples += [
            (
                f"size_effect.sizes scale {size['scale']!r} x {geometry_key(config, sized)}",
                sized,
                size_effect.scaled_geometry(geometry, size["scale"]),
            )
            for size in config["size_effect"]["sizes"]
        ]
    if swept in config["rocks"]:
        geometry = config["rocks"][swept]["geometry"]
        samples += [
            (
                f"tradeoff.knobs.{tradeoff.RESOLUTION} {scale!r} x {geometry_key(config, swept)}",
                swept,
                {
                    **geometry,
                    "r_min": geometry["r_min"] * scale,
                    "r_max": geometry["r_max"] * scale,
                },
            )
            for scale in config["tradeoff"]["knobs"].get(tradeoff.RESOLUTION, [])
        ]
    return samples


def samples_stay_below_the_particle_limit(config: dict) -> list[str]:
    limit = config["sample"]["max_particles"]
    problems = []
    for key, rock_id, geometry in planned_samples(config):
        particles = estimated_particles(geometry)
        if particles <= limit:
            continue
        steps = estimated_rock_steps(config["rocks"][rock_id], geometry, config["loading"])
        problems.append(
            f"{key}: an estimated {particles:,} particles ({cost_text(particles, steps)}) "
            f"are more than sample.max_particles {limit!r}: enlarge the grains or shrink "
            "the cylinder, or raise sample.max_particles to run it"
        )
    return list(dict.fromkeys(problems))


# ---- loading and learning


def time_steps_pass_the_guard(config: dict) -> list[str]:
    loading, sweep = config["loading"], config["tradeoff"]
    runs = [
        ("loading.dt_fraction", loading["dt_fraction"], "loading.dt_safety", loading["dt_safety"])
    ]
    reference = sweep["reference"]
    if "dt_fraction" in reference or "dt_safety" in reference:
        runs.append(
            (
                "tradeoff.reference.dt_fraction",
                reference.get("dt_fraction", loading["dt_fraction"]),
                "tradeoff.reference.dt_safety" if "dt_safety" in reference else "loading.dt_safety",
                reference.get("dt_safety", loading["dt_safety"]),
            )
        )
    runs += [
        ("tradeoff.knobs.dt_fraction", value, "loading.dt_safety", loading["dt_safety"])
        for value in sweep["knobs"].get("dt_fraction", [])
    ]
    return [
        f"{key}: {fraction!r} is above {guard_key} {guard!r}: the engine refuses a time "
        "step above that fraction of its critical step"
        for key, fraction, guard_key, guard in runs
        if fraction > guard
    ] + [
        f"{key}: {fraction!r} is above {STABLE_DT_FRACTION}, the largest fraction of the "
        "critical time step at which runs stayed stable (docs/performance.md#stability): "
        "a larger step blows the sample apart, whatever dt_safety allows"
        for key, fraction, _, _ in runs
        if fraction > STABLE_DT_FRACTION
    ]


def checkpoints_fit_the_step_cap(config: dict) -> list[str]:
    loading, sweep = config["loading"], config["tradeoff"]
    reference = {**loading, **sweep["reference"]}
    reference_key = {k: f"tradeoff.reference.{k}" for k in sweep["reference"]}
    # (the key each setting comes from, the settings) of every loading a run gets
    runs = [({}, loading), (reference_key, reference)]
    runs += [
        (
            {"checkpoint_every": "tradeoff.knobs.checkpoint_every"},
            {**loading, "checkpoint_every": every},
        )
        for every in sweep["knobs"].get("checkpoint_every", [])
    ]
    problems = []
    for keys, settings in runs:
        every, cap, ramp = (settings[k] for k in ("checkpoint_every", "max_steps", "ramp_steps"))
        every_key, cap_key, ramp_key = (
            keys.get(k, f"loading.{k}") for k in ("checkpoint_every", "max_steps", "ramp_steps")
        )
        if every > cap:
            problems.append(
                f"{every_key}: {every!r} is more than {cap_key} {cap!r}: the run would go on "
                f"to its first checkpoint at step {every}, past its cap"
            )
        elif MIN_CHECKPOINTS * every > cap:
            problems.append(
                f"{every_key}: {every!r} leaves room for fewer than {MIN_CHECKPOINTS} "
                f"checkpoints within {cap_key} {cap!r}: too few to fit E and see the failure"
            )
        if ramp >= cap:
            problems.append(
                f"{ramp_key}: {ramp!r} is not below {cap_key} {cap!r}: the platens would "
                "not reach their speed before the run is cut off"
            )
    return list(dict.fromkeys(problems))


def folds_fit_the_runs(config: dict) -> list[str]:
    learning = config["learning"]
    runs = config["study"]["training_runs"] * len(config["rocks"])
    # the grouped protocol holds out whole runs (GroupShuffleSplit rounds the
    # held-out share up) and folds the rest by run
    kept = runs - math.ceil(learning["test_fraction"] * runs)
    if learning["folds"] <= kept:
        return []
    return [
        f"learning.folds: {learning['folds']!r} is more than the {kept} training runs the "
        f"grouped protocol folds ({runs} training runs, less learning.test_fraction "
        f"{learning['test_fraction']!r} held out)"
    ]


def _unknown_rock(section: str, config: dict) -> list[str]:
    """The message for a section's ``rock`` that names no rock of the config, if it does not."""
    rock = config[section]["rock"]
    if rock in config["rocks"]:
        return []
    return [
        f"{section}.rock: {rock!r} is no rock of the config; known: {', '.join(config['rocks'])}"
    ]


def tradeoff_names_are_known(config: dict) -> list[str]:
    sweep = config["tradeoff"]
    problems = _unknown_rock("tradeoff", config)
    loading_keys = [
        f.name
        for f in dataclasses.fields(Loading)
        if f.name not in ("particle_dumps", "break_catalogue")
    ]
    problems += [
        f"tradeoff.reference.{key}: unknown loading key; known: {', '.join(loading_keys)}"
        for key in sweep["reference"]
        if key not in loading_keys
    ]
    knobs = (*tradeoff.LOADING_KNOBS, tradeoff.RESOLUTION)
    problems += [
        f"tradeoff.knobs.{knob}: unknown knob; known: {', '.join(knobs)}"
        for knob in sweep["knobs"]
        if knob not in knobs
    ]
    return problems


def validation_rock_is_known(config: dict) -> list[str]:
    validation = config["validation"]
    unknown = _unknown_rock("validation", config)
    if unknown:
        return unknown
    rock = config["rocks"][validation["rock"]]
    if validation["paper_micro"]:
        return []
    return [
        f"validation.paper_micro: false (calibrated micro-parameters) needs "
        f"rocks.{validation['rock']}.laboratory.{name}, which the calibration aims at"
        for name in missing_laboratory_ranges(rock)
    ]


def size_effect_sizes_are_distinct(config: dict) -> list[str]:
    """Two sizes of one scale would write the same runs."""
    scales = [size_effect.scale_label(size["scale"]) for size in config["size_effect"]["sizes"]]
    repeated = sorted({scale for scale in scales if scales.count(scale) > 1})
    problems = _unknown_rock("size_effect", config)
    if repeated:
        problems.append(f"size_effect.sizes: scale(s) {', '.join(repeated)} given more than once")
    return problems


def b_value_events_fit_the_window(config: dict) -> list[str]:
    events = config["events"]
    if events["min_events"] <= events["sliding_events"]:
        return []
    return [
        f"events.min_events: {events['min_events']!r} is more than the "
        f"events.sliding_events ({events['sliding_events']!r}) a b-value is taken over"
    ]


CHECKS = [
    laboratory_ranges_for_calibration,
    design_spreads_are_known,
    changed_micro_parameters_stay_valid,
    paper_numbers_are_unique,
    particles_fit_the_cylinder,
    samples_stay_below_the_particle_limit,
    time_steps_pass_the_guard,
    checkpoints_fit_the_step_cap,
    folds_fit_the_runs,
    tradeoff_names_are_known,
    validation_rock_is_known,
    size_effect_sizes_are_distinct,
    b_value_events_fit_the_window,
]
