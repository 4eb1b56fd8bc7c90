"""Random Forest regression of axial stress and time to failure from pseudo acoustic emission.

One model per target, feature set and protocol.  What is scored, and how:

- **test-set scores** (the paper's Section 3.3): R², MAE and MSE on the 20 %
  hold-out of ``repeats`` seeded 80/20 splits, as mean and standard
  deviation (ddof 1) over the repeats.  Each split refits the search's best
  parameters on its 80 % and scores its 20 %.  The parameters are selected
  once per feature set and target, for both protocols, by the grid search over
  all training rows under folds grouped by run (``search_model``), so the
  selection has seen every split's test rows: the spread of the grid's
  cross-validation R² (``grid_r2_spread``) bounds that optimism.
- **cross-validation scores**, reported apart and labelled as such: the best
  parameters' K folds, shuffled (``KFold(shuffle=True)``) and unshuffled
  (scikit-learn's default, contiguous blocks of rows), and grouped by run.
- **the verification model**: the best forest refitted on every training row
  (all training runs), which predicts the verification runs.
- **prediction intervals** (``learning.intervals``): cross-validation residuals.
  The absolute residuals of out-of-fold predictions under ``GroupKFold`` by run
  give the half-width that covers ``coverage`` of the rows of a run never seen,
  when runs are exchangeable (not CV+); and the same of residuals scaled by the
  rock.

Two protocols:

- ``"random"`` (the paper's): rows are split and folded at random.  Neighbouring
  checkpoints of one run fall on both sides, so the score is flattered by
  interpolation inside runs the model has already seen.
- ``"grouped"``: runs are kept whole (``GroupShuffleSplit``, ``GroupKFold``).

Rows: with ``rows="until_failure"`` (the paper predicts "until failure") only
the checkpoints up to the run's failure time enter training and scoring;
verification is scored over both spans.

Targets are in the paper's units (axial stress in MPa, time to failure in
ms) or dimensionless (``quantities.DIMENSIONLESS_TARGETS``).  R² is a
fraction.  Everything is seeded by ``LearningSettings.seed``.
"""

from failcast.learning.explain import (
    load_explanations,
    save_explanation,
    shap_importance,
    shap_values,
)
from failcast.learning.forests import (
    conformal_halfwidth,
    fitted,
    fold_scores,
    forest,
    forest_predictions,
    mean_std,
    metrics_of,
    out_of_fold,
    repeated_split_scores,
    split_predictions,
    tree_count,
)
from failcast.learning.model import TrainedModel, train_and_score, train_protocols
from failcast.learning.report import (
    cross_validation_table,
    formatted_mean_std,
    metrics_table,
    model_list,
)
from failcast.learning.rows import (
    add_targets,
    check_columns,
    cv_folds,
    feature_list,
    holdout_split,
    learning_rows,
    until_failure,
)
from failcast.learning.search import (
    GridSearch,
    ModelSearch,
    grid_search,
    rows_digest,
    search_model,
)
from failcast.learning.settings import CV_KINDS, METRICS, ROWS, SPANS, LearningSettings
from failcast.learning.store import (
    best_params,
    load_model,
    load_models,
    load_search,
    model_fitted_on,
    save_model,
    save_search,
)
from failcast.learning.verification import coverage_table, predictions, verification_summary, verify
from failcast.quantities import PROTOCOLS, TARGETS

__all__ = [
    "CV_KINDS",
    "METRICS",
    "PROTOCOLS",
    "ROWS",
    "SPANS",
    "TARGETS",
    "GridSearch",
    "LearningSettings",
    "ModelSearch",
    "TrainedModel",
    "add_targets",
    "best_params",
    "check_columns",
    "conformal_halfwidth",
    "coverage_table",
    "cross_validation_table",
    "cv_folds",
    "feature_list",
    "fitted",
    "fold_scores",
    "forest",
    "forest_predictions",
    "formatted_mean_std",
    "grid_search",
    "holdout_split",
    "learning_rows",
    "load_explanations",
    "load_model",
    "load_models",
    "load_search",
    "mean_std",
    "metrics_of",
    "metrics_table",
    "model_fitted_on",
    "model_list",
    "out_of_fold",
    "predictions",
    "repeated_split_scores",
    "save_explanation",
    "save_model",
    "save_search",
    "rows_digest",
    "search_model",
    "shap_importance",
    "shap_values",
    "split_predictions",
    "train_and_score",
    "train_protocols",
    "tree_count",
    "until_failure",
    "verification_summary",
    "verify",
]
