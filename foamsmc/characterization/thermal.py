"""``foamsmc fit thermal``: conductivity kappa and gap conductance k from a heated stack.

Paper section 2.1: a stack of ten 1.1 mm SMC sheets (H = 11 mm) lies on a
mold at T_M = 145 degC, insulated elsewhere; thermocouples sit between the
layers, T1 on the bottom surface (z = 0, between mold and stack).  The
model is 1D conduction with a gap conductance at z = 0 and an adiabatic
top, uniform T_0 = 24 degC at t = 0; rho and c_p are known.  kappa and k are
fitted by least squares on all sensor histories with the exact eigen-series
(:func:`foamsmc.materials.thermal.robin_slab_series`).

Input CSV (``#`` comment lines allowed): a column ``time_s`` (s since the
stack was placed on the mold) and one column per thermocouple named by its
height above the mold surface, ``T_<z>mm_C`` (degC), e.g.::

    time_s,T_0mm_C,T_1.1mm_C,T_2.2mm_C,T_3.3mm_C
    0,24.0,24.0,24.0,24.0
    10,61.2,30.5,24.9,24.1
"""

from __future__ import annotations

import re
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from scipy import optimize

from foamsmc import tables, units
from foamsmc.characterization.report import FitResult, check_fragment, undetermined
from foamsmc.errors import InputError
from foamsmc.materials.thermal import robin_slab_series

#: The paper's fitted values (Table 2), SI.
PAPER = {"conductivity": 0.163, "gap_conductance": 403.0}

#: Known quantities of the experiment (paper section 2.1), SI; ``run`` options override them.
DEFAULTS = {"rho": 1480.0, "cp": 1530.0, "TM": 418.15, "T0": 297.15, "H": 0.011}

#: Engineers' form of each option of :func:`run` and its dimension for units.parse.
OPTIONS = {"rho": "density", "cp": "specific heat", "TM": "temperature",
           "T0": "temperature", "H": "length"}

#: The command-line option of each of :data:`OPTIONS` (``run(flags=FLAGS)`` names them so).
FLAGS = {"rho": "--density", "cp": "--specific-heat", "TM": "--mold-temperature",
         "T0": "--initial-temperature", "H": "--height"}

#: The card's or case's key whose bounds each option has (foamsmc.config: a density of
#: 100 to 20 000 kg/m^3, a specific heat of 100 to 1e5 J/(kg K), temperatures of -100 to
#: 400 degC, a stack of at most 200 mm).
SCHEMA = {"rho": ("material", "density"), "cp": ("thermal", "specific_heat"),
          "TM": ("process", "mold_temperature"), "T0": ("process", "initial_temperature"),
          "H": ("geometry", "stack_height")}

#: What the data and options must give for kappa and k to be determined (docs/refuses.md):
#: a mold at least MIN_CONTRAST hotter or colder than the stack, thermocouples that change by
#: at least MIN_RISE of that difference, relative standard errors of at most MAX_REL_STDERR.
MIN_CONTRAST = 5.0          # K
MIN_RISE = 0.1
MAX_REL_STDERR = 1.0

#: Sensor heights of the paper's stack: T1..T10 at (i - 1) * 1.1 mm; T9, T10 see no change.
PAPER_SENSORS = np.arange(10) * 1.1e-3

_SENSOR = re.compile(r"^T_(?P<pos>\d+(?:\.\d*)?|\.\d+)mm_C$")



def sensor_column(z):
    """CSV column name of a thermocouple at height z (m), e.g. ``T_1.1mm_C``."""
    return f"T_{units.to(z, 'mm'):.6g}mm_C"


def read(path):
    """Read a thermocouple CSV: (times in s, sensor heights z in m, T in K of shape (n_t, n_z))."""
    fixed, z, T = tables.read_sensor_table(path, ["time_s"], _SENSOR.pattern, "T_1.1mm_C",
                                           greater_than={"T_*": (-273.15, "absolute zero")})
    return fixed["time_s"], z, units.si(T, "degC")


def write_csv(path, times, z, T, comment=""):
    """Write histories T (K, shape (n_t, n_z)) at heights z (m) in the format :func:`read` reads."""
    header = ",".join(["time_s"] + [sensor_column(zi) for zi in z])
    lines = [f"# {c}" for c in comment.splitlines()] + [header]
    lines += [",".join(f"{v:.6g}" for v in row) for row in np.column_stack([times, units.to(T, "degC")])]
    Path(path).write_text("\n".join(lines) + "\n")


def model(times, z, kappa, k, rho=DEFAULTS["rho"], cp=DEFAULTS["cp"], TM=DEFAULTS["TM"],
          T0=DEFAULTS["T0"], H=DEFAULTS["H"]):
    """Modelled sensor histories T (K), shape (n_t, n_z): the exact series of paper section 2.1."""
    t = np.asarray(times, dtype=float)[:, None]
    return robin_slab_series(np.asarray(z, dtype=float)[None, :], t, H, kappa, k, rho, cp, T0, TM)


