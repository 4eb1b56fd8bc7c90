"""Tables matching the paper's: per rock (Tables 1-4), and the paper's numbers beside ours."""

from __future__ import annotations

from html import escape as html_escape
from pathlib import Path

import numpy as np
import pandas as pd

from failcast.atomic import write_text
from failcast.study import paper_test_name

# macro-property: (label, unit, scale from SI to the unit)
MACRO = {
    "youngs_modulus": ("E", "GPa", 1e-9),
    "ucs": ("UCS", "MPa", 1e-6),
    "poisson_ratio": ("Poisson's ratio", "-", 1.0),
    "critical_strain": ("critical strain", "%", 100.0),
}
MICRO = {
    "E_b": ("E_b", "MPa", 1e-6),
    "nu_b": ("nu_b", "-", 1.0),
    "c_b": ("c_b", "MPa", 1e-6),
    "tan_phi_b": ("tan phi_b", "-", 1.0),
    "stiffness_ratio": ("stiffness ratio k_n/k_s", "-", 1.0),
}


def _span(values, scale: float, digits: int = 4) -> str:
    values = np.asarray(values, dtype=float) * scale
    low, high = values.min(), values.max()
    if np.isclose(low, high, rtol=1e-9):
        return f"{low:.{digits}g}"
    return f"{low:.{digits}g} - {high:.{digits}g}"


def _inside_mask(values, bounds) -> np.ndarray:
    low, high = bounds
    values = np.asarray(values, dtype=float)
    # a single laboratory value ("~0.52 %") is given as [v, v]: allow 10 % around it
    if low == high:
        low, high = 0.9 * low, 1.1 * high
    return (values >= low) & (values <= high)


def _inside(values, bounds) -> str:
    if bounds is None:
        return ""
    inside = _inside_mask(values, bounds)
    return "all" if inside.all() else f"{inside.sum()} of {len(inside)}"


def _outside(summaries: list[dict], name: str, bounds) -> str:
    """The runs whose ``name`` lies outside ``bounds``, by run id."""
    if bounds is None:
        return ""
    inside = _inside_mask([s[name] for s in summaries], bounds)
    return ", ".join(s.get("run", "?") for s, ok in zip(summaries, inside) if not ok)


def rock_table(rock: dict, summaries: list[dict]) -> pd.DataFrame:
    """The paper's Table 1-4 for one rock, over its training runs, with the runs
    whose macro-parameters fall outside the laboratory ranges named."""
    geometry, lab, paper = rock["geometry"], rock["laboratory"], rock.get("paper", {})
    # both platens close: the stroke rate is twice a platen's speed (the paper's
    # "0.2 mm/s" is in its mm-ms units: 0.2 mm/ms = 0.2 m/s)
    stroke = [2 * s["loading"]["platen_speed"] for s in summaries]
    rows = [
        ("geometry", "cylinder height", "mm", "", "", f"{geometry['height'] * 1e3:g}", ""),
        ("geometry", "cylinder radius", "mm", "", "", f"{geometry['radius'] * 1e3:g}", ""),
        (
            "geometry",
            "particle radii",
            "mm",
            "",
            "",
            f"{geometry['r_min'] * 1e3:g} - {geometry['r_max'] * 1e3:g}",
            "",
        ),
        (
            "geometry",
            "particle density",
            "kg/m^3",
            _span(lab.get("density", [np.nan] * 2), 1),
            "",
            f"{geometry['density']:g}",
            _inside([geometry["density"]], lab.get("density")),
        ),
        (
            "geometry",
            "particles",
            "-",
            "",
            str(paper.get("particles", "")),
            _span([s["particles"] for s in summaries], 1, 6),
            "",
        ),
        ("geometry", "bonds", "-", "", "", _span([s["bonds"] for s in summaries], 1, 6), ""),
        (
            "geometry",
            "solid fraction",
            "-",
            "",
            "",
            _span([s["solid_fraction"] for s in summaries], 1, 3),
            "",
        ),
        (
            "geometry",
            "time step",
            "s",
            "",
            f"{paper['time_step']:.4g}" if "time_step" in paper else "",
            _span([s["time_step"] for s in summaries], 1, 4),
            "",
        ),
        ("geometry", "stroke rate", "m/s", "", "0.2", _span(stroke, 1, 3), ""),
        (
            "geometry",
            "run time (one core)",
            "s",
            "",
            f"{paper.get('computational_time', '')}",
            _span([s["wall_time"] for s in summaries], 1, 3),
            "",
        ),
    ]
    rows = [(*row, "") for row in rows]
    for name, (label, unit, scale) in MICRO.items():
        paper_value = _span(paper[name], scale) if name in paper else ""
        rows.append(
            (
                "micro-parameters",
                label,
                unit,
                "",
                paper_value,
                _span([s["micro"][name] for s in summaries], scale),
                "",
                "",
            )
        )
    for name, (label, unit, scale) in MACRO.items():
        values = [s[name] for s in summaries]
        rows.append(
            (
                "macro-parameters",
                label,
                unit,
                _span(lab[name], scale) if name in lab else "",
                _span(paper[name], scale) if name in paper else "",
                _span(values, scale),
                _inside(values, lab.get(name)),
                _outside(summaries, name, lab.get(name)),
            )
        )
    return pd.DataFrame(
        rows,
        columns=[
            "group",
            "quantity",
            "unit",
            "laboratory",
            "paper (ESyS)",
            "failcast",
            "failcast runs inside lab range",
            "runs outside",
        ],
    )


