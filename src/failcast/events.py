"""Acoustic-emission events from a run's bond breaks (docs/events.md).

After Hazzard & Young (2000), breaks close in space and time are one event:
two breaks are linked when their midpoints lie within the spatial window
and their times within the temporal window of each other, and an event is a
connected group of linked breaks (single linkage: a crack that runs on
stays one event while each new break is close to one before it).  The
windows are named in the config (``events``): the radius in mean particle
diameters of the sample, the time in the times a bar wave, sqrt(E/rho) with
the run's own Young's modulus, takes to cross that radius.

An event has the location of its breaks' mean midpoint, the onset of its
first break, a size (its breaks), an energy (the elastic energy its bonds
held when they broke) and the energy magnitude of Gutenberg & Richter
(1956), ``M = 2/3 log10(E / 1 J) - 3.2`` (``magnitude``): this catalogue
knows the energy each bond released, not the moment tensor from which
Hazzard & Young's moment magnitude follows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from failcast.catalogue import MODES
from failcast.schema import default


@dataclass(frozen=True)
class EventSettings:
    """The config's ``events`` section: the clustering windows (relative to the
    sample) and the sliding windows of the statistics."""

    radius: float = default("events", "radius")  # mean particle diameters
    window: float = default("events", "window")  # bar-wave crossings of the radius
    sliding_events: int = default("events", "sliding_events")
    min_events: int = default("events", "min_events")

    def __post_init__(self):
        for name in ("radius", "window"):
            if not getattr(self, name) > 0:
                raise ValueError(f"events.{name} must be > 0, got {getattr(self, name)!r}")
        if not 2 <= self.min_events <= self.sliding_events:
            raise ValueError(
                f"events.min_events ({self.min_events}) must lie between 2 and "
                f"events.sliding_events ({self.sliding_events})"
            )


@dataclass(frozen=True)
class Windows:
    """The clustering windows of one run, in SI."""

    radius: float  # m
    time: float  # s


def windows_of(
    settings: EventSettings, mean_diameter: float, youngs_modulus: float, density: float
) -> Windows:
    """The spatial (m) and temporal (s) windows of a sample of particles of
    ``mean_diameter`` (m), Young's modulus (Pa) and density (kg/m^3)."""
    radius = settings.radius * mean_diameter
    bar_wave_speed = np.sqrt(youngs_modulus / density)
    return Windows(radius=radius, time=settings.window * radius / bar_wave_speed)


def magnitude(energy) -> np.ndarray:
    """Energy magnitude of Gutenberg & Richter (1956): 2/3 log10(E / J) - 3.2."""
    return 2.0 / 3.0 * np.log10(np.asarray(energy, dtype=float)) - 3.2


def cluster_breaks(positions: np.ndarray, times: np.ndarray, windows: Windows) -> np.ndarray:
    """Event number of each break: breaks within ``windows.radius`` of each other
    and within ``windows.time`` are linked, an event is a connected group of
    linked breaks.  Events are numbered from 0 in the order of their first break
    (the breaks' order: by time)."""
    count = len(times)
    if count == 0:
        return np.zeros(0, dtype=int)
    pairs = cKDTree(positions).query_pairs(windows.radius, output_type="ndarray")
    linked = pairs[np.abs(times[pairs[:, 0]] - times[pairs[:, 1]]) <= windows.time]
    graph = coo_matrix((np.ones(len(linked)), (linked[:, 0], linked[:, 1])), shape=(count, count))
    events, labels = connected_components(graph, directed=False)
    first = np.full(events, count)
    np.minimum.at(first, labels, np.arange(count))
    number = np.empty(events, dtype=int)
    number[np.argsort(first, kind="stable")] = np.arange(events)
    return number[labels]


EVENT_COLUMNS = {
    "event": ("-", "event number, in the order of onset"),
    "onset_step": ("-", "step of the event's first break"),
    "onset": ("s", "time of the event's first break"),
    "end_step": ("-", "step of its last break"),
    "duration": ("s", "time from its first break to its last"),
    "x": ("m", "location: mean of its breaks' midpoints, x"),
    "y": ("m", "location, y"),
    "z": ("m", "location, z (the loading axis)"),
    "breaks": ("-", "size: bonds broken in the event"),
    "energy": ("J", "elastic energy its bonds held when they broke"),
    "magnitude": ("-", "energy magnitude 2/3 log10(energy / J) - 3.2"),
    "mode": ("-", "the mode most of its breaks broke in (ties: tension, shear, bending, twisting)"),
}


def events_of(breaks: pd.DataFrame, labels: np.ndarray) -> pd.DataFrame:
    """One row per event (``EVENT_COLUMNS``) from the breaks (``failcast.catalogue``,
    by time) and their event numbers."""
    if not len(breaks):
        return pd.DataFrame({column: [] for column in EVENT_COLUMNS})
    grouped = breaks.assign(event=labels).groupby("event", sort=True)
    table = grouped.agg(
        onset_step=("step", "min"),
        onset=("time", "min"),
        end_step=("step", "max"),
        end=("time", "max"),
        x=("x", "mean"),
        y=("y", "mean"),
        z=("z", "mean"),
        breaks=("time", "size"),
        energy=("energy", "sum"),
    )
    counts = pd.crosstab(labels, breaks["mode"].to_numpy()).reindex(
        columns=list(MODES.values()), fill_value=0
    )
    table["duration"] = table["end"] - table["onset"]
    table["magnitude"] = magnitude(table["energy"])
    table["mode"] = counts.idxmax(axis=1).to_numpy()
    return table.reset_index()[list(EVENT_COLUMNS)]


def events_known_at(
    breaks: pd.DataFrame, labels: np.ndarray, events: pd.DataFrame, step: int, windows: Windows
) -> pd.DataFrame:
    """The events as the breaks up to ``step`` make them (nothing later is used):
    an event over by then is as in ``events``; one still going on is clustered
    again from its breaks so far, which may split it (a later break may be what
    linked them).  Ordered by onset."""
    over = events[events["end_step"] <= step]
    going_on = events.loc[(events["onset_step"] <= step) & (events["end_step"] > step), "event"]
    partial = breaks[np.isin(labels, going_on.to_numpy()) & (breaks["step"] <= step).to_numpy()]
    if not len(partial):
        return over
    partial_labels = cluster_breaks(
        partial[["x", "y", "z"]].to_numpy(), partial["time"].to_numpy(), windows
    )
    parts = events_of(partial, partial_labels)
    return pd.concat([over, parts], ignore_index=True).sort_values("onset", kind="stable")