def synthesize(times, z=PAPER_SENSORS[:8], kappa=PAPER["conductivity"], k=PAPER["gap_conductance"],
               noise=0.01, seed=0, **known):
    """Synthetic thermocouple histories (K), shape (n_t, n_z), for tests and documentation.

    The exact model plus Gaussian noise of standard deviation
    ``noise * (T_M - T_0)`` (additive, a fraction of the whole temperature
    rise: 1 % is 1.21 K for the paper's 24 -> 145 degC).  ``known``: rho,
    cp, TM, T0, H in SI (defaults :data:`DEFAULTS`).
    """
    p = {**DEFAULTS, **known}
    T = model(times, z, kappa, k, **p)
    rng = np.random.default_rng(seed)
    return T + noise * (p["TM"] - p["T0"]) * rng.standard_normal(T.shape)


def check_option(key: str, text, name: str | None = None) -> float:
    """Option ``key`` (``text`` with its unit) in SI, within the bounds of the card's or the
    case's key for it (:data:`SCHEMA`); InputError naming ``name`` (default the key)."""
    from typing import Annotated

    import pydantic

    from foamsmc.config import case, material
    name = name or key
    try:
        value = units.parse(text, OPTIONS[key])
    except ValueError as exc:
        raise InputError(str(exc), key=name) from None
    model, field = SCHEMA[key]
    owner = {"material": material.Material, "thermal": material.Thermal,
             "process": case.Process, "geometry": case.Geometry}[model]
    info = owner.model_fields[field]
    try:
        pydantic.TypeAdapter(Annotated[info.annotation, *info.metadata]).validate_python(text)
    except pydantic.ValidationError as exc:
        msg = exc.errors()[0]["msg"].removeprefix("Value error, ")
        where = f"{model}.{field}" if model != "material" else field
        raise InputError(f"{text!r}: {msg} (the bounds of {where} in a "
                         f"{'card' if model in ('material', 'thermal') else 'case'})",
                         key=name) from None
    return value


def check_data(times, z, T, p: dict, source=None, flags=None) -> None:
    """Refuse options and data that cannot determine kappa and k (InputError, the options
    named by ``flags``): a mold within :data:`MIN_CONTRAST` of the initial temperature, a
    history that changes by less than :data:`MIN_RISE` of that difference."""
    names = flags or {}
    contrast = abs(p["TM"] - p["T0"])
    if contrast < MIN_CONTRAST:
        raise InputError(f"the mold temperature ({units.to(p['TM'], 'degC'):g} degC) is within "
                         f"{MIN_CONTRAST:g} K of the initial temperature "
                         f"({units.to(p['T0'], 'degC'):g} degC): no heat flows that the fit "
                         f"could follow (give the {names.get('TM', 'TM')} and "
                         f"{names.get('T0', 'T0')} of the test)", key=names.get("TM", "TM"))
    if T.size == 0 or times.size < 3:
        raise undetermined(f"{times.size} time(s): the histories need three or more", source)
    rise = float(np.max(np.ptp(T, axis=0)))
    if rise < MIN_RISE * contrast:
        raise undetermined(
            f"the thermocouples change by at most {rise:.3g} K, less than {100 * MIN_RISE:g} % "
            f"of the {contrast:.4g} K between the mold and the initial temperature: the "
            "histories show no heating that could determine the conductivity and the gap "
            "conductance", source)


