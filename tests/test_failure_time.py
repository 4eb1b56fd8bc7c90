"""Failure-time definitions on checkpoint tables sampled from a known stress history."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from failcast.macro import FAILURE_DEFINITIONS, MacroError, failure_time

INTERVAL = 1e-5  # s between checkpoints
BURST_TIME = 3.0e-4  # s: the main crack of the history below
PEAK_TIME = 2.6e-4  # s


def stress_history(t):
    """Pa: a rise to 100 MPa at PEAK_TIME, softening to 95 MPa, then the main
    crack, a drop to 40 MPa within a tenth of an interval, centred on BURST_TIME."""
    rise = 100e6 * np.clip(t / PEAK_TIME, 0, 1) ** 1.2
    soften = -5e6 * np.clip((t - PEAK_TIME) / (BURST_TIME - PEAK_TIME), 0, 1)
    crack = -55e6 * np.clip((t - BURST_TIME) / (0.1 * INTERVAL) + 0.5, 0, 1)
    return rise + soften + crack


def broken_history(t):
    """Broken bonds by time t: a trickle, then 200 breaks in the crack."""
    return np.floor(t / INTERVAL) + 200 * np.clip((t - BURST_TIME) / (0.1 * INTERVAL) + 0.5, 0, 1)


def sampled(offset: float, until: float = 4e-4) -> pd.DataFrame:
    """Checkpoints every INTERVAL from ``offset`` (a fraction of the interval)."""
    time = (np.arange(1, int(until / INTERVAL)) + offset) * INTERVAL
    return pd.DataFrame(
        {
            "step": np.arange(1, len(time) + 1) * 1000,
            "time": time,
            "stress": stress_history(time),
            "broken_bonds": broken_history(time),
        }
    )


def test_a_burst_split_across_two_checkpoints_moves_the_robust_time_by_far_less_than_an_interval():
    """The argmax of breaks jumps a whole interval when a near-even split tips over;
    an interpolated crossing moves continuously with the split."""
    # the burst falls 55/45 and 45/55 across a checkpoint: the same crack, sampled
    # twice a twentieth of its duration apart
    early, late = sampled(offset=0.005), sampled(offset=-0.005)
    legacy_move = abs(failure_time(early, "most_breaks") - failure_time(late, "most_breaks"))
    assert legacy_move == pytest.approx(INTERVAL, rel=0.2)  # the fragile one jumps
    for definition in ("stress_below_90", "stress_below_80", "peak"):
        move = abs(failure_time(early, definition) - failure_time(late, definition))
        assert move < 0.25 * INTERVAL, definition
    # and the interpolated crossing lies within one interval of the crack itself
    for table in (early, late):
        assert abs(failure_time(table, "stress_below_80") - BURST_TIME) < INTERVAL


def test_the_robust_time_does_not_depend_on_where_the_run_stopped():
    whole = sampled(offset=0.3)
    stress = whole.stress.to_numpy()
    peak = int(np.argmax(stress))
    # stopped at the first checkpoint after the peak below 60 % or 70 % of it
    for stop in (0.6, 0.7):
        below = peak + np.flatnonzero(stress[peak:] < stop * stress[peak])[0]
        stopped = whole.iloc[: below + 1]
        assert len(stopped) < len(whole)
        assert failure_time(stopped, "stress_below_80") == failure_time(whole, "stress_below_80")
        assert failure_time(stopped, "peak") == failure_time(whole, "peak")


def test_the_legacy_time_follows_a_late_burst_after_the_crack():
    table = sampled(offset=0.3)
    late = table.index[table.time > BURST_TIME + 5 * INTERVAL][0]
    table.loc[late:, "broken_bonds"] += 500  # fragments break off well after the crack
    assert failure_time(table, "most_breaks") > BURST_TIME + 4 * INTERVAL
    assert abs(failure_time(table, "stress_below_80") - BURST_TIME) < INTERVAL


def test_the_peak_and_largest_drop_are_where_the_history_puts_them():
    table = sampled(offset=0.5)
    assert abs(failure_time(table, "peak") - PEAK_TIME) <= INTERVAL
    assert abs(failure_time(table, "largest_drop") - BURST_TIME) <= INTERVAL


def test_a_level_never_crossed_and_an_unknown_definition_are_named():
    table = sampled(offset=0.3, until=2.9e-4)  # stopped before the crack
    with pytest.raises(MacroError, match="80 %"):
        failure_time(table, "stress_below_80")
    with pytest.raises(ValueError, match="most_breaks"):
        failure_time(table, "main_crack")
    assert set(FAILURE_DEFINITIONS) >= {"peak", "largest_drop", "stress_below_80", "most_breaks"}


def test_the_config_schema_offers_exactly_the_defined_failures_and_row_choices():
    from failcast.learning import ROWS
    from failcast.schema import schema

    learning = schema()["properties"]["learning"]["properties"]
    assert set(learning["failure"]["enum"]) == set(FAILURE_DEFINITIONS)
    assert set(learning["rows"]["enum"]) == set(ROWS)
