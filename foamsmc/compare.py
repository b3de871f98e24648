"""`foamsmc compare`: any set of runs (1D, smcFoam, later bundles) side by side.

A run is a timeseries.csv, or a folder holding one (DIR/timeseries.csv or
DIR/results/timeseries.csv).  All share the 1D model's column names and units (t s, t_rel s,
F kN, X mm, p_<sensor> bar, Axx ...); columns a run lacks are left out of its curves.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from foamsmc.errors import InputError
from foamsmc.history import fill_time


def find_timeseries(path: str | Path) -> Path:
    """The timeseries.csv of a run given as the file or its folder."""
    p = Path(path)
    for cand in (p, p / "timeseries.csv", p / "results" / "timeseries.csv"):
        if cand.is_file():
            return cand
    raise InputError("no timeseries.csv here (expected the file, DIR/timeseries.csv or "
                     "DIR/results/timeseries.csv)", file=str(path))


def load_frame(path: str | Path) -> dict[str, np.ndarray]:
    """A run's timeseries as a frame (see foamsmc.oned.output.frame), ``t_plot`` added."""
    from foamsmc.timeseries import read_timeseries
    fr = read_timeseries(find_timeseries(path))
    t = fr["t"]
    rel = fr.get("t_rel")
    if rel is not None and np.any(np.isfinite(rel)):
        i = int(np.argmax(np.isfinite(rel)))
        fr["t_plot"] = t - (t[i] - rel[i])
    else:
        fr["t_plot"] = t
    for k in ("Axx", "Ayy"):
        fr.setdefault(k, np.full_like(t, np.nan))
    return fr


def metrics(fr: dict[str, np.ndarray], tool_length: float | None = None) -> dict[str, float]:
    """Switch time, fill time, peak force and final values of one run (engineers' units).

    The tool is full when the front X reaches ``tool_length`` (mm; smcFoam's runs end there),
    or, without it, when X reaches its largest value and stays there."""
    t, rel = fr["t"], fr.get("t_rel", np.full_like(fr["t"], np.nan))
    out = {"switch (s after contact)": float(t[np.argmax(np.isfinite(rel))]) if np.any(np.isfinite(rel)) else np.nan,
           "peak force (kN)": float(np.nanmax(fr["F"])), "final force (kN)": float(fr["F"][-1])}
    if "X" in fr and np.any(np.isfinite(fr["X"])):
        X = fr["X"]
        if tool_length is not None:
            tf = fill_time(fr["t_plot"], X, tool_length, 1e-3)
        else:                       # the front reaches its farthest point and stays there
            tf = fill_time(fr["t_plot"], X, np.nanmax(X), 1e-3)
            if tf is not None and not (tf < fr["t_plot"][-1] and
                                       np.allclose(X[fr["t_plot"] >= tf], X[-1], atol=1e-3)):
                tf = None
        out["fill (s after switch)"] = np.nan if tf is None else tf
    if np.any(np.isfinite(fr["Axx"])):
        out["final Axx"] = float(fr["Axx"][-1])
    return out


def differences(ref: dict, other: dict) -> dict[str, float]:
    """RMS differences of ``other`` against ``ref`` over their common time after the switch
    (``ref``'s, for a run that never switched)."""
    lo = max(np.nanmin(ref["t_plot"]), np.nanmin(other["t_plot"]), 0.0)
    hi = min(np.nanmax(ref["t_plot"]), np.nanmax(other["t_plot"]))
    if hi <= lo:
        return {}
    tt = np.linspace(lo, hi, 400)
    out = {}
    for k in ["F"] + sorted(c for c in ref if c.startswith("p_") and c in other) + ["Axx"]:
        a = np.interp(tt, ref["t_plot"], ref[k])
        b = np.interp(tt, other["t_plot"], other[k])
        if np.all(np.isfinite(a)) and np.all(np.isfinite(b)):
            unit = " (kN)" if k == "F" else " (bar)" if k.startswith("p_") else ""
            out[f"RMS d{k}{unit}"] = float(np.sqrt(np.mean((b - a) ** 2)))
    return out


def load_runs(runs: list[str | Path]) -> list[dict[str, np.ndarray]]:
    """The frames of ``runs`` (see :func:`load_frame`), aligned for one figure and one table."""
    frames = [load_frame(r) for r in runs]
    # A run that never switched has no time of its own to align: it is drawn and differenced
    # from contact, against the first run's switch (all runs count time from contact).
    ref_switch = metrics(frames[0])["switch (s after contact)"]
    for fr in frames[1:]:
        if np.isnan(metrics(fr)["switch (s after contact)"]) and np.isfinite(ref_switch):
            fr["t_plot"] = fr["t"] - ref_switch
    return frames


def table(frames: list[dict], labels: list[str], case=None) -> tuple[list[str], list[dict]]:
    """The columns and one row per run: its label, metrics and RMS differences against the
    first run."""
    tool_length = case.geometry.tool_length * 1e3 if case is not None else None     # mm
    rows = []
    for lab, fr in zip(labels, frames):
        rows.append({"run": lab, **metrics(fr, tool_length), **(differences(frames[0], fr) if fr is not frames[0] else {})})
    keys = ["run"] + sorted({k for r in rows for k in r if k != "run"}, key=lambda k: (k.startswith("RMS"), k))
    return keys, rows


def write_table(path: str | Path, keys: list[str], rows: list[dict]) -> None:
    """The rows as CSV: numbers to 5 digits, text as it is, empty where missing or NaN."""
    def cell(v):
        return v if isinstance(v, str) else ("" if v is None or np.isnan(v) else f"{v:.5g}")
    with Path(path).open("w", newline="") as fh:      # labels may hold commas
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(keys)
        w.writerows([cell(r.get(k)) for k in keys] for r in rows)


def compare(runs: list[str | Path], labels: list[str] | None = None, outdir: str | Path = "results/compare",
            case=None) -> str:
    """Figure (compare.png) and table (compare.csv, and the text returned) of runs side by side."""
    from foamsmc import plots
    frames = load_runs(runs)
    labels = labels or [Path(r).as_posix() for r in runs]
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    plots.save(plots.results_figure(list(zip(labels, frames)), case), outdir / "compare.png")
    keys, rows = table(frames, labels, case)
    write_table(outdir / "compare.csv", keys, rows)
    width = max(len(k) for k in keys)
    col = max([18, *(len(lab) for lab in labels)])       # whole labels: they name the runs
    text = [f"{'':{width}}  " + "  ".join(f"{lab:>{col}}" for lab in labels)]
    for k in keys[1:]:
        text.append(f"{k:{width}}  " + "  ".join(
            f"{r[k]:>{col}.5g}" if k in r and not np.isnan(r[k]) else f"{'':>{col}}" for r in rows))
    return "\n".join(text)