def fit(times, z, T, *, kappa0=0.3, k0=200.0, source=None, flags=None, **known) -> FitResult:
    """Fit kappa (W/(m K)) and k (W/(m^2 K)) to histories T (K, (n_t, n_z)) at heights z (m).

    Least squares on all samples (K) over log(kappa), log(k), which keeps
    both positive and makes their very different scales comparable.
    ``known``: rho, cp, TM, T0, H in SI (defaults :data:`DEFAULTS`, the paper's).
    The standard errors come from the Jacobian at the optimum.
    ``source`` (the data's file) and ``flags`` (the options' names) are for the messages:
    data that cannot determine kappa and k (:func:`check_data`), standard errors that are not
    finite or above :data:`MAX_REL_STDERR`, values a card refuses: InputError.
    """
    p = {**DEFAULTS, **known}
    unknown = set(p) - set(DEFAULTS)
    if unknown:
        raise TypeError(f"unknown option(s) {sorted(unknown)}; expected {sorted(DEFAULTS)}")
    times, z, T = (np.asarray(a, dtype=float) for a in (times, z, T))
    check_data(times, z, T, p, source, flags)

    def residual(x):
        return (model(times, z, *np.exp(x), **p) - T).ravel()

    sol = optimize.least_squares(residual, np.log([kappa0, k0]), x_scale=1.0, method="trf")
    kappa, k = np.exp(sol.x)
    rms = float(np.sqrt(np.mean(sol.fun**2)))
    dof = max(sol.fun.size - 2, 1)
    try:  # covariance of log-parameters = relative standard errors
        cov = np.linalg.inv(sol.jac.T @ sol.jac) * (sol.fun @ sol.fun) / dof
        rel_err = np.sqrt(np.diag(cov))
    except np.linalg.LinAlgError:
        rel_err = np.full(2, np.nan)
    if not (np.all(np.isfinite(sol.x)) and np.isfinite(rms)):
        raise undetermined("the fit does not converge to finite values", source)
    if not np.any(np.isfinite(rel_err)):
        raise undetermined("the data do not determine the conductivity and the gap "
                           "conductance (the fit's Jacobian is singular: the histories do "
                           "not change with them)", source)
    for name, err in zip(("conductivity", "gap conductance"), rel_err):
        if not (np.isfinite(err) and err <= MAX_REL_STDERR):
            raise undetermined(f"the data do not determine the {name} (relative standard "
                               f"error {100 * err:.3g} %, expected at most "
                               f"{100 * MAX_REL_STDERR:g} %)", source)
    parameters = {"conductivity": float(kappa), "gap_conductance": float(k),
                  "conductivity_rel_stderr": float(rel_err[0]),
                  "gap_conductance_rel_stderr": float(rel_err[1]),
                  "rms_residual": rms, "biot": float(k * p["H"] / kappa), **p}
    fragment = {"thermal": {
        "specific_heat": units.format(p["cp"], "J/(kg K)"),
        "conductivity": units.format(kappa, "W/(m K)", digits=4),
        "gap_conductance": units.format(k, "W/(m^2 K)", digits=4),
    }}
    check_fragment(fragment, source)
    return FitResult("thermal", parameters, fragment, _report(parameters, times, z),
                     _figure(times, z, T, model(times, z, kappa, k, **p)))


def _report(par, times, z):
    rows = [("conductivity kappa", "conductivity", "W/(m K)"),
            ("gap conductance k", "gap_conductance", "W/(m^2 K)")]
    lines = ["Transverse thermal properties (paper section 2.1): 1D conduction, gap conductance",
             "at the mold (z = 0), adiabatic top, fitted to all thermocouple histories.", "",
             f"{'':22s}{'fitted':>20s}{'paper':>20s}{'difference':>12s}"]
    for label, key, unit in rows:
        v, ref = par[key], PAPER[key]
        lines.append(f"{label:22s}{units.format(v, unit, 4):>20s}{units.format(ref, unit, 4):>20s}"
                     f"{100 * (v / ref - 1):+11.1f}%   (+-{100 * par[key + '_rel_stderr']:.1f}%)")
    lines += ["",
              f"RMS residual: {par['rms_residual']:.3f} K over {len(times)} times x {len(z)} sensors"
              f" ({times[0]:g} to {times[-1]:g} s)",
              "sensor heights: " + ", ".join(f"{units.to(zi, 'mm'):g}" for zi in z) + " mm",
              f"Biot number k H / kappa = {par['biot']:.1f}",
              f"known: rho = {units.format(par['rho'], 'kg/m^3')}, "
              f"c_p = {units.format(par['cp'], 'J/(kg K)')}, "
              f"T_M = {units.to(par['TM'], 'degC'):g} degC, T_0 = {units.to(par['T0'], 'degC'):g} degC, "
              f"H = {units.format(par['H'], 'mm')}"]
    return "\n".join(lines)


def _figure(times, z, T, T_fit):
    """Measured (light solid) and fitted (dark dashed) histories per sensor, like the paper's figure."""
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(z)))
    for j, c in enumerate(colors):
        label = f"z = {units.to(z[j], 'mm'):g} mm"
        ax.plot(times, units.to(T[:, j], "degC"), color=c, alpha=0.45, lw=1.5, label=label)
        ax.plot(times, units.to(T_fit[:, j], "degC"), color=c, ls="--", lw=1.2)
    ax.plot([], [], "k--", lw=1.2, label="fit")
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("temperature T (°C)")
    ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def run(csv_path, outdir, flags=None, **options) -> FitResult:
    """Read ``csv_path``, fit, write ``thermal_fit.{yaml,txt,png}`` into ``outdir``.

    ``options``: rho, cp, TM, T0, H as strings with units (e.g. ``TM="145 degC"``,
    ``H="11 mm"``); missing ones take the paper's values (:data:`DEFAULTS`); each within the
    bounds of its card or case key (:data:`SCHEMA`). ``flags``: how messages name the
    options (the command line's :data:`FLAGS`; default the keywords).
    """
    known = {}
    for key, text in options.items():
        if key not in OPTIONS:
            raise InputError(f"unknown option; expected one of {', '.join(OPTIONS)}", key=key)
        known[key] = check_option(key, text, (flags or {}).get(key))
    times, z, T = read(csv_path)
    H = known.get("H", DEFAULTS["H"])
    if np.any(z > H) or np.any(z < 0):
        raise InputError(f"sensor heights must lie in [0, H = {units.format(H, 'mm')}]",
                         file=str(csv_path))
    result = fit(times, z, T, source=str(csv_path), flags=flags, **known)
    result.write(outdir)
    return result
