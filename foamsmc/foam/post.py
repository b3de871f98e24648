"""`foamsmc post`: an smcFoam run as the 1D model's outputs.

postProcessing/press.dat (SI, one line per time step, docs/foam_case_contract.md) becomes
DIR/results/timeseries.csv with the 1D model's column names and units where they apply
(t, t_rel s; h mm; hdot mm/s; F kN; X mm if written; mode; p_<sensor> bar) plus smcMass
and smcOut (g: the SMC in the domain and through the vent, for the whole tool width), the
paper-style figure (results.png), the 1D model of the same case (results/oned/) and both
in one figure (results_vs_oned.png), and summary.txt with the SMC lost through the vent.
A run with bundles adds their results (foamsmc.foam.bundle_results).
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import numpy as np

from foamsmc import history, units
from foamsmc.foam.pressdat import read_press_dat, switch_time


#: Largest acceptable SMC mass through the vent, relative to the initial mass.
MAX_VENT_LOSS = 1e-3

#: press.dat columns that timeseries.csv carries (in engineers' units, foamsmc.oned.output's),
#: in CSV order; the sensors p_<name> and the masses follow.
COLUMNS = ("h", "hdot", "F", "X", "T_avg", "Axx", "Ayy", "Axy")


class VentLossWarning(UserWarning):
    """More SMC than :data:`MAX_VENT_LOSS` of the initial mass left through the vent."""


def frame(data: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """press.dat columns in engineers' units, keyed like foamsmc.oned.output.frame where
    they apply; ``t_plot`` (s) is the time relative to the switch, for plotting."""
    t = data["t"]
    ts = switch_time(data)
    fr = {"t": t, "t_rel": np.where(t >= ts, t - ts, np.nan) if ts is not None
          else np.full_like(t, np.nan)}
    fr["t_plot"] = t - (ts or 0.0)
    from foamsmc.timeseries import unit_of
    keys = [k for k in COLUMNS if k in data] + ["mode"] \
        + [k for k in data if k.startswith("p_")] + ["smcMass", "smcOut"]
    for key in keys:
        unit = unit_of(key) if key != "mode" else None
        fr[key] = units.to(data[key], unit) if unit else data[key]
    # CSV order: the 1D model's, then the masses
    order = ["t", "t_rel", "t_plot", "h", "hdot", "F", "X", "mode", "T_avg"]
    keys = [k for k in order if k in fr] + [k for k in fr if k not in order]
    return {k: fr[k] for k in keys}


def fill_time(data: dict[str, np.ndarray], tool_length: float) -> float | None:
    """Time (s) the flow front X first reaches the tool's end (within 1 um), None before."""
    return history.fill_time(data["t"], data["X"], tool_length, 1e-6) if "X" in data else None


def force_hold(data: dict[str, np.ndarray], max_force: float, period: float,
               periods: int = 3) -> dict[str, float] | None:
    """How well the press held F_max from ``periods`` control periods after the switch on:
    the RMS and the largest |F/F_max - 1| over those steps and the number of sign changes of
    the closing speed; None if the run never switched or ended before."""
    ts = switch_time(data)
    if ts is None:
        return None
    held = data["t"] >= ts + periods * period - 1e-12
    if not held.any():
        return None
    e = data["F"][held] / max_force - 1
    hdot = data["hdot"][held]
    return {"rms": float(np.sqrt(np.mean(e ** 2))), "max": float(np.abs(e).max()),
            "steps": int(held.sum()),
            "hdot_sign_changes": int(np.count_nonzero(np.diff(np.sign(hdot)) != 0))}


def vent_loss(data: dict[str, np.ndarray]) -> float:
    """SMC mass through the vent at the end relative to the initial mass in the domain."""
    return float(data["smcOut"][-1] / data["smcMass"][0])


#: Air a filled tool may hold at the end, relative to the tool's volume.
MAX_AIR_LEFT = 1e-3


def air_left(case_dir: Path, case) -> tuple[float, float, float] | None:
    """The air in the tool at the last write time: its fraction of the tool's volume and the
    x range (m) of the cells holding more than 1 % of it; None without a write time after 0,
    or when the case's mesh is not the one case.yaml gives (a hand-refined blockMeshDict;
    post warns of the edit).

    The squeeze scales every cell alike, so the first contact's block mesh weighs the cells."""
    from foamsmc.foam.build import Mesh
    from foamsmc.foam.fields import mesh_cells, read_internal_field, write_times
    times = [t for t in write_times(case_dir, ("alpha.smc",)) if float(t) > 0]
    if not times:
        return None
    mesh = Mesh.from_case(case)
    volumes = mesh.volumes()
    # the field against the case's own mesh (refused if it does not fit it), then skipped if
    # that mesh is not case.yaml's
    cells = mesh_cells(case_dir)
    alpha = np.clip(read_internal_field(case_dir / times[-1] / "alpha.smc", cells), 0, 1)
    if alpha.shape != volumes.shape:
        return None
    air = float(np.sum((1 - alpha) * volumes) / volumes.sum())
    x = mesh.cells()[0][:, 0][alpha < 0.99]
    return (air, float(x.min()), float(x.max())) if len(x) else (air, np.nan, np.nan)


