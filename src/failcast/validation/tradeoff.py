"""Run time against error: sweeps of the settings that trade speed for accuracy.

Every sweep point changes one knob of the study's loading (or the particle
size) and is compared with a reference run whose knobs all sit at their most
accurate values, made in the same invocation on the same sample.  Errors are
relative differences of E, UCS, critical strain and failure time against that
reference, and a feature error: the RMS difference of each feature's curve
against strain (interpolated onto the reference's strains) over the reference
curve's spread, averaged over the seven features.

The reference loads at half the study's platen speed: the slower loading is
the nearer to quasi-static, so it is the reference of E, UCS and critical
strain, and the failure time is compared at its platen speed (times the speed
it is a strain).  The features are not comparable across speeds: the velocity
features scale with the platen speed, so against a half-speed reference even
the study's own settings err by most of a spread, which is the loading rate
and says nothing of the numerics.  So a point's
feature error is measured against a reference at its own platen speed: the
same converged knobs, the point's speed (the study's, or the swept one for the
platen-speed points).  The rate's own effect is reported beside it
(``rate_feature_error``): the feature error of that same-rate reference
against the half-speed one, on the same packing.  Each same-rate reference is
also a row of its own (knob ``same_rate_reference``, value its platen speed):
its errors against the half-speed reference are the loading rate's alone.

Failure is chaotic: a change as small as the rounding of one formula moves a
sample's peak by a percent or two.  So every point runs on several packings
(seeds), each against its own references, and a point's error is the mean of
the signed errors (the knob's systematic effect); the worst single packing is
reported beside it.  The recommended setting of each numerical knob (time
step, skin, contact delay, sort interval) is its fastest value that passes
two tests:

- its systematic E and UCS errors lie within the tolerance;
- its features (the models' inputs) stay as close to the same-rate reference
  as round-off alone leaves the study's settings, within ``FEATURE_SLACK``.
  The velocity features are as chaotic as the peak: the mean velocities of a
  run and of its round-off twin differ by about one spread of their curves.
  The twins are the values of ``ROUND_OFF_KNOB``, the interval at which
  LIGGGHTS sorts the atoms in memory, which reorders the sums and nothing
  else; the floor is the largest feature error among them and the study's
  own settings.

The study's own value is kept unless a passing value is faster than it on
every packing, by more than ``TIMING_NOISE``.  Wall times scatter: two runs of
the same work, each sharing the 2-core machine with another run, differ by up
to a fifth, so a few percent in the mean says nothing; a real speed-up shows
on each packing, compared pairwise (``gain_worst``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from statistics import fmean

import numpy as np
import pandas as pd

from failcast.parameters import Loading, Sample
from failcast.quantities import FEATURES

LOADING_KNOBS = (
    "dt_fraction",
    "platen_speed",
    "skin_fraction",
    "checkpoint_every",
    "contact_delay",
    "sort_every",
)
INTEGER_KNOBS = ("checkpoint_every", "contact_delay", "sort_every")
# its values change only the order of the atoms in memory: runs at them are the
# study's settings up to round-off
ROUND_OFF_KNOB = "sort_every"
RESOLUTION = "radius_scale"  # multiplies r_min and r_max: coarser or finer samples
PROPERTIES = ("youngs_modulus", "ucs", "critical_strain", "failure_time")


# sweep points besides the knob values: the converged reference run and the
# study's own settings (which stands for the study's value of every knob)
REFERENCE, STUDY = "reference", "study"
# the reference's knobs at another platen speed (``same_rate_reference__0.1``):
# what the features of the points at that speed are compared with
SAME_RATE_REFERENCE = "same_rate_reference"


def point_name(knob: str, value) -> str:
    """The name (a path component) of the sweep point setting ``knob`` to ``value``."""
    return f"{knob}__{value}"


def parse_point(name: str) -> tuple[str, float]:
    """The knob and value a sweep point's name stands for."""
    knob, value = name.split("__")
    return knob, float(value)


