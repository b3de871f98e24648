"""``foamsmc fit friction``: power-law mold friction from press-rheometer pressure sensors.

model.md §1.3 (paper section 2.3.1).  Plug flow between two sensors at
x_s < x_{s+1} balances the pressure drop against the friction on both molds,

    tau = h (p_{s+1} - p_s) / (2 (x_{s+1} - x_s))          (< 0 while SMC flows outward)
    v_s = -(hdot/h) (x_s + (x_{s+1} - x_s)/2)               (> 0 while the mold closes)

(the paper prints v_s without the minus sign).  Only adjacent pairs with
p_s - p_{s+1} > 5 bar, both sensors covered, and only while the gap
closes are used.  The pairs are fitted to tau = -lambda (|v_s|/v0)^(m-1) v_s,
i.e. log|tau| = log(lambda v0) + m log(|v_s|/v0), by linear least squares,
then (by default) refined against the law averaged over each pair's span,
which is what the pressure difference measures (see :func:`pair_average_stress`).

Input CSV (``#`` comment lines allowed): ``time_s``, the gap ``gap_mm`` and one
pressure column per sensor named by its position along the flow,
``p_<x>mm_bar``, e.g.::

    time_s,gap_mm,p_32mm_bar,p_146mm_bar,p_248mm_bar,p_450mm_bar
    0.00,4.500,130.2,118.5,104.3,61.0
    0.05,4.450,133.0,121.1,106.6,62.8
"""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import FuncFormatter
from scipy import optimize

from foamsmc import tables, units
from foamsmc.characterization.report import FitResult, check_fragment
from foamsmc.errors import InputError
from foamsmc.materials.friction import friction_stress

#: The paper's parameters (Table 4), SI.
PAPER = {"lambda": 3.0e6, "m": 0.6, "v0": 1e-3}

#: Centre-line sensors of the press rheometer (model.md §2), m.
RHEOMETER_SENSORS = {"P1": 0.032, "P2": 0.146, "P3": 0.248, "P5": 0.450, "P6": 0.552,
                     "P7": 0.604, "P9": 0.709}

#: Options of :func:`run` and :func:`pairs`: SI default and dimension for units.parse.
OPTIONS = {"dp_min": (5e5, "pressure"), "p_covered": (1e5, "pressure"), "v0": (1e-3, "velocity")}

#: The command-line option of each of :data:`OPTIONS` (``run(flags=FLAGS)`` names them so).
FLAGS = {"dp_min": "--min-drop", "p_covered": "--p-covered", "v0": "--v0"}

#: The pairs' slip velocities must span at least this factor for lambda and m (the slope of
#: log|tau| over log v_s) to be determined (docs/refuses.md).
SLIP_SPAN = 2.0

_SENSOR = re.compile(r"^p_(?P<pos>\d+(?:\.\d*)?|\.\d+)mm_bar$")


def sensor_column(x):
    """CSV column name of a pressure sensor at position x (m), e.g. ``p_32mm_bar``."""
    return f"p_{units.to(x, 'mm'):.6g}mm_bar"


def sensor_label(x):
    """``P1 (32 mm)`` for a rheometer sensor, else ``32 mm``."""
    name = next((n for n, xs in RHEOMETER_SENSORS.items() if abs(xs - x) < 5e-4), None)
    mm = f"{units.to(x, 'mm'):g} mm"
    return f"{name} ({mm})" if name else mm


def read(path):
    """Read a sensor CSV: (times s, gap m, sensor positions x m (sorted), p Pa of shape (n_t, n_x))."""
    fixed, x, p = tables.read_sensor_table(path, ["time_s", "gap_mm"], _SENSOR.pattern, "p_32mm_bar")
    gap = units.si(fixed["gap_mm"], "mm")
    if np.any(gap <= 0):
        raise InputError("column 'gap_mm' must be > 0", file=str(path), key="gap_mm")
    return fixed["time_s"], gap, x, units.si(p, "bar")


