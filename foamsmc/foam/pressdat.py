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

#: The press's control modes (``mode`` column): the profile's speed, then the force.
MODES = ("velocity", "force")

#: Columns that are positive on every line, and what they are.
POSITIVE = {"h": "the gap between the molds", "smcMass": "the SMC mass in the domain"}


def read_press_dat(path: str | Path, write_times: list[float] | None = None
                   ) -> dict[str, np.ndarray]:
    """The columns of press.dat (SI; ``mode`` as strings), sorted by time.

    The header is the first ``# t h hdot ...`` line; later comment lines are skipped.
    A time written twice (a resumed run appending) keeps its last line.
    Refused (InputError with the line): a value that is not a finite number, a ``mode``
    other than ``velocity`` or ``force``, a gap ``h`` or an ``smcMass`` that is not positive,
    lines out of time order that are not a restart (:func:`check_time_order`; with
    ``write_times``, by default the case's when the file is in its postProcessing/), a
    history that goes back from force to velocity control.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("no such file: has smcFoam run? (foamsmc run DIR)", file=str(path))
    header, header_line, rows = None, None, []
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
            if header is None and s.lstrip("#").split():
                header, header_line = s.lstrip("#").split(), n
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
    twice = sorted({c for c in header if header.count(c) > 1})
    if twice:
        raise InputError(f"columns {', '.join(twice)} named twice in the header",
                         file=str(path), line=header_line)
    cols: dict[str, np.ndarray] = {}
    for j, name in enumerate(header):
        raw = [vals[j] for _, vals in rows]
        if name == "mode":
            bad = next((n for n, vals in rows if vals[j] not in MODES), None)
            if bad is not None:
                raise InputError(f"column 'mode': {rows_at(rows, bad)[j]!r}, expected "
                                 f"{' or '.join(MODES)}", file=str(path), line=bad)
            cols[name] = np.array(raw)
            continue
        bad = next((n for n, vals in rows if finite_number(vals[j]) is None), None)
        if bad is not None:
            raise InputError(f"column '{name}': not a finite number (the run diverged, or "
                             "the file is corrupted)", file=str(path), line=bad)
        cols[name] = np.array(raw, dtype=float)
    numbers = np.array([n for n, _ in rows])
    for name, what in POSITIVE.items():
        bad = np.flatnonzero(cols[name] <= 0)
        if bad.size:
            raise InputError(f"column '{name}': {cols[name][bad[0]]:g}, expected {what} "
                             "(positive)", file=str(path), line=int(numbers[bad[0]]))
    t = cols["t"]
    if np.any(np.diff(t) <= 1e-9 * np.maximum(np.abs(t[1:]), 1e-12)):     # not in order
        times, step = restart_times(path) if write_times is None else (write_times, None)
        check_time_order(cols, numbers, path, times, step)
    last = last_line_of_each_time(cols["t"])
    mode, kept = cols["mode"][last], numbers[last]
    back = np.flatnonzero((mode[:-1] == "force") & (mode[1:] == "velocity"))
    if back.size:
        raise InputError("column 'mode': velocity control after force control (the press "
                         f"switches once, at line {kept[np.argmax(mode == 'force')]})",
                         file=str(path), line=int(kept[back[0] + 1]))
    return {k: v[last] for k, v in cols.items()}


def rows_at(rows: list[tuple[int, list[str]]], line: int) -> list[str]:
    """The values of the data line numbered ``line``."""
    return next(vals for n, vals in rows if n == line)


def _same_time(a: float, b: float) -> bool:
    return abs(a - b) <= 1e-9 * max(abs(a), abs(b), 1e-12)


def check_time_order(cols: dict[str, np.ndarray], lines: np.ndarray, path: Path,
                     write_times: list[float] | None = None,
                     max_step: float | None = None) -> None:
    """Times increase, line by line, except where a resumed run appends: smcFoam, resumed
    from a write time, writes the steps after it again, so its first line goes back to (or
    repeats) the time of an earlier line and the lines after it increase again, superseding
    the earlier run's lines from that time on (:func:`last_line_of_each_time`). Its steps
    may differ from the earlier run's (the larger ``maxDeltaTFilled`` once the tool is full).

    Refused, with the line: a line whose time goes back and after which the time does not
    go on increasing (lines in reverse order, a line appended out of order at the end), a
    line going back before the first line of the file, a time written twice with other
    values without the lines after it going on (a repeated line with the same values is
    harmless), and, given the case's ``write_times`` after t = 0, a restart that does not
    start at or after a write time, within ``max_step`` (the case's largest time step) of it
    if given: a line out of order in a run, two lines swapped."""
    t = cols["t"]
    names = [k for k in cols]
    where = dict(file=str(path))
    resumable = sorted(w for w in write_times or [] if w > 0)
    for i in range(1, len(t)):
        prev, now = t[i - 1], t[i]
        if now > prev and not _same_time(now, prev):
            continue                                           # in order
        nxt = t[i + 1] if i + 1 < len(t) else None
        goes_on = nxt is not None and nxt > now and not _same_time(nxt, now)
        if _same_time(now, prev):                              # the same time again
            if all(cols[k][i] == cols[k][i - 1] for k in names):
                continue                                       # a line written twice
            if not goes_on:
                raise InputError(f"the time {now:g} s of line {lines[i - 1]} again, with "
                                 "other values, and no lines after it: not a resumed run "
                                 "(whose lines go on from its restart time; a resume that "
                                 "stopped after one step: resume it again, or delete the "
                                 "line)", line=int(lines[i]), **where)
        elif not goes_on:
            raise InputError(f"the time goes back ({now:g} s after {prev:g} s) and does not "
                             "go on increasing after it: lines out of time order (a resumed "
                             "run's lines go on from its restart time)", line=int(lines[i]),
                             **where)
        elif now < t[0] and not _same_time(now, t[0]):
            raise InputError(f"the time goes back to {now:g} s, before the first line's "
                             f"{t[0]:g} s: not a restart of this run (two runs' press.dat "
                             "pasted together?)", line=int(lines[i]), **where)
        if not resumable:
            continue
        before = [w for w in resumable if w < now or _same_time(w, now)]
        if not before:
            raise InputError(f"the time goes back ({now:g} s after {prev:g} s), but the case "
                             f"has no write time after 0 to resume from before it (its first "
                             f"is {resumable[0]:g} s): a line out of time order, not a "
                             "resumed run", line=int(lines[i]), **where)
        if max_step is not None and now - before[-1] > max_step * (1 + 1e-6):
            raise InputError(f"the time goes back ({now:g} s after {prev:g} s), more than a "
                             f"time step (maxDeltaT {max_step:g} s) after the write time "
                             f"{before[-1]:g} s: a line out of time order, not a resumed run "
                             "(whose first step starts at a write time)",
                             line=int(lines[i]), **where)


def restart_times(path: Path) -> tuple[list[float], float | None]:
    """The write times (s) of the case whose postProcessing/ holds ``path``, in the case and
    in processor0 (a decomposed run's), and its largest time step (system/controlDict's
    maxDeltaT or maxDeltaTFilled; None if not read): where a resumed run's lines may start.
    Empty for a file elsewhere."""
    from foamsmc.foam import dictionary
    from foamsmc.foam.fields import time_folders

    if path.parent.name != "postProcessing":
        return [], None
    case = path.parent.parent
    try:
        times = sorted({float(p.name) for d in (case, case / "processor0")
                        for p in time_folders(d)})
    except (OSError, ValueError):
        return [], None
    steps = []
    for key in ("maxDeltaT", "maxDeltaTFilled"):
        try:
            steps.append(dictionary.number(case / "system" / "controlDict", key))
        except (InputError, OSError):
            pass
    return times, (max(steps) if steps else None)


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
