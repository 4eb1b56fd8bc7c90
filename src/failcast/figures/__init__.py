"""The study's figures, drawn headless (matplotlib's Agg canvas, no pyplot state).

Each function draws one figure, writes it as a PNG so that the path is either
absent, old or complete (temporary file in the same folder, then
``os.replace``) and returns the path.

- ``stress_strain_figure``: stress-strain curves of one rock with its laboratory
  E and UCS ranges (paper Figs. 2, 4, 6, 8);
- ``feature_curves_figure``: one rock's seven pseudo-AE features against strain and
  time to failure, its training and verification runs, failure marked;
- ``curves_figure``: several runs' stress and features against strain (one sample
  in several engines for the ESyS-Particle validation; one rock at several sizes);
- ``moving_window_figure``: the moving time window drawn from a real run (Fig. 9);
- ``predicted_vs_actual_figure``: test-set predictions per target and protocol (Fig. 10);
- ``shap_figure``: mean |SHAP| bars and beeswarms per target (Fig. 11);
- ``verification_figure``: verification runs of one target (one rock's in the
  study), with the prediction interval as a band (Figs. 12, 13).

All are drawn at print size, at most ``common.PRINT_WIDTH`` wide, in seaborn's
style, with no text under ``common.MIN_FONT_SIZE``.
"""

from failcast.figures.evaluation import shift_figure
from failcast.figures.learning import predicted_vs_actual_figure, shap_figure, verification_figure
from failcast.figures.runs import (
    curves_figure,
    feature_curves_figure,
    moving_window_figure,
    stress_strain_figure,
)

__all__ = [
    "curves_figure",
    "feature_curves_figure",
    "moving_window_figure",
    "predicted_vs_actual_figure",
    "shap_figure",
    "shift_figure",
    "stress_strain_figure",
    "verification_figure",
]