def sweep_points(settings: dict, study_platen_speed: float) -> list[str]:
    """Every point of the config's ``tradeoff`` section: the reference, the study,
    a same-rate reference per other platen speed of the sweep, then the knob values.

    Parameters
    ----------
    settings : dict
        The config's ``tradeoff`` section.
    study_platen_speed : float
        The study's platen speed (m/s), ``loading.platen_speed``.
    """
    return (
        [REFERENCE, STUDY]
        + [
            point_name(SAME_RATE_REFERENCE, speed)
            for speed in same_rate_speeds(settings, study_platen_speed)
        ]
        + [
            point_name(knob, value)
            for knob, values in settings["knobs"].items()
            for value in values
        ]
    )


def same_rate_speeds(settings: dict, study_platen_speed: float) -> list[float]:
    """The platen speeds (m/s) the sweep loads at besides the reference's own."""
    reference_speed = settings["reference"].get("platen_speed", study_platen_speed)
    speeds = {float(study_platen_speed), *map(float, settings["knobs"].get("platen_speed", []))}
    return sorted(speeds - {float(reference_speed)})


def point_run_settings(
    point: str, sample: Sample, loading: Loading, reference: dict
) -> tuple[Sample, Loading]:
    """The sample and loading of sweep point ``point``, from the study's;
    ``reference`` holds the reference run's loading changes."""
    if point == REFERENCE:
        return sample, dataclasses.replace(loading, **reference)
    if point == STUDY:
        return sample, loading
    knob, value = parse_point(point)
    if knob == SAME_RATE_REFERENCE:
        return sample, dataclasses.replace(loading, **{**reference, "platen_speed": value})
    return point_settings(sample, loading, knob, value)


def point_settings(
    sample: Sample, loading: Loading, knob: str, value: float
) -> tuple[Sample, Loading]:
    """The sample and loading of one sweep point."""
    if knob == RESOLUTION:
        return dataclasses.replace(
            sample, r_min=sample.r_min * value, r_max=sample.r_max * value
        ), loading
    if knob not in LOADING_KNOBS:
        raise ValueError(f"unknown knob {knob!r}; known: {', '.join((*LOADING_KNOBS, RESOLUTION))}")
    cast = int if knob in INTEGER_KNOBS else float
    return sample, dataclasses.replace(loading, **{knob: cast(value)})


def feature_errors(run: pd.DataFrame, reference: pd.DataFrame) -> dict[str, float]:
    """Per feature, the RMS curve difference against strain over the reference's spread."""
    before_end = run.strain <= reference.strain.max()
    errors = {}
    for feature in FEATURES:
        expected = np.interp(run.strain[before_end], reference.strain, reference[feature])
        spread = reference[feature].std()
        difference = run[feature][before_end].to_numpy() - expected
        errors[feature] = float(np.sqrt(np.mean(difference**2)) / spread) if spread > 0 else 0.0
    return errors


def feature_error(run: pd.DataFrame, reference: pd.DataFrame) -> float:
    """The mean over the features of ``feature_errors``."""
    return float(np.mean(list(feature_errors(run, reference).values())))


def compare(
    point: tuple[dict, pd.DataFrame],
    reference: tuple[dict, pd.DataFrame],
    same_rate_reference: tuple[dict, pd.DataFrame],
    study_wall_time: float,
) -> dict:
    """One sweep point's cost and signed relative errors on one packing.

    Each run is its (summary, checkpoints).  The properties are compared with
    ``reference``, the features with ``same_rate_reference`` (the reference's
    knobs at the point's platen speed; ``reference`` itself at its own), and
    ``rate_feature_error`` is the feature error of the latter against the former.
    ``gain_over_study`` is the speed-up over the study's settings.
    """
    (summary, table), (reference_summary, reference_table) = point, reference
    row = {
        "wall_time": summary["wall_time"],
        "steps": summary["steps"],
        "particles": summary["particles"],
        "speedup": reference_summary["wall_time"] / summary["wall_time"],
        "gain_over_study": study_wall_time / summary["wall_time"],
    }
    for name in PROPERTIES:
        row[f"{name}_error"] = _rate_free(summary, name) / _rate_free(reference_summary, name) - 1
    row["feature_error"] = feature_error(table, same_rate_reference[1])
    row["rate_feature_error"] = feature_error(same_rate_reference[1], reference_table)
    return row


def _rate_free(summary: dict, name: str) -> float:
    """The failure time times the platen speed (a closure), else the property."""
    if name == "failure_time":
        return summary[name] * platen_speed(summary)
    return summary[name]


