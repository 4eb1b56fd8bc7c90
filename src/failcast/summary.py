"""``results/SUMMARY.md``: what a user of the study reads first.

Written by ``rule all`` from the study's own tables (paper design): the
headline scores beside the paper's, the aims met per verification run, the
four sandstones in brief (Tables 1-4), a link to every figure and table with
what it is, and the environment the results came from.

The scores open the page, one table each, in the order of ``SCORE_TABLES``:
a new table of scores (the catalogue feature set beside the paper's, say) is one
entry there, a title and a function of the summary's inputs, plus its file
among the rule's inputs.
"""

from __future__ import annotations

import fnmatch
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from failcast import paper
from failcast.atomic import write_text
from failcast.learning import formatted_mean_std
from failcast.quantities import DEFAULT_FEATURE_SET, TARGETS
from failcast.study import paper_test_name

# the project's aim for every verification run, R² until failure (docs/learning.md):
# as good as the paper's weakest axial-stress test, and better than chance for time
AIMS = {"axial_stress": 0.75, "time_to_failure_ms": 0.5}
# the macro-parameters of Tables 1-4 shown in brief, as the rock tables name them
BRIEF = ("E", "UCS", "Poisson's ratio")
# what each output is: a pattern of its name (or, with a slash, of its path under
# results/) and its description; the first match wins
DESCRIPTIONS = [
    ("sample_*.png", "the sample before and after failure, with its bonds (Figs. 1, 3, 5, 7)"),
    (
        "stress_strain_*.png",
        "stress-strain curves with the laboratory E and UCS (Figs. 2, 4, 6, 8)",
    ),
    ("features_*.png", "the seven pseudo-AE features against strain and time to failure"),
    ("moving_window.png", "the moving time window, drawn from a run (Fig. 9)"),
    ("predicted_vs_actual.png", "test-set predictions against the truth, by rock (Fig. 10)"),
    ("shap_*.png", "mean |SHAP| and SHAP values per checkpoint of one feature set (Fig. 11)"),
    ("verification_axial_stress_*.png", "one rock's verification runs, axial stress (Fig. 12)"),
    (
        "verification_time_to_failure_ms_*.png",
        "one rock's verification runs, time to failure (Fig. 13)",
    ),
    (
        "table_*",
        "the rock's Table 1-4: geometry, micro- and macro-parameters beside the laboratory's",
    ),
    ("metrics.*", "test-set R², MAE, MSE per feature set, target and protocol (Section 3.3)"),
    ("cross_validation.*", "cross-validation scores of the best parameters, every kind"),
    ("skill.*", "every learner beside the rock clock: median and worst per-run skill"),
    ("skill_runs.*", "every run's R² and skill against the rock clock, per protocol"),
    ("horizons.*", "time-to-failure error by quarter of the run's life"),
    ("test_set.*", "the test-set scores of the forests beside the baselines"),
    ("verification.*", "every verification run scored, per model (Section 3.5)"),
    ("verification_summary.*", "median and range of the per-run verification R²"),
    ("intervals.*", "coverage of the prediction intervals on the verification runs"),
    ("paper_vs_failcast.*", "the paper's numbers beside failcast's"),
    ("failure_definitions.*", "the definitions of failure compared, and the one chosen"),
    ("feature_sets.*", "the paper's seven features beside the other feature sets"),
    ("shap.*", "mean absolute SHAP per feature, with the paper's rank"),
    ("transfer.*", "one forest across rocks, with and without rock descriptors"),
    ("calibration/*.json", "the rock's calibration: its micro-parameters and every iteration"),
    ("*/environment.json", "pip freeze, the engine build and the platform of the results"),
]


@dataclass(frozen=True)
class SummaryInputs:
    """What the summary is made from, read: the paper design's tables and records."""

    metrics: pd.DataFrame
    verification: pd.DataFrame
    rock_tables: dict[str, pd.DataFrame]  # rock id -> its Table 1-4 (CSV)
    environment: dict
    rocks: dict  # the config's rocks (name, paper.number)
    outputs: list[Path]  # every file the study made, relative to results/
    skill: pd.DataFrame  # tables/skill.csv: every learner beside the rock clock