def write_csv(path, times, gap, x, p, comment=""):
    """Write a trial (SI arrays; p of shape (n_t, n_x)) in the format :func:`read` reads."""
    header = ",".join(["time_s", "gap_mm"] + [sensor_column(xi) for xi in x])
    cols = np.column_stack([times, units.to(gap, "mm"), units.to(np.asarray(p), "bar")])
    lines = [f"# {c}" for c in comment.splitlines()] + [header]
    lines += [",".join(f"{v:.7g}" for v in row) for row in cols]
    Path(path).write_text("\n".join(lines) + "\n")


@dataclasses.dataclass
class Pairs:
    """(v_s, tau) evaluations of adjacent sensor pairs, SI.

    tau:   mean friction stress between the two sensors, Pa (< 0)
    rate:  -hdot/h at the sample, 1/s (> 0 while closing); v = rate * x in plug flow
    first, second: positions x_s < x_{s+1} of the pair's sensors, m
    trial: index of the trial (file) the pair comes from
    """

    tau: np.ndarray
    rate: np.ndarray
    first: np.ndarray
    second: np.ndarray
    trial: np.ndarray

    @property
    def v_s(self):
        """Slip velocity at the pair's mid point, v_s = -(hdot/h)(x_s + (x_{s+1} - x_s)/2), m/s."""
        return self.rate * 0.5 * (self.first + self.second)

    @classmethod
    def concatenate(cls, items):
        return cls(*(np.concatenate([getattr(i, f.name) for i in items])
                     for f in dataclasses.fields(cls)))

    def __len__(self):
        return len(self.tau)


def pairs(times, gap, x, p, dp_min=OPTIONS["dp_min"][0], p_covered=OPTIONS["p_covered"][0],
          trial=0) -> Pairs:
    """(v_s, tau) of every adjacent sensor pair and sample that passes the filters (model.md §1.3).

    times (s), gap h (m), sorted sensor positions x (m), pressures p (Pa, (n_t, n_x)).
    hdot = dh/dt by central differences (np.gradient).  A sample counts while
    the gap closes (hdot < 0), for pairs with p_s - p_{s+1} > dp_min (the
    paper's 5 bar) whose two sensors both read at least ``p_covered``: a
    pair whose downstream sensor is not yet reached by the flow front (it
    reads ~0) sees the pressure drop over less than x_{s+1} - x_s, which
    would bias tau low (the paper does not say how it treats them).
    """
    times, h, x, p = (np.asarray(a, dtype=float) for a in (times, gap, x, p))
    if np.any(np.diff(x) <= 0):
        raise ValueError("sensor positions must increase strictly")
    rate = -np.gradient(h, times) / h
    tau = h[:, None] * (p[:, 1:] - p[:, :-1]) / (2.0 * np.diff(x))
    use = ((rate > 0)[:, None] & (p[:, :-1] - p[:, 1:] > dp_min)
           & (p[:, :-1] >= p_covered) & (p[:, 1:] >= p_covered))
    shape = tau.shape
    return Pairs(tau[use], np.broadcast_to(rate[:, None], shape)[use],
                 np.broadcast_to(x[:-1], shape)[use], np.broadcast_to(x[1:], shape)[use],
                 np.full(int(use.sum()), trial))


#: Gauss-Legendre nodes and weights on [0, 1] for the pair averages.
_GL = tuple(0.5 * (a + 1.0) if i == 0 else 0.5 * a
            for i, a in enumerate(np.polynomial.legendre.leggauss(8)))


def pair_average_stress(pr: Pairs, lam, m, v0):
    """Friction law averaged over each pair's span, (1/dx) int tau(rate x) dx, Pa.

    This is what tau = h dp/(2 dx) measures exactly in plug flow (v = rate x);
    the paper's evaluation at the mid point instead underestimates |tau| by
    the concavity of v^m (1.8 % for the pair 32/146 mm at m = 0.6, which
    biases a fit of lambda by about 4 % through the extrapolation to v0).
    """
    nodes, weights = _GL
    xq = pr.first[:, None] + (pr.second - pr.first)[:, None] * nodes
    return friction_stress(pr.rate[:, None] * xq, lam, m, v0) @ weights


