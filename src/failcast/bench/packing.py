"""``failcast-bench packing``: the project's packer and GenGeo side by side on the study's rocks.

For each rock's cylinder and radius range (``rocks.*.geometry``) both packers
(``failcast.packers``) pack one sample with the config's seed; the table gives
per packer the particle count beside the paper's, the solid fraction, the
coordination number (bonds per particle by the project's bond rule,
``failcast.bonding.find_bonds`` with ``sample.gap_tolerance``), the radius
distribution (quantiles, and counts in equal bins from r_min to r_max), the
largest overlap, and the wall and CPU time of the packing (CPU time, the
process's and its subprocesses', barely depends on what else the machine
runs), with GenGeo's CPU time as a ratio to the project packer's from the
same invocation.  GenGeo packs with
the config's ``sample.gengeo`` settings, recorded in the table.

Outputs (written atomically): ``packing.md`` and ``packing.csv`` (the
table), ``packing_radii.png`` (per rock, the number of particles and the
share of the solid volume per radius bin, for both packers).
"""

from __future__ import annotations

import resource
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from failcast import config as configuration
from failcast import packers
from failcast.bonding import coordination_number, find_bonds, max_overlap
from failcast.figures.common import new_figure, save
from failcast.packing import Packing
from failcast.parameters import GenGeoSettings
from failcast.tables import write_table

QUANTILES = (0.05, 0.25, 0.5, 0.75, 0.95)
HISTOGRAM_BINS = 8
MILLIMETRE = 1e-3


@dataclass(frozen=True)
class Cylinder:
    """One rock's sample to pack (SI) and the paper's particle count for it, if any."""

    rock: str
    radius: float
    height: float
    r_min: float
    r_max: float
    paper_particles: int | None = None


def cylinders_of(config: dict, rocks: list[str] | None = None) -> list[Cylinder]:
    """The config's rocks (all, or those named) as cylinders to pack."""
    for rock in rocks or ():  # all refused before any is packed
        configuration.rock(config, rock)
    cylinders = []
    for rock in rocks or list(config["rocks"]):
        geometry = config["rocks"][rock]["geometry"]
        cylinders.append(
            Cylinder(
                rock,
                geometry["radius"],
                geometry["height"],
                geometry["r_min"],
                geometry["r_max"],
                config["rocks"][rock].get("paper", {}).get("particles"),
            )
        )
    return cylinders


def radius_histogram(
    radii: np.ndarray, r_min: float, r_max: float, weights: np.ndarray | None = None
) -> np.ndarray:
    """Sums of ``weights`` (counts if None) of radii in equal bins spanning [r_min, r_max]."""
    edges = np.linspace(r_min, r_max, HISTOGRAM_BINS + 1)
    return np.histogram(np.clip(radii, r_min, r_max), edges, weights=weights)[0]


def wall_excess(packing: Packing) -> float:
    """How far the spheres reach past the cylinder's surfaces (m; <= 0 when all are inside)."""
    axial = np.hypot(packing.positions[:, 0], packing.positions[:, 1])
    z = packing.positions[:, 2]
    return float(
        max(
            np.max(axial + packing.radii) - packing.cylinder_radius,
            np.max(packing.radii - z),
            np.max(z + packing.radii) - packing.height,
        )
    )


def cpu_seconds() -> float:
    """CPU time of this process and of its finished children (s): a subprocess's work counts."""
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.process_time() + children.ru_utime + children.ru_stime


def packing_statistics(packing: Packing, gap_tolerance: float) -> dict:
    """Count, solid fraction, coordination number, radii and how clean the packing is."""
    radii = packing.radii
    bonds = find_bonds(packing, gap_tolerance)
    return {
        "particles": int(len(radii)),
        "solid_fraction": packing.solid_fraction(),
        "coordination_number": coordination_number(len(radii), bonds),
        "mean_radius": float(radii.mean()),
        **{f"radius_q{round(100 * q):02d}": float(np.quantile(radii, q)) for q in QUANTILES},
        "max_overlap": max_overlap(packing),
        "wall_excess": wall_excess(packing),
    }


