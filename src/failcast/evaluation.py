"""Every score beside baselines that lack the pseudo-AE signal, run by run.

The paper's claim is that pseudo acoustic emission predicts axial stress and
time to failure.  A score tests it only beside predictions that do without
it, made on the same rows under the same splits:

- the rock clock (``learning.baselines``): the rock's mean training curve at
  the same checkpoint, no pseudo-AE at all;
- forests on elapsed time alone, on axial strain alone, and on the broken-bond
  fraction alone (one pseudo-AE feature).

Each learner learns a target (``quantities.ALL_TARGETS``) and is scored in
the paper's units (MPa, ms; ``learning.conversion``), on the rows until
failure, per run.  A run's skill is ``1 - MSE / MSE of the rock clock`` on
that run: positive where a learner beats the clock.  Held-out protocols:

- ``verification``: fitted on every training run, predicting the verification runs;
- ``held-out runs``: folds of whole training runs (``GroupKFold`` by run);
- ``held-out packings``: one packing left out at a time (a design that packs
  per run; under the paper's design every run of a rock shares one packing);
- ``leave one rock out``: fitted on the other rocks' training runs.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from sklearn.model_selection import GroupKFold

from failcast import learning
from failcast.atomic import write_parquet
from failcast.learning.baselines import RockClock
from failcast.learning.conversion import in_paper_units, paper_target
from failcast.quantities import ALL_TARGETS, FEATURE_SETS, TARGETS
from failcast.tables import write_table

CLOCK = "rock clock"
# forests given no pseudo-AE, or only one feature of it
BASELINE_FEATURES = {
    "elapsed-time forest": ["time"],
    "strain forest": ["strain"],
    "broken-bond forest": ["bonds"],
}
# the learned target that carries across rocks, for each of the paper's
CROSS_ROCK = {"axial_stress": "stress_over_ucs", "time_to_failure_ms": "time_over_failure_time"}
PROTOCOLS = ("verification", "held-out runs", "held-out packings", "leave one rock out")
QUARTERS = ("0-25 %", "25-50 %", "50-75 %", "75-100 %")  # of the run's life, t / t_f
# a learner beats the clock on a run when its MSE there is lower by more than this share
# (the clock learning sigma / UCS equals the plain clock but for round-off)
BEATS_BY = 1e-3


@dataclass(frozen=True)
class Learner:
    """One way of predicting: a forest on named features, or the rock clock (no
    features), learning ``target`` and scored as the paper's target it stands for."""

    name: str
    target: str
    features: tuple = ()
    params: dict = field(default_factory=dict)

    @property
    def scored_as(self) -> str:
        return paper_target(self.target)

    @property
    def is_clock(self) -> bool:
        return not self.features


def learners(feature_sets: list[str], params: dict[str, dict]) -> list[Learner]:
    """The learners of an evaluation: per paper target, a forest on each named feature
    set learning it and learning its cross-rock twin, the rock clock of both, and the
    baseline forests.  ``params`` maps each paper target to its forests' parameters."""
    found = []
    for target in TARGETS:
        twin = CROSS_ROCK[target]
        twin_label = ALL_TARGETS[twin].label
        found += [Learner(CLOCK, target), Learner(f"{CLOCK}, {twin_label}", twin)]
        for name, features in BASELINE_FEATURES.items():
            found.append(Learner(name, target, tuple(features), params[target]))
        for feature_set in feature_sets:
            features = tuple(FEATURE_SETS[feature_set])
            found += [
                Learner(f"{feature_set} forest", target, features, params[target]),
                Learner(f"{feature_set} forest, {twin_label}", twin, features, params[target]),
            ]
    return found


def protocol_splits(protocol: str, training: pd.DataFrame, folds: int) -> list:
    """(fit, predict) position pairs into ``training`` for a protocol of held-out
    training rows; each row is predicted once."""
    if protocol == "held-out runs":
        runs = training["run"].astype(str).to_numpy()
        return list(GroupKFold(n_splits=min(folds, len(set(runs)))).split(runs, groups=runs))
    key = {"held-out packings": ["rock", "packing"], "leave one rock out": ["rock"]}[protocol]
    groups = training[key].astype(str).agg(":".join, axis=1).to_numpy()
    return [
        (np.flatnonzero(groups != group), np.flatnonzero(groups == group))
        for group in sorted(set(groups))
    ]