def platen_speed(summary: dict) -> float:
    """The platen speed (m/s) a run loaded at, from its summary (macro.json)."""
    return summary["loading"]["platen_speed"]


def over_seeds(rows: list[dict]) -> dict:
    """One sweep point over its packings: mean cost, the smallest speed-up over
    the study's settings, the systematic error of each property (magnitude of
    the mean signed error) and the worst packing's."""
    table = pd.DataFrame(rows)
    summary = {"seeds": len(table)}
    for column in (
        "wall_time",
        "steps",
        "particles",
        "speedup",
        "feature_error",
        "rate_feature_error",
    ):
        summary[column] = float(table[column].mean())
    summary["gain_worst"] = float(table["gain_over_study"].min())
    for name in PROPERTIES:
        signed = table[f"{name}_error"]
        summary[f"{name}_error"] = abs(float(signed.mean()))
        summary[f"{name}_worst"] = float(signed.abs().max())
    return summary


@dataclass(frozen=True)
class SweepSummary:
    table: pd.DataFrame  # one row per knob value: cost and errors over the packings
    title: str
    recommendation: dict  # what recommended.json holds
    round_off: (
        pd.DataFrame
    )  # per round-off twin and packing: feature_errors against the study's run


def summarise(
    runs: dict[str, dict[str, tuple[dict, pd.DataFrame]]], settings: dict, study_loading: Loading
) -> SweepSummary:
    """The sweep's table and recommendation.

    Parameters
    ----------
    runs : dict
        Point name -> packing (e.g. ``seed1``) -> (summary, checkpoints) of
        every sweep run (``sweep_points``): the reference, the study's settings
        and the same-rate references included.
    settings : dict
        The config's ``tradeoff`` section.
    study_loading : Loading
        The study's loading.

    Returns
    -------
    SweepSummary
        One row per knob value (wall time in s, errors as fractions), the
        table's title and the recommendation.
    """
    by_point = dict(runs)
    references = by_point.pop(REFERENCE)
    study_runs = by_point.pop(STUDY)
    # packing -> platen speed -> the converged reference at that speed; the
    # same-rate references stay rows of the table: the rate's own effect
    same_rate = {seed: {platen_speed(run[0]): run} for seed, run in references.items()}
    for point in [p for p in by_point if parse_point(p)[0] == SAME_RATE_REFERENCE]:
        for seed, run in by_point[point].items():
            same_rate.setdefault(seed, {})[platen_speed(run[0])] = run

    def same_rate_reference(point: str, seed: str, summary: dict) -> tuple[dict, pd.DataFrame]:
        speed = platen_speed(summary)
        if speed not in same_rate.get(seed, {}):
            raise ValueError(
                f"sweep point {point} ({seed}) loads at {speed} m/s, and no reference "
                f"run of that packing does (it has {sorted(same_rate.get(seed, {}))}); "
                "tradeoff.sweep_points names one per platen speed of the sweep"
            )
        return same_rate[seed][speed]

    def errors_over_seeds(point: str, point_runs: dict[str, tuple[dict, pd.DataFrame]]) -> dict:
        return over_seeds(
            [
                compare(
                    run,
                    references[seed],
                    same_rate_reference(point, seed, run[0]),
                    study_wall_time=study_runs[seed][0]["wall_time"],
                )
                for seed, run in point_runs.items()
            ]
        )

    study = errors_over_seeds(STUDY, study_runs)
    rows = []
    for point, point_runs in by_point.items():
        knob, value = parse_point(point)
        rows.append(
            {
                "knob": knob,
                "value": value,
                "study_setting": False,
                **errors_over_seeds(point, point_runs),
            }
        )
    for knob in settings["knobs"]:  # the study's own value of every knob: one shared run
        value = getattr(study_loading, knob, 1.0)  # radius_scale 1: the sample as configured
        rows.append({"knob": knob, "value": float(value), "study_setting": True, **study})
    table = pd.DataFrame(rows).sort_values(["knob", "value"]).reset_index(drop=True)
    reference_seconds = fmean([summary["wall_time"] for summary, _ in references.values()])
    reference_steps = fmean([summary["steps"] for summary, _ in references.values()])
    reference_speed = platen_speed(next(iter(references.values()))[0])
    title = (
        f"Run time against error, {settings['rock']}, mean over packing seeds "
        f"{', '.join(sorted(references))} (reference: {reference_seconds:.1f} s, "
        f"{reference_steps:.0f} steps, {reference_speed:g} m/s; features against its "
        "knobs at the point's platen speed, rate_feature_error: that run against it)"
    )
    recommended = recommend(table, settings["tolerance"])
    recommendation = {
        "tolerance": settings["tolerance"],
        "feature_floor": round_off_floor(table),
        "recommended": recommended,
        "study_uses": {k: getattr(study_loading, k, 1.0) for k in recommended},
    }
    twins = [
        {"point": point, "seed": seed, **feature_errors(run[1], study_runs[seed][1])}
        for point, point_runs in by_point.items()
        if parse_point(point)[0] == ROUND_OFF_KNOB
        for seed, run in sorted(point_runs.items())
    ]
    round_off = pd.DataFrame(twins, columns=["point", "seed", *FEATURES])
    return SweepSummary(table, title, recommendation, round_off)


