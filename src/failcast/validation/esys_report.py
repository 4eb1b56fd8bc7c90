"""What the ESyS-Particle validation reports: its tables, checkpoints, figure and summary,
and the table of the study's switches taken one at a time toward ESyS-Particle's."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pandas as pd

from failcast import figures
from failcast.atomic import write_parquet, write_text
from failcast.calibration import rock_micro
from failcast.engine import binary_from_record
from failcast.macro import macro_properties
from failcast.parameters import (
    FORMER_STUDY,
    GenGeoSettings,
    Loading,
    MicroParameters,
    Sample,
    run_parameters,
)
from failcast.schema import default
from failcast.simulation import read_checkpoints
from failcast.tables import write_table
from failcast.validation.esys_runs import (
    ESYS_COLUMNS,
    EngineRun,
    EsysSettings,
    ensure_esys,
    run_liggghts,
    validate,
)

COMPARED = {
    "youngs_modulus": ("E (platens' strain)", "GPa", 1e-9),
    "youngs_modulus_mid": ("E (mid-sample strain)", "GPa", 1e-9),
    "ucs": ("UCS", "MPa", 1e-6),
    "poisson_ratio": ("Poisson's ratio", "-", 1.0),
    "critical_strain": ("critical strain", "%", 100.0),
    "broken_at_peak": ("broken-bond fraction at the peak", "%", 100.0),
    "broken_first_checkpoint": ("bonds broken by the first checkpoint", "-", 1.0),
    "time_step": ("time step", "s", 1.0),
    "steps": ("steps run", "-", 1.0),
    "wall_time": ("wall time", "s", 1.0),
    "core_seconds": ("core-seconds", "s", 1.0),
    "processes": ("processes (MPI ranks)", "-", 1.0),
}


def _values(run: EngineRun) -> dict[str, float]:
    return {
        **run.macro.as_dict(),
        "broken_at_peak": run.broken_at_peak,
        "youngs_modulus_mid": run.youngs_modulus_mid,
        "broken_first_checkpoint": float(run.checkpoints.broken_bonds.iloc[0]),
        "time_step": run.time_step,
        "steps": float(run.checkpoints.step.iloc[-1]),
        "wall_time": run.wall_time,
        "core_seconds": run.core_seconds,
        "processes": float(run.processes),
    }


def _significant(value: float, digits: int = 4) -> float:
    return float(f"{value:.{digits}g}")


def comparison_table(liggghts: EngineRun, esys: EngineRun) -> pd.DataFrame:
    """One row per quantity, in the stated unit: failcast's LIGGGHTS, ESyS and their
    difference (ESyS minus LIGGGHTS, and relative to LIGGGHTS in per cent); last,
    each run's sanity verdict."""
    ours, theirs = _values(liggghts), _values(esys)
    rows = []
    for key, (label, unit, scale) in COMPARED.items():
        a, b = ours[key] * scale, theirs[key] * scale
        rows.append(
            {
                "quantity": label,
                "unit": unit,
                liggghts.label: _significant(a),
                esys.label: _significant(b),
                "ESyS - LIGGGHTS": _significant(b - a),
                "relative difference (%)": _significant(100 * (b - a) / a) if a else np.nan,
            }
        )
    rows.append(
        {
            "quantity": "sanity check",
            "unit": "",
            liggghts.label: liggghts.sanity,
            esys.label: esys.sanity,
            "ESyS - LIGGGHTS": "",
            "relative difference (%)": "",
        }
    )
    return pd.DataFrame(rows)


SWITCHES = [
    ("platen springs pi r K", ("platen_spring",)),
    ("frictionless platens", ("platen_friction",)),
    ("lever_arm esys", ("lever_arm",)),
    ("breaking step loaded", ("breaking_step",)),
    ("no contact dashpot (restitution 1)", ("restitution",)),
    ("no bond dashpots", ("bond_damping",)),
]


def switch_steps(
    micro: MicroParameters, loading: Loading
) -> list[tuple[str, MicroParameters, Loading]]:
    """The former study's settings (``parameters.FORMER_STUDY``), then each switch of
    ``SWITCHES`` turned to ``micro``'s and ``loading``'s in turn, keeping the ones before:
    the last step is ``micro`` and ``loading`` themselves."""
    former = {key: value for key, value in FORMER_STUDY.items() if key != "bond_damping"}
    step_micro = dataclasses.replace(micro, damping=FORMER_STUDY["bond_damping"])
    step_loading = dataclasses.replace(loading, **former)
    steps = [("former study", step_micro, step_loading)]
    for label, keys in SWITCHES:
        for key in keys:
            if key == "bond_damping":
                step_micro = dataclasses.replace(step_micro, damping=micro.damping)
            else:
                step_loading = dataclasses.replace(step_loading, **{key: getattr(loading, key)})
        steps.append((f"+ {label}", step_micro, step_loading))
    if steps[-1][1:] != (micro, loading):
        raise ValueError(
            "the switches do not lead to the given settings: a switch is missing "
            "from failcast.validation.esys_report.SWITCHES"
        )
    return steps