def summary(data: dict[str, np.ndarray], case, case_dir: Path) -> str:
    """The one-screen summary of a run."""
    g = case.geometry
    t, F, h = data["t"], data["F"], data["h"]
    ts = switch_time(data)
    m0_case = case.material.density * g.stack_length * g.stack_height * g.tool_width
    loss = vent_loss(data)
    balance = (data["smcMass"][-1] + data["smcOut"][-1]) / data["smcMass"][0] - 1.0
    lines = [f"smcFoam run of {case.name} ({case_dir}): t = {t[0]:g} .. {t[-1]:g} s, "
             f"{len(t)} time steps"]
    if ts is None:
        lines.append(f"  the force never reached F_max = {units.to(case.press.max_force, 'kN'):g}"
                     f" kN (peak {units.to(F.max(), 'kN'):.0f} kN)")
    else:
        lines.append(f"  switch to force control   {ts:8.3f} s after first contact, gap "
                     f"{units.to(float(np.interp(ts, t, h)), 'mm'):.3f} mm")
        hold = force_hold(data, case.press.max_force, case.press.control_period)
        if hold is not None:
            lines.append(f"  force after the switch    |F/F_max - 1| {hold['rms'] * 100:.2f} % RMS, "
                         f"{hold['max'] * 100:.2f} % at most over {hold['steps']} steps (from 3 "
                         f"control periods on)")
    tf = fill_time(data, g.tool_length)
    if tf is not None:
        lines.append(f"  tool filled (front at the end) {tf:8.3f} s"
                     + (f", {tf - ts:.3f} s after the switch" if ts is not None else ""))
        air = air_left(case_dir, case)
        if air is not None:
            where = (f", in x = {units.to(air[1], 'mm'):.0f} .. {units.to(air[2], 'mm'):.0f} mm"
                     if air[0] > 0 and np.isfinite(air[1]) else "")
            lines.append(f"  air left in the tool      {air[0] * 100:.2f} % of its volume at the "
                         f"last write time{where}")
            if air[0] >= MAX_AIR_LEFT:
                why = ("the press squeezes it (numerics.foam.air: compressible)"
                       if case.numerics.foam.air == "compressible" else
                       "the incompressible air keeps its volume (the experimental "
                       "numerics.foam.air: compressible squeezes it)")
                lines.append("  WARNING: the front reached the tool's end but the charge does not "
                             "fill the tool: the air the paste closed in (at the vent, behind a "
                             f"folding front) cannot leave; {why}")
    lines += [f"  peak force                {units.to(F.max(), 'kN'):8.1f} kN",
              f"  final gap                 {units.to(h[-1], 'mm'):8.3f} mm"]
    sensors = [k for k in data if k.startswith("p_")]
    if sensors:
        lines.append("  final sensor pressures (bar): " + ", ".join(
            f"{k[2:]} {units.to(data[k][-1], 'bar'):.1f}" for k in sensors))
    lines += [f"  SMC mass                  {data['smcMass'][0]:.6g} kg at the start "
              f"(case: {m0_case:.6g} kg), balance error {balance:.1e} (relative)",
              f"  through the vent          {data['smcOut'][-1]:.4g} kg = {loss * 100:.3g} % of "
              f"the initial mass (limit {MAX_VENT_LOSS * 100:g} %)"]
    if loss >= MAX_VENT_LOSS:
        lines.append("  WARNING: more SMC than the limit left through the vent: the vent is too "
                     "large or too close to the flow front (numerics.foam.vent_fraction)")
    return "\n".join(lines)