def fit_pairs(pr: Pairs, v0=PAPER["v0"], refine=True):
    """lambda (Pa s/m) and m of tau = -lambda (|v_s|/v0)^(m-1) v_s from pair evaluations.

    First linear least squares of log|tau| = log(lambda v0) + m log(|v_s|/v0)
    with v_s at the pairs' mid points (the paper's evaluation; sensor errors
    are roughly relative, so log residuals).  ``refine``: then nonlinear
    least squares of the same log residuals against the pair-averaged law
    (:func:`pair_average_stress`), which removes the mid-point bias.
    Returns (lambda, m).
    """
    if len(pr) < 2 or np.ptp(np.log(pr.v_s)) == 0:
        raise ValueError(f"need pairs at two or more slip velocities to fit lambda and m, "
                         f"got {len(pr)} pair evaluation(s)")
    span = float(pr.v_s.max() / pr.v_s.min())
    if span < SLIP_SPAN:
        raise ValueError(f"the {len(pr)} pair evaluations have slip velocities from "
                         f"{units.to(pr.v_s.min(), 'mm/s'):.4g} to "
                         f"{units.to(pr.v_s.max(), 'mm/s'):.4g} mm/s, a factor of {span:.3g}: "
                         f"m (the slope of log|tau| over log v_s) needs slip velocities "
                         f"spanning a factor of {SLIP_SPAN:g} or more (sensors further apart, "
                         "trials at other closing speeds)")
    A = np.column_stack([np.ones(len(pr)), np.log(pr.v_s / v0)])
    (c, m), *_ = np.linalg.lstsq(A, np.log(np.abs(pr.tau)), rcond=None)
    lam = np.exp(c) / v0
    if refine:
        def residual(q):
            return np.log(pair_average_stress(pr, np.exp(q[0]), q[1], v0) / pr.tau)

        sol = optimize.least_squares(residual, [np.log(lam), m])
        lam, m = np.exp(sol.x[0]), sol.x[1]
    return float(lam), float(m)


def fit(times, gap, x, p, *, dp_min=OPTIONS["dp_min"][0], p_covered=OPTIONS["p_covered"][0],
        v0=PAPER["v0"], refine=True, source=None) -> FitResult:
    """Fit lambda and m to one trial (SI arrays, see :func:`pairs`); see :func:`fit_trials`."""
    return fit_trials([(times, gap, x, p)], dp_min=dp_min, p_covered=p_covered, v0=v0,
                      refine=refine, source=source)


def fit_trials(trials, *, dp_min=OPTIONS["dp_min"][0], p_covered=OPTIONS["p_covered"][0],
               v0=PAPER["v0"], refine=True, names=None, source=None) -> FitResult:
    """Fit lambda and m to the pooled pairs of several trials [(times, gap, x, p), ...] (SI).

    Pairs whose slip velocities span less than :data:`SLIP_SPAN` (ValueError), or a lambda or
    m that a card refuses (InputError naming ``source``, the data files): nothing fitted."""
    pr = Pairs.concatenate([pairs(*tr, dp_min=dp_min, p_covered=p_covered, trial=i)
                            for i, tr in enumerate(trials)])
    lam, m = fit_pairs(pr, v0=v0, refine=refine)
    if not (np.isfinite(lam) and np.isfinite(m)):
        raise ValueError(f"the fit does not converge (lambda = {lam}, m = {m})")
    resid = np.log((pair_average_stress(pr, lam, m, v0) if refine
                    else friction_stress(pr.v_s, lam, m, v0)) / pr.tau)
    parameters = {"lambda": lam, "m": m, "v0": v0, "pairs": len(pr),
                  "rms_log_residual": float(np.sqrt(np.mean(resid**2))),
                  "dp_min": dp_min, "p_covered": p_covered}
    fragment = {"friction": {"lambda": units.format(lam, "MN s/m^3", digits=4),
                             "m": float(f"{m:.4g}"),
                             "v0": units.format(v0, "mm/s")}}
    check_fragment(fragment, source)
    names = names or [f"trial {i + 1}" for i in range(len(trials))]
    return FitResult("friction", parameters, fragment,
                     _report(parameters, pr, refine, names), _figure(pr, lam, m, v0, names))