HTML_STYLE = (
    "body{font-family:sans-serif;font-size:14px;margin:1em}"
    "table{border-collapse:collapse}th,td{padding:3px 8px;border-bottom:1px solid #ddd}"
    "th{text-align:left;background:#f4f4f4}tr:hover td{background:#f9f9f9}"
)


def write_table(
    table: pd.DataFrame, markdown: Path, csv: Path, title: str = "", html: Path | None = None
) -> None:
    """A table as Markdown (titled), CSV and, if ``html`` is given, a standalone HTML
    page, the form ``snakemake --report`` shows (its viewer does not render Markdown)."""
    heading = f"# {title}\n\n" if title else ""
    write_text(Path(markdown), heading + table.to_markdown(index=False) + "\n")
    write_text(Path(csv), table.to_csv(index=False))
    if html is not None:
        write_text(Path(html), html_page(table, title))


def html_page(table: pd.DataFrame, title: str) -> str:
    escaped = html_escape(title)
    body = table.to_html(index=False, border=0, na_rep="", escape=True)
    return (
        f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>{escaped}</title>'
        f"<style>{HTML_STYLE}</style></head>\n<body><h1>{escaped}</h1>\n{body}\n</body></html>\n"
    )


def _mean_std(mean: float, std: float, scale: float = 1.0) -> str:
    return f"{mean * scale:.3g} ± {std * scale:.2g}"


