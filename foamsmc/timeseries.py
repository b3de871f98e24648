"""The timeseries format shared by the 1D model and smcFoam's post (timeseries.csv, gap.csv):
column keys, their engineers' units in the headers (``F_kN``, ``p_P1_bar``), number formats,
the writer and the reader (which also takes older runs' headers without units)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

#: The force breakdown's columns (kN).
BREAKDOWN = ("F_compaction", "F_matrix", "F_fiber", "F_friction")

#: Engineers' units of the timeseries columns (1D and smcFoam), in the CSV headers as
#: <key>_<unit> (``F_kN``, ``p_P1_bar``, ``hdot_mm_per_s``); dimensionless columns keep their
#: key. The frames (and the readers) use the keys.
UNITS = {"t": "s", "t_rel": "s", "h": "mm", "hdot": "mm/s", "F": "kN", "X": "mm",
         "T_avg": "degC", "smcMass": "g", "smcOut": "g", **{k: "kN" for k in BREAKDOWN}}


def unit_of(key: str) -> str | None:
    """The unit of a timeseries (or gap.csv) column, None if dimensionless."""
    if key.startswith("p_"):
        return "bar"
    if key.startswith("u_mean_"):
        return "mm/s"
    if key.startswith("dT_"):                # gap.csv: bottom minus top temperature
        return "K"
    return UNITS.get(key)


def _suffix(unit: str) -> str:
    return unit.replace("/", "_per_")


def column_name(key: str) -> str:
    unit = unit_of(key)
    return key if unit is None else f"{key}_{_suffix(unit)}"


def column_key(name: str) -> str:
    """The key of a CSV column written by :func:`column_name`; an older run's plain key is
    its own key."""
    for suffix in {_suffix(u) for u in (*UNITS.values(), unit_of("p_"), unit_of("u_mean_"),
                                        unit_of("dT_"))}:
        key = name[:-len(suffix) - 1]
        if name.endswith("_" + suffix) and key and column_name(key) == name:
            return key
    return name


def read_timeseries(path: str | Path, required=("t", "F")) -> dict[str, np.ndarray]:
    """A timeseries.csv (or gap.csv) as a frame keyed like foamsmc.oned.output.frame, from the headers of
    this version (with units) or of older runs (without)."""
    from foamsmc.errors import InputError
    from foamsmc.tables import read_csv
    raw = read_csv(path, text_columns=("mode",), empty_as_nan=True)
    fr = {column_key(k): v for k, v in raw.items()}
    name = {column_key(k): k for k in raw}           # as the file's header has it
    missing = [k for k in required if k not in fr]
    if missing:
        other = [c for c in raw for k in missing if c.startswith(f"{k}_")]   # another unit
        raise InputError(f"missing columns {', '.join(column_name(k) for k in missing)}"
                         + (f" (the header has {', '.join(other)}: another unit)"
                            if other else ""), file=str(path))
    lines = None
    for key in required:                 # a value on every line (other columns may be empty)
        empty = np.flatnonzero(np.isnan(fr[key])) if fr[key].dtype.kind == "f" else []
        if len(empty):
            lines = lines or data_lines(path)
            whole = " (the whole column is empty)" if len(empty) == len(fr[key]) else ""
            raise InputError(f"column '{name[key]}': empty, expected "
                             f"{'the time' if key == 't' else 'a number'} on every line{whole}",
                             file=str(path), line=lines[empty[0]])
    if "t" in fr:
        back = np.flatnonzero(np.diff(fr["t"]) <= 0)
        if back.size:
            lines = lines or data_lines(path)
            raise InputError(f"the time does not increase: {fr['t'][back[0] + 1]:g} s after "
                             f"{fr['t'][back[0]]:g} s (not one run's history?)",
                             file=str(path), line=lines[back[0] + 1])
    return fr


def data_lines(path: str | Path) -> list[int]:
    """The line numbers of a CSV table's data rows, counted as foamsmc.tables.read_csv counts
    them (blank and ``#`` lines skipped, the first other line the header)."""
    import io

    from foamsmc.tables import read_text
    out, header = [], False
    text = read_text(Path(path), "save the table as UTF-8 CSV")
    with io.StringIO(text, newline="") as fh:
        for lineno, row in enumerate(csv.reader(fh), start=1):
            if not row or not "".join(row).strip() or row[0].lstrip().startswith("#"):
                continue
            if header:
                out.append(lineno)
            header = True
    return out


#: Columns of timeseries.csv with their number formats (empty cells for NaN).
COLUMN_FORMAT = {"t": ".6f", "t_rel": ".6f", "h": ".6f", "hdot": ".6f", "F": ".4f", "X": ".4f",
                 "mode": "s", "T_avg": ".4f", "Axx": ".6f", "Ayy": ".6f", "Axy": ".6f"}


def timeseries_rows(fr: dict[str, np.ndarray]) -> tuple[list[str], list[list[str]]]:
    """Header and rows of timeseries.csv from a frame (column names shared with smcFoam's post)."""
    keys = [k for k in fr if k != "t_plot"]
    fmts = [COLUMN_FORMAT.get(k, ".5f" if k.startswith("p_") else ".4f") for k in keys]
    rows = []
    for i in range(len(fr["t"])):
        row = []
        for k, f in zip(keys, fmts):
            v = fr[k][i]
            row.append(str(v) if f == "s" else ("" if np.isnan(v) else format(v, f)))
        rows.append(row)
    return [column_name(k) for k in keys], rows


def write_csv(path: Path, header, rows) -> None:
    tmp = path.with_suffix(".csv.part")
    with tmp.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)
    tmp.replace(path)