# Knobs that only change how the model is integrated.  Platen speed, checkpoint
# interval and particle size define the experiment (time to failure in ms,
# the paper's checkpoint every 1000 steps, the sample): they are measured and
# reported, not recommended away.
NUMERICAL_KNOBS = ("dt_fraction", "skin_fraction", "contact_delay", "sort_every")
FEATURE_SLACK = 1.1
TIMING_NOISE = 0.05


def recommend(table: pd.DataFrame, tolerance: float) -> dict:
    """Per numerical knob, the fastest value that passes (see the module's
    notes); the study's value unless a passing one is faster on every packing."""
    feature_floor = round_off_floor(table)
    chosen = {}
    for knob, rows in table[table.knob.isin(NUMERICAL_KNOBS)].groupby("knob"):
        good = rows[
            (rows.youngs_modulus_error <= tolerance)
            & (rows.ucs_error <= tolerance)
            & (rows.feature_error <= FEATURE_SLACK * feature_floor)
        ]
        if not len(good):
            continue
        if good.study_setting.any():
            good = good[good.study_setting | (good.gain_worst > 1 + TIMING_NOISE)]
        best = good.sort_values("wall_time").iloc[0]
        chosen[knob] = {
            "value": best["value"],
            "wall_time": best["wall_time"],
            "youngs_modulus_error": best["youngs_modulus_error"],
            "ucs_error": best["ucs_error"],
            "feature_error": best["feature_error"],
        }
    return chosen


def round_off_floor(table: pd.DataFrame) -> float:
    """The largest feature error of a run that differs from the study's
    settings by round-off alone: the study's own, or one of ``ROUND_OFF_KNOB``'s."""
    twins = table[table.study_setting | (table.knob == ROUND_OFF_KNOB)]
    if not len(twins):
        raise ValueError("the sweep table has no row of the study's settings")
    return float(twins.feature_error.max())


def pareto_figure(table: pd.DataFrame, path: Path, tolerance: float) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from failcast.atomic import staged

    figure, ax = plt.subplots(figsize=(7, 5))
    for knob, rows in table.groupby("knob"):
        rows = rows.sort_values("wall_time")
        error = np.maximum(rows.youngs_modulus_error, rows.ucs_error) * 100
        ax.plot(rows.wall_time, error, "o-", label=knob)
        for _, row in rows.iterrows():
            ax.annotate(
                f"{row['value']:g}",
                (row["wall_time"], max(row["youngs_modulus_error"], row["ucs_error"]) * 100),
                fontsize=8,
                xytext=(3, 3),
                textcoords="offset points",
            )
    ax.axhline(tolerance * 100, color="grey", linestyle="--", label=f"tolerance {tolerance:.0%}")
    ax.set_xlabel("wall time of the run (s, one core)")
    ax.set_ylabel("max(E error, UCS error) vs reference (%)")
    ax.set_title("Run time against error, one knob at a time")
    ax.legend(fontsize=8)
    figure.tight_layout()
    with staged(path) as scratch:
        figure.savefig(scratch, format="png", dpi=130)
    plt.close(figure)
    return Path(path)
