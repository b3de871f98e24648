"""Outputs of a 1D run: timeseries.csv, profiles.csv, paper-style plots and the summary.

Engineers' units at this edge only: mm, mm/s, kN, bar, degC.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from foamsmc import units
from foamsmc.oned.solver import Result

BREAKDOWN = ("F_compaction", "F_matrix", "F_fiber", "F_friction")


def sensor_pressures(result: Result) -> dict[str, np.ndarray]:
    """Mold pressure (Pa) at each sensor of the case over the records; 0 where uncovered."""
    out = {}
    for name, sensor in result.case.geometry.sensors.items():
        vals = []
        for r in result.records:
            if sensor.x > r.X or r.x.size == 0:
                vals.append(0.0)
            else:
                vals.append(float(np.interp(sensor.x, r.x, r.mold_pressure)))
        out[name] = np.array(vals)
    return out


def t_rel(result: Result) -> np.ndarray:
    """Time since the switch to force control (s), NaN before it or without a switch."""
    t = result.series("t")
    if result.t_switch is None:
        return np.full_like(t, np.nan)
    return np.where(t >= result.t_switch - 1e-12, t - result.t_switch, np.nan)


def frame(result: Result) -> dict[str, np.ndarray]:
    """The timeseries as arrays in engineers' units, keyed like the CSV columns.

    ``t_plot`` (s) is the time relative to the switch, negative before it, for plotting.
    """
    R = result.records
    fr = {"t": result.series("t"), "t_rel": t_rel(result)}
    fr["t_plot"] = fr["t"] - (result.t_switch if result.t_switch is not None else 0.0)
    for key, attr, unit in (("h", "h", "mm"), ("hdot", "hdot", "mm/s"), ("F", "F", "kN"),
                            ("X", "X", "mm")):
        fr[key] = units.to(result.series(attr), unit)
    fr["mode"] = np.array([r.mode for r in R])
    fr["T_avg"] = units.to(result.series("T_avg"), "degC")
    for name, p in sensor_pressures(result).items():
        fr[f"p_{name}"] = units.to(p, "bar")
    A = result.series("A_avg")
    fr["Axx"], fr["Ayy"], fr["Axy"] = A[:, 0], A[:, 1], A[:, 2]
    for k in BREAKDOWN:
        fr[k] = units.to(result.series(k), "kN")
    return fr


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
    return UNITS.get(key)


def _suffix(unit: str) -> str:
    return unit.replace("/", "_per_")


def column_name(key: str) -> str:
    unit = unit_of(key)
    return key if unit is None else f"{key}_{_suffix(unit)}"


def column_key(name: str) -> str:
    """The key of a CSV column written by :func:`column_name`; an older run's plain key is
    its own key."""
    for suffix in {_suffix(u) for u in (*UNITS.values(), unit_of("p_"), unit_of("u_mean_"))}:
        key = name[:-len(suffix) - 1]
        if name.endswith("_" + suffix) and key and column_name(key) == name:
            return key
    return name


def read_timeseries(path: str | Path, required=("t", "F")) -> dict[str, np.ndarray]:
    """A timeseries.csv (or gap.csv) as a frame keyed like :func:`frame`, from the headers of
    this version (with units) or of older runs (without)."""
    from foamsmc.errors import InputError
    from foamsmc.tables import read_csv
    raw = read_csv(path, text_columns=("mode",), empty_as_nan=True)
    fr = {column_key(k): v for k, v in raw.items()}
    missing = [k for k in required if k not in fr]
    if missing:
        raise InputError(f"missing columns {', '.join(column_name(k) for k in missing)}",
                         file=str(path))
    return fr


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


def profile_records(result: Result) -> list[tuple[float, object]]:
    """(requested t_rel, record) nearest each of the case's profile times."""
    t = result.series("t")
    t0 = result.t_switch if result.t_switch is not None else 0.0
    out = []
    for want in result.case.output.profile_times:
        i = int(np.argmin(np.abs(t - (t0 + want))))
        if abs(t[i] - (t0 + want)) < 0.05 + 1e-9 or want == result.case.output.profile_times[-1]:
            out.append((want, result.records[i]))
    return out


