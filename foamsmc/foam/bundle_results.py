"""The bundles of an smcFoam run, for `foamsmc post`.

smcFoam writes ``<time>/bundles.csv`` at its write times and one line per step to
``postProcessing/bundles.dat`` (docs/bundles.md).  From them: the length-weighted orientation
tensor of all bundles over time, the per-cell orientation tensor and fiber volume fraction at
the last write time (on the mesh as it is then: the gap has closed, so the points are mapped
into the mesh at first contact by z h0/h), the top view of the tagged bundles and a VTU of
their polylines, and the split of the run's CPU time between the matrix and the bundles.
"""

from __future__ import annotations

from pathlib import Path

import re

import numpy as np

from foamsmc.bundles.generation import Bundles, write_vtu
from foamsmc.foam.pressdat import last_line_of_each_time

#: What smcFoam writes per step (postProcessing/bundles.dat), in order.
DAT_COLUMNS = ("t", "lengthError", "dragX", "dragY", "dragZ", "power", "reactionX",
               "reactionY", "reactionZ", "matrixSeconds", "bundleSeconds", "contacts",
               "toleratedContacts", "deepContacts", "overlap", "contactForce", "lubricationForce",
               "sweeps", "sweepResidual")


def read_csv(path: str | Path, area: float) -> Bundles:
    """A bundles.csv (bundle, node, x, y, z in m, sheet, tagged) as a population of
    cross-section ``area`` (m^2)."""
    rows = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    bundle = rows[:, 0].astype(int)
    first = np.flatnonzero(np.r_[True, bundle[1:] != bundle[:-1]])
    start = np.r_[first, len(rows)]
    return Bundles(rows[:, 2:5].copy(), start, rows[first, 5].astype(int),
                   rows[first, 6].astype(bool), area)


def written(case_dir: str | Path) -> list[tuple[float, Path]]:
    """(time, bundles.csv) of the initial bundles (constant/) and of every write time of a
    run that has them, by time."""
    from foamsmc.foam.fields import time_folders
    d = Path(case_dir)
    out = [(float(f.name), f / "bundles.csv") for f in time_folders(d)
           if (f / "bundles.csv").is_file()]
    if (d / "constant" / "bundles.csv").is_file() and not (out and out[0][0] == 0):
        out.insert(0, (0.0, d / "constant" / "bundles.csv"))
    return out


def read_dat(path: str | Path) -> dict[str, np.ndarray]:
    """postProcessing/bundles.dat as columns (SI), named by its header line (``# t(s)
    lengthError dragX(N) ...``; a run of an older smcFoam has fewer columns), sorted by time.

    A resumed run appends: a time written twice keeps its last line, and the CPU seconds,
    which count from each start, are summed over the starts (``matrixSeconds`` and
    ``bundleSeconds`` are then the whole run's so far)."""
    path = Path(path)
    with path.open() as f:
        head = f.readline()
    names = [re.sub(r"\(.*\)$", "", w) for w in head.lstrip("#").split()] \
        if head.startswith("#") else list(DAT_COLUMNS)
    rows = np.loadtxt(path, comments="#", ndmin=2)
    cols = {k: rows[:, i] for i, k in enumerate(names) if i < rows.shape[1]}
    for k in ("matrixSeconds", "bundleSeconds"):
        if k in cols:
            step = np.diff(cols[k], prepend=0.0)
            restart = step < 0                     # a new start counts from zero again
            step[restart] = cols[k][restart]
            cols[k] = np.cumsum(step)
    keep = last_line_of_each_time(cols[names[0]])
    return {k: v[keep] for k, v in cols.items()}


def post(case_dir: str | Path, case, press: dict[str, np.ndarray], out: Path) -> list[str]:
    """Write the bundle results of the run in ``case_dir`` into ``out``; the summary lines."""
    from foamsmc import plots
    from foamsmc.bundles.fields import cell_fields
    from foamsmc.foam.build import Mesh
    from foamsmc.timeseries import write_csv

    d = Path(case_dir)
    area = case.material.fibers.bundle_area
    times = written(d)
    lines = []
    if not times:
        return ["  bundles                   none (no constant/bundles.csv)"]
    rows, first, last = [], None, None
    for t, path in times:
        last = read_csv(path, area)
        if first is None:
            first = last
        A = last.orientation_tensor()
        rows.append([t, A[0, 0], A[1, 1], A[2, 2], A[0, 1], A[0, 2], A[1, 2],
                     last.lengths().sum()])
    write_csv(out / "bundles_timeseries.csv",
              ["t_s", "Axx", "Ayy", "Azz", "Axy", "Axz", "Ayz", "total_length_m"], rows)
    h = float(np.interp(t, press["t"], press["h"]))
    mesh = Mesh.from_case(case)
    scale = h / case.geometry.stack_height
    A, fraction = cell_fields(last, mesh, scale)
    centres, _ = mesh.cells()
    write_csv(out / "bundles_cells.csv",
              ["x_mm", "y_mm", "z_mm", "Axx", "Ayy", "Azz", "Axy", "Axz", "Ayz",
               "fiber_fraction"],
              np.column_stack([centres[:, 0] * 1e3, centres[:, 1] * 1e3,
                               centres[:, 2] * scale * 1e3,
                               A[:, 0, 0], A[:, 1, 1], A[:, 2, 2], A[:, 0, 1], A[:, 0, 2],
                               A[:, 1, 2], fraction]).tolist())
    write_vtu(last, out / f"bundles_{t:g}.vtu")
    plots.save(plots.bundles_top_view(last, f"{case.name} (smcFoam) at t = {t:g} s: "
                                             f"{last.count} bundles"), out / "bundles_top.png")
    A0 = first.orientation_tensor() if len(times) > 1 else None
    Af = last.orientation_tensor()
    lines.append(f"  bundles                   {last.count} at t = {t:g} s, A_xx "
                 + (f"{A0[0, 0]:.4f} -> " if A0 is not None else "") + f"{Af[0, 0]:.4f}, "
                 f"A_yy {Af[1, 1]:.4f} (length-weighted)")
    dat = d / "postProcessing" / "bundles.dat"
    if dat.is_file():
        s = read_dat(dat)
        matrix, bundle = s["matrixSeconds"][-1], s["bundleSeconds"][-1]
        lines.append(f"  bundle length error       {s['lengthError'].max():.1e} (largest)")
        lines.append(f"  CPU seconds               matrix {matrix:.1f}, bundles {bundle:.1f} "
                     f"({bundle / max(matrix, 1e-12):.2f} x the matrix)")
        if "contacts" in s and s["contacts"][-1] > 0:
            deep = (f"at most {s['deepContacts'].max():.0f} pairs beyond it by > 10 % of the "
                    "contact thickness, " if "deepContacts" in s else "")
            lines.append(f"  bundle contact            {s['contacts'][-1]:.0f} segment pairs touching "
                         f"at the end, {s['toleratedContacts'][-1]:.0f} of them by an initial "
                         f"overlap; {deep}the largest beyond it {s['overlap'].max():.2f} of the contact "
                         "thickness")
            if "sweeps" in s:
                lines.append(f"  contact sweeps            {s['sweeps'].mean():.1f} a step on average, "
                             f"{s['sweeps'].max():.0f} at most; the last sweep's correction "
                             f"{s['sweepResidual'].max():.3f} of the contact thickness at most")
    return lines