def paper_vs_failcast(
    metrics: pd.DataFrame, verification: pd.DataFrame, summaries: list[dict], config: dict
) -> pd.DataFrame:
    """Like beside like: the paper's Section 3.3 test-set metrics beside our test-set
    metrics (mean ± std over repeated splits, the paper's seven features), its
    Section 3.5 verification R² beside ours per run (until failure, as the paper
    predicts), and each rock's macro-properties."""
    from failcast import paper

    rows = []
    metrics = metrics[metrics.features == "paper"]
    for target, reported in paper.TEST_METRICS.items():
        for metric, (mean, std) in reported.items():
            row = {
                "section": "3.3 test-set metrics",
                "item": f"{target} {metric.upper()}",
                "paper": _mean_std(mean, std),
            }
            for protocol in ("random", "grouped"):
                found = metrics[(metrics.target == target) & (metrics.protocol == protocol)]
                row[f"failcast ({protocol} split)"] = (
                    _mean_std(
                        found[f"test_{metric}_mean"].iloc[0], found[f"test_{metric}_std"].iloc[0]
                    )
                    if len(found)
                    else ""
                )
            rows.append(row)
    verification = verification[
        (verification.features == "paper") & (verification.span == "until failure")
    ]
    # the paper's test names (test11 ... test42) through each rock's paper.number
    paper_names = verification.run.map(lambda run: paper_test_name(config["rocks"], run))
    for target, reported in paper.VERIFICATION_R2.items():
        for test, value in reported.items():
            row = {
                "section": "3.5 verification R² (until failure)",
                "item": f"{target} {test}",
                "paper": f"{value:.3g}",
            }
            for protocol in ("random", "grouped"):
                found = verification[
                    (verification.target == target)
                    & (verification.protocol == protocol)
                    & (paper_names == test)
                ]
                row[f"failcast ({protocol} split)"] = (
                    f"{found.r2.iloc[0]:.3g}" if len(found) else ""
                )
            rows.append(row)
    for rock_id, rock in config["rocks"].items():
        runs = [s for s in summaries if s.get("rock") == rock_id]
        for name, (label, unit, scale) in MACRO.items():
            if not runs:
                continue
            rows.append(
                {
                    "section": f"{rock_id} macro-parameters",
                    "item": f"{label} ({unit})",
                    "paper": _span(rock["paper"][name], scale)
                    if name in rock.get("paper", {})
                    else "",
                    "failcast": _span([s[name] for s in runs], scale),
                    "laboratory": _span(rock["laboratory"][name], scale)
                    if name in rock["laboratory"]
                    else "",
                }
            )
    return pd.DataFrame(rows).fillna("")


def design_comparison(
    metrics: dict[str, pd.DataFrame],
    verification: dict[str, pd.DataFrame],
    summaries: dict[str, list[dict]],
    config: dict,
) -> pd.DataFrame:
    """The study's answers under each design side by side: learning scores,
    per-run verification R² (median and worst), and per rock the particle counts
    and the training runs inside the laboratory ranges.

    Each argument maps a design name to that design's metrics table, verification
    table and run summaries."""
    designs = list(metrics)
    # like the paper: its seven features; verification until failure
    metrics = {d: table[table.features == "paper"] for d, table in metrics.items()}
    verification = {
        d: table[(table.features == "paper") & (table.span == "until failure")]
        for d, table in verification.items()
    }
    rows = []
    for target in metrics[designs[0]].target.unique():
        for protocol in ("random", "grouped"):
            row = {
                "section": "test-set R² (repeated 80/20 splits)",
                "item": f"{target}, {protocol} split",
            }
            for design in designs:
                found = metrics[design][
                    (metrics[design].target == target) & (metrics[design].protocol == protocol)
                ]
                row[design] = (
                    _mean_std(found.test_r2_mean.iloc[0], found.test_r2_std.iloc[0])
                    if len(found)
                    else ""
                )
            rows.append(row)
            row = {
                "section": "verification R² per run (until failure)",
                "item": f"{target}, {protocol} split",
            }
            for design in designs:
                scores = verification[design][
                    (verification[design].target == target)
                    & (verification[design].protocol == protocol)
                ].r2
                row[design] = (
                    f"median {scores.median():.3g}, worst {scores.min():.3g}" if len(scores) else ""
                )
            rows.append(row)
    for rock_id, rock in config["rocks"].items():
        training = {
            design: [
                s
                for s in summaries[design]
                if s.get("rock") == rock_id and s.get("split") == "training"
            ]
            for design in designs
        }
        row = {"section": f"{rock_id} samples", "item": "particles (training runs)"}
        row.update(
            {
                design: _span([s["particles"] for s in runs], 1, 6) if runs else ""
                for design, runs in training.items()
            }
        )
        rows.append(row)
        for name, (label, _, _) in MACRO.items():
            if name not in rock["laboratory"] or name == "critical_strain":
                continue
            row = {
                "section": f"{rock_id} samples",
                "item": f"training runs with {label} inside the laboratory range",
            }
            row.update(
                {
                    design: _inside([s[name] for s in runs], rock["laboratory"][name])
                    if runs
                    else ""
                    for design, runs in training.items()
                }
            )
            rows.append(row)
    return pd.DataFrame(rows)
