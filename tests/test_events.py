"""AE events from bond breaks: clustering windows, magnitudes, b-values, causal intervals."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from failcast.catalogue import BREAK_COLUMNS, column_units, write_documented
from failcast.events import (
    EventSettings,
    Windows,
    cluster_breaks,
    events_of,
    magnitude,
    windows_of,
)
from failcast.figures.events import (
    crack_map_figure,
    crack_plane_axes,
    magnitude_figure,
    seismicity_figure,
)
from failcast.seismicity import (
    aki_b_value,
    b_value,
    completeness_magnitude,
    interval_statistics,
    localisation,
)
from test_figures import drawn  # noqa: F401 (autouse: every figure at its print size)

WINDOWS = Windows(radius=1.0e-3, time=1.0e-6)


def breaks_table(points, times, energies=None, modes=None, dt=1.0e-8) -> pd.DataFrame:
    """Breaks at ``points`` (m) and ``times`` (s), sorted by time, steps of ``dt``."""
    points, times = np.asarray(points, dtype=float), np.asarray(times, dtype=float)
    count = len(times)
    table = pd.DataFrame(
        {
            "step": np.round(times / dt).astype(int),
            "time": times,
            "tag_a": np.arange(count),
            "tag_b": np.arange(count) + count,
            "x": points[:, 0],
            "y": points[:, 1],
            "z": points[:, 2],
            "mode": modes if modes is not None else ["tension"] * count,
            "energy": energies if energies is not None else np.full(count, 1.0e-6),
        }
    )
    return table.sort_values(["step", "tag_a"], ignore_index=True)


def events_of_two(distance: float, delay: float) -> int:
    breaks = breaks_table([[0, 0, 0], [distance, 0, 0]], [1e-5, 1e-5 + delay])
    labels = cluster_breaks(breaks[["x", "y", "z"]].to_numpy(), breaks["time"].to_numpy(), WINDOWS)
    return len(set(labels))


@pytest.mark.parametrize(
    "distance, delay, expected",
    [
        (0.9e-3, 0.9e-6, 1),  # inside both windows: one event
        (1.1e-3, 0.0, 2),  # too far apart, at once
        (0.0, 1.1e-6, 2),  # at one place, too late
        (1.1e-3, 1.1e-6, 2),
    ],
)
def test_clustering_joins_breaks_inside_both_windows_and_separates_the_others(
    distance, delay, expected
):
    assert events_of_two(distance, delay) == expected


def test_a_crack_running_on_stays_one_event_while_each_break_is_near_the_last():
    # single linkage: the ends are 2.7 radii and 2.7 windows apart
    steps = np.arange(4)
    breaks = breaks_table(
        np.column_stack([0.9e-3 * steps, 0 * steps, 0 * steps]), 1e-5 + 0.9e-6 * steps
    )
    separate = breaks_table([[5e-3, 0, 0]], [1.2e-5])
    both = pd.concat([breaks, separate]).sort_values("time", ignore_index=True)
    labels = cluster_breaks(both[["x", "y", "z"]].to_numpy(), both["time"].to_numpy(), WINDOWS)
    events = events_of(both, labels)
    assert list(events["breaks"]) == [4, 1]  # numbered by onset
    assert list(events["event"]) == [0, 1]


def test_an_event_sums_its_breaks_energy_and_takes_their_mean_location_and_main_mode():
    points = [[0, 0, 0], [0.5e-3, 0, 0], [0, 0.5e-3, 0]]
    breaks = breaks_table(
        points,
        [1e-5, 1.05e-5, 1.1e-5],
        energies=[1.0, 2.0, 7.0],
        modes=["shear", "tension", "shear"],
    )
    labels = cluster_breaks(breaks[["x", "y", "z"]].to_numpy(), breaks["time"].to_numpy(), WINDOWS)
    event = events_of(breaks, labels).iloc[0]
    assert event["breaks"] == 3
    assert event["energy"] == pytest.approx(10.0)
    # Gutenberg & Richter's energy magnitude: 10 J is magnitude 2/3 - 3.2
    assert event["magnitude"] == pytest.approx(2 / 3 - 3.2)
    assert (event["x"], event["y"]) == pytest.approx((0.5e-3 / 3, 0.5e-3 / 3))
    assert event["mode"] == "shear"
    assert event["onset"] == 1e-5 and event["duration"] == pytest.approx(0.1e-5)


def test_the_energy_magnitude_grows_by_two_thirds_per_decade_of_energy():
    assert magnitude([1.0, 1e3]) == pytest.approx([-3.2, -1.2])


def test_the_windows_scale_with_the_grains_and_the_bar_wave_speed():
    windows = windows_of(EventSettings(radius=2.0, window=1.0), 0.5e-3, 25.0e9, 2500.0)
    assert windows.radius == pytest.approx(1.0e-3)
    assert windows.time == pytest.approx(1.0e-3 / np.sqrt(1.0e7))  # 1 mm at 3162 m/s


def gutenberg_richter(b: float, count: int, lowest: float, seed: int) -> np.ndarray:
    """Magnitudes above ``lowest`` with log10 N(>=M) = a - b M: exponential with rate b ln 10."""
    rng = np.random.default_rng(seed)
    return lowest + rng.exponential(1.0 / (b * np.log(10.0)), count)


def test_aki_estimator_recovers_b_one_within_its_standard_error():
    magnitudes = gutenberg_richter(1.0, 2000, -6.0, seed=3)
    fit = b_value(magnitudes, min_events=30)
    assert abs(fit.completeness - (-6.0 + 0.2)) <= 0.1 + 1e-9  # the first bin, corrected
    assert fit.events > 0.5 * 2000
    assert abs(fit.b - 1.0) <= fit.error


def test_aki_standard_error_covers_the_true_b_as_often_as_a_standard_error_should():
    within = [
        abs(aki_b_value(gutenberg_richter(1.0, 400, -6.0, seed), -6.0).b - 1.0)
        <= aki_b_value(gutenberg_richter(1.0, 400, -6.0, seed), -6.0).error
        for seed in range(300)
    ]
    assert 0.60 <= np.mean(within) <= 0.76  # 68 % for a normal estimate


def test_too_few_events_above_completeness_give_no_b_value():
    fit = b_value(gutenberg_richter(1.0, 20, -6.0, seed=1), min_events=30)
    assert np.isnan(fit.b) and fit.events < 30


def test_completeness_is_where_the_distribution_peaks():
    # single-bond events pile up at one magnitude, bigger events follow the law above it
    rng = np.random.default_rng(0)
    magnitudes = np.concatenate(
        [rng.normal(-6.55, 0.02, 500), gutenberg_richter(1.0, 300, -6.5, 1)]
    )
    assert completeness_magnitude(magnitudes) == pytest.approx(-6.6 + 0.2)


def test_localisation_falls_from_a_third_for_a_cloud_to_zero_for_a_plane():
    rng = np.random.default_rng(1)
    cloud = rng.uniform(-1, 1, (2000, 3))
    plane = cloud * np.array([1.0, 1.0, 0.001])
    assert localisation(cloud) == pytest.approx(1 / 3, abs=0.03)
    assert localisation(plane) < 1e-5
    assert np.isnan(localisation(cloud[:3]))


def random_breaks(count: int, seed: int) -> pd.DataFrame:
    """Breaks in bursts: a few clusters in space and time, some breaks alone."""
    rng = np.random.default_rng(seed)
    centres = rng.uniform(0, 5e-3, (count // 5, 3))
    points = centres[rng.integers(0, len(centres), count)] + rng.normal(0, 0.4e-3, (count, 3))
    times = np.sort(rng.uniform(0, 2e-4, count))
    energies = 10 ** rng.uniform(-7, -4, count)
    return breaks_table(points, times, energies)


def test_each_checkpoint_row_uses_only_the_breaks_up_to_its_step():
    breaks = random_breaks(400, seed=2)
    checkpoints = pd.DataFrame({"step": np.arange(1000, 21000, 1000)})
    checkpoints["time"] = checkpoints["step"] * 1.0e-8
    settings = EventSettings(sliding_events=40, min_events=10)

    def intervals(kept: pd.DataFrame) -> pd.DataFrame:
        labels = cluster_breaks(kept[["x", "y", "z"]].to_numpy(), kept["time"].to_numpy(), WINDOWS)
        events = events_of(kept, labels)
        return interval_statistics(kept, labels, events, checkpoints, WINDOWS, settings)

    full = intervals(breaks)
    assert full["events"].sum() == full["known_events"].iloc[-1]
    assert full["breaks"].sum() == len(breaks)
    assert full["b_value"].notna().any()
    for cut in (5000, 12000):
        early = intervals(breaks[breaks["step"] <= cut])
        rows = full["step"] <= cut
        pd.testing.assert_frame_equal(full[rows], early[rows], check_exact=True)


def test_parquet_fields_carry_their_units(tmp_path):
    frame = pd.DataFrame({"time": [1.0e-6], "energy": [2.0e-6]})
    columns = {name: BREAK_COLUMNS[name] for name in ("time", "energy")}
    write_documented(frame, columns, tmp_path / "table.parquet", {"radius_m": "0.001"})
    assert column_units(tmp_path / "table.parquet") == {"time": "s", "energy": "J"}
    pd.testing.assert_frame_equal(pd.read_parquet(tmp_path / "table.parquet"), frame)


def test_the_crack_map_finds_the_plane_the_breaks_gather_on(tmp_path):
    # breaks on the plane x cos 30 + y sin 30 = z - 5 mm, tilted about a horizontal axis
    rng = np.random.default_rng(4)
    u, v = rng.uniform(-2e-3, 2e-3, (2, 300))
    azimuth = np.radians(30.0)
    normal = np.array([np.cos(azimuth), np.sin(azimuth), -1.0]) / np.sqrt(2)
    along = np.array([-np.sin(azimuth), np.cos(azimuth), 0.0])
    down_dip = np.cross(normal, along)
    points = 5e-3 * np.array([0, 0, 1.0]) + np.outer(u, along) + np.outer(v, down_dip)
    h, view = crack_plane_axes(points)
    assert abs(h @ [np.cos(azimuth), np.sin(azimuth), 0]) == pytest.approx(1.0, abs=1e-6)
    assert view @ normal == pytest.approx(0.0, abs=1e-6)  # the plane is seen edge-on
    breaks = breaks_table(points, np.sort(rng.uniform(0, 1e-4, 300)))
    breaks = breaks.assign(radius_a=2e-4, radius_b=2e-4)
    path = crack_map_figure(breaks, 3e-3, 10e-3, 8e-5, tmp_path / "crack_map.png", "tilted")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_seismicity_and_magnitude_figures_draw_a_run(tmp_path):
    breaks = random_breaks(400, seed=5)
    checkpoints = pd.DataFrame({"step": np.arange(1000, 21000, 1000)})
    checkpoints["time"] = checkpoints["step"] * 1.0e-8
    checkpoints["stress"] = 1e6 * np.minimum(checkpoints.index, 30 - checkpoints.index)
    checkpoints["time_to_failure"] = 1.5e-4 - checkpoints["time"]
    labels = cluster_breaks(breaks[["x", "y", "z"]].to_numpy(), breaks["time"].to_numpy(), WINDOWS)
    events = events_of(breaks, labels)
    settings = EventSettings(sliding_events=40, min_events=10)
    intervals = interval_statistics(breaks, labels, events, checkpoints, WINDOWS, settings)
    for path in (
        seismicity_figure({"run": (intervals, checkpoints)}, tmp_path / "b.png", "one run"),
        magnitude_figure(events, tmp_path / "m.png", "one run", settings.min_events),
    ):
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