def test_set_scores(inputs: SummaryInputs) -> tuple[pd.DataFrame, str]:
    """Test-set R² of the paper's features beside the paper's, both protocols."""
    metrics = inputs.metrics[inputs.metrics.features == DEFAULT_FEATURE_SET]
    rows = []
    for target, reported in paper.TEST_METRICS.items():
        row = {"target": TARGETS[target].label, "paper": formatted_mean_std(*reported["r2"])}
        for protocol, label in (
            ("random", "random split (the paper's)"),
            ("grouped", "grouped by run"),
        ):
            found = metrics[(metrics.target == target) & (metrics.protocol == protocol)]
            row[f"failcast, {label}"] = (
                formatted_mean_std(found.test_r2_mean.iloc[0], found.test_r2_std.iloc[0])
                if len(found)
                else ""
            )
        rows.append(row)
    repeats = int(metrics.repeats.max()) if len(metrics) else 0
    return pd.DataFrame(rows), f"The paper's seven features; {repeats} splits (metrics.md)."


def verification_scores(inputs: SummaryInputs) -> tuple[pd.DataFrame, str]:
    """Per verification run, R² until failure (paper's features, random protocol)
    beside the paper's, and whether it meets the aim."""
    scores = inputs.verification[
        (inputs.verification.features == DEFAULT_FEATURE_SET)
        & (inputs.verification.protocol == "random")
        & (inputs.verification.span == "until failure")
    ]
    rows = []
    for run in sorted(scores.run.unique()):
        test = paper_test_name(inputs.rocks, run)
        row = {"test": test or "", "run": run}
        for target, aim in AIMS.items():
            found = scores[(scores.run == run) & (scores.target == target)]
            r2 = float(found.r2.iloc[0])
            reported = paper.VERIFICATION_R2[target].get(test)
            row[f"{TARGETS[target].label} R²"] = f"{r2:.3f}"
            row[f"{TARGETS[target].label}, paper"] = "" if reported is None else f"{reported:.3f}"
            row[f"≥ {aim}"] = "yes" if r2 >= aim else "**no**"
        rows.append(row)
    table = pd.DataFrame(rows)
    return table, aims_line(table)


# the learners the summary sets beside each other: the baseline without pseudo-AE,
# the strongest forest without it, and the paper's forest on its own target
BASELINE_ROWS = ("rock clock", "strain forest", "paper forest")
# the protocols, a row each: new runs of the training's rocks, then the verification
BASELINE_PROTOCOLS = ("held-out runs", "verification")


def baseline_scores(inputs: SummaryInputs) -> tuple[pd.DataFrame, str]:
    """Per-run R² of the paper's forest beside the rock clock and the strain forest,
    which see no pseudo-AE: median and worst run, and on how many runs each beats
    the clock."""
    skill = inputs.skill[
        inputs.skill.protocol.isin(BASELINE_PROTOCOLS)
        & (inputs.skill.population == "all runs")
        & inputs.skill.learner.isin(BASELINE_ROWS)
    ]
    rows = []
    for protocol in BASELINE_PROTOCOLS:
        for target, scored in skill[skill.protocol == protocol].groupby("scored_as"):
            row = {"protocol": protocol, "target": TARGETS[target].label}
            for learner in BASELINE_ROWS:
                found = scored[scored.learner == learner].iloc[0]
                row["runs"] = found.runs
                beats = "" if learner == "rock clock" else f"; beats it on {found.beats_clock}"
                row[learner] = f"{found.median_r2:.3f} (worst {found.worst_r2:.3f}{beats})"
            rows.append(row)
    note = (
        "Median per-run R² until failure (worst run; runs on which a learner beats the "
        "rock clock, its mean training curve at the same checkpoint). The clock and the "
        "strain forest see no pseudo-AE (skill.md, docs/evaluation.md)."
    )
    return pd.DataFrame(rows), note


# the summary's tables of scores, in order (see the module's notes): a title and a
# function of the inputs giving the table and a line beneath it
SCORE_TABLES: list[tuple[str, Callable[[SummaryInputs], tuple[pd.DataFrame, str]]]] = [
    ("Test-set R² (mean ± std over the repeated 80/20 splits)", test_set_scores),
    (
        "Verification runs: R² until failure, and the aims "
        + " and ".join(f"{TARGETS[t].label} ≥ {aim}" for t, aim in AIMS.items()),
        verification_scores,
    ),
    ("Beside baselines without pseudo-AE", baseline_scores),
]


