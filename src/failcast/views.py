"""Views of one sample before and after failure, with its bonds (the paper's Figs. 1, 3, 5, 7)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Line3DCollection  # noqa: E402

from failcast.atomic import staged  # noqa: E402
from failcast.datafile import BondedSpheres, read_data_file  # noqa: E402


def _particles(axes, spheres: BondedSpheres, colour_by: np.ndarray, label: str, vmax: float):
    x, y, z = (spheres.positions * 1e3).T
    # marker area grows with the sphere's cross-section; scaled to the figure
    sizes = (spheres.radii / spheres.radii.max()) ** 2 * 40
    points = axes.scatter(x, y, z, s=sizes, c=colour_by, cmap="viridis", vmin=0, vmax=vmax,
                          depthshade=False, linewidths=0)
    plt.colorbar(points, ax=axes, shrink=0.6, pad=0.12, label=label)


def _bonds(axes, spheres: BondedSpheres, colour: str):
    ends = spheres.positions[spheres.bonds] * 1e3
    axes.add_collection3d(Line3DCollection(ends, colors=colour, linewidths=0.3))


def _frame(axes, reference: BondedSpheres, title: str):
    lows, highs = reference.positions.min(0) * 1e3, reference.positions.max(0) * 1e3
    centre, half = (lows + highs) / 2, (highs - lows).max() / 2 * 1.05
    for setter, c in zip((axes.set_xlim, axes.set_ylim, axes.set_zlim), centre):
        setter(c - half, c + half)
    axes.set_xlabel("x (mm)")
    axes.set_ylabel("y (mm)")
    axes.set_zlabel("z (mm)")
    axes.set_title(title, fontsize=10)


def sample_views(initial_data: Path, final_data: Path, path: Path, title: str) -> Path:
    """Four panels: sample and bonds before loading, sample and intact bonds after failure."""
    before, after = read_data_file(initial_data), read_data_file(final_data)
    displacement = np.linalg.norm(after.positions - before.positions, axis=1) * 1e6
    figure = plt.figure(figsize=(12, 10))
    panels = [figure.add_subplot(2, 2, k, projection="3d") for k in range(1, 5)]
    radius_um = before.radii * 1e6
    _particles(panels[0], before, radius_um, "radius (µm)", radius_um.max())
    _frame(panels[0], before, f"(A) sample before loading: {len(before.radii)} particles")
    _bonds(panels[1], before, "tab:blue")
    _frame(panels[1], before, f"(B) bonds before loading: {len(before.bonds)}")
    _particles(panels[2], after, displacement, "displacement (µm)", np.percentile(displacement, 99))
    _frame(panels[2], before, "(C) sample just after failure")
    _bonds(panels[3], after, "tab:red")
    broken = len(before.bonds) - len(after.bonds)
    _frame(panels[3], before, f"(D) intact bonds after failure: {len(after.bonds)} "
                              f"({broken} broken)")
    figure.suptitle(title)
    figure.tight_layout()
    with staged(path) as scratch:
        figure.savefig(scratch, format="png", dpi=120)
    plt.close(figure)
    return Path(path)