def _predicted(tasks: list, settings: learning.LearningSettings) -> list[np.ndarray]:
    """Each ``(protocol, learner, fit rows, rows, model)`` task's predictions of its
    rows: by ``model``, the learner's own trained fit (``own_model``), where there is
    one, or else by the learner fitted on the fit rows.  The forests of all the tasks
    grow together, one per process (``learning.forest_predictions``), so that every
    process stays busy: a forest's threads share too little work."""
    predicted, grown, forests = [None] * len(tasks), [], []
    for index, (_, learner, fit_rows, rows, model) in enumerate(tasks):
        if model is not None:
            predicted[index] = model.predict(rows)
        elif learner.is_clock:
            predicted[index] = RockClock().fit(fit_rows, learner.target).predict_rows(rows)
        else:
            features = list(learner.features)
            y_fit = fit_rows[learner.target].to_numpy(dtype=float)
            forests.append((learner.params, fit_rows[features], y_fit, rows[features]))
            grown.append(index)
    for index, values in zip(
        grown, learning.forest_predictions(forests, settings.seed, settings.n_jobs)
    ):
        predicted[index] = values
    return predicted


def _prediction_frame(learner: Learner, rows, predicted, protocol: str) -> pd.DataFrame:
    """``rows`` and ``learner``'s predictions of them, both in the paper's units."""
    scored_as = learner.scored_as
    return pd.DataFrame(
        {
            "protocol": protocol,
            "learner": learner.name,
            "target": learner.target,
            "scored_as": scored_as,
            "run": rows["run"].astype(str).to_numpy(),
            "rock": rows["rock"].astype(str).to_numpy(),
            "kind": rows["kind"].astype(str).to_numpy(),
            "step": rows["step"].to_numpy(),
            "time": rows["time"].to_numpy(dtype=float),
            "failure_time": rows["failure_time"].to_numpy(dtype=float),
            "actual": rows[scored_as].to_numpy(dtype=float),
            "predicted": in_paper_units(learner.target, predicted, rows),
        }
    )


def own_model(models, learner: Learner, train: pd.DataFrame, settings, protocol=None):
    """The trained model among ``models`` that is ``learner`` fitted on ``train``, the
    evaluation's rows (``learning.model_fitted_on``), or None."""
    if learner.is_clock:
        return None
    return learning.model_fitted_on(
        models, train, learner.target, learner.features, learner.params, settings, protocol
    )


def evaluation_rows(frame: pd.DataFrame) -> pd.DataFrame:
    """The rows learnt from and predicted: until failure, every target added."""
    return learning.add_targets(frame[learning.until_failure(frame)]).reset_index(drop=True)


def predictions(
    training: pd.DataFrame,
    verification: pd.DataFrame,
    chosen: list[Learner],
    protocols: list[str],
    settings: learning.LearningSettings,
    models=(),
) -> pd.DataFrame:
    """Every learner's held-out predictions under every protocol, in the paper's
    units: one row per (protocol, learner, checkpoint until failure).  A learner
    that is one of the trained ``models`` predicts the verification runs with that
    model's forest."""
    train = evaluation_rows(training)
    tasks = []
    for protocol in protocols:
        if protocol == "verification":
            tests = evaluation_rows(verification)
            tasks += [
                (protocol, learner, train, tests, own_model(models, learner, train, settings))
                for learner in chosen
            ]
            continue
        pairs = [
            (train.iloc[fit], train.iloc[test])
            for fit, test in protocol_splits(protocol, train, settings.folds)
        ]
        tasks += [(protocol, learner, fit, rows, None) for learner in chosen for fit, rows in pairs]
    parts = [
        _prediction_frame(learner, rows, values, protocol)
        for (protocol, learner, _, rows, _), values in zip(tasks, _predicted(tasks, settings))
    ]
    return pd.concat(parts, ignore_index=True)


def per_run_scores(predicted: pd.DataFrame) -> pd.DataFrame:
    """Per protocol, learner and run: R², MSE, MAE (paper units), and the skill
    ``1 - MSE / MSE of the rock clock`` on the same rows."""
    keys = ["protocol", "learner", "target", "scored_as", "run", "rock", "kind"]
    rows = []
    for key, part in predicted.groupby(keys, sort=False):
        rows.append(
            {
                **dict(zip(keys, key)),
                "checkpoints": len(part),
                **learning.metrics_of(part.actual, part.predicted),
            }
        )
    table = pd.DataFrame(rows)
    clock = table[table.learner == CLOCK].set_index(["protocol", "scored_as", "run"]).mse
    reference = clock.reindex(pd.MultiIndex.from_frame(table[["protocol", "scored_as", "run"]]))
    return table.assign(skill=1.0 - table.mse.to_numpy() / reference.to_numpy())