def write_gap(case_dir: Path, case, t_switch: float | None, out: Path) -> None:
    """results/gap.csv and gap.png: the plug-flow departure (foamsmc.foam.gap) under each
    sensor at every write time, and its profiles at the case's profile times (t_rel)."""
    from foamsmc import plots, timeseries
    from foamsmc.foam import gap

    stations = {name: s.x for name, s in case.geometry.sensors.items()}
    survey = gap.survey(case_dir, stations)
    hist = survey.history()
    t0 = t_switch if t_switch is not None else 0.0
    fr = {"t": hist["t"], "t_rel": hist["t"] - t0 if t_switch is not None
          else np.full_like(hist["t"], np.nan)}
    for name in stations:                    # engineers' units at the edge
        fr[f"u_mean_{name}"] = units.to(hist[f"u_mean_{name}"], "mm/s")
        for key in ("shear", "z_peak", "dT", "eta_ratio"):
            fr[f"{key}_{name}"] = hist[f"{key}_{name}"]
    timeseries.write_csv(out / "gap.csv", *timeseries.timeseries_rows(fr))
    times = [t0 + w for w in case.output.profile_times]
    times = [t for t in times if hist["t"][0] - 0.05 <= t <= hist["t"][-1] + 0.05] \
        or list(np.linspace(hist["t"][0], hist["t"][-1], 4))
    plots.save(plots.gap_figure(survey.profiles(times), hist, t_switch,
                                f"{case.name} (smcFoam): through the gap, against plug flow"),
               out / "gap.png")


def post_case(case_dir: str | Path, oned=None) -> Path:
    """Write DIR/results/ from DIR/postProcessing/press.dat; returns the results folder.

    ``oned``: a result of the 1D model (foamsmc.oned.run; the CLI solves it for the case
    stored at build time, DIR/case.yaml) written into results/oned/ and drawn with the run in
    results_vs_oned.png; None: no overlay.  orientation.png shows the fiber
    orientation along the strip at the last write time.  Warns (VentLossWarning) if the
    SMC lost through the vent reaches :data:`MAX_VENT_LOSS` of the initial mass.
    """
    from foamsmc.foam.build import edited_files
    from foamsmc.foam.dictionary import built_case
    from foamsmc.foam.run import run_state
    from foamsmc.outputs import Outputs
    d = Path(case_dir)
    case = built_case(d)
    data = read_press_dat(d / "postProcessing" / "press.dat")
    notes = run_state(d).warnings()
    edited = edited_files(d, case)
    if edited:
        notes.append(f"{', '.join(edited)} differ from what case.yaml gives (edited after "
                     "build-case?): the summary and the 1D overlay describe case.yaml")
    for w in notes:
        print(f"foamsmc: warning: {d}: {w}", file=sys.stderr)
    # the run's fields read (and checked against the mesh: foamsmc.foam.fields) before
    # anything is written
    from foamsmc.foam.fields import read_cells, write_times
    cells = read_cells(d, ("A", "alpha.smc")) \
        if [t for t in write_times(d) if float(t) > 0] else None   # the last write time's
    text = summary(data, case, d)
    # written beside DIR/results, replacing its files only once all are written (exports stay)
    results = Outputs(d / "results", files=[], overwrite=True)
    with results.writing() as out:
        _write_results(d, case, data, notes, out, oned, cells, text)
    out = d / "results"
    if vent_loss(data) >= MAX_VENT_LOSS:
        warnings.warn(f"{d}: {vent_loss(data) * 100:.3f} % of the SMC left through the vent "
                      f"(limit {MAX_VENT_LOSS * 100:g} %)", VentLossWarning, stacklevel=2)
    return out


def _write_results(d: Path, case, data, notes: list[str], out: Path, oned, cells,
                   text: str) -> None:
    from foamsmc import plots, timeseries
    fr = frame(data)
    timeseries.write_csv(out / "timeseries.csv", *timeseries.timeseries_rows(fr))
    shown = dict(fr)
    for k in ("Axx", "Ayy"):                       # press.dat of runs before the orientation
        shown.setdefault(k, np.full_like(fr["t"], np.nan))
    runs = [(f"{case.name} (smcFoam)", shown)]
    plots.save(plots.results_figure(runs, case), out / "results.png")
    from foamsmc.foam import gap
    from foamsmc.foam.fields import write_times
    if cells is not None:                          # the last write time's orientation
        plots.save(plots.orientation_field_figure(
            cells.centroids, cells.fields["A"], np.clip(cells.fields["alpha.smc"], 0, 1),
            f"{case.name} (smcFoam) at t = {cells.time:g} s"), out / "orientation.png")
    if case.geometry.sensors and write_times(d, gap.FIELDS):
        write_gap(d, case, switch_time(data), out)
    if oned is not None:                           # a 1D result given by the caller
        from foamsmc.oned import output
        output.write(oned, out / "oned")
        plots.save(plots.results_figure(runs + [(f"{case.name} (1D)", output.frame(oned))], case),
                   out / "results_vs_oned.png")
    if (d / "constant" / "bundleProperties").is_file():      # a run with bundles
        from foamsmc.foam import bundle_results
        text += "\n" + "\n".join(bundle_results.post(d, case, data, out))
    text += "".join(f"\n  WARNING: {w}" for w in notes)
    (out / "summary.txt").write_text(text + "\n")


