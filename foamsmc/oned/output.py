"""Outputs of a 1D run: timeseries.csv, profiles.csv, paper-style plots and the summary.

Engineers' units at this edge only: mm, mm/s, kN, bar, degC.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from foamsmc import units
from foamsmc.oned.solver import Result
from foamsmc.timeseries import (BREAKDOWN, COLUMN_FORMAT, UNITS, column_key,  # noqa: F401
                                 column_name, read_timeseries, timeseries_rows, unit_of,
                                 write_csv)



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
    write_csv(outdir / "profiles.csv", ["t_rel_requested_s", "t_rel_s", "x_mm", "rho_kg_per_m3",
                                        "v_mm_per_s", "p_mold_bar", "Axx"], prow)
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