# the switch table's columns: quantity -> (label, scale from SI)
SWITCH_COLUMNS = {
    "youngs_modulus": ("E (GPa)", 1e-9),
    "youngs_modulus_mid": ("E mid-sample (GPa)", 1e-9),
    "ucs": ("UCS (MPa)", 1e-6),
    "poisson_ratio": ("Poisson's ratio", 1.0),
    "critical_strain": ("critical strain (%)", 100.0),
    "broken_at_peak": ("broken at the peak (%)", 100.0),
}


def switch_table(runs: list[EngineRun], esys: EngineRun) -> pd.DataFrame:
    """One row per run (the switch steps, then ESyS): each quantity of
    ``SWITCH_COLUMNS``, and its difference from ESyS (per cent of ESyS; for
    Poisson's ratio and the broken fraction, in their own units)."""
    theirs = _values(esys)
    rows = []
    for run in [*runs, esys]:
        ours = _values(run)
        row = {"run": run.label}
        for key, (label, scale) in SWITCH_COLUMNS.items():
            row[label] = _significant(ours[key] * scale)
            if run is esys:
                continue
            if key in ("poisson_ratio", "broken_at_peak"):
                row[f"{label} - ESyS"] = _significant((ours[key] - theirs[key]) * scale, 3)
            else:
                row[f"{label} vs ESyS (%)"] = _significant(100 * (ours[key] / theirs[key] - 1), 3)
        rows.append(row)
    return pd.DataFrame(rows).fillna("")  # ESyS's own row has no differences


def write_checkpoints(runs: list[EngineRun], path: Path) -> None:
    """All runs' checkpoints in one table, labelled by engine (the columns both engines write)."""
    frame = pd.concat(
        [run.checkpoints[ESYS_COLUMNS].assign(engine=run.label) for run in runs], ignore_index=True
    )
    write_parquet(frame, path)


def _sample_of_entry(
    rock: dict, entry: dict, sample_settings: dict, seed: int, loading_settings: dict, micro: dict
) -> tuple[Sample, MicroParameters, Loading]:
    """One ``validation.samples`` entry: the rock's geometry with the entry's radius range,
    packed by the entry's packer and recorded at its checkpoint interval (if given)."""

    def given(keys):
        return {key: entry[key] for key in keys if key in entry}

    return run_parameters(
        {**rock["geometry"], **given(("r_min", "r_max"))},
        {**sample_settings, **given(("packer",))},
        {**loading_settings, **given(("checkpoint_every",))},
        micro,
        seed,
    )


def _validation_settings(validation: dict, sample_settings: dict) -> dict:
    gap_tolerance = validation["gap_tolerance"]
    if gap_tolerance is None:
        return sample_settings
    return {**sample_settings, "gap_tolerance": gap_tolerance}


def _micro_source(validation: dict, calibration: str | None) -> str:
    if validation["paper_micro"]:
        return "the config's micro-parameters"
    if calibration is None:
        raise ValueError("validation.paper_micro is false but no calibration report was given")
    return "calibrated micro-parameters"


