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
- no time step fraction exceeds the engine's ``dt_safety`` guard;
- the largest particle fits the cylinder;
- the benchmark's rock, reference keys and knobs exist;
- the ESyS validation's rock exists (with laboratory ranges when it is calibrated).
"""

from __future__ import annotations

import dataclasses
import math

from failcast import size_effect, study, tradeoff
from failcast.calibration import KNOBS
from failcast.parameters import Loading
from failcast.schema import schema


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
        node = {**schema()["definitions"][node["$ref"].rsplit("/", 1)[1]],
                **{k: v for k, v in node.items() if k != "$ref"}}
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
    return [f"{path}: {value!r} must be written as an integer ({int(value)})"
            for path, value in _integer_values(schema(), config, "")
            if isinstance(value, float)]


# ---- rocks


def missing_laboratory_ranges(rock: dict) -> list[str]:
    """The laboratory ranges a calibration of ``rock`` aims at and its config lacks."""
    return [name for name in KNOBS if name not in rock["laboratory"]]


def laboratory_ranges_for_calibration(config: dict) -> list[str]:
    if not config["calibration"]["enabled"]:
        return []
    return [f"rocks.{rock_id}.laboratory.{name}: missing, and calibration.enabled is true "
            f"(the calibration aims at the middle of it); give the range or set "
            f"calibration.enabled: false"
            for rock_id, rock in config["rocks"].items()
            for name in missing_laboratory_ranges(rock)]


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
        changed = [(f"rocks.{rock_id}.significant_change.{name}", factor, name, micro[name] * factor)
                   for name, factor in rock["significant_change"].items()]
        for design in study.DESIGNS:
            try:
                spread = study.design_spread(config, design, rock)
            except ValueError:
                continue  # design_spreads_are_known names it
            changed += [(f"study.designs.{design}.spread.{name}", width, name,
                         micro[name] * (1 + sign * width))
                        for name, width in spread.items() for sign in (-1, 1)]
        for key, setting, name, value in changed:
            broken = _outside(name, value)
            if broken:
                problems.append(f"{key}: {setting!r} takes rocks.{rock_id}.micro.{name} "
                                f"{micro[name]!r} to {value:.6g}, {broken}")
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
            problems.append(f"rocks.{rock_id}.paper.number: {number!r} is also "
                            f"rocks.{first[number]}.paper.number")
        first.setdefault(number, rock_id)
    return problems


def particles_fit_the_cylinder(config: dict) -> list[str]:
    problems = []
    scales = config["benchmark"]["knobs"].get(tradeoff.RESOLUTION, [])
    for rock_id, rock in config["rocks"].items():
        geometry = rock["geometry"]
        biggest = [(f"rocks.{rock_id}.geometry.r_max", geometry["r_max"])]
        if rock_id == config["benchmark"]["rock"]:
            biggest += [(f"benchmark.knobs.{tradeoff.RESOLUTION} {scale!r} x rocks.{rock_id}."
                         "geometry.r_max", geometry["r_max"] * scale) for scale in scales]
        for key, r_max in biggest:
            if r_max > geometry["radius"] or 2 * r_max > geometry["height"]:
                problems.append(f"{key}: {r_max!r} does not fit the cylinder (radius "
                                f"{geometry['radius']!r}, height {geometry['height']!r})")
    return problems


# ---- loading and learning


def time_steps_pass_the_guard(config: dict) -> list[str]:
    loading, benchmark = config["loading"], config["benchmark"]
    runs = [("loading.dt_fraction", loading["dt_fraction"], "loading.dt_safety",
             loading["dt_safety"])]
    reference = benchmark["reference"]
    if "dt_fraction" in reference or "dt_safety" in reference:
        runs.append(("benchmark.reference.dt_fraction",
                     reference.get("dt_fraction", loading["dt_fraction"]),
                     "benchmark.reference.dt_safety" if "dt_safety" in reference
                     else "loading.dt_safety", reference.get("dt_safety", loading["dt_safety"])))
    runs += [("benchmark.knobs.dt_fraction", value, "loading.dt_safety", loading["dt_safety"])
             for value in benchmark["knobs"].get("dt_fraction", [])]
    return [f"{key}: {fraction!r} is above {guard_key} {guard!r}: the engine refuses a time "
            "step above that fraction of its critical step"
            for key, fraction, guard_key, guard in runs if fraction > guard]


def folds_fit_the_runs(config: dict) -> list[str]:
    learning = config["learning"]
    runs = config["study"]["training_runs"] * len(config["rocks"])
    # the grouped protocol holds out whole runs (GroupShuffleSplit rounds the
    # held-out share up) and folds the rest by run
    kept = runs - math.ceil(learning["test_fraction"] * runs)
    if learning["folds"] <= kept:
        return []
    return [f"learning.folds: {learning['folds']!r} is more than the {kept} training runs the "
            f"grouped protocol folds ({runs} training runs, less learning.test_fraction "
            f"{learning['test_fraction']!r} held out)"]


def _unknown_rock(section: str, config: dict) -> list[str]:
    """The message for a section's ``rock`` that names no rock of the config, if it does not."""
    rock = config[section]["rock"]
    if rock in config["rocks"]:
        return []
    return [f"{section}.rock: {rock!r} is no rock of the config; known: {', '.join(config['rocks'])}"]


def benchmark_names_are_known(config: dict) -> list[str]:
    benchmark = config["benchmark"]
    problems = _unknown_rock("benchmark", config)
    loading_keys = [f.name for f in dataclasses.fields(Loading) if f.name != "particle_dumps"]
    problems += [f"benchmark.reference.{key}: unknown loading key; known: {', '.join(loading_keys)}"
                 for key in benchmark["reference"] if key not in loading_keys]
    knobs = (*tradeoff.LOADING_KNOBS, tradeoff.RESOLUTION)
    problems += [f"benchmark.knobs.{knob}: unknown knob; known: {', '.join(knobs)}"
                 for knob in benchmark["knobs"] if knob not in knobs]
    return problems


def validation_rock_is_known(config: dict) -> list[str]:
    validation = config["validation"]
    unknown = _unknown_rock("validation", config)
    if unknown:
        return unknown
    rock = config["rocks"][validation["rock"]]
    if validation["paper_micro"]:
        return []
    return [f"validation.paper_micro: false (calibrated micro-parameters) needs "
            f"rocks.{validation['rock']}.laboratory.{name}, which the calibration aims at"
            for name in missing_laboratory_ranges(rock)]


def size_effect_sizes_are_distinct(config: dict) -> list[str]:
    """Two sizes of one scale would write the same runs."""
    scales = [size_effect.scale_label(size["scale"]) for size in config["size_effect"]["sizes"]]
    repeated = sorted({scale for scale in scales if scales.count(scale) > 1})
    problems = _unknown_rock("size_effect", config)
    if repeated:
        problems.append(f"size_effect.sizes: scale(s) {', '.join(repeated)} given more than once")
    return problems


CHECKS = [laboratory_ranges_for_calibration, design_spreads_are_known,
          changed_micro_parameters_stay_valid, paper_numbers_are_unique, particles_fit_the_cylinder,
          time_steps_pass_the_guard, folds_fit_the_runs, benchmark_names_are_known,
          validation_rock_is_known, size_effect_sizes_are_distinct]
