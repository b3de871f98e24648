"""`foamsmc fit compaction`: an EOS table from compaction trials (paper section 2.4).

At 100 % mold coverage nothing flows sideways: each trial is a curve of mold
pressure over Hencky strain E = ln(h/h0).  As in the paper, the trials are
averaged at fixed pressure levels: each trial's strain is interpolated (linearly
in p, through the origin E = 0 at p = 0) at every level, and the strains are
averaged.  Levels above a trial's highest pressure use that trial's last slope, at most
up to :data:`EXTRAPOLATION` times that pressure (the report lists the trials extrapolated).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from foamsmc import units
from foamsmc.characterization import COMPACTION_EXTRAPOLATION, COMPACTION_MAX_LEVELS
from foamsmc.characterization.report import FitResult, check_fragment, undetermined
from foamsmc.errors import InputError
from foamsmc.materials.compaction import check_table
from foamsmc.tables import read_csv

COLUMNS = ["trial", "hencky_strain", "pressure_bar"]

#: How far beyond a trial's highest pressure its last slope may carry the table, and the most
#: pressure levels of a table (one owner for the fits and the CLI's help: the package).
EXTRAPOLATION, MAX_LEVELS = COMPACTION_EXTRAPOLATION, COMPACTION_MAX_LEVELS
#: Trials averaged: their spread (the table's E sd) needs two.
MIN_TRIALS = 2


def read(path: str | Path) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """{trial: (strain, pressure in Pa)} from a trials CSV; each trial must be monotone."""
    c = read_csv(path, COLUMNS)
    trials = {}
    for t in np.unique(c["trial"]):
        if t != int(t):
            raise InputError(f"column 'trial': {t:g} is not a whole number (the trials are "
                             "numbered)", file=str(path))
        s = c["trial"] == t
        E, p = c["hencky_strain"][s], units.parse("1 bar", "pressure") * c["pressure_bar"][s]
        order = np.argsort(p)
        try:
            check_table(np.r_[0.0, E[order]], np.r_[0.0, p[order]])
        except ValueError as exc:
            raise InputError(f"trial {t:g}: {exc} (counting the origin as row 1)",
                             file=str(path)) from None
        trials[int(t)] = (E[order], p[order])
    return trials


def strain_at(levels, E, p):
    """Strain of one trial at pressure ``levels`` (Pa): linear through (0, 0), last slope beyond."""
    Es, ps = np.r_[0.0, E], np.r_[0.0, p]
    out = np.interp(levels, ps, Es)
    slope = (Es[-1] - Es[-2]) / (ps[-1] - ps[-2])
    return np.where(levels > ps[-1], Es[-1] + slope * (levels - ps[-1]), out)


def fit(trials: dict[int, tuple[np.ndarray, np.ndarray]], p_max: float = 120e5, levels: int = 20,
        reference: tuple[np.ndarray, np.ndarray] | None = None, source=None) -> FitResult:
    """Average the trials at ``levels`` pressures from 0 to ``p_max`` (Pa) into an EOS table.

    reference: optional (strain, pressure Pa) curve to compare with (the paper's interpolation).
    source: the data's file, for the messages. Refused (InputError, nothing fitted): fewer
    than :data:`MIN_TRIALS` trials, ``p_max`` beyond :data:`EXTRAPOLATION` times a trial's
    highest pressure, a table that is not finite or that a card refuses.
    """
    if isinstance(levels, bool) or not isinstance(levels, (int, np.integer)) or \
            not 2 <= levels <= MAX_LEVELS:
        raise InputError(f"expected a whole number of at least 2 and at most {MAX_LEVELS}, "
                         f"got {levels!r}", key="--levels")
    if not (np.isfinite(p_max) and p_max > 0):
        raise InputError(f"expected a positive pressure, got {p_max!r} Pa", key="--p-max")
    if len(trials) < MIN_TRIALS:
        raise undetermined(f"{len(trials)} trial(s): the table averages {MIN_TRIALS} or more "
                           "trials (their spread, E sd, needs two)", source)
    tops = {t: float(p[-1]) for t, (_, p) in trials.items()}
    lowest = min(tops, key=tops.get)
    if p_max > EXTRAPOLATION * tops[lowest] * (1 + 1e-12):
        raise undetermined(
            f"trial {lowest} reaches {units.to(tops[lowest], 'bar'):g} bar: a table to "
            f"{units.to(p_max, 'bar'):g} bar would extrapolate it beyond {EXTRAPOLATION:g} "
            f"times its highest pressure; give --p-max at most "
            f"{units.to(EXTRAPOLATION * tops[lowest], 'bar'):.4g} bar, or trials that reach "
            "higher", source)
    extrapolated = [(t, top) for t, top in tops.items() if p_max > top]
    P = np.linspace(0.0, p_max, levels)
    strains = np.array([strain_at(P, E, p) for E, p in trials.values()])
    E_avg = strains.mean(axis=0)
    E_avg[0] = 0.0
    spread = strains.std(axis=0, ddof=1)
    if not (np.all(np.isfinite(E_avg)) and np.all(np.isfinite(spread))):
        raise undetermined("the averaged table is not finite", source)
    try:
        check_table(E_avg, P)
    except ValueError as exc:
        raise undetermined(f"the averaged table is not a compaction curve ({exc})",
                           source) from None
    params = {"hencky_strain": E_avg, "pressure": P, "spread": spread}
    fragment = {"compaction": {"table": "fitted", "tables": {"fitted": {
        "source": f"average of {len(trials)} compaction trials at {levels} pressure levels",
        "pressure_unit": "bar",
        "hencky_strain": [round(float(e), 6) for e in E_avg],
        "pressure": [round(float(x), 4) for x in units.to(P, "bar")],
    }}}}
    check_fragment(fragment, source)
    lines = [
        "Compaction equation of state from trials at 100 % mold coverage",
        f"  {len(trials)} trials averaged at {levels} pressure levels, 0 to "
        f"{units.to(p_max, 'bar'):g} bar",
        "",
        f"  {'p (bar)':>9}{'E mean':>11}{'E sd':>9}" + (f"{'paper':>11}{'diff':>9}" if reference else ""),
    ]
    dev = None
    if reference is not None:
        E_ref = np.interp(P, reference[1], reference[0])
        dev = float(np.max(np.abs(E_avg - E_ref)))
        params["max_strain_difference"] = dev
    for i, pl in enumerate(P):
        row = f"  {units.to(pl, 'bar'):9.2f}{E_avg[i]:11.5f}{params['spread'][i]:9.5f}"
        if reference is not None:
            row += f"{E_ref[i]:11.5f}{E_avg[i] - E_ref[i]:9.5f}"
        lines.append(row)
    if dev is not None:
        lines += ["", f"  largest strain difference from the paper's interpolation: {dev:.5f}"]
    if extrapolated:
        lines += ["", "  extrapolated with the last slope (at most "
                  f"{EXTRAPOLATION:g} x a trial's highest pressure) beyond:"]
        lines += [f"    trial {t}: {units.to(top, 'bar'):g} bar" for t, top in extrapolated]
    return FitResult("compaction", params, fragment, "\n".join(lines),
                     _figure(trials, E_avg, P, reference))


def _figure(trials, E_avg, P, reference):
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.8), layout="constrained")
    for i, (t, (E, p)) in enumerate(trials.items()):
        ax.plot(-np.r_[0.0, E], units.to(np.r_[0.0, p], "bar"), "o-", ms=3, lw=1, alpha=0.7,
                color=f"C{i}", label=f"trial {t}")
    ax.plot(-E_avg, units.to(P, "bar"), "k-", lw=2, label="average (EOS table)")
    if reference is not None:
        ax.plot(-reference[0], units.to(reference[1], "bar"), "k--", lw=1, label="paper's interpolation")
    ax.set(xlabel="compressive Hencky strain -ln(h/h0)", ylabel="pressure (bar)",
           title="SMC compaction, 100 % mold coverage")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def read_reference(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """A (hencky_strain, pressure_bar) curve as (strain, Pa)."""
    c = read_csv(path, ["hencky_strain", "pressure_bar"])
    return c["hencky_strain"], units.parse("1 bar", "pressure") * c["pressure_bar"]


def run(path: str | Path, outdir: str | Path, reference: str | Path | None = None,
        p_max: float = 120e5, levels: int = 20) -> FitResult:
    """Read the trials (and optionally a reference curve), average, write the outputs."""
    trials = read(path)
    ref = read_reference(reference) if reference else None
    result = fit(trials, p_max, levels, ref, source=str(path))
    result.write(outdir)
    return result