def aims_line(verification: pd.DataFrame) -> str:
    """Which verification runs meet every aim, which miss one, as a sentence."""
    aim_columns = [c for c in verification.columns if c.startswith("≥ ")]
    met = verification[aim_columns].eq("yes").all(axis=1)
    named = verification.test.where(verification.test != "", verification.run)
    return (
        f"Aims met on {int(met.sum())} of {len(met)} verification runs "
        f"({', '.join(named[met]) or 'none'}); missed on {', '.join(named[~met]) or 'none'}."
    )


def rocks_in_brief(inputs: SummaryInputs) -> pd.DataFrame:
    """Tables 1-4 in a row per rock: particles, and E, UCS and Poisson's ratio of the
    training runs beside the laboratory range, with how many fall inside."""
    rows = []
    for rock_id, table in inputs.rock_tables.items():
        quantity = table.set_index("quantity")
        row = {
            "rock": f"{rock_id}: {inputs.rocks[rock_id]['name']}",
            "particles": quantity.loc["particles", "failcast"],
        }
        for name in BRIEF:
            found = quantity.loc[name]
            inside = found["failcast runs inside lab range"]
            row[f"{name} ({found.unit})"] = (
                f"{found.failcast} (lab {found.laboratory}; inside: {inside})"
            )
        rows.append(row)
    return pd.DataFrame(rows).fillna("")


def output_links(outputs: list[Path]) -> str:
    """A Markdown list of every output, by folder: one line per table with its
    formats, one per figure, and the runs of a design in one line."""
    runs: dict[Path, set[str]] = {}
    items: dict[tuple[Path, str], list[Path]] = {}
    for path in outputs:
        if "runs" in path.parts[:-1]:
            at = path.parts.index("runs")
            runs.setdefault(Path(*path.parts[: at + 1]), set()).add(path.parts[at + 1])
        else:
            items.setdefault((path.parent, path.stem), []).append(path)
    lines, folder = [], None
    for (parent, stem), paths in sorted(
        items.items(), key=lambda item: (str(item[0][0]), item[0][1])
    ):
        if parent != folder:
            folder = parent
            lines.append(f"\n**{folder}/**\n")
        formats = ", ".join(f"[{p.suffix[1:]}]({p.as_posix()})" for p in sorted(paths))
        what = _description(paths[0])
        lines.append(f"- {stem} ({formats})" + (f": {what}" if what else ""))
    for folder, names in sorted(runs.items()):
        lines.append(
            f"\n**{folder}/**: {len(names)} runs, each a folder of checkpoints.parquet "
            "(a row per checkpoint) and macro.json (E, UCS, Poisson's ratio, failure ...)"
        )
    return "\n".join(lines).lstrip("\n")


def _description(path: Path) -> str:
    return next(
        (
            text
            for pattern, text in DESCRIPTIONS
            if fnmatch.fnmatch(path.as_posix() if "/" in pattern else path.name, pattern)
        ),
        "",
    )


def environment_lines(environment: dict) -> str:
    engine, platform = environment["engine"], environment["platform"]
    return "\n".join(
        [
            f"- failcast {environment['failcast']}, engine build {engine['key']}: {engine['version']}",
            f"- Python {platform['python']} on {platform['system']}, {platform['cpus']} CPUs ({platform['cpu']})",
            f"- {len(environment['packages'])} Python packages: "
            "[paper/environment.json](paper/environment.json)",
        ]
    )


def summary_page(inputs: SummaryInputs) -> str:
    """The whole of SUMMARY.md."""
    parts = [
        "# failcast: the study at a glance (paper design)",
        "Read this first. Made by `snakemake --cores 2` from the study's own tables, "
        "linked below; what each score means is in docs/learning.md. "
        "`snakemake --report results/report.html` gathers the figures and tables.",
    ]
    for title, scores in SCORE_TABLES:
        table, note = scores(inputs)
        parts += [f"## {title}", table.to_markdown(index=False), note]
    parts += [
        "## The four sandstones (Tables 1-4 in brief; training runs)",
        rocks_in_brief(inputs).to_markdown(index=False),
        "## Every figure and table",
        output_links(inputs.outputs),
        "## Where the results came from",
        environment_lines(inputs.environment),
    ]
    return "\n\n".join(parts) + "\n"


def write_summary(inputs: SummaryInputs, path: Path | str) -> None:
    write_text(Path(path), summary_page(inputs))
