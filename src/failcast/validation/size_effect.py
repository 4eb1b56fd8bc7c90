"""Does the sample's size change what it does?  One rock at several linear sizes.

The paper compressed 5 mm x 20 mm cylinders because DEM was too slow for
laboratory ones, and relied on a size-independence result (its reference
[18]: 5 mm x 20 mm behaves like 18.75 mm x 75 mm, 3.75 times the linear
size).  ``snakemake --cores 2 size_effect`` tests that claim:

- the rock's cylinder at each scale of ``size_effect.sizes`` (radius and height
  times the scale, the grains unchanged, so the particle count grows with the
  cube of the scale), packed by the study's packer for ``seeds`` packing seeds;
- each compressed on ``size_effect.ranks`` MPI ranks with the rock's calibrated
  micro-parameters, at the study's strain rate: the platen speed grows with
  the scale (the time step, set by the smallest grain, stays the same);
- a table of E, UCS, Poisson's ratio and critical strain against size (mean and
  spread over the seeds, change against the smallest size, run times), with the
  packings' solid fraction and coordination number, which the cylinder's wall
  changes most in the smallest samples, and a
  figure of the stress and the seven features against strain.

One packing is one realisation of a random sample: a difference between sizes
means something only against the spread between seeds of one size, which the
table sets beside it.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import pandas as pd

from failcast.atomic import write_text
from failcast.outputs import read_json, read_parquet
from failcast.quantities import FEATURES, axis_role

# the macro-properties compared across sizes: column, heading, scale to the unit
PROPERTIES = [
    ("youngs_modulus", "E (GPa)", 1e-9),
    ("ucs", "UCS (MPa)", 1e-6),
    ("poisson_ratio", "Poisson's ratio", 1.0),
    ("critical_strain", "critical strain (%)", 100.0),
]


def scale_label(scale: float) -> str:
    """How a scale is written in paths and tables: 1, 1.5, 3.75."""
    return f"{scale:g}"


def planned_runs(settings: dict) -> list[tuple[str, int]]:
    """(scale label, packing seed) of every run of the config's ``size_effect`` section:
    seeds 1 to ``seeds`` at each size."""
    return [
        (scale_label(size["scale"]), seed)
        for size in settings["sizes"]
        for seed in range(1, size["seeds"] + 1)
    ]


def scaled_geometry(geometry: dict, scale: float) -> dict:
    """A rock's geometry with the cylinder's radius and height times ``scale``, the grains kept."""
    return {**geometry, "radius": geometry["radius"] * scale, "height": geometry["height"] * scale}


def scaled_loading(loading_settings: dict, scale: float) -> dict:
    """The loading at the same strain rate on a cylinder ``scale`` times as tall."""
    return {**loading_settings, "platen_speed": loading_settings["platen_speed"] * scale}


def run_rows(summaries: list[dict]) -> pd.DataFrame:
    """One row per run: its scale, seed, size, macro-properties and costs."""
    rows = []
    for summary in summaries:
        sample = summary["sample"]
        core_seconds = summary["wall_time"] * summary["ranks"]
        rows.append(
            {
                "scale": summary["scale"],
                "seed": sample["seed"],
                "diameter_mm": 2e3 * sample["radius"],
                "height_mm": 1e3 * sample["height"],
                "particles": summary["particles"],
                "bonds": summary["bonds"],
                "solid_fraction": summary["solid_fraction"],
                "coordination_number": summary["coordination_number"],
                **{name: summary[name] for name, _, _ in PROPERTIES},
                "steps": summary["steps"],
                "ranks": summary["ranks"],
                "wall_time_s": summary["wall_time"],
                "core_us_per_particle_step": 1e6
                * core_seconds
                / (summary["particles"] * summary["steps"]),
            }
        )
    return pd.DataFrame(rows).sort_values(["scale", "seed"], ignore_index=True)


def size_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Per size: the mean and spread over its seeds of each property, its change
    against the smallest size's mean, and the run costs."""
    smallest = runs[runs.scale == runs.scale.min()]
    rows = []
    for scale, group in runs.groupby("scale", sort=True):
        row = {
            "scale": scale_label(scale),
            "diameter x height (mm)": f"{group.diameter_mm.iloc[0]:.4g} x {group.height_mm.iloc[0]:.4g}",
            "particles": f"{group.particles.mean():.0f}",
            "seeds": len(group),
            # a small cylinder packs its largest grains against the wall
            "solid fraction": f"{group.solid_fraction.mean():.3f}",
            "coordination number": f"{group.coordination_number.mean():.2f}",
        }
        for name, heading, unit in PROPERTIES:
            values = group[name] * unit
            spread = f" ± {values.std(ddof=1):#.2g}" if len(group) > 1 else ""
            row[heading] = f"{values.mean():.4g}{spread}"
            change = group[name].mean() / smallest[name].mean() - 1.0
            row[f"{heading.split(' (')[0]} change"] = f"{100 * change:+.1f} %"
        row["wall time per run (s)"] = f"{group.wall_time_s.mean():.0f}"
        row["ranks"] = int(group.ranks.iloc[0])
        row["core-µs per particle-step"] = f"{group.core_us_per_particle_step.mean():.3g}"
        rows.append(row)
    return pd.DataFrame(rows)


