"""postProcessing/press.dat of an smcFoam run (SI, one line per time step, the columns of
docs/foam_case_contract.md): the one reader of it, for post, run's progress, the bundles'
results and the benchmarks."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from foamsmc.errors import InputError
from foamsmc.tables import finite_number, read_text

#: Columns press.dat must have (besides p_<sensor>).
REQUIRED = ("t", "h", "hdot", "F", "mode", "smcMass", "smcOut")


def read_press_dat(path: str | Path) -> dict[str, np.ndarray]:
    """The columns of press.dat (SI; ``mode`` as strings), sorted by time.

    The header is the first ``# t h hdot ...`` line; later comment lines are skipped.
    A time written twice (a resumed run appending) keeps its last line.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("no such file: has smcFoam run? (foamsmc run DIR)", file=str(path))
    header, rows = None, []
    text = read_text(path, "the file is corrupted (binary data)")
    lines = text.splitlines()
    if lines and not text.endswith("\n"):
        # the line being written when the run was killed: all before it is kept
        warnings.warn(f"{path}:{len(lines)}: incomplete last line skipped (the run stopped "
                      "while writing it)", stacklevel=2)
        lines.pop()
    for n, line in enumerate(lines, 1):
        s = line.strip()
        if not s:
            continue
        if s.startswith("#"):
            header = header or s.lstrip("#").split()
            continue
        if header is None:
            raise InputError("expected the header line '# t h hdot F mode ...' first",
                             file=str(path), line=n)
        vals = s.split()
        if len(vals) != len(header):
            raise InputError(f"{len(vals)} values for {len(header)} columns", file=str(path),
                             line=n)
        rows.append((n, vals))
    if header is None or not rows:
        raise InputError("no header or no data lines", file=str(path))
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise InputError(f"missing columns {', '.join(missing)} (header: {' '.join(header)})",
                         file=str(path))
    cols: dict[str, np.ndarray] = {}
    for j, name in enumerate(header):
        raw = [vals[j] for _, vals in rows]
        if name == "mode":
            cols[name] = np.array(raw)
            continue
        bad = next((n for n, vals in rows if finite_number(vals[j]) is None), None)
        if bad is not None:
            raise InputError(f"column '{name}': not a finite number (the run diverged, or "
                             "the file is corrupted)", file=str(path), line=bad)
        cols[name] = np.array(raw, dtype=float)
    last = last_line_of_each_time(cols["t"])
    return {k: v[last] for k, v in cols.items()}


def last_line_of_each_time(t: np.ndarray) -> np.ndarray:
    """Indices of the lines that make one history in increasing time: a resumed run appends
    the steps after its restart time again, and where the time goes back every earlier line
    from that time on is superseded (also a time written again with more digits)."""
    kept: list[int] = []
    for i, ti in enumerate(t):
        tol = 1e-9 * max(abs(ti), 1e-12)
        while kept and t[kept[-1]] >= ti - tol:
            kept.pop()
        kept.append(i)
    return np.array(kept, dtype=int)


def switch_time(data: dict[str, np.ndarray]) -> float | None:
    """Time (s) of the first line in force control, None if the press never switched."""
    force = np.flatnonzero(data["mode"] == "force")
    return float(data["t"][force[0]]) if force.size else None
