"""Statistics of a run's acoustic-emission events: b-values, localisation, rates (docs/events.md).

- The b-value of Gutenberg and Richter's law log10 N(>=M) = a - b M, by Aki's
  (1965) maximum-likelihood estimator b = log10(e) / (mean(M) - M_c) over the
  events of magnitude M >= M_c, with its standard error b / sqrt(n).
- The completeness magnitude M_c of a set of events: the maximum curvature
  (Wiemer & Wyss 2000), the lower edge of the most populated magnitude bin of
  width ``MAGNITUDE_BIN``, plus ``MAXC_CORRECTION`` (Woessner & Wiemer 2005).
  Every break is recorded, so nothing goes undetected: below M_c the
  distribution bends away from the law because an event is made of whole
  bonds (the smallest is one bond's energy).
- Localisation: the smallest eigenvalue's share of the covariance of the
  event locations, 1/3 for a cloud spread alike in every direction, falling
  towards 0 as events gather on a plane.

Each is taken over a sliding window of the last ``events.sliding_events``
events: in ``events.parquet`` the window ends at each event; in
``event_intervals.parquet`` at each checkpoint, from the events as the breaks
up to that checkpoint make them, so a row uses nothing that came after it and
joins the checkpoint table on ``step``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from failcast.catalogue import write_documented
from failcast.datafile import read_data_file
from failcast.events import (
    EVENT_COLUMNS,
    EventSettings,
    Windows,
    cluster_breaks,
    events_known_at,
    events_of,
    windows_of,
)
from failcast.outputs import read_json, read_parquet

MAGNITUDE_BIN = 0.1
MAXC_CORRECTION = 0.2
LOCALISATION_EVENTS = 4  # fewer locations span no volume


def completeness_magnitude(magnitudes: np.ndarray) -> float:
    """M_c by maximum curvature: the most populated bin's lower edge plus the correction."""
    bins = np.floor(np.asarray(magnitudes) / MAGNITUDE_BIN).astype(int)
    values, counts = np.unique(bins, return_counts=True)
    return float(values[np.argmax(counts)] * MAGNITUDE_BIN + MAXC_CORRECTION)


@dataclass(frozen=True)
class BValue:
    b: float  # nan where fewer than the needed events reach M_c
    error: float  # Aki's standard error b / sqrt(n)
    completeness: float  # M_c
    events: int  # n, the events at or above M_c


def aki_b_value(magnitudes, completeness: float, min_events: int = 2) -> BValue:
    """Aki's estimate over the magnitudes at or above ``completeness`` (continuous
    magnitudes: no binning correction)."""
    above = np.asarray(magnitudes, dtype=float)
    above = above[above >= completeness]
    n = len(above)
    excess = above.mean() - completeness if n else 0.0
    if n < min_events or excess <= 0:
        return BValue(float("nan"), float("nan"), completeness, n)
    b = np.log10(np.e) / excess
    return BValue(float(b), float(b / np.sqrt(n)), completeness, n)


def b_value(magnitudes, min_events: int) -> BValue:
    """The b-value of a set of events at its own completeness magnitude."""
    magnitudes = np.asarray(magnitudes, dtype=float)
    if not len(magnitudes):
        return BValue(float("nan"), float("nan"), float("nan"), 0)
    return aki_b_value(magnitudes, completeness_magnitude(magnitudes), min_events)


def localisation(locations: np.ndarray) -> float:
    """The smallest eigenvalue's share of the locations' covariance (nan below 4)."""
    if len(locations) < LOCALISATION_EVENTS:
        return float("nan")
    eigenvalues = np.linalg.eigvalsh(np.cov(np.asarray(locations, dtype=float), rowvar=False))
    total = eigenvalues.sum()
    return float(eigenvalues[0] / total) if total > 0 else float("nan")


WINDOW_COLUMNS = {
    "b_value": ("-", "Aki's b-value of the sliding window's events at or above its M_c"),
    "b_value_error": ("-", "its standard error b / sqrt(n)"),
    "completeness_magnitude": ("-", "M_c of the window: maximum curvature + 0.2"),
    "b_events": ("-", "n: the window's events at or above M_c"),
    "localisation": ("-", "smallest eigenvalue share of the window's event locations' covariance"),
}


def window_statistics(events: pd.DataFrame, settings: EventSettings) -> dict:
    """``WINDOW_COLUMNS`` over the last ``settings.sliding_events`` of ``events`` (by onset)."""
    window = events.tail(settings.sliding_events)
    fit = b_value(window["magnitude"].to_numpy(), settings.min_events)
    return {
        "b_value": fit.b,
        "b_value_error": fit.error,
        "completeness_magnitude": fit.completeness,
        "b_events": fit.events,
        "localisation": localisation(window[["x", "y", "z"]].to_numpy()),
    }


def with_sliding_statistics(events: pd.DataFrame, settings: EventSettings) -> pd.DataFrame:
    """``events`` with ``WINDOW_COLUMNS`` over the window that ends at each event."""
    rows = [window_statistics(events.iloc[: index + 1], settings) for index in range(len(events))]
    return events.assign(**pd.DataFrame(rows, columns=list(WINDOW_COLUMNS), index=events.index))