def write_csv(path: Path, header, rows) -> None:
    tmp = path.with_suffix(".csv.part")
    with tmp.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)
    tmp.replace(path)


def write(result: Result, outdir: str | Path, wall_time: float | None = None) -> Path:
    """Write timeseries.csv, profiles.csv, the plots and summary.txt into ``outdir``."""
    import matplotlib
    matplotlib.use("Agg")
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    fr = frame(result)
    write_csv(outdir / "timeseries.csv", *timeseries_rows(fr))
    prow = []
    t0 = result.t_switch or 0.0
    for want, r in profile_records(result):
        for j in range(r.x.size):
            prow.append([f"{want:g}", f"{r.t - t0:.6f}", f"{units.to(r.x[j], 'mm'):.4f}",
                         f"{r.rho[j]:.3f}", f"{units.to(r.v[j], 'mm/s'):.5f}",
                         f"{units.to(r.mold_pressure[j], 'bar'):.5f}", f"{r.Axx[j]:.6f}"])
    write_csv(outdir / "profiles.csv", ["t_rel_requested", "t_rel", "x", "rho", "v", "p_mold", "Axx"], prow)
    from foamsmc import plots
    plots.save(plots.results_figure([(result.case.name + " (1D)", fr)], result.case),
               outdir / "results.png")
    plots.save(plots.breakdown_figure(fr, result.case), outdir / "force_breakdown.png")
    plots.save(plots.profiles_figure(profile_records(result), result), outdir / "profiles.png")
    text = summary(result, wall_time)
    (outdir / "summary.txt").write_text(text + "\n")
    return outdir


def summary(result: Result, wall_time: float | None = None) -> str:
    """The one-screen summary of a run."""
    c = result.case
    F = result.series("F")
    lines = [f"foamsmc 1D model: {c.name}" + (f" — {c.description}" if c.description else ""),
             f"  controller {c.press.controller}, control period "
             f"{units.to(c.press.control_period, 'ms'):g} ms, {c.numerics.oned.cells} cells, "
             f"{c.numerics.oned.grid} grid, temperature: {c.numerics.oned.temperature}"]
    if result.t_switch is None:
        lines.append(f"  the force never reached F_max = {units.to(c.press.max_force, 'kN'):g} kN "
                     f"(peak {units.to(F.max(), 'kN'):.0f} kN)")
    else:
        lines.append(f"  switch to force control   {result.t_switch:8.3f} s after first contact, "
                     f"gap {units.to(np.interp(result.t_switch, result.series('t'), result.series('h')), 'mm'):.3f} mm")
    if result.t_fill is not None:
        rel = result.t_fill - (result.t_switch or 0.0)
        lines.append(f"  mold filled               {rel:8.3f} s after the switch"
                     if result.t_switch is not None and result.t_fill >= result.t_switch
                     else f"  mold filled               {result.t_fill:8.3f} s after first contact")
    else:
        lines.append(f"  mold not filled: front at {units.to(result.records[-1].X, 'mm'):.1f} of "
                     f"{units.to(c.geometry.tool_length, 'mm'):g} mm")
    last = result.records[-1]
    lines += [f"  peak force                {units.to(F.max(), 'kN'):8.1f} kN",
              f"  final gap                 {units.to(last.h, 'mm'):8.3f} mm, mean temperature "
              f"{units.to(last.T_avg, 'degC'):.1f} °C, A_xx {last.A_avg[0]:.3f}",
              "  final sensor pressures (bar): " + ", ".join(
                  f"{n} {units.to(p[-1], 'bar'):.1f}" for n, p in sensor_pressures(result).items()),
              f"  mass conservation {result.mass_error:.1e} (relative), {result.steps} steps, "
              f"{result.rejected} retried" + (f", {wall_time:.2f} s wall time" if wall_time else "")]
    return "\n".join(lines)
