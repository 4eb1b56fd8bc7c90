"""The catalogue of bond breaks a run's engine wrote: one row per broken bond.

BONDGRAN's ``fix bond/breaks`` logs every break where the bond style
decides it, once (at the processor owning the bond's lower-tag end), and
writes them at the end of every run command of the deck (``breaks.txt``).
``read_engine_breaks`` reads that file; ``write_breaks`` stores it as
``breaks.parquet`` with each column's unit and meaning in the Parquet field
metadata (``BREAK_COLUMNS`` is the data dictionary, docs/events.md prints it).
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from failcast.atomic import staged
from failcast.engine import EngineError

# the engine's mode numbers: the term of the failure criterion that dominated
# (F_n/F_nc, |F_s|/F_sc, |M_b|/M_bc, |M_t|/M_tc; bond_gran.txt)
MODES = {1: "tension", 2: "shear", 3: "bending", 4: "twisting"}

# column: (unit, meaning), in the order the engine writes them
BREAK_COLUMNS = {
    "step": (
        "-",
        "time step in which the bond broke (its loads acted in it: breaking_step loaded)",
    ),
    "time": ("s", "simulation time of that step"),
    "tag_a": ("-", "atom id of the bond's lower-id particle"),
    "tag_b": ("-", "atom id of the other particle"),
    "x": ("m", "bond midpoint (halfway between the centres) at the break, x"),
    "y": ("m", "bond midpoint, y"),
    "z": ("m", "bond midpoint, z (the loading axis)"),
    "mode": ("-", "the dominant term of the criterion: tension, shear, bending or twisting"),
    "energy": ("J", "elastic energy the bond's four springs held when it broke (released)"),
    "radius_a": ("m", "radius of particle tag_a"),
    "radius_b": ("m", "radius of particle tag_b"),
    "tension": ("-", "F_n/F_nc, F_nc = c_b A/tan_phi_b (negative in compression)"),
    "shear": ("-", "|F_s|/F_sc, F_sc = c_b A"),
    "bending": ("-", "|M_b|/M_bc, M_bc = c_b I/(R tan_phi_b), M_b the applied moment"),
    "twisting": ("-", "|M_t|/M_tc, M_tc = c_b J/R"),
}
INTEGER_COLUMNS = ("step", "tag_a", "tag_b")


def read_engine_breaks(path: Path) -> pd.DataFrame:
    """The breaks ``fix bond/breaks`` wrote to ``path``, its mode numbers named.

    Raises
    ------
    EngineError
        The file is missing or its columns are not the engine's.
    """
    path = Path(path)
    if not path.exists():
        raise EngineError(f"the engine wrote no break catalogue {path}; see the log beside it")
    table = pd.read_csv(path, sep=r"\s+", comment="#")
    if list(table.columns) != list(BREAK_COLUMNS):
        raise EngineError(f"{path}: unexpected columns {list(table.columns)}")
    unknown = sorted(set(table["mode"]) - set(MODES))
    if unknown:
        raise EngineError(f"{path}: unknown break mode(s) {unknown}")
    table = table.astype({column: "int64" for column in INTEGER_COLUMNS})
    return table.assign(mode=table["mode"].map(MODES))


def check_count(breaks: pd.DataFrame, broken_bonds: int, source: Path) -> None:
    """Refuse a catalogue whose rows are not the engine's count of broken bonds
    (compute bond/broken at the run's last checkpoint), or that lists a bond twice."""
    pairs = breaks[["tag_a", "tag_b"]]
    if len(breaks) != broken_bonds or pairs.duplicated().any():
        raise EngineError(
            f"{source}: {len(breaks)} breaks ({int(pairs.duplicated().sum())} repeated) where "
            f"compute bond/broken counts {broken_bonds} broken bonds"
        )


def write_documented(
    frame: pd.DataFrame, columns: dict, path: Path, about: dict | None = None
) -> None:
    """``frame``'s ``columns`` (name: (unit, meaning)) as Parquet, atomically, each
    field's unit and meaning in its metadata, and ``about`` (name: text) in the file's."""
    table = pa.Table.from_pandas(frame[list(columns)], preserve_index=False)
    schema = pa.schema(
        [
            table.schema.field(name).with_metadata({"unit": unit, "description": meaning})
            for name, (unit, meaning) in columns.items()
        ],
        metadata=about,
    )
    with staged(path) as scratch:
        pq.write_table(table.cast(schema), scratch)


def write_breaks(breaks: pd.DataFrame, path: Path) -> None:
    """``breaks.parquet``, atomically, with the units in its field metadata."""
    write_documented(breaks, BREAK_COLUMNS, path)


def column_units(path: Path) -> dict[str, str]:
    """Each column's unit, from a Parquet file's field metadata."""
    return {
        field.name: field.metadata[b"unit"].decode()
        for field in pq.read_schema(path)
        if field.metadata and b"unit" in field.metadata
    }