INTERVAL_COLUMNS = {
    "step": ("-", "the checkpoint's step (joins checkpoints.parquet)"),
    "time": ("s", "the checkpoint's time"),
    "events": ("-", "events with their onset in the interval since the previous checkpoint"),
    "event_rate": ("1/s", "those events per second of the interval"),
    "breaks": ("-", "bonds broken in the interval"),
    "energy_release_rate": ("W", "elastic energy of the bonds broken in the interval per second"),
    "mean_magnitude": ("-", "mean magnitude of the interval's events (as known at the checkpoint)"),
    "max_magnitude": ("-", "largest magnitude of the interval's events"),
    "known_events": ("-", "events so far"),
    **WINDOW_COLUMNS,
}


def interval_statistics(
    breaks: pd.DataFrame,
    labels: np.ndarray,
    events: pd.DataFrame,
    checkpoints: pd.DataFrame,
    windows: Windows,
    settings: EventSettings,
) -> pd.DataFrame:
    """One row per checkpoint (``INTERVAL_COLUMNS``), from the breaks up to its step only."""
    rows = []
    previous_step, previous_time = -1, 0.0
    for step, time in zip(checkpoints["step"].astype(int), checkpoints["time"].astype(float)):
        known = events_known_at(breaks, labels, events, step, windows)
        new = known[known["onset_step"] > previous_step]
        in_interval = breaks[(breaks["step"] > previous_step) & (breaks["step"] <= step)]
        duration = time - previous_time
        rows.append(
            {
                "step": step,
                "time": time,
                "events": len(new),
                "event_rate": len(new) / duration if duration > 0 else float("nan"),
                "breaks": len(in_interval),
                "energy_release_rate": (
                    in_interval["energy"].sum() / duration if duration > 0 else float("nan")
                ),
                "mean_magnitude": new["magnitude"].mean() if len(new) else float("nan"),
                "max_magnitude": new["magnitude"].max() if len(new) else float("nan"),
                "known_events": len(known),
                **window_statistics(known, settings),
            }
        )
        previous_step, previous_time = step, time
    return pd.DataFrame(rows, columns=list(INTERVAL_COLUMNS))


def run_windows(
    settings: EventSettings, sample_file: Path, summary: dict, youngs_modulus: float
) -> Windows:
    """A run's clustering windows: its sample's mean particle diameter, its rock's
    laboratory Young's modulus ``youngs_modulus`` (known before the test, so that
    no statistic of a checkpoint depends on what the run shows later) and its
    particles' density (``macro.json``)."""
    radii = read_data_file(sample_file).radii
    return windows_of(
        settings, 2.0 * float(np.mean(radii)), youngs_modulus, summary["sample"]["density"]
    )


def write_run_events(
    breaks_path: Path,
    checkpoints_path: Path,
    summary_path: Path,
    sample_file: Path,
    settings: EventSettings,
    youngs_modulus: float,
    events_path: Path,
    intervals_path: Path,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """A run's ``events.parquet`` and ``event_intervals.parquet`` from its break
    catalogue and checkpoints; the windows used go into the events file's metadata."""
    breaks, checkpoints = read_parquet(breaks_path), read_parquet(checkpoints_path)
    windows = run_windows(settings, sample_file, read_json(summary_path), youngs_modulus)
    labels = cluster_breaks(breaks[["x", "y", "z"]].to_numpy(), breaks["time"].to_numpy(), windows)
    events = with_sliding_statistics(events_of(breaks, labels), settings)
    intervals = interval_statistics(breaks, labels, events, checkpoints, windows, settings)
    about = {"radius_m": repr(float(windows.radius)), "window_s": repr(float(windows.time))}
    write_documented(events, {**EVENT_COLUMNS, **WINDOW_COLUMNS}, events_path, about)
    write_documented(intervals, INTERVAL_COLUMNS, intervals_path)
    return events, intervals


# the catalogue feature set (quantities.CATALOGUE_COLUMNS), per checkpoint from its
# interval statistics, each from the checkpoints up to it only; before a statistic is
# known it takes a value it never has, so that a forest can tell "not yet" apart
NOT_YET = {"magnitude": -20.0, "b_value": 0.0, "localisation": -1.0}
TREND_INTERVALS = 3  # the event rate's trend: against the mean of this many before


def catalogue_features(intervals: pd.DataFrame) -> pd.DataFrame:
    """One run's catalogue features per checkpoint, by step: the event rate and its
    trend (against the mean of the previous ``TREND_INTERVALS``), the energy release
    rate, the mean magnitude of the latest interval with events and the largest
    magnitude so far, the sliding b-value and its change since the previous
    checkpoint, and the localisation of the latest events."""
    ordered = intervals.sort_values("step").reset_index(drop=True)
    rate = ordered["event_rate"].fillna(0.0)
    before = rate.shift(1).rolling(TREND_INTERVALS, min_periods=1).mean().fillna(0.0)
    b_value = ordered["b_value"].ffill()
    return pd.DataFrame(
        {
            "step": ordered["step"],
            "event_rate": rate,
            "event_rate_trend": rate - before,
            "energy_release_rate": ordered["energy_release_rate"].fillna(0.0),
            "mean_magnitude": ordered["mean_magnitude"].ffill().fillna(NOT_YET["magnitude"]),
            "max_magnitude": ordered["max_magnitude"].cummax().fillna(NOT_YET["magnitude"]),
            "b_value": b_value.fillna(NOT_YET["b_value"]),
            "b_value_change": b_value.diff().fillna(0.0),
            "localisation": ordered["localisation"].ffill().fillna(NOT_YET["localisation"]),
        }
    )
