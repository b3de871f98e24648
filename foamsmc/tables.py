"""Reading measurement tables (CSV) with messages that name the file, line and column.

Files may start with ``#`` comment lines; the first other line is the header.
Column names carry their unit as a suffix (``pressure_bar``, ``shear_rate_1_per_s``):
:func:`read_csv` returns the columns as given, the caller converts them to SI once.
"""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path

import numpy as np

from foamsmc.errors import InputError


def read_text(path: Path, hint: str) -> str:
    """A user's text file as UTF-8 (a byte-order mark accepted); other bytes are an
    InputError naming the file, the line and ``hint`` (what to do about it)."""
    raw = path.read_bytes()
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"not text (not UTF-8 at byte {exc.start}); {hint}", file=str(path),
                         line=raw[:exc.start].count(b"\n") + 1) from None


def finite_number(text: str) -> float | None:
    """``text`` as a finite number, None if it is not one (nan, inf, a word)."""
    try:
        value = float(text)
    except ValueError:
        return None
    return value if math.isfinite(value) else None


def _rows(fh, path: Path):
    """(line, row) of a CSV text; the csv module's own refusals (a cell longer than its field
    limit, a NUL byte, a quote left open) become an InputError with the file and line."""
    reader = csv.reader(fh)
    lineno = 0
    while True:
        try:
            row = next(reader)
        except StopIteration:
            return
        except csv.Error as exc:
            reason = str(exc)
            if "field larger than field limit" in reason:
                reason = (f"a cell of more than {csv.field_size_limit()} characters; a "
                          "measurement table holds numbers (is this a CSV table?)")
            raise InputError(f"not a readable CSV table: {reason}", file=str(path),
                             line=reader.line_num or lineno + 1) from None
        lineno += 1
        yield lineno, row


def read_csv(path: str | Path, required: list[str] | None = None, *,
             prefix_columns: list[str] | None = None, text_columns: tuple[str, ...] = (),
             empty_as_nan: bool = False,
             greater_than: dict[str, tuple[float, str]] | None = None) -> dict[str, np.ndarray]:
    """Read a numeric CSV table into ``{column: float array}``.

    required:        columns that must be present (InputError naming the file otherwise)
    prefix_columns:  prefixes of which at least one column must exist (e.g. ``["p_"]``)
    text_columns:    columns kept as strings (e.g. ``("mode",)``)
    empty_as_nan:    read empty cells as NaN instead of rejecting them
    greater_than:    ``{column: (bound, what the bound is)}``: every cell of the column must
                     exceed the bound (a name ending in ``*`` stands for the columns it
                     starts), else an InputError with the line, e.g.
                     ``{"temperature_C": (-273.15, "absolute zero")}``
    Every other cell must be a number.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("no such file", file=str(path))
    rows, header, header_line = [], None, None
    text = read_text(path, "save the table as UTF-8 CSV")
    with io.StringIO(text, newline="") as fh:
        for lineno, row in _rows(fh, path):
            if not row or not "".join(row).strip() or row[0].lstrip().startswith("#"):
                continue
            cells = [c.strip() for c in row]
            if header is None:
                header, header_line = cells, lineno
                if len(set(header)) != len(header):
                    raise InputError("duplicate column names in the header "
                                     f"{_cut(str(header), 300)}", file=str(path), line=lineno)
                continue
            if len(cells) != len(header):
                raise InputError(f"expected {len(header)} values ({', '.join(header)}), "
                                 f"found {len(cells)}", file=str(path), line=lineno)
            values = []
            for name, cell in zip(header, cells):
                if name in text_columns or (empty_as_nan and cell == ""):
                    values.append(cell if name in text_columns else np.nan)
                    continue
                v = finite_number(cell)
                if v is None:
                    raise InputError(f"column '{name}': expected a finite number, got "
                                     f"{_cut(cell)!r}", file=str(path), line=lineno)
                bound = _bound(greater_than, name)
                if bound is not None and not v > bound[0]:
                    raise InputError(f"column '{name}': {cell} is not above {bound[1]} "
                                     f"({bound[0]:g})", file=str(path), line=lineno)
                values.append(v)
            rows.append(values)
    if header is None:
        raise InputError("empty table: no header line", file=str(path))
    missing = [c for c in required or [] if c not in header]
    if missing:
        raise InputError(f"missing column(s) {missing}; the header (line {header_line}) has "
                         f"{_cut(str(header), 300)}", file=str(path))
    for pre in prefix_columns or []:
        if not any(h.startswith(pre) for h in header):
            raise InputError(f"expected at least one column named '{pre}...'; the header "
                             f"(line {header_line}) has {_cut(str(header), 300)}",
                             file=str(path))
    if not rows:
        raise InputError("the table has a header but no data rows", file=str(path))
    data = np.array(rows, dtype=object)
    return {name: data[:, i].astype(str if name in text_columns else float)
            for i, name in enumerate(header)}


def _cut(text: str, n: int = 60) -> str:
    return text if len(text) <= n else text[:n] + "..."


def _bound(bounds: dict[str, tuple[float, str]] | None, name: str) -> tuple[float, str] | None:
    for key, b in (bounds or {}).items():
        if key == name or (key.endswith("*") and name.startswith(key[:-1])):
            return b
    return None


def read_sensor_table(path: str | Path, fixed: list[str], pattern: str, example: str,
                      greater_than: dict[str, tuple[float, str]] | None = None
                      ) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray]:
    """A table of time histories, one column per sensor whose position is in its name.

    fixed:   the other columns, all required; the first is the time and must increase
    pattern: regular expression of a sensor column with a group ``pos`` (the position in mm)
    example: a sensor column name for the error message, e.g. ``p_32mm_bar``
    greater_than: as for :func:`read_csv`
    Returns (the fixed columns, sensor positions in m sorted, values of shape (n_t, n_sensors)).
    """
    import re
    rx = re.compile(pattern)
    data = read_csv(path, required=fixed, prefix_columns=[example.split("_")[0] + "_"],
                    greater_than=greater_than)
    pos, cols = [], []
    for name, values in data.items():
        if name in fixed:
            continue
        m = rx.match(name)
        if not m:
            raise InputError(f"column in the header is neither {' nor '.join(map(repr, fixed))} "
                             f"nor a sensor column such as '{example}' (position in mm)",
                             file=str(path), key=name)
        pos.append(float(m["pos"]) * 1e-3)
        cols.append(values)
    t = data[fixed[0]]
    if np.any(np.diff(t) <= 0):
        raise InputError(f"column '{fixed[0]}' must increase strictly", file=str(path), key=fixed[0])
    order = np.argsort(pos)
    return {k: data[k] for k in fixed}, np.array(pos)[order], np.array(cols).T[:, order]
