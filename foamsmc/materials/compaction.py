"""Compaction equation of state of the SMC, p(rho), from a table (model.md §1.2).

The table gives the mold pressure over the Hencky strain E = ln(h/h0) measured at
100 % mold coverage, where nothing flows sideways, so that rho/rho0 = h0/h and
E = ln(rho0/rho) <= 0.  Pressures in Pa, densities in kg/m^3.

- Between table points p(E) is interpolated monotonically (PCHIP by default,
  or piecewise linear).
- Beyond the last (most compressed) point it is extrapolated with the slope
  the interpolant has there, so that p and dp/dE stay continuous.
- For E > 0 (rho < rho0) the material carries no tension: p = 0, unless a
  ``tension_modulus`` K > 0 is given, in which case p = -K E < 0 there.  A
  small K regularises solvers that need a sound speed in the unloaded state.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import PPoly, PchipInterpolator


def check_table(strain, pressure) -> tuple[np.ndarray, np.ndarray]:
    """Validated copies of an EOS table; raises ValueError saying which row is wrong.

    Expected: at least two rows, strains <= 0 strictly decreasing, pressures
    >= 0 strictly increasing (a compaction curve is monotone).
    """
    E = np.asarray(strain, dtype=float).ravel()
    p = np.asarray(pressure, dtype=float).ravel()
    if E.size != p.size:
        raise ValueError(f"{E.size} strains but {p.size} pressures")
    if E.size < 2:
        raise ValueError("an EOS table needs at least two rows")
    if not (np.all(np.isfinite(E)) and np.all(np.isfinite(p))):
        raise ValueError("the table holds non-finite values")
    if np.any(E > 0):
        i = int(np.argmax(E > 0))
        raise ValueError(f"row {i + 1}: Hencky strain {E[i]:g} > 0; compaction strains "
                         "ln(h/h0) are <= 0")
    for name, bad in (("Hencky strain must decrease", np.diff(E) >= 0),
                      ("pressure must increase", np.diff(p) <= 0)):
        if np.any(bad):
            i = int(np.argmax(bad)) + 1
            raise ValueError(f"row {i + 1}: the table is not monotonic ({name} strictly, "
                             f"row {i}: E={E[i - 1]:g}, p={p[i - 1]:g}; "
                             f"row {i + 1}: E={E[i]:g}, p={p[i]:g})")
    if p[0] < 0:
        raise ValueError(f"row 1: negative pressure {p[0]:g}")
    return E, p


class CompactionEOS:
    """Tabulated p(E) with the extrapolation rules of the module docstring.

    strain:          Hencky strains E_i <= 0, decreasing (-)
    pressure:        pressures p_i >= 0, increasing (Pa)
    interpolation:   "pchip" (monotone cubic) or "linear"
    tension_modulus: K >= 0 (Pa) of the tension branch p = -K E for E > 0

    The whole curve, extrapolations included, is one piecewise polynomial in
    the compressive strain -E, so an evaluation is a single vectorised call.
    """

    def __init__(self, strain, pressure, interpolation: str = "pchip",
                 tension_modulus: float = 0.0):
        E, p = check_table(strain, pressure)
        if interpolation not in ("pchip", "linear"):
            raise ValueError(f"interpolation must be 'pchip' or 'linear', got {interpolation!r}")
        if tension_modulus < 0:
            raise ValueError("tension_modulus must be >= 0")
        self.strain, self.table_pressure = E, p
        self.interpolation, self.tension_modulus = interpolation, float(tension_modulus)
        x = -E  # compressive strain, increasing
        if interpolation == "pchip":
            inner = PchipInterpolator(x, p)
            c = inner.c
            end_slope = float(inner.derivative()(x[-1]))
        else:
            slopes = np.diff(p) / np.diff(x)
            c = np.vstack([np.zeros_like(slopes), np.zeros_like(slopes), slopes, p[:-1]])
            end_slope = float(slopes[-1])
        # prepend the tension branch on [x0 - 1, x0], append the last slope on [x_end, x_end + 1];
        # PPoly extrapolates both linearly beyond
        K = self.tension_modulus
        first = np.array([[0.0], [0.0], [K], [p[0] - K]])
        last = np.array([[0.0], [0.0], [end_slope], [p[-1]]])
        self._p = PPoly(np.hstack([first, c, last]), np.r_[x[0] - 1.0, x, x[-1] + 1.0])
        self._dp = self._p.derivative()
        # plain arrays: scipy's PPoly.x and .c convert on every access
        self._pieces = (np.asarray(self._p.x), np.asarray(self._p.c))
        self._dpieces = (np.asarray(self._dp.x), np.asarray(self._dp.c))
        self.end_slope = end_slope

    def pressure_of_strain(self, E):
        """p(E) in Pa for Hencky strains E = ln(h/h0) = ln(rho0/rho)."""
        p = _evaluate(*self._pieces, -np.asarray(E, dtype=float))
        return p if p.ndim else float(p)

    def dpressure_dstrain(self, E):
        """dp/dE in Pa (negative: compressing raises the pressure)."""
        d = -_evaluate(*self._dpieces, -np.asarray(E, dtype=float))
        return d if d.ndim else float(d)

    def pressure(self, rho, rho0):
        """p(rho) in Pa for densities rho (kg/m^3) relative to the stack density rho0."""
        return self.pressure_of_strain(np.log(rho0 / np.asarray(rho, dtype=float)))

    def dpressure_ddensity(self, rho, rho0):
        """dp/drho in Pa m^3/kg (= squared sound speed), from E = ln(rho0/rho)."""
        rho = np.asarray(rho, dtype=float)
        return -self.dpressure_dstrain(np.log(rho0 / rho)) / rho

    def strain_of_pressure(self, p):
        """Inverse: the Hencky strain E <= 0 at which the EOS gives pressure p >= 0 (Pa)."""
        p = np.asarray(p, dtype=float)
        if np.any(p < self.table_pressure[0]):
            raise ValueError("the inverse is defined for pressures >= the first table pressure")
        x = np.empty_like(p)
        flat = p.ravel()
        out = x.ravel()
        for i, target in enumerate(flat):
            roots = self._p.solve(target, extrapolate=True)
            roots = roots[np.isfinite(roots) & (roots >= -self.strain[0] - 1e-15)]
            out[i] = roots.min()
        E = -x
        return E if E.ndim else float(E)


def _evaluate(breaks: np.ndarray, c: np.ndarray, x: np.ndarray) -> np.ndarray:
    """A piecewise polynomial (scipy's PPoly layout: breakpoints, coefficients (k, m)) at x,
    without scipy's per-call checks (the 1D model evaluates the EOS thousands of times on small
    arrays); beyond the breakpoints the end pieces extend."""
    i = np.searchsorted(breaks[1:-1], x, side="right")     # the piece, end pieces extended
    d = x - breaks[i]
    out = c[0, i]
    for k in range(1, c.shape[0]):
        out = out * d + c[k, i]
    return out
