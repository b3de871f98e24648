"""Transverse heat conduction through the SMC with gap conductance (model.md §3, 4, 6.5).

SI units throughout: lengths in m, times in s, temperatures in K,
conductivity kappa in W/(m K), gap conductance k in W/(m^2 K), density in
kg/m^3, specific heat c_p in J/(kg K).

Sign convention (model.md §4): at a mold contact the heat flux *into*
the SMC is k (T_M - T), i.e. -kappa dT/dn = k (T - T_M) with n the outward
normal of the SMC.

Three pieces:

- :func:`dirichlet_average_temperature`: the paper's closed form for the
  thickness average between two plates at T_M with ideal contact (with the
  typo cos(q pi - 1) -> cos(q pi) - 1 fixed);
- :func:`robin_slab_series`: the exact eigen-series for a slab heated
  through a gap conductance on one side and adiabatic on the other
  (paper section 2.1; the model of the thermal characterization);
- :class:`SlabConduction`: a finite-volume solver through the thickness on
  the material coordinate zeta = z/h, for a varying gap and arbitrary
  contacts, used by the 1D model and verified against the two above.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy import integrate, linalg, optimize, special


# --------------------------------------------------------------------------- Dirichlet average

def fourier_number(t, h, kappa, rho, cp):
    """Fourier number Fo(t) = int_0^t kappa / (rho c_p h(t')^2) dt' of a gap history (dimensionless).

    ``t`` (s) and ``h`` (m) are sampled histories starting at the first
    contact; the integral is the cumulative trapezoid rule, so sample h
    finely where it changes fast.  For a constant gap it is
    kappa t / (rho c_p h^2), for a constant closing speed exactly
    kappa t / (rho c_p h0 h(t)) (see :func:`fourier_number_closing`).
    """
    t = np.asarray(t, dtype=float)
    h = np.asarray(h, dtype=float)
    return integrate.cumulative_trapezoid(kappa / (rho * cp * h**2), t, initial=0.0)


def fourier_number_closing(t, h0, hdot, kappa, rho, cp):
    """Fo(t) = kappa t / (rho c_p h0 h(t)) for a gap closing at constant speed, h = h0 + hdot t.

    Exact: int_0^t dt'/(h0 + hdot t')^2 = t / (h0 h(t)).  This is the form
    the paper writes in its average-temperature formula (model.md §3).
    """
    t = np.asarray(t, dtype=float)
    return kappa * t / (rho * cp * h0 * (h0 + hdot * t))


def dirichlet_average_temperature(fourier, T0, TM, nterms=200):
    """Thickness-averaged temperature between two plates at T_M with ideal contact, K.

    model.md §1.5 (paper appendix, typo cos(q pi - 1) -> cos(q pi) - 1 fixed):

        T(Fo) = T_M + (T_M - T_0) (4/pi^2) sum_{q>=1} (cos(q pi) - 1)/q^2 exp(-q^2 pi^2 Fo)

    with the Fourier number Fo = int_0^t kappa/(rho c_p h^2) dt' (see
    :func:`fourier_number`; it reduces to kappa t/(h0 h rho c_p) at constant
    closing speed) counted from the first contact, uniform T_0 at Fo = 0.
    Only odd q contribute (cos(q pi) - 1 = -2).

    ``nterms`` odd terms are summed; the rest of the series is added as the
    midpoint-rule integral of its terms, so that even at Fo = 0, where the
    terms decay only like 1/q^2, the result is T_0 to about 1e-8 (T_M - T_0).
    """
    fo = np.asarray(fourier, dtype=float)
    if np.any(fo < 0):
        raise ValueError("the Fourier number must be >= 0")
    q = 2.0 * np.arange(nterms) + 1.0                      # odd q
    b = np.pi**2 * fo[..., None]
    s = np.sum(np.exp(-b * q**2) / q**2, axis=-1)
    # tail: sum over odd q >= Q + 2 of e^{-b q^2}/q^2 ~ (1/2) int_{Q+1}^inf e^{-b x^2}/x^2 dx
    a = q[-1] + 1.0
    bt = np.pi**2 * fo
    s += 0.5 * (np.exp(-bt * a**2) / a - np.sqrt(np.pi * bt) * special.erfc(a * np.sqrt(bt)))
    return TM - (TM - T0) * (8.0 / np.pi**2) * s


def dirichlet_average_temperature_constant_gap(t, h, kappa, rho, cp, T0, TM, nterms=200):
    """:func:`dirichlet_average_temperature` for a constant gap h (m) at times t (s), K."""
    fo = kappa * np.asarray(t, dtype=float) / (rho * cp * h**2)
    return dirichlet_average_temperature(fo, T0, TM, nterms)


# --------------------------------------------------------------------------- Robin slab series

def robin_eigenvalues(biot, nterms):
    """The first ``nterms`` roots beta_n of beta tan(beta) = Bi (Bi > 0), dimensionless.

    The n-th root lies in ((n-1) pi, (n-1/2) pi).  f(beta) = beta sin(beta)
    - Bi cos(beta) is used instead of the tangent form: it has the same
    roots in these intervals, no poles, and changes sign at their ends.
    """
    if not biot > 0:
        raise ValueError(f"the Biot number must be > 0, got {biot}")
    f = lambda b: b * math.sin(b) - biot * math.cos(b)  # noqa: E731
    return np.array([optimize.brentq(f, (n - 1) * math.pi, (n - 0.5) * math.pi, xtol=1e-14,
                                     rtol=4 * np.finfo(float).eps)
                     for n in range(1, nterms + 1)])


def robin_slab_series(z, t, H, kappa, k, rho, cp, T0, TM, nterms=200):
    """Exact temperature T(z, t) (K) of a slab heated through a gap conductance at z = 0.

    model.md §6.5, paper section 2.1:

        rho c_p dT/dt = kappa d2T/dz2,   z in [0, H]
        -kappa dT/dz = k (T_M - T)  at z = 0   (heat flows in from the mold)
        dT/dz = 0                   at z = H   (adiabatic)
        T = T_0 at t = 0.

    With theta = (T - T_M)/(T_0 - T_M), Bi = k H/kappa, Fo = kappa t/(rho c_p H^2):

        theta = sum_n C_n cos(beta_n (1 - z/H)) exp(-beta_n^2 Fo),
        C_n = 4 sin(beta_n) / (2 beta_n + sin(2 beta_n)),   beta_n tan(beta_n) = Bi.

    ``z`` (m) and ``t`` (s) broadcast against each other (e.g. ``t[:, None]``
    and ``z[None, :]``).  At t = 0 the series converges slowly; for t > 0
    the terms decay like exp(-n^2 pi^2 Fo) and 200 terms are ample.
    """
    beta = robin_eigenvalues(k * H / kappa, nterms)
    C = 4.0 * np.sin(beta) / (2.0 * beta + np.sin(2.0 * beta))
    xi = np.asarray(z, dtype=float) / H
    fo = kappa * np.asarray(t, dtype=float) / (rho * cp * H**2)
    xi, fo = np.broadcast_arrays(xi, fo)
    theta = np.sum(C * np.cos(beta * (1.0 - xi[..., None])) * np.exp(-beta**2 * fo[..., None]),
                   axis=-1)
    return TM + (T0 - TM) * theta


# --------------------------------------------------------------------------- finite volumes

@dataclasses.dataclass(frozen=True)
class Contact:
    """Thermal contact of one SMC surface with a mold.

    conductance: gap conductance k, W/(m^2 K); ``math.inf`` is ideal
                 (Dirichlet) contact, 0 is adiabatic.
    T_mold:      mold temperature T_M, K.
    """

    conductance: float
    T_mold: float

    def __post_init__(self):
        if not self.conductance >= 0:
            raise ValueError(f"the gap conductance must be >= 0, got {self.conductance}")


class SlabConduction:
    """Implicit finite-volume heat conduction through the thickness of the SMC.

    ``n_cells`` equal cells on the material coordinate zeta = z/h in [0, 1]
    (zeta = 0 on the bottom mold, 1 on the top mold).  With a uniform
    through-thickness strain rate D_zz = hdot/h (the 1D model's kinematics)
    zeta is material, and rho c_p dT/dt = d/dz(kappa dT/dz) becomes

        rho c_p dT/dt|_zeta = (kappa/h^2) d2T/dzeta2,

    so a closing gap needs no convective term: it only changes the cell
    size h/n_cells.  Each side is a :class:`Contact` or ``None`` (adiabatic);
    ``bottom`` and ``top`` may be reassigned between steps (e.g. when the
    upper mold touches the stack).

    The boundary flux is k (T_M - T_1) through the series resistance
    1/k + dz/(2 kappa) of the gap and the half cell, so ideal contact
    (k = inf) is a Dirichlet condition at the face.

    theta: time weighting, 0.5 Crank-Nicolson (second order, default),
    1 backward Euler (first order, L-stable: no oscillations after a
    sudden contact with a large step).  Both are unconditionally stable.
    """

    def __init__(self, n_cells, kappa, rho, cp, bottom: Contact | None = None,
                 top: Contact | None = None, theta=0.5):
        if n_cells < 1:
            raise ValueError("n_cells must be >= 1")
        if not 0.5 <= theta <= 1.0:
            raise ValueError("theta must lie in [0.5, 1] for unconditional stability")
        self.n_cells, self.kappa, self.rho, self.cp = int(n_cells), kappa, rho, cp
        self.bottom, self.top, self.theta = bottom, top, theta

    def cell_centres(self, h):
        """Heights z (m) of the cell centres for a gap h (m)."""
        return (np.arange(self.n_cells) + 0.5) * h / self.n_cells

    @staticmethod
    def average(T):
        """Thickness average of a cell profile (equal cells), K."""
        return np.mean(T, axis=-1)

    def _boundary_conductance(self, contact, dz):
        """Conductance (W/(m^2 K)) mold -> first cell centre, 1/(1/k + dz/(2 kappa)); 0 if adiabatic."""
        if contact is None or contact.conductance == 0:
            return 0.0
        return 1.0 / (1.0 / contact.conductance + 0.5 * dz / self.kappa)

    def _operator(self, h, rho):
        """(M, b) of the semi-discrete system dT/dt = M T + b, M as a tridiagonal banded array."""
        n, dz = self.n_cells, h / self.n_cells
        cap = rho * self.cp * dz                        # heat capacity per area of a cell, J/(m^2 K)
        g = np.full(n - 1, self.kappa / dz)             # face conductances between cells
        gb = self._boundary_conductance(self.bottom, dz)
        gt = self._boundary_conductance(self.top, dz)
        diag = -np.concatenate(([0.0], g)) - np.concatenate((g, [0.0]))
        diag[0] -= gb
        diag[-1] -= gt
        b = np.zeros(n)
        if gb:
            b[0] += gb * self.bottom.T_mold
        if gt:
            b[-1] += gt * self.top.T_mold
        M = np.zeros((3, n))                             # banded storage for solve_banded
        M[0, 1:], M[1], M[2, :-1] = g, diag, g
        return M / cap, b / cap

    def step(self, T, dt, h, rho=None, theta=None):
        """Temperatures (K) after one implicit step of dt (s) from the cell profile ``T`` (K).

        ``h`` is the gap during the step (m): pass its mid-step value for a
        moving mold to keep second order.  ``rho`` overrides the density
        (kg/m^3) for a compacting stack; the heat capacity per area is
        rho c_p h, so pass the current density together with the current h.
        ``theta`` overrides the time weighting for this step.
        """
        T = np.asarray(T, dtype=float)
        if T.shape != (self.n_cells,):
            raise ValueError(f"expected {self.n_cells} cell temperatures, got shape {T.shape}")
        M, b = self._operator(h, self.rho if rho is None else rho)
        th = self.theta if theta is None else theta
        explicit = T + (1.0 - th) * dt * (M[1] * T)
        explicit[:-1] += (1.0 - th) * dt * M[0, 1:] * T[1:]
        explicit[1:] += (1.0 - th) * dt * M[2, :-1] * T[:-1]
        A = -th * dt * M
        A[1] += 1.0
        return linalg.solve_banded((1, 1), A, explicit + dt * b)

    def solve(self, T_init, times, h, dt_max=None):
        """Cell profiles (K), shape (len(times), n_cells), at the increasing output ``times`` (s).

        ``T_init``: initial cell profile (K) at times[0], or a scalar for a
        uniform one.  ``h``: the gap (m), a constant or a callable h(t)
        evaluated at mid-step.  ``dt_max``: largest internal step (default:
        1/200 of the span).  With Crank-Nicolson the first step is replaced
        by four backward-Euler quarter steps (Rannacher start-up), which
        damps the oscillations a sudden contact would otherwise excite.
        """
        times = np.asarray(times, dtype=float)
        if np.any(np.diff(times) < 0):
            raise ValueError("output times must be increasing")
        gap = h if callable(h) else (lambda _t, _h=float(h): _h)
        T = np.full(self.n_cells, float(T_init)) if np.ndim(T_init) == 0 \
            else np.array(T_init, dtype=float)
        span = times[-1] - times[0]
        dt_max = span / 200.0 if dt_max is None else dt_max
        out = np.empty((len(times), self.n_cells))
        out[0] = T
        started = self.theta == 1.0
        for i in range(1, len(times)):
            t0, interval = times[i - 1], times[i] - times[i - 1]
            nsteps = max(1, math.ceil(interval / dt_max - 1e-9)) if interval > 0 else 0
            dt = interval / nsteps if nsteps else 0.0
            for j in range(nsteps):
                t = t0 + j * dt
                if not started:
                    for q in range(4):
                        T = self.step(T, dt / 4, gap(t + (q + 0.5) * dt / 4), theta=1.0)
                    started = True
                else:
                    T = self.step(T, dt, gap(t + 0.5 * dt))
            out[i] = T
        return out


def preheated_profile(cells: int, h0: float, kappa: float, rho: float, cp: float, k: float,
                      T0: float, TM: float, preheat_time: float) -> np.ndarray:
    """Temperature (K) of ``cells`` equal layers of a stack h0 thick, uniform at T0, after
    lying ``preheat_time`` on the bottom mold at TM (gap conductance k) with its top
    adiabatic (model.md §1.5): the initial state of the 1D model and of smcFoam's 0/T. The
    verification is :func:`robin_slab_series`."""
    slab = SlabConduction(cells, kappa, rho, cp, bottom=Contact(k, TM), top=None)
    T = np.full(int(cells), float(T0))
    if preheat_time > 0:
        n = max(20, int(np.ceil(preheat_time / 0.05)))
        for _ in range(n):
            T = slab.step(T, preheat_time / n, h0)
    return T