def _report(par, pr, refine, names):
    lam_unit = "MN s/m^3"
    lines = ["Hydrodynamic power-law mold friction (model.md §1.3):",
             "tau = -lambda (|v_s|/v0)^(m-1) v_s, from adjacent sensor pairs in plug flow.", "",
             f"{'':10s}{'fitted':>16s}{'paper':>16s}{'difference':>12s}",
             f"{'lambda':10s}{units.format(par['lambda'], lam_unit, 4):>16s}"
             f"{units.format(PAPER['lambda'], lam_unit, 4):>16s}"
             f"{100 * (par['lambda'] / PAPER['lambda'] - 1):+11.1f}%",
             f"{'m':10s}{par['m']:>16.4g}{PAPER['m']:>16.4g}"
             f"{100 * (par['m'] / PAPER['m'] - 1):+11.1f}%",
             f"{'v0':10s}{units.format(par['v0'], 'mm/s'):>16s}"
             f"{units.format(PAPER['v0'], 'mm/s'):>16s}", "",
             "fit: linear least squares in log-log at the pairs' mid points"
             + (", refined against the pair-averaged law" if refine else " (the paper's)"),
             f"pairs used: {par['pairs']} evaluations"
             f" (p_s - p_s+1 > {units.to(par['dp_min'], 'bar'):g} bar, both sensors"
             f" >= {units.to(par['p_covered'], 'bar'):g} bar, gap closing)",
             f"RMS of log(tau_fit/tau): {par['rms_log_residual']:.3f}",
             f"slip velocities {units.to(pr.v_s.min(), 'mm/s'):.3g} to "
             f"{units.to(pr.v_s.max(), 'mm/s'):.3g} mm/s", ""]
    for first in np.unique(pr.first):
        sel = pr.first == first
        lines.append(f"  pairs from {sensor_label(first):>14s}: {int(sel.sum())}")
    if len(names) > 1:
        lines += [f"  {n}: {int(np.sum(pr.trial == i))} evaluations" for i, n in enumerate(names)]
    return "\n".join(lines)


def _tick(v, _pos):
    mantissa = v / 10 ** np.floor(np.log10(v)) if v > 0 else 0
    return f"{v:g}" if np.isclose(mantissa, [1, 2, 5]).any() else ""


def _figure(pr, lam, m, v0, names):
    """Log-log |tau| (kPa) over v_s (mm/s), coloured by the pair's first sensor, like the paper's."""
    fig, ax = plt.subplots(figsize=(6.0, 4.4))
    firsts = np.unique(pr.first)
    colors = plt.cm.tab10(np.arange(len(firsts)) % 10)
    markers = "o^sDvP*X"
    for c, first in zip(colors, firsts):
        for i in range(len(names)):
            sel = (pr.first == first) & (pr.trial == i)
            if sel.any():
                ax.loglog(units.to(pr.v_s[sel], "mm/s"), units.to(np.abs(pr.tau[sel]), "kPa"),
                          markers[i % len(markers)], ms=3, color=c, alpha=0.6, mfc="none",
                          label=sensor_label(first) if i == 0 else None)
    v = np.geomspace(pr.v_s.min(), pr.v_s.max(), 100)
    ax.loglog(units.to(v, "mm/s"), units.to(np.abs(friction_stress(v, lam, m, v0)), "kPa"), "k--",
              label=f"fit: λ = {units.format(lam, 'MN s/m^3', 3)}, m = {m:.3g}")
    ax.loglog(units.to(v, "mm/s"),
              units.to(np.abs(friction_stress(v, PAPER["lambda"], PAPER["m"], PAPER["v0"])), "kPa"),
              ":", color="0.5", label="paper: λ = 3.0 MN s/m³, m = 0.6")
    for axis in (ax.xaxis, ax.yaxis):  # plain numbers at 1, 2, 5 x 10^n, not powers of ten
        axis.set_major_formatter(FuncFormatter(_tick))
        axis.set_minor_formatter(FuncFormatter(_tick))
    ax.set_xlabel("slip velocity $v_s$ (mm/s)")
    ax.set_ylabel("friction stress $|\\tau|$ (kPa)")
    ax.legend(fontsize=7, title="first sensor of the pair", title_fontsize=7)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    return fig