def compare_packers(
    cylinders: list[Cylinder],
    seed: int,
    gap_tolerance: float,
    gengeo: GenGeoSettings,
    packer_names: tuple[str, ...] = packers.PACKERS,
) -> tuple[pd.DataFrame, dict]:
    """Pack every cylinder with every packer named (the first is the time baseline).

    Returns the table (one row per rock and packer; lengths in mm, time in s)
    and the packings themselves, keyed by (rock, packer).
    """
    rows, packings = [], {}
    for cylinder in cylinders:
        times, cpu_times = {}, {}
        for packer in packer_names:
            start, cpu_start = time.perf_counter(), cpu_seconds()
            packed = packers.pack(
                packer,
                cylinder.radius,
                cylinder.height,
                cylinder.r_min,
                cylinder.r_max,
                seed,
                gengeo,
            )
            times[packer] = time.perf_counter() - start
            cpu_times[packer] = cpu_seconds() - cpu_start
            packings[cylinder.rock, packer] = packed
            stats = packing_statistics(packed, gap_tolerance)
            paper = cylinder.paper_particles
            settings = (
                f"seed {seed}"
                if packer == "failcast"
                else "seed {seed}, insert_fails {insert_fails}, tolerance {tolerance_mm:g} mm, "
                "max_iterations {max_iterations}, old_seeding {old_seeding}".format(
                    seed=seed, **asdict(gengeo)
                )
            )
            rows.append(
                {
                    "rock": cylinder.rock,
                    "packer": packer,
                    "settings": settings,
                    "radius range (mm)": f"{cylinder.r_min / MILLIMETRE:g}-{cylinder.r_max / MILLIMETRE:g}",
                    "paper particles": paper if paper is not None else "",
                    "particles": stats["particles"],
                    "vs paper (%)": (
                        round(100 * (stats["particles"] / paper - 1), 1)
                        if paper is not None
                        else ""
                    ),
                    "solid fraction": round(stats["solid_fraction"], 3),
                    "coordination number": round(stats["coordination_number"], 2),
                    "mean radius (mm)": round(stats["mean_radius"] / MILLIMETRE, 3),
                    **{
                        f"r q{round(100 * q):02d} (mm)": round(
                            stats[f"radius_q{round(100 * q):02d}"] / MILLIMETRE, 3
                        )
                        for q in QUANTILES
                    },
                    f"particles per radius bin ({HISTOGRAM_BINS} equal bins, r_min to r_max)": " ".join(
                        str(n)
                        for n in radius_histogram(packed.radii, cylinder.r_min, cylinder.r_max)
                    ),
                    "max overlap / smaller radius": f"{stats['max_overlap']:.1e}",
                    "reach past the wall (mm)": f"{stats['wall_excess'] / MILLIMETRE:.1e}",
                    "time (s)": round(times[packer], 2),
                    "CPU time (s)": round(cpu_times[packer], 2),
                    f"CPU time / {packer_names[0]}'s": round(
                        cpu_times[packer] / cpu_times[packer_names[0]], 2
                    ),
                }
            )
    return pd.DataFrame(rows), packings


def radii_figure(cylinders: list[Cylinder], packings: dict, path: Path) -> Path:
    """Per rock: particles and share of the solid volume per radius bin, for each packer."""
    figure = new_figure(3.2 * len(cylinders), 6.0)
    axes = figure.subplots(2, len(cylinders), squeeze=False)
    for column, cylinder in enumerate(cylinders):
        edges = np.linspace(cylinder.r_min, cylinder.r_max, HISTOGRAM_BINS + 1) / MILLIMETRE
        drawn = [packer for rock, packer in packings if rock == cylinder.rock]
        for colour, packer in zip(("C0", "C1", "C2"), drawn):
            radii = packings[cylinder.rock, packer].radii
            counts = radius_histogram(radii, cylinder.r_min, cylinder.r_max)
            volume = radius_histogram(radii, cylinder.r_min, cylinder.r_max, weights=radii**3)
            axes[0][column].stairs(
                counts, edges, color=colour, lw=1.5, label=f"{packer}: {len(radii)} particles"
            )
            axes[1][column].stairs(volume / volume.sum(), edges, color=colour, lw=1.5, label=packer)
        paper = (
            f" (paper: {cylinder.paper_particles} particles)" if cylinder.paper_particles else ""
        )
        axes[0][column].set_title(f"{cylinder.rock}{paper}", fontsize=9)
        axes[0][column].set_yscale("log")
        axes[0][column].set_ylabel("particles per bin")
        axes[1][column].set_ylabel("share of solid volume")
        axes[1][column].set_xlabel("radius (mm)")
        for ax in axes[:, column]:
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7, frameon=False)
    return save(figure, path)


def packing_benchmark(
    folder: Path,
    config: dict,
    seed: int | None = None,
    rocks: list[str] | None = None,
    packer_names: tuple[str, ...] = packers.PACKERS,
) -> dict:
    """Run the comparison on the config's rocks and write its table and figure into ``folder``.

    ``seed`` defaults to the config's ``sample.seed``, ``rocks`` to all.
    """
    sample = config["sample"]
    cylinders = cylinders_of(config, rocks)
    seed = sample["seed"] if seed is None else seed
    gengeo = GenGeoSettings(**sample["gengeo"])
    table, packings = compare_packers(
        cylinders, seed, sample["gap_tolerance"], gengeo, packer_names
    )
    title = (
        f"Packers side by side: seed {seed}, bonds at gap <= {sample['gap_tolerance']:g} x "
        f"smaller radius"
    )
    write_table(table, folder / "packing.md", folder / "packing.csv", title=title)
    radii_figure(cylinders, packings, folder / "packing_radii.png")
    return {
        "title": title,
        "rows": table.to_dict(orient="records"),
        "markdown": table.to_markdown(index=False),
    }