def skill_summary(per_run: pd.DataFrame) -> pd.DataFrame:
    """Per protocol, learner and population (all runs, and per kind of run): the median
    and worst per-run R² and skill, and the runs where the learner beats the clock."""
    parts = [per_run.assign(population="all runs")]
    if per_run.kind.nunique() > 1:
        parts.append(per_run.assign(population=per_run.kind))
    frame = pd.concat(parts, ignore_index=True)
    return per_run_summary(
        frame, ["protocol", "scored_as", "population", "learner", "target"], sort=False
    )


def per_run_summary(frame: pd.DataFrame, keys: list[str], sort: bool) -> pd.DataFrame:
    """Per group of ``keys``: how many runs, the median and worst per-run R² and skill,
    and the runs where the learner beats the clock."""
    summary = frame.groupby(keys, sort=sort).agg(
        runs=("r2", "size"),
        median_r2=("r2", "median"),
        worst_r2=("r2", "min"),
        median_skill=("skill", "median"),
        worst_skill=("skill", "min"),
        beats_clock=("skill", lambda s: int((s > BEATS_BY).sum())),
    )
    return summary.reset_index()


def horizons(predicted: pd.DataFrame) -> pd.DataFrame:
    """Time-to-failure error by how far a run is from failure: the mean absolute
    error as a share of the run's failure time, in each quarter of its life
    (t / t_f), over all runs of a protocol and for the worst run."""
    timed = predicted[predicted.scored_as == "time_to_failure_ms"]
    life = timed.time.to_numpy() / timed.failure_time.to_numpy()
    quarter = np.clip((4 * life).astype(int), 0, 3)
    share = np.abs(timed.predicted - timed.actual).to_numpy() / (
        timed.failure_time.to_numpy() * TARGETS["time_to_failure_ms"].scale
    )
    frame = timed.assign(quarter=np.asarray(QUARTERS)[quarter], error_share=share)
    keys = ["protocol", "learner"]
    by_run = frame.groupby([*keys, "quarter", "run"], sort=False).error_share.mean()
    rows = []
    for key, part in by_run.groupby(keys, sort=False):
        row = dict(zip(keys, key))
        for name in QUARTERS:
            shares = part[part.index.get_level_values("quarter") == name]
            row[f"{name} mean"] = float(shares.mean()) if len(shares) else float("nan")
            row[f"{name} worst run"] = float(shares.max()) if len(shares) else float("nan")
        rows.append(row)
    return pd.DataFrame(rows)


def test_set_scores(
    training: pd.DataFrame,
    chosen_by_protocol: dict,
    settings: learning.LearningSettings,
    models=(),
) -> pd.DataFrame:
    """The paper's Section 3.3 scores beside the baselines: per split protocol
    (``learning.PROTOCOLS``) and learner, R², MAE, MSE in the paper's units over
    the hold-outs of the repeated seeded splits the models' test sets use,
    as mean and standard deviation (ddof 1).  A learner that is one of the
    trained ``models`` takes that model's own scores of the same splits."""
    train = evaluation_rows(training)
    entries, tasks = [], []  # per (protocol, learner): its own model, or its splits' tasks
    for protocol, chosen in chosen_by_protocol.items():
        splits = [
            learning.holdout_split(train, protocol, settings, seed=settings.seed + repeat)
            for repeat in range(settings.repeats)
        ]
        for learner in chosen:
            model = own_model(models, learner, train, settings, protocol)
            first = len(tasks)
            if model is None:
                tasks += [
                    (protocol, learner, train.iloc[fit], train.iloc[test], None)
                    for fit, test in splits
                ]
            entries.append((protocol, learner, model, range(first, len(tasks))))
    predicted = _predicted(tasks, settings)
    rows = []
    for protocol, learner, model, positions in entries:
        if model is None:
            frames = [
                _prediction_frame(learner, tasks[i][3], predicted[i], protocol) for i in positions
            ]
            scores = [learning.metrics_of(frame.actual, frame.predicted) for frame in frames]
        else:
            scores = model.test_scores[list(learning.METRICS)].to_dict("records")
        row = {"protocol": protocol, "scored_as": learner.scored_as}
        row.update({"learner": learner.name, "target": learner.target})
        for name in learning.METRICS:
            mean, std = learning.mean_std([score[name] for score in scores])
            row[f"test {name.upper()}"] = learning.formatted_mean_std(mean, std)
            row[f"test_{name}_mean"], row[f"test_{name}_std"] = mean, std
        rows.append(row)
    return pd.DataFrame(rows)


