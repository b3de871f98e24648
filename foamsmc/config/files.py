"""Data files a case or card names (compaction tables, initial-orientation tables): checked
to be a CSV table before they are read, so that a file that is not one (``/etc/passwd``, an
image, a folder) is refused with its name and line, without its content echoed back."""

from __future__ import annotations

import csv
import io
import re
from pathlib import Path

from foamsmc.errors import InputError
from foamsmc.tables import read_text

#: The largest table file read (docs/refuses.md): measured tables are kB to a few MB.
MAX_TABLE_BYTES = 100_000_000
_COLUMN = re.compile(r"[A-Za-z_][A-Za-z0-9_.-]{0,99}")


def csv_table(path: str | Path, what: str, example: str) -> list[int]:
    """Check that ``path`` is a UTF-8 CSV table whose first line (after ``#`` comments) is a
    header of column names; return the 1-based line of each data row (in the order
    :func:`foamsmc.tables.read_csv` returns them).

    ``what`` names the table in messages ("a compaction table"), ``example`` is its header
    ("hencky_strain,pressure_bar").  Raises InputError naming the file and line.
    """
    path = Path(path)
    if path.is_dir():
        raise InputError(f"is a folder, not {what} (a CSV file)", file=str(path))
    if not path.is_file():
        raise InputError("not a regular file (a device, a pipe?)" if path.exists() else
                         "no such file", file=str(path))
    size = path.stat().st_size
    if size > MAX_TABLE_BYTES:
        raise InputError(f"{size} bytes: more than {what} holds (at most "
                         f"{MAX_TABLE_BYTES // 1_000_000} MB)", file=str(path))
    text = read_text(path, "save the table as UTF-8 CSV")
    expected = (f"expected {what}: a CSV file whose first line (after # comments) is the "
                f"header of column names, e.g. {example}")
    if "\0" in text:
        raise InputError(f"not a text table (it holds NUL characters); {expected}",
                         file=str(path), line=text[:text.index("\0")].count("\n") + 1)
    header, lines = None, []
    lineno = 0
    try:
        for lineno, row in enumerate(csv.reader(io.StringIO(text, newline="")), start=1):
            if not row or not "".join(row).strip() or row[0].lstrip().startswith("#"):
                continue
            if header is None:
                header = [c.strip() for c in row]
                if not all(_COLUMN.fullmatch(c) for c in header):
                    raise InputError(f"this line is not a header of column names; {expected}",
                                     file=str(path), line=lineno)
                continue
            lines.append(lineno)
    except csv.Error as exc:
        raise InputError(f"not a CSV table ({exc}); {expected}", file=str(path),
                         line=lineno + 1) from None
    if header is None:
        raise InputError(f"empty table: no header line; {expected}", file=str(path))
    return lines
