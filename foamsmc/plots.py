"""Paper-style figures of molding results; every solver's results come as a *frame*:
a dict of arrays keyed like timeseries.csv (engineers' units)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from foamsmc import units  # noqa: E402

STYLES = ("-", "--", ":", "-.")


def save(fig, path) -> None:
    """Write ``fig`` as a PNG (130 dpi) and close it (long runs make many figures)."""
    fig.savefig(path, dpi=130)
    plt.close(fig)


def orientation_field_figure(centroids, A, alpha, title: str = ""):
    """The fiber orientation along the strip at one time: the SMC-weighted averages of A_xx,
    A_yy and A_zz over each column of cells (top) and A_xx over x-z where there is SMC
    (bottom).  ``centroids`` (n, 3) in m, ``A`` (n, 3, 3), ``alpha`` (n,)."""
    x, z = centroids[:, 0] * 1e3, centroids[:, 2] * 1e3
    cols, col = np.unique(np.round(x, 6), return_inverse=True)
    w = np.bincount(col, alpha)
    smc = w / np.bincount(col) > 0.5
    fig, ax = plt.subplots(2, 1, figsize=(11, 6.5), layout="constrained", sharex=True)
    for (i, name), c in zip(((0, "A_xx"), (1, "A_yy"), (2, "A_zz")), ("C0", "C1", "C2")):
        mean = np.bincount(col, alpha * A[:, i, i]) / np.where(w > 0, w, 1)
        ax[0].plot(cols[smc], mean[smc], ".-", color=c, ms=3, label=name)
    ax[0].set(ylabel="orientation (through the gap)", ylim=(0, 1),
              title="fiber orientation where the SMC is (column average, weighted by the SMC)")
    ax[0].grid(True, alpha=0.3)
    ax[0].legend(fontsize=8)
    import matplotlib.tri as mtri
    tri = mtri.Triangulation(x, z)
    tri.set_mask(alpha[tri.triangles].mean(axis=1) < 0.5)       # the air left blank
    # the colour scale spans the SMC's own values (a nearly uniform field would show as one
    # colour on 0..1), at least 0.02 wide
    shown = A[alpha >= 0.5, 0, 0] if np.any(alpha >= 0.5) else A[:, 0, 0]
    lo, hi = float(shown.min()), float(shown.max())
    mid, half = 0.5 * (lo + hi), max(0.5 * (hi - lo), 0.01)
    pc = ax[1].tripcolor(tri, A[:, 0, 0], shading="gouraud", cmap="viridis",
                         vmin=max(mid - half, 0.0), vmax=min(mid + half, 1.0))
    fig.colorbar(pc, ax=ax[1], label="A_xx")
    ax[1].set(xlabel="x (mm)", ylabel="z (mm)", title="A_xx in the SMC")
    if title:
        fig.suptitle(title, fontsize=10)
    return fig


def bundles_top_view(bundles, title: str = "", window: float = 0.04, bin: float = 5e-3):
    """Top view (x-y) of a bundle population, like the paper's picture of the coloured centre
    sheet. Above: each sheet's share of the fiber length along the charge (``bin`` wide, m),
    where the sheets went: a centre sheet squeezed out leads at the front, a stack sliding on
    its hot bottom has its lowest sheet ahead. Below: the bundles themselves in the last
    ``window`` (m) before the front, tagged ones coloured by sheet, the others faint."""
    from matplotlib.collections import LineCollection

    ends = bundles.segment_ends()[:, :, :2]
    which = bundles.segment_bundle()
    tagged = bundles.tagged[which]
    sheet = bundles.sheet[which]
    x = ends.mean(axis=1)[:, 0]
    length = np.linalg.norm(ends[:, 1] - ends[:, 0], axis=1)
    fig, ax = plt.subplots(2, 1, figsize=(11, 6), layout="constrained", height_ratios=[1, 1.2])

    edges = np.arange(x.min(), x.max() + bin, bin)
    total, _ = np.histogram(x, edges, weights=length)
    centres = 0.5 * (edges[1:] + edges[:-1]) * 1e3
    sheets = np.unique(bundles.sheet)
    for k in sheets:
        part, _ = np.histogram(x, edges, weights=length * (sheet == k))
        with np.errstate(invalid="ignore", divide="ignore"):
            share = np.where(total > 0, part / total, np.nan)
        marked = bool(bundles.tagged[bundles.sheet == k].any())
        ax[0].plot(centres, share, color=f"C{(k - 1) % 10}", lw=1.8 if marked else 0.8,
                   label=f"sheet {k}" + (" (tagged)" if marked else ""))
    ax[0].axhline(1 / len(sheets), color="k", lw=0.5, ls=":")
    ax[0].set(ylabel="share of fiber length", ylim=(0, None), xlim=(centres[0], centres[-1]),
              title=title or f"{bundles.count} bundles, {int(bundles.tagged.sum())} tagged")
    ax[0].legend(ncol=len(sheets), fontsize="small", loc="upper left")

    front = ends[:, :, 0].max()
    near = x > front - window
    segs = ends[near] * 1e3
    near_tagged = tagged[near]
    thin = min(0.8, 30 / np.sqrt(max(near.sum(), 1)))       # dense populations stay legible
    ax[1].add_collection(LineCollection(segs[~near_tagged], colors="0.8",
                                        linewidths=0.5 * thin))
    colors = [f"C{(k - 1) % 10}" for k in sheet[near][near_tagged]]
    ax[1].add_collection(LineCollection(segs[near_tagged], colors=colors, linewidths=thin))
    ax[1].autoscale()
    ax[1].set_aspect("equal")
    ax[1].set(xlabel="x (mm)", ylabel="y (mm)",
              title=f"the last {window * 1e3:g} mm before the front: tagged bundles coloured")
    return fig


def results_figure(runs: list[tuple[str, dict]], case=None):
    """Force, sensor pressures and orientation over t_rel, runs side by side (line styles).

    ``case`` (optional) adds F_max, the nominal pressure and the title.
    """
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.4), layout="constrained")
    sensors = list(case.geometry.sensors) if case is not None else sorted(
        {k[2:] for _, fr in runs for k in fr if k.startswith("p_")})
    colors = {n: f"C{i}" for i, n in enumerate(sensors)}
    for k, (label, fr) in enumerate(runs):
        ls = STYLES[k % len(STYLES)]
        t = fr["t_plot"]
        ax[0].plot(t, fr["F"], ls, color="k", label=label)
        for n in sensors:
            if f"p_{n}" in fr:
                ax[1].plot(t, fr[f"p_{n}"], ls, color=colors[n], label=n if k == 0 else None)
        ax[2].plot(t, fr["Axx"], ls, color="C0", label=f"A_xx {label}")
        ax[2].plot(t, fr["Ayy"], ls, color="C1", label=f"A_yy {label}")
    ax[0].set(xlabel="time after switch to force control (s)", ylabel="compression force (kN)",
              title="force")
    ax[1].set(xlabel="time after switch to force control (s)", ylabel="mold pressure (bar)",
              title="sensor pressures")
    if case is not None:
        F_max = units.to(case.press.max_force, "kN")
        ax[0].axhline(F_max, color="gray", lw=0.8, ls=":")
        p_nom = units.to(case.press.max_force / (case.geometry.tool_length * case.geometry.tool_width), "bar")
        ax[1].axhline(p_nom, color="gray", lw=0.8, ls=":")
        ax[0].set_title(f"force (F_max = {F_max:g} kN)")
        ax[1].set_title(f"sensor pressures (nominal {p_nom:.0f} bar)")
    ax[2].set(xlabel="time after switch to force control (s)", ylabel="orientation (charge average)",
              title="fiber orientation", ylim=(0, 1))
    for a in ax:
        a.grid(True, alpha=0.3)
        if a.get_legend_handles_labels()[0]:       # a run without sensors or orientation
            a.legend(fontsize=7)
    if case is not None:
        fig.suptitle(case.description or case.name, fontsize=10)
    return fig


def breakdown_figure(fr: dict, case):
    """What the force is made of: two exact decompositions of F over t_rel."""
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2), layout="constrained", sharey=True)
    t = fr["t_plot"]
    for a in ax:
        a.plot(t, fr["F"], "k-", lw=2, label="total")
    ax[0].plot(t, fr["F_compaction"], label="compaction p(ρ)")
    ax[0].plot(t, fr["F_fiber"], label="fiber stress (η₂ term)")
    ax[0].plot(t, fr["F_matrix"], label="matrix viscous stress")
    ax[0].set(title="force = compaction + viscous normal stresses on the mold", ylabel="force (kN)")
    ax[1].plot(t, fr["F_friction"], label="borne by mold friction (-σ_xx)")
    ax[1].plot(t, fr["F"] - fr["F_friction"], label="elongational stress (σ_xx - σ_zz)")
    ax[1].set(title="force = friction-borne + elongational")
    for a in ax:
        a.set_xlabel("time after switch to force control (s)")
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(f"{case.name}: force breakdown", fontsize=10)
    return fig


def profiles_figure(profiles, result):
    """Density, velocity, mold pressure and A_xx along x at selected times."""
    fig, ax = plt.subplots(2, 2, figsize=(11, 7), layout="constrained", sharex=True)
    t0 = result.t_switch or 0.0
    for k, (want, r) in enumerate(profiles):
        lab = f"t_rel = {r.t - t0:.2f} s"
        x = units.to(r.x, "mm")
        ax[0, 0].plot(x, r.rho, label=lab)
        ax[0, 1].plot(x, units.to(r.v, "mm/s"), label=lab)
        ax[1, 0].plot(x, units.to(r.mold_pressure, "bar"), label=lab)
        ax[1, 1].plot(x, r.Axx, label=lab)
    for a, yl in zip(ax.flat, ("density (kg/m³)", "velocity (mm/s)", "mold pressure (bar)", "A_xx")):
        a.set_ylabel(yl)
        a.grid(True, alpha=0.3)
    for a in ax[1]:
        a.set_xlabel("x (mm)")
    ax[0, 0].legend(fontsize=7)
    fig.suptitle(f"{result.case.name}: profiles along the flow", fontsize=10)
    return fig


def gap_figure(profiles, history, t_switch: float | None, title: str = ""):
    """Where the 3D flow departs from plug flow (foamsmc.foam.gap): for each station, U_x over
    its SMC mean (1 everywhere in plug flow) and the temperature through the gap at a few
    times (rows 1-2), and over time the shear measure (max - min U_x)/mean at every station
    (row 3).  ``profiles``: {station: [gap.Profile]}, ``history``: gap.Survey.history's columns."""
    names = list(profiles)
    t0 = t_switch or 0.0
    fig = plt.figure(figsize=(2.1 * max(len(names), 4) + 1, 9), layout="constrained")
    grid = fig.add_gridspec(3, len(names))
    colors = plt.cm.viridis(np.linspace(0, 0.9, max(len(p) for p in profiles.values())))
    first_u = first_T = None                 # every column on the same scales, to compare
    for j, name in enumerate(names):
        au = fig.add_subplot(grid[0, j], sharex=first_u, sharey=first_u)
        aT = fig.add_subplot(grid[1, j], sharex=first_T, sharey=au)
        first_u, first_T = first_u or au, first_T or aT
        for k, pr in enumerate(profiles[name]):
            if not pr.covered:
                continue
            m = pr.departure()
            zeta = pr.z / pr.gap
            lab = f"{pr.time - t0:+.1f} s"
            if np.isfinite(m["shear"]):
                au.plot(pr.u / m["u_mean"], zeta, ".-", color=colors[k], ms=3, label=lab)
            aT.plot(units.to(pr.T, "degC"), zeta, ".-", color=colors[k], ms=3, label=lab)
        au.axvline(1.0, color="k", lw=0.8, ls=":")
        au.set(title=f"{name} (x = {units.to(profiles[name][0].x, 'mm'):.0f} mm)",
               xlabel="U_x / SMC mean")
        aT.set(xlabel="T (°C)")
        for a in (au, aT):
            a.grid(True, alpha=0.3)
        if j == 0:
            au.set_ylabel("z / gap (bottom mold 0)")
            aT.set_ylabel("z / gap")
            au.legend(fontsize=7, title="t_rel", title_fontsize=7)
    ah = fig.add_subplot(grid[2, :])
    t = history["t"] - t0
    for j, name in enumerate(names):
        ah.plot(t, history[f"shear_{name}"], ".-", ms=3, label=name)
    ah.set(xlabel="time after the switch to force control (s)" if t_switch is not None
           else "time after first contact (s)",
           ylabel="(max − min U_x) / mean", title="through-thickness shear (0 in plug flow)")
    ah.set_ylim(bottom=0)
    ah.grid(True, alpha=0.3)
    ah.legend(fontsize=7, ncol=len(names))
    if title:
        fig.suptitle(title, fontsize=10)
    return fig