def evaluate(
    models,
    training: pd.DataFrame,
    verification: pd.DataFrame,
    settings: learning.LearningSettings,
    feature_sets: list[str],
    protocols: list[str],
    outputs: dict,
) -> None:
    """The evaluation rule: predictions, per-run scores, their summary, the horizon
    table and the test-set table with the baselines, into ``outputs``.  The forests
    take the best parameters the paper feature set's search found for the target."""

    chosen = learners(feature_sets, {t: learning.best_params(models, t) for t in TARGETS})
    predicted = predictions(training, verification, chosen, protocols, settings, models)
    write_parquet(predicted, outputs["predictions"])
    per_run = per_run_scores(predicted)
    where = "rows until failure, in MPa and ms"
    write_table(
        skill_summary(per_run),
        outputs["skill"],
        outputs["skill_csv"],
        f"Skill against the rock clock (1 - MSE / MSE of the clock), run by run: median "
        f"and worst over the runs of each protocol, {where}",
    )
    write_table(
        per_run, outputs["runs"], outputs["runs_csv"], f"Every run's scores and skill, {where}"
    )
    write_table(
        horizons(predicted),
        outputs["horizons"],
        outputs["horizons_csv"],
        "Time-to-failure error as a share of the run's failure time, by quarter of the "
        "run's life (t / t_f): mean over the runs, and the worst run",
    )
    write_table(
        test_set_scores(training, {p: chosen for p in learning.PROTOCOLS}, settings, models),
        outputs["test_set"],
        outputs["test_set_csv"],
        f"Test-set scores (the paper's Section 3.3) beside the baselines: mean ± std over "
        f"{settings.repeats} seeded 80/20 splits, {where}",
    )


def shift_table(per_run: pd.DataFrame) -> pd.DataFrame:
    """Per shifted parameter and factor (the runs' kind, ``study.shift_label``): each
    learner's median per-run R² and skill, the worst skill and the runs beating the
    clock; the rock's own values (``nominal``) stand at factor 1 of every parameter."""
    kinds = per_run.kind.unique()
    shifted = sorted({kind.split(" x")[0] for kind in kinds if kind != "nominal"})
    parts = []
    for parameter in shifted:
        part = per_run[(per_run.kind == "nominal") | per_run.kind.str.startswith(f"{parameter} x")]
        factor = [1.0 if k == "nominal" else float(k.split(" x")[1]) for k in part.kind]
        parts.append(part.assign(parameter=parameter, factor=factor))
    frame = pd.concat(parts, ignore_index=True)
    return per_run_summary(
        frame, ["scored_as", "parameter", "factor", "learner", "target"], sort=True
    )


def shift(
    models,
    training: pd.DataFrame,
    shifted: pd.DataFrame,
    settings: learning.LearningSettings,
    feature_sets: list[str],
    outputs: dict,
) -> None:
    """The shift rule: the design's forests and baselines, fitted on its training runs,
    predicting the shifted runs; per-run scores and the table against the shift."""
    from failcast.figures import shift_figure

    params = {t: learning.best_params(models, t) for t in TARGETS}
    predicted = predictions(
        training, shifted, learners(feature_sets, params), ["verification"], settings, models
    ).assign(protocol="shift")
    write_parquet(predicted, outputs["predictions"])
    per_run = per_run_scores(predicted)
    where = "rows until failure, in MPa and ms"
    write_table(
        per_run, outputs["runs"], outputs["runs_csv"], f"Every shifted run's scores, {where}"
    )
    table = shift_table(per_run)
    write_table(
        table,
        outputs["table"],
        outputs["csv"],
        "Scores against the shift of one micro-parameter, forests trained on the design's "
        f"training runs: median over the runs of each factor, {where}",
    )
    shift_figure(table, outputs["figure"])
