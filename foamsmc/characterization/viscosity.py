"""`foamsmc fit viscosity`: Cross-WLF-like parameters from rheometer data (paper section 2.2).

The paper minimises "the sum of squares of the normalized least-squares error at
each measured temperature for all specimens".  foamsmc reads that as: at every
measured (T, gamma_dot) the specimens are averaged, and the model's error is
normalised by that mean, r = (eta_model - eta_mean)/eta_mean.  This reproduces
the paper's plotted curve within 3.1 %; a relative error against each specimen
separately gives 8 %, a log error 7 % (both tried).

gamma_dot_0 = 0.1 1/s is fixed as in the paper.  With three temperatures the four
WLF parameters (D1, T*, alpha1, alpha2) are determined only up to a one-parameter
family: eta0 at the measured temperatures is fixed by the data, the parameters
are not.  The report says so and lists eta0(T_i) beside the paper's.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

from foamsmc import units
from foamsmc.characterization.report import FitResult, check_fragment, undetermined
from foamsmc.errors import InputError
from foamsmc.materials.viscosity import cross_wlf, zero_shear_viscosity
from foamsmc.tables import read_csv

#: The paper's parameters (table 2), SI.
PAPER = {"D1": 72e3, "shear_rate_0": 0.1, "n": 0.385, "T_star": 313.88,
         "alpha1": 7.94, "alpha2": 105.96}
NAMES = ("D1", "n", "T_star", "alpha1", "alpha2")
COLUMNS = ["temperature_C", "specimen", "shear_rate_1_per_s", "viscosity_kPa_s"]

#: What the data must hold for the fit to determine its parameters (docs/refuses.md): at every
#: temperature the Cross curve (eta0(T) and n) from MIN_SHEAR_RATES shear rates spanning a
#: factor of SHEAR_RATE_SPAN; the WLF terms (T*, alpha1, alpha2 beside D1) from
#: MIN_TEMPERATURES temperatures at least TEMPERATURE_STEP apart.
MIN_SHEAR_RATES = 3
SHEAR_RATE_SPAN = 2.0
MIN_TEMPERATURES = 3
TEMPERATURE_STEP = 1.0          # K

#: Columns that must be positive, and temperatures above absolute zero.
POSITIVE = {"temperature_C": (-273.15, "absolute zero"), "shear_rate_1_per_s": (0.0, "zero"),
            "viscosity_kPa_s": (0.0, "zero")}


def read(path: str | Path) -> dict[str, np.ndarray]:
    """Measurements in SI: T (K), specimen, shear_rate (1/s), eta (Pa s)."""
    c = read_csv(path, COLUMNS, greater_than=POSITIVE)
    return {"T": c["temperature_C"] + 273.15, "specimen": c["specimen"],
            "shear_rate": c["shear_rate_1_per_s"], "eta": c["viscosity_kPa_s"] * 1e3}


def specimen_means(T, shear_rate, eta):
    """Mean over specimens at every measured (T, gamma_dot): arrays (T, gamma_dot, mean, std)."""
    keys = sorted(set(zip(np.round(T, 6), np.round(shear_rate, 9))))
    Tm = np.array([k[0] for k in keys])
    gm = np.array([k[1] for k in keys])
    sel = [(np.isclose(T, a)) & (np.isclose(shear_rate, b)) for a, b in keys]
    mean = np.array([eta[s].mean() for s in sel])
    std = np.array([eta[s].std(ddof=1) if s.sum() > 1 else 0.0 for s in sel])
    return Tm, gm, mean, std


def _model(theta, shear_rate, T, shear_rate_0):
    D1, n, T_star, a1, a2 = theta
    return cross_wlf(shear_rate, T, D1, shear_rate_0, n, T_star, a1, a2)


def check_data(T, shear_rate, source=None) -> None:
    """Refuse data that cannot determine the fit (InputError naming ``source``): fewer than
    :data:`MIN_TEMPERATURES` temperatures, or a temperature with fewer than
    :data:`MIN_SHEAR_RATES` shear rates spanning less than :data:`SHEAR_RATE_SPAN`."""
    T, shear_rate = np.asarray(T, dtype=float), np.asarray(shear_rate, dtype=float)
    if T.size == 0:
        raise undetermined("no measurements", source)
    if np.any(T <= 0):
        raise undetermined("a temperature at or below absolute zero", source)
    for t in np.unique(np.round(T, 6)):
        g = np.unique(np.round(shear_rate[np.isclose(T, t)], 9))
        if g.size < MIN_SHEAR_RATES or g.max() / g.min() < SHEAR_RATE_SPAN:
            raise undetermined(
                f"at {t - 273.15:g} degC the data hold {g.size} shear rate(s)"
                + (f" ({g.min():g} to {g.max():g} 1/s)" if g.size > 1 else "")
                + f": the curve's zero-shear viscosity and n need at least {MIN_SHEAR_RATES} "
                f"shear rates spanning a factor of {SHEAR_RATE_SPAN:g} at every temperature",
                source)
    temps = np.unique(np.round(T, 6))
    groups = 1 + int(np.sum(np.diff(temps) >= TEMPERATURE_STEP))
    if groups < MIN_TEMPERATURES:
        shown = ", ".join(f"{t - 273.15:g}" for t in temps[:6]) + (" ..." if temps.size > 6 else "")
        raise undetermined(
            f"{groups} temperature(s) ({shown} degC): T_star, alpha1 and alpha2 need "
            f"measurements at {MIN_TEMPERATURES} or more temperatures at least "
            f"{TEMPERATURE_STEP:g} K apart", source)


def fit(T, shear_rate, eta, shear_rate_0: float = 0.1,
        paper_curve: dict | None = None, source=None) -> FitResult:
    """Fit D1, n, T*, alpha1, alpha2 (SI) by the normalised least squares of the module docstring.

    T (K), shear_rate (1/s), eta (Pa s): all measurements, all specimens.
    paper_curve: optional {"T", "shear_rate", "eta"} of the paper's plotted fit, for the figure
    and the report's comparison. source: the data's file, for the messages.
    Data that cannot determine the parameters (:func:`check_data`), a fit that ends on the
    edge of its search range, or parameters a card refuses: InputError, nothing fitted.
    """
    check_data(T, shear_rate, source)
    if not (np.isfinite(shear_rate_0) and shear_rate_0 > 0):
        raise InputError(f"expected a positive shear rate, got {shear_rate_0!r}",
                         key="--shear-rate-0")
    Tm, gm, mean, std = specimen_means(T, shear_rate, eta)
    temps = np.unique(Tm)
    # A generic start, not the paper's answer: middle temperature, a Cross slope of 0.5.
    T0 = float(temps[len(temps) // 2])
    n0 = 0.5
    low = gm == gm[Tm == T0].min()
    D10 = float(mean[(Tm == T0) & low][0] * (1 + (gm[(Tm == T0) & low][0] / shear_rate_0) ** (1 - n0)))
    x0 = np.array([np.log(D10), n0, T0, 10.0, 100.0])
    lo = np.array([np.log(1.0), 0.01, temps.min() - 100.0, 0.0, 1.0])
    hi = np.array([np.log(1e9), 1.0, temps.max() + 100.0, 100.0, 1000.0])

    def residual(x):
        th = (np.exp(x[0]), *x[1:])
        return (_model(th, gm, Tm, shear_rate_0) - mean) / mean

    sol = least_squares(residual, x0, bounds=(lo, hi), x_scale="jac", xtol=1e-14, ftol=1e-14)
    theta = (float(np.exp(sol.x[0])), *map(float, sol.x[1:]))
    params = dict(zip(NAMES, theta)) | {"shear_rate_0": shear_rate_0}
    rms = float(np.sqrt(np.mean(sol.fun ** 2)))
    if not (np.all(np.isfinite(sol.x)) and np.isfinite(rms)):
        raise undetermined("the fit of the viscosity does not converge to finite values", source)
    span = hi - lo
    for i, name in enumerate(NAMES):
        at_low = sol.x[i] - lo[i] <= 1e-6 * span[i]
        at_high = hi[i] - sol.x[i] <= 1e-6 * span[i] and name != "n"   # n = 1: Newtonian
        if at_low or at_high:
            edge = [np.exp(lo[0]), lo[1], lo[2] - 273.15, lo[3], lo[4]][i] if at_low else \
                [np.exp(hi[0]), hi[1], hi[2] - 273.15, hi[3], hi[4]][i]
            raise undetermined(f"the fit runs to the edge of its search range, {name} = "
                               f"{edge:g}{' degC' if name == 'T_star' else ''}: the data do not "
                               f"determine {name}", source)
    sv = np.linalg.svd(sol.jac, compute_uv=False)

    fragment = {"viscosity": {
        "model": "cross_wlf",
        "D1": units.format(params["D1"], "kPa s", 7),
        "shear_rate_0": units.format(shear_rate_0, "1/s"),
        "n": round(params["n"], 7),
        "T_star": f"{params['T_star'] - 273.15:.7g} degC",
        "alpha1": round(params["alpha1"], 7),
        "alpha2": f"{params['alpha2']:.7g} K",
    }}
    check_fragment(fragment, source)
    dev = None
    if paper_curve is not None:
        pred = _model(theta, paper_curve["shear_rate"], paper_curve["T"], shear_rate_0)
        dev = float(np.max(np.abs(pred / paper_curve["eta"] - 1)))

    lines = [
        "Cross-WLF-like viscosity fit  eta = eta0(T) / (1 + (gamma_dot/gamma_dot_0)^(1-n))",
        "  eta0 = D1 exp(-alpha1 (T - T*) / (alpha2 + T - T*)),  gamma_dot_0 = "
        f"{shear_rate_0:g} 1/s fixed",
        f"  data: {eta.size} points, {len(np.unique(np.round(T, 6)))} temperatures, "
        f"specimens averaged at each (T, gamma_dot): {mean.size} means",
        "  objective: sum of ((eta_model - eta_mean)/eta_mean)^2",
        "",
        f"  {'parameter':<12}{'fitted':>14}{'paper':>14}",
    ]
    show = {"D1": (1e-3, "kPa s"), "n": (1, ""), "T_star": (None, "degC"),
            "alpha1": (1, ""), "alpha2": (1, "K")}
    for k, (scale, unit) in show.items():
        f, p = params[k], PAPER[k]
        if scale is None:
            f, p = f - 273.15, p - 273.15
        else:
            f, p = f * scale, p * scale
        lines.append(f"  {k:<12}{f:>14.5g}{p:>14.5g}  {unit}")
    lines += ["", "  zero-shear viscosity at the measured temperatures (determined by the data):"]
    for t in temps:
        e_fit = zero_shear_viscosity(t, params["D1"], params["T_star"], params["alpha1"], params["alpha2"])
        e_pap = zero_shear_viscosity(t, PAPER["D1"], PAPER["T_star"], PAPER["alpha1"], PAPER["alpha2"])
        lines.append(f"    T = {t - 273.15:5.1f} degC   eta0 = {e_fit / 1e3:10.4g} kPa s   "
                     f"(paper {e_pap / 1e3:10.4g} kPa s)")
    lines += [
        "",
        f"  RMS normalised error against the specimen means: {rms:.4f}",
        f"  Jacobian singular values: {', '.join(f'{s:.3g}' for s in sv)}",
        "  note: with three temperatures D1, T*, alpha1, alpha2 form a one-parameter family of",
        "        equally good fits; compare eta0(T) above rather than the parameters one by one.",
    ]
    if dev is not None:
        lines.append(f"  largest deviation from the paper's plotted curve: {100 * dev:.2f} %")
    params["rms_normalised_error"] = rms
    if dev is not None:
        params["max_deviation_from_paper_curve"] = dev
    return FitResult("viscosity", params, fragment, "\n".join(lines),
                     _figure(T, shear_rate, eta, Tm, gm, mean, std, theta, shear_rate_0, paper_curve))


def _figure(T, g, eta, Tm, gm, mean, std, theta, g0, paper_curve):
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.8), layout="constrained")
    grid = np.geomspace(min(g.min(), 0.3), max(g.max(), 60), 200)
    for i, t in enumerate(np.unique(Tm)):
        color = f"C{i}"
        s = np.isclose(Tm, t)
        ax.errorbar(gm[s], mean[s] / 1e3, yerr=std[s] / 1e3, fmt="o", ms=4, color=color,
                    alpha=0.6, label=f"{t - 273.15:.0f} °C measured (mean ± sd)")
        ax.plot(grid, _model(theta, grid, t, g0) / 1e3, "-", color=color, label=f"{t - 273.15:.0f} °C fit")
        if paper_curve is not None:
            p = np.isclose(paper_curve["T"], t)
            ax.plot(paper_curve["shear_rate"][p], paper_curve["eta"][p] / 1e3, "--", color="k",
                    lw=1, label="paper's fit" if i == 0 else None)
    ax.set(xscale="log", yscale="log", xlabel="shear rate (1/s)", ylabel="viscosity (kPa s)",
           title="SMC paste viscosity, Cross-WLF-like fit")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    return fig


def read_paper_curve(path: str | Path) -> dict[str, np.ndarray]:
    """The paper's plotted fit (temperature_C, shear_rate_1_per_s, viscosity_kPa_s) in SI."""
    c = read_csv(path, ["temperature_C", "shear_rate_1_per_s", "viscosity_kPa_s"],
                 greater_than=POSITIVE)
    return {"T": c["temperature_C"] + 273.15, "shear_rate": c["shear_rate_1_per_s"],
            "eta": c["viscosity_kPa_s"] * 1e3}


def run(path: str | Path, outdir: str | Path, paper_curve: str | Path | None = None,
        shear_rate_0: float = 0.1) -> FitResult:
    """Read the measurements (and optionally the paper's curve), fit, write the outputs."""
    d = read(path)
    curve = read_paper_curve(paper_curve) if paper_curve else None
    result = fit(d["T"], d["shear_rate"], d["eta"], shear_rate_0, curve, source=str(path))
    result.write(outdir)
    return result