def seed_spread(runs: pd.DataFrame) -> dict[str, float]:
    """Relative spread (standard deviation over mean) of each property between
    the seeds of the smallest size; NaN with a single seed."""
    smallest = runs[runs.scale == runs.scale.min()]
    return {
        name: float(smallest[name].std(ddof=1) / smallest[name].mean())
        if len(smallest) > 1
        else float("nan")
        for name, _, _ in PROPERTIES
    }


def verdict(runs: pd.DataFrame) -> str:
    """The largest size's change of E and UCS against the smallest's, beside the
    smallest size's seed-to-seed spread: the sentence under the table."""
    largest, smallest = runs.scale.max(), runs.scale.min()
    spread = seed_spread(runs)
    parts = []
    for name, heading, _ in PROPERTIES[:2]:
        change = (
            runs[runs.scale == largest][name].mean() / runs[runs.scale == smallest][name].mean()
            - 1.0
        )
        parts.append(
            f"{heading.split(' (')[0]} changes by {100 * change:+.1f} % "
            f"(seed spread at {scale_label(smallest)}x: {100 * spread[name]:.1f} %)"
        )
    return (
        f"From {scale_label(smallest)}x to {scale_label(largest)}x the linear size: "
        + "; ".join(parts)
        + "."
    )


def size_figure(
    checkpoints: Mapping[str, pd.DataFrame], platen_speeds: Mapping[str, float], path, title: str
) -> Path:
    """Stress and the seven features against strain, one curve per run; velocity
    features divided by the run's platen speed, which grows with the scale."""
    from failcast import figures  # matplotlib and scikit-learn: not for a config check

    scaled = {}
    for label, table in checkpoints.items():
        velocities = [f for f in FEATURES if axis_role(f) != "-"]
        scaled[label] = table.assign(**{f: table[f] / platen_speeds[label] for f in velocities})
    return figures.curves_figure(scaled, path, title, velocity_unit="/ platen speed")


def size_effect_target(
    outputs: dict[str, str], *, summaries: list[str], tables: list[str], rock_id: str
) -> pd.DataFrame:
    """The workflow's ``size_effect`` summary from the runs' ``macro.json`` and
    ``checkpoints.parquet`` files (``summaries`` and ``tables``, in one order).

    Writes ``table`` (Markdown: per size, and the largest size's change against
    the seed spread), ``csv`` (the same table), ``runs`` (CSV, one row per run)
    and ``figure``."""
    loaded = [read_json(path) for path in summaries]
    runs = run_rows(loaded)
    table = size_table(runs)
    title = f"{rock_id} at several linear sizes (same grains, same strain rate)"
    write_text(
        Path(outputs["table"]),
        f"# {title}\n\n{table.to_markdown(index=False)}\n\n{verdict(runs)}\n",
    )
    write_text(Path(outputs["csv"]), table.to_csv(index=False))
    write_text(Path(outputs["runs"]), runs.to_csv(index=False))
    labels = [
        f"{scale_label(s['scale'])}x seed {s['sample']['seed']} ({s['particles']} particles)"
        for s in loaded
    ]
    size_figure(
        {label: read_parquet(path) for label, path in zip(labels, tables)},
        {label: s["loading"]["platen_speed"] for label, s in zip(labels, loaded)},
        outputs["figure"],
        title,
    )
    return table