def validation_target(
    outputs: dict[str, str],
    *,
    sample_name: str,
    engine_record: str,
    calibration: str | None,
    rock_id: str,
    rock: dict,
    validation: dict,
    sample_settings: dict,
    loading_settings: dict,
) -> list[EngineRun]:
    """The workflow's ``esys_validation`` of one sample: a rock's sample in both engines.

    Installs ESyS-Particle if needed, runs ``validate`` and writes, into
    ``outputs``: ``table`` (Markdown) and ``csv`` (``comparison_table``),
    ``figure`` (stress-strain and feature curves of both runs), ``checkpoints``
    (Parquet, both runs') and ``summary`` (JSON).  The engines' own files, the
    sample's data file and apt-get's log (``install.log``) go beside them.

    Parameters
    ----------
    outputs : dict
        Output name -> path, as above.
    sample_name : str
        The ``validation.samples`` entry to run.
    engine_record : str
        The engine record (``results/engine/liggghts.json``).
    calibration : str or None
        The rock's calibration report when ``validation.paper_micro`` is false.
    rock_id, rock : str, dict
        The rock and its ``geometry`` and ``micro`` config (SI).
    validation, sample_settings, loading_settings : dict
        The config's ``validation``, ``sample`` and ``loading`` sections.
        The sample's bond gap tolerance is ``validation.gap_tolerance`` unless
        that is null.
    """
    entries = {entry["name"]: entry for entry in validation["samples"]}
    entry = entries[sample_name]
    micro_source = _micro_source(validation, calibration)
    sample, micro, loading = _sample_of_entry(
        rock,
        entry,
        _validation_settings(validation, sample_settings),
        validation["seed"],
        loading_settings,
        rock_micro(rock, None if validation["paper_micro"] else calibration),
    )
    folder = Path(outputs["table"]).parent
    folder.mkdir(parents=True, exist_ok=True)
    ensure_esys(folder / "install.log")
    runs = validate(
        folder,
        sample,
        micro,
        loading,
        esys=EsysSettings(workers=validation["ranks"], timeout=validation["timeout"]),
        ranks=validation["ranks"],
        binary=binary_from_record(engine_record),
    )
    particles = int(runs[0].checkpoints.particles.iloc[0])
    title = (
        f"{rock_id}, sample {sample_name} (r {sample.r_min * 1e3:g}-{sample.r_max * 1e3:g} mm):"
        f" failcast's LIGGGHTS and ESyS-Particle ({particles} particles, seed "
        f"{validation['seed']}, {micro_source})"
    )
    write_table(
        comparison_table(runs[0], runs[1]), Path(outputs["table"]), Path(outputs["csv"]), title
    )
    figures.curves_figure({run.label: run.checkpoints for run in runs}, outputs["figure"], title)
    write_checkpoints(runs, Path(outputs["checkpoints"]))
    summary = {
        "rock": rock_id,
        "sample_name": sample_name,
        "micro_source": micro_source,
        "sample": dataclasses.asdict(sample),
        "micro": dataclasses.asdict(micro),
        "loading": dataclasses.asdict(loading),
        "validation": validation,
        "esys_version": json.loads((folder / "esys" / "esys.json").read_text())["esys_version"],
        "runs": {run.label: {**_values(run), "sanity": run.sanity} for run in runs},
    }
    write_text(Path(outputs["summary"]), json.dumps(summary, indent=2) + "\n")
    return runs


def switches_target(
    outputs: dict[str, str],
    *,
    validated: str,
    engine_record: str,
    ranks: int = default("validation", "ranks"),
) -> list[EngineRun]:
    """The workflow's ``esys_switches``: on a validated sample (the folder of its
    ``validation_target`` summary ``validated``), LIGGGHTS at each step of
    ``switch_steps`` beside that sample's ESyS run; writes ``table`` (Markdown) and
    ``csv`` (``switch_table``) and ``figure`` (every run's curves).  The runs' files
    go into a folder ``switches`` beside them."""
    summary = json.loads(Path(validated).read_text())
    validated_folder = Path(validated).parent
    sample = Sample(
        **{**summary["sample"], "gengeo": GenGeoSettings(**summary["sample"]["gengeo"])}
    )
    micro = MicroParameters(**summary["micro"])
    loading = Loading(**summary["loading"])
    esys_checkpoints = read_checkpoints(validated_folder / "esys" / "checkpoints.txt", ESYS_COLUMNS)
    esys_label = next(label for label in summary["runs"] if label.startswith("ESyS"))
    esys_values = summary["runs"][esys_label]
    esys = EngineRun(
        esys_label,
        esys_checkpoints,
        macro_properties(esys_checkpoints),
        esys_values["time_step"],
        esys_values["wall_time"],
        esys_values["core_seconds"],
        int(esys_values["processes"]),
        esys_values["sanity"],
    )
    folder = Path(outputs["table"]).parent
    binary = binary_from_record(engine_record)
    steps = switch_steps(micro, loading)
    runs = [
        run_liggghts(
            folder / "switches" / f"step{number}",
            validated_folder / "sample.data",
            sample,
            step_micro,
            step_loading,
            ranks=ranks,
            binary=binary,
            label=label,
        )
        for number, (label, step_micro, step_loading) in enumerate(steps)
    ]
    title = (
        f"{summary['rock']}, sample {summary['sample_name']}: the former study's physics "
        "turned into ESyS-Particle's one switch at a time (LIGGGHTS), beside ESyS-Particle"
    )
    write_table(switch_table(runs, esys), Path(outputs["table"]), Path(outputs["csv"]), title)
    figures.curves_figure(
        {run.label: run.checkpoints for run in [*runs, esys]}, outputs["figure"], title
    )
    return runs
