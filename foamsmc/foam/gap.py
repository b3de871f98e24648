"""Through the gap: where the 3D flow departs from plug flow.

The 1D model (model.md §3) assumes plug flow: U_x uniform between the molds. smcFoam
resolves the gap, and the asymmetric temperature (the stack heated from below before the
upper mold touches it) makes the viscosity vary by orders of magnitude through it, so the
flow shears. This module takes the column of cells under a point x of the mold at each write
time and measures that departure:

- ``u_mean``: the SMC's mean velocity along the flow, sum(alpha U_x) / sum(alpha) (m/s),
- ``shear``: (max U_x - min U_x) / u_mean over the SMC's cells, 0 in plug flow (the
  Navier-slip squeeze flow has 1.5 / (1 + 6 eta/(lambda h)) between mid-plane and wall),
- ``z_peak``: height of the fastest cell above the bottom mold over the gap, 0.5 if
  symmetric,
- ``dT``: bottom row minus top row temperature (K), ``eta_ratio``: the largest over the
  smallest viscosity in the column.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from foamsmc.errors import InputError
from foamsmc.foam.fields import Cells, read_cells, write_times

FIELDS = ("U", "T", "mu", "alpha.smc")
#: a column counts as covered where the SMC fills this much of it
COVERED = 0.5


@dataclass
class Profile:
    """One column of cells through the gap at x, bottom to top (SI)."""
    time: float          #: s
    x: float             #: m, the column's centre
    z: np.ndarray        #: (k,) cell centres above the bottom mold, m
    gap: float           #: m, bottom to top mold
    u: np.ndarray        #: U_x, m/s
    T: np.ndarray        #: K
    eta: np.ndarray      #: mixture viscosity, Pa s
    alpha: np.ndarray    #: SMC fraction

    @property
    def covered(self) -> bool:
        return float(np.mean(self.alpha)) >= COVERED

    def departure(self) -> dict[str, float]:
        """The plug-flow departure measures of the module docstring (nan where the column
        is not covered by SMC or the SMC stands still)."""
        keys = ("u_mean", "shear", "z_peak", "dT", "eta_ratio")
        if not self.covered:
            return dict.fromkeys(keys, np.nan)
        smc = self.alpha >= COVERED
        u_mean = float(np.sum(self.alpha * self.u) / np.sum(self.alpha))
        u = self.u[smc]
        moving = abs(u_mean) > 1e-12
        return {"u_mean": u_mean,
                "shear": float((u.max() - u.min()) / u_mean) if moving else np.nan,
                "z_peak": float(self.z[smc][np.argmax(u * np.sign(u_mean))] / self.gap),
                "dT": float(self.T[smc][0] - self.T[smc][-1]),
                "eta_ratio": float(self.eta[smc].max() / self.eta[smc].min())}


def column(cells: Cells, x: float) -> Profile:
    """The column of ``cells`` (fields :data:`FIELDS`) nearest to x (m)."""
    c = cells.centroids
    x_near = c[np.argmin(np.abs(c[:, 0] - x)), 0]      # a tie goes to one column
    idx = np.flatnonzero(np.abs(c[:, 0] - x_near) <= 1e-9)
    if len(np.unique(np.round(c[idx, 1], 9))) > 1:      # 3D cases: the strip's centre row
        y = c[idx, 1]
        idx = idx[np.abs(y - np.median(y)) <= np.abs(y - np.median(y)).min() + 1e-9]
    idx = idx[np.argsort(c[idx, 2])]
    z_pts = cells.points[:, 2]
    z0, z1 = float(z_pts.min()), float(z_pts.max())
    f = cells.fields
    return Profile(cells.time, float(c[idx[0], 0]), c[idx, 2] - z0, z1 - z0, f["U"][idx, 0],
                   f["T"][idx], f["mu"][idx], np.clip(f["alpha.smc"][idx], 0.0, 1.0))


@dataclass
class Survey:
    """The column under each station at every write time of a run, each time read once."""

    times: np.ndarray                     # s
    columns: list[dict[str, Profile]]     # per write time: station -> Profile

    def history(self) -> dict[str, np.ndarray]:
        """The departure measures at each write time: columns ``t`` and
        ``<measure>_<station>``."""
        rows = []
        for t, cols in zip(self.times, self.columns):
            row = {"t": float(t)}
            for name, prof in cols.items():
                for key, v in prof.departure().items():
                    row[f"{key}_{name}"] = v
            rows.append(row)
        return {k: np.array([r[k] for r in rows]) for k in rows[0]}

    def profiles(self, times: list[float]) -> dict[str, list[Profile]]:
        """{station: [Profile at the write time nearest to each of ``times`` (s)]}."""
        chosen = sorted({int(np.argmin(np.abs(self.times - t))) for t in times})
        return {name: [self.columns[i][name] for i in chosen] for name in self.columns[0]}


def survey(case_dir: str | Path, stations: dict[str, float]) -> Survey:
    """The columns under the stations (name -> x, m) at every write time of a run."""
    d = Path(case_dir)
    times = write_times(d, FIELDS)
    if not times:
        raise InputError("no write time with " + ", ".join(FIELDS) + ": run the case first",
                         file=str(d))
    columns, written = [], []
    for t in times:
        cells = read_cells(d, FIELDS, t)
        written.append(cells.time)
        columns.append({name: column(cells, x) for name, x in stations.items()})
    return Survey(np.array(written), columns)