def synthesize(lam=PAPER["lambda"], m=PAPER["m"], v0=PAPER["v0"], *, h0=4.5e-3, X0=0.6,
               hdot=-1e-3, x=tuple(RHEOMETER_SENSORS.values()), X_max=0.8, n_times=200,
               noise=0.0, seed=0):
    """Synthetic trial (times s, gap m, x m, p Pa (n_t, n_x)) of friction-dominated plug flow.

    model.md §6.3 (incompressible, viscous stress neglected), constant
    closing speed hdot < 0 from h0, front X = X0 h0/h:

        p(x) = (2 lambda / (h v0^(m-1))) (|hdot|/h)^m (X^(m+1) - x^(m+1)) / (m+1),  x < X,

    and 0 at uncovered sensors.  The trial ends when the front reaches
    X_max (the mold's end).  Defaults: the 75 % trial (600 mm stack,
    4.5 mm high).  ``noise``: standard deviation (Pa) of Gaussian sensor
    noise added where a sensor is covered.
    """
    x = np.asarray(x, dtype=float)
    h_end = h0 * X0 / X_max
    times = np.linspace(0.0, (h_end - h0) / hdot, n_times)
    h = h0 + hdot * times
    X = (X0 * h0 / h)[:, None]
    p = (2.0 * lam / (h * v0 ** (m - 1.0)) * (abs(hdot) / h) ** m)[:, None] \
        * (X ** (m + 1.0) - x ** (m + 1.0)) / (m + 1.0)
    covered = x < X
    rng = np.random.default_rng(seed)
    p = np.where(covered, p + noise * rng.standard_normal(p.shape), 0.0)
    return times, h, x, p


def run(csv_paths, outdir, *, refine=True, flags=None, **options) -> FitResult:
    """Read one or several trial CSVs, fit, write ``friction_fit.{yaml,txt,png}`` into ``outdir``.

    ``options``: dp_min (default "5 bar"), p_covered ("1 bar"), v0 ("1 mm/s"),
    as strings with units. ``flags``: how messages name the options (the command line's
    :data:`FLAGS`; default the keywords).
    """
    known = {}
    for key, text in options.items():
        if key not in OPTIONS:
            raise InputError(f"unknown option; expected one of {', '.join(OPTIONS)}", key=key)
        flag = (flags or {}).get(key, key)
        try:
            known[key] = units.parse(text, OPTIONS[key][1])
        except ValueError as exc:
            raise InputError(str(exc), key=flag) from None
        if key == "v0" and known[key] <= 0:
            raise InputError(f"the reference velocity must be positive, got {text!r}",
                             key=(flags or {}).get(key, "--v0"))
        if known[key] < 0:
            raise InputError(f"expected a pressure of 0 or more, got {text!r}", key=flag)
    paths = [csv_paths] if isinstance(csv_paths, (str, Path)) else list(csv_paths)
    trials = [read(p) for p in paths]
    where = ", ".join(str(p) for p in paths)
    try:
        result = fit_trials(trials, refine=refine, names=[Path(p).name for p in paths],
                            source=where, **known)
    except ValueError as exc:  # too few usable pairs: say which files
        raise InputError(f"{exc}; nothing was written", file=where) from None
    result.write(outdir)
    return result
