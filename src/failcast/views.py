"""Views of one sample before and after failure, with its bonds (the paper's Figs. 1, 3, 5, 7)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from mpl_toolkits.mplot3d.art3d import Line3DCollection

from failcast.datafile import BondedSpheres, read_data_file
from failcast.figures.common import PRINT_WIDTH, new_figure, save, styled


def _particles(axes, spheres: BondedSpheres, colour_by: np.ndarray, label: str, vmax: float):
    x, y, z = (spheres.positions * 1e3).T
    # marker area grows with the sphere's cross-section; scaled to the figure
    sizes = (spheres.radii / spheres.radii.max()) ** 2 * 40
    points = axes.scatter(
        x,
        y,
        z,
        s=sizes,
        c=colour_by,
        cmap="viridis",
        vmin=0,
        vmax=vmax,
        depthshade=False,
        linewidths=0,
    )
    # beside the panel, not carved out of it: the four panels keep one size
    axes.figure.colorbar(points, cax=axes.inset_axes([1.05, 0.2, 0.04, 0.6]), label=label)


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
    axes.set_title(title)


@styled
def _broken_bonds(axes, breaks: pd.DataFrame):
    """The broken bonds at their midpoints, coloured by when they broke."""
    x, y, z = (breaks[["x", "y", "z"]].to_numpy() * 1e3).T
    points = axes.scatter(
        x, y, z, s=6, c=breaks["time"] * 1e3, cmap="viridis", depthshade=False, linewidths=0
    )
    axes.figure.colorbar(
        points, cax=axes.inset_axes([1.05, 0.2, 0.04, 0.6]), label="break time (ms)"
    )


def sample_views(
    initial_data: Path, final_data: Path, breaks_file: Path, path: Path, title: str
) -> Path:
    """Four panels: sample and bonds before loading, sample and broken bonds after failure."""
    before, after = read_data_file(initial_data), read_data_file(final_data)
    breaks = pd.read_parquet(breaks_file)
    displacement = np.linalg.norm(after.positions - before.positions, axis=1) * 1e6
    # constrained layout cannot see where a 3D axes' labels fall: fixed margins
    figure = new_figure(PRINT_WIDTH, 7.0, layout=None)
    figure.subplots_adjust(left=0.01, right=0.9, bottom=0.02, top=0.9, wspace=0.35, hspace=0.12)
    panels = [figure.add_subplot(2, 2, k, projection="3d") for k in range(1, 5)]
    for panel in panels:
        panel.set_box_aspect((1, 1, 1.6), zoom=0.85)
    radius_um = before.radii * 1e6
    _particles(panels[0], before, radius_um, "radius (µm)", radius_um.max())
    _frame(panels[0], before, f"(A) before loading: {len(before.radii)} particles")
    _bonds(panels[1], before, "tab:blue")
    _frame(panels[1], before, f"(B) bonds before loading: {len(before.bonds)}")
    _particles(panels[2], after, displacement, "displacement (µm)", np.percentile(displacement, 99))
    _frame(panels[2], before, "(C) just after failure")
    _broken_bonds(panels[3], breaks)
    _frame(panels[3], before, f"(D) broken bonds: {len(breaks)} of {len(before.bonds)}")
    figure.suptitle(title)
    return save(figure, path)
