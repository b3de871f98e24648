"""The 1D macroscale press-rheometer model (model.md §3): one implicit time step.

Thickness-averaged plug flow along x in [0, X(t)], no shear, no vorticity:

    rho_dot/rho = -D_xx - hdot/h
    rho v_dot   = d/dx(-p(rho) + V_xxxx D_xx + V_xxzz D_zz) - 2 lambda_eff(v) v / h
    A_xx_dot = 2 (A_xx - A_xxxx) D_xx,  A_yy_dot = -2 A_yyxx D_xx,
    A_xy_dot = (A_xy - 2 A_xyxx) D_xx        (the appendix drops the 2)

Discretisation.  N cells between N+1 nodes.  On the default Lagrangian grid the
nodes are material points: they move with v, each cell keeps its mass per unit
width m_j = rho_j h dx_j, so mass is conserved exactly and rho follows from the
cell length.  Strain rates over a step are the logarithmic ones,
D_xx = ln(dx^{n+1}/dx^n)/dt and D_zz = ln(h^{n+1}/h^n)/dt, which makes the
density update and the stretch the fibers see exact.  The paper's variant
(``grid: stretched``) keeps the nodes at fixed x* = x/X and integrates
rho_dot/rho at fixed x* as if it were the material derivative.

The step is implicit in v, rho, the viscosity and hdot (backward Euler); the
orientation is taken at the start of the step in the stresses and advanced
after it.  Momentum is quasi-static by default (``inertia: false``).  Unknowns:
the node velocities v_1..v_N (v_0 = 0 at the closed end of the tool) and hdot;
equations: the force balance of each node and the press constraint
g(hdot, F) = 0 (foamsmc.press).  Newton with a finite-difference Jacobian
(tridiagonal, coloured) bordered by hdot's column and the constraint's row.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.linalg import lapack, lu_factor, lu_solve

from foamsmc.materials import friction
from foamsmc.materials.viscosity import shear_thinning
from foamsmc.orientation.closures import get as get_closure, ibof_planar_xx

#: Pressure scale of the residuals (Pa) and velocity scale of the unknowns (m/s).
P_SCALE, V_SCALE = 1e5, 1e-3


@dataclasses.dataclass
class State:
    """State of the charge at one time (SI).  Arrays of nodes (N+1) or cells (N)."""

    t: float
    h: float
    hdot: float
    x: np.ndarray          # node positions (m), x[0] = 0, x[-1] = X
    v: np.ndarray          # node velocities (m/s)
    rho: np.ndarray        # cell densities (kg/m^3)
    A: np.ndarray          # cell in-plane orientation (N, 3): A_xx, A_yy, A_xy
    filled: bool = False

    @property
    def X(self) -> float:
        return float(self.x[-1])

    @property
    def dx(self) -> np.ndarray:
        """Cell lengths (m), computed once per state."""
        if getattr(self, "_dx", None) is None or self._dx_of is not self.x:
            self._dx, self._dx_of = np.diff(self.x), self.x
        return self._dx

    def copy(self) -> "State":
        return dataclasses.replace(self, x=self.x.copy(), v=self.v.copy(), rho=self.rho.copy(),
                                   A=self.A.copy())


@dataclasses.dataclass
class Fields:
    """Everything a step computes for the cells at its end (SI)."""

    dx: np.ndarray
    rho: np.ndarray
    Dxx: np.ndarray
    Dzz: float
    eta: np.ndarray
    eta2: np.ndarray
    p: np.ndarray           # compaction pressure p(rho)
    sigma_xx: np.ndarray
    mold_pressure: np.ndarray  # -sigma_zz
    fiber_zz: np.ndarray    # fiber part of -sigma_zz
    matrix_zz: np.ndarray   # matrix viscous part of -sigma_zz


class PlanarClosure:
    """In-plane fourth-order moments A_xxxx, A_yyxx, A_xyxx from (A_xx, A_yy, A_xy)."""

    def __init__(self, name: str):
        self.name, self.closure = name.lower(), get_closure(name)

    def __call__(self, A: np.ndarray) -> np.ndarray:
        if self.name == "ibof":
            return ibof_planar_xx(A[..., 0], A[..., 1], A[..., 2])
        T = np.zeros(A.shape[:-1] + (3, 3))
        T[..., 0, 0], T[..., 1, 1] = A[..., 0], A[..., 1]
        T[..., 0, 1] = T[..., 1, 0] = A[..., 2]
        A4 = self.closure(T)
        return np.stack([A4[..., 0, 0, 0, 0], A4[..., 1, 1, 0, 0], A4[..., 0, 1, 0, 0]], axis=-1)

    def rate(self, A: np.ndarray, Dxx: np.ndarray, M: np.ndarray | None = None) -> np.ndarray:
        """dA/dt of the planar Jeffery equations (module docstring) for xi = 1.

        M: the closure's moments of A if already known.
        """
        M = self(A) if M is None else M
        return np.stack([2 * (A[..., 0] - M[..., 0]), -2 * M[..., 1],
                         A[..., 2] - 2 * M[..., 2]], axis=-1) * Dxx[..., None]


class Model:
    """The discrete equations of one case; :meth:`step` advances a :class:`State`."""

    def __init__(self, case, controller, temperature):
        m, g, num = case.material, case.geometry, case.numerics.oned
        self.case, self.press, self.temperature = case, controller, temperature
        self.width, self.X_max = g.tool_width, g.tool_length
        self.rho0, self.eos = m.density, m.eos
        self.visc, self.eta2_ratio = m.viscosity, m.fibers.eta2_ratio
        self.fr = m.friction
        self.closure = PlanarClosure(m.fibers.closure)
        self.stretched = num.grid == "stretched"
        self.inertia = num.inertia
        self.N = num.cells
        self._jac_cache = None

    # ------------------------------------------------------------------ set-up
    def initial_state(self) -> State:
        g = self.case.geometry
        x = np.linspace(0.0, g.stack_length, self.N + 1)
        A = np.tile([0.5, 0.5, 0.0], (self.N, 1))
        # a stack that covers the whole tool cannot flow (compaction test): filled from the start
        return State(t=0.0, h=g.stack_height, hdot=self.press.profile.speed(g.stack_height),
                     x=x, v=np.zeros(self.N + 1), rho=np.full(self.N, self.rho0), A=A,
                     filled=g.stack_length >= g.tool_length)

    def masses(self, s: State) -> np.ndarray:
        """Cell masses per unit width rho h dx (kg/m), invariant on the Lagrangian grid."""
        return s.rho * s.h * s.dx

    # ------------------------------------------------------------------ physics
    def fields(self, s: State, v: np.ndarray, hdot: float, dt: float, eta0: float,
               mass: np.ndarray, A4: np.ndarray) -> Fields:
        """Cell fields at the end of a step from s with node velocities v and closing speed hdot.

        A4: the closure's (A_xxxx, A_yyxx, A_xyxx) of s.A (the orientation lags by a step).
        """
        h = s.h + hdot * dt
        dx_old = s.dx
        Dzz = np.log(h / s.h) / dt
        if self.stretched:
            X = s.X + v[-1] * dt
            dx = dx_old * (X / s.X)
            Dxx = (v[1:] - v[:-1]) / dx
            rho = s.rho * np.exp(-(Dxx + Dzz) * dt)
        else:
            dx = dx_old + (v[1:] - v[:-1]) * dt
            # a Newton trial that inverts a cell (dx <= 0) is rejected by the caller; its
            # fields are kept finite (without np.errstate, which costs more than the step's math)
            dx_pos = np.maximum(dx, 1e-300)
            Dxx = np.log(dx_pos / dx_old) / dt
            rho = mass / (h * dx_pos)
        # equivalent shear rate sqrt(2 D':D') of D = diag(Dxx, 0, Dzz), written out for speed
        tr = (Dxx + Dzz) / 3.0
        gdot = np.sqrt(2.0 * ((Dxx - tr) ** 2 + tr ** 2 + (Dzz - tr) ** 2))
        eta = eta0 * shear_thinning(gdot, self.visc.shear_rate_0, self.visc.n)
        eta2 = self.eta2_ratio * eta
        Axx, Axxxx = s.A[:, 0], A4[:, 0]
        p = self.eos.pressure(rho, self.rho0)
        # planar components of the viscosity tensor (model.md §1.4)
        V_xxxx = 4.0 / 3.0 * eta + eta2 * (Axxxx - Axx / 3.0)
        V_xxzz = -2.0 / 3.0 * eta
        V_zzxx = -2.0 / 3.0 * eta - eta2 * Axx / 3.0
        V_zzzz = 4.0 / 3.0 * eta
        sigma_xx = -p + V_xxxx * Dxx + V_xxzz * Dzz
        matrix_zz = 2.0 / 3.0 * eta * Dxx - V_zzzz * Dzz
        fiber_zz = eta2 * Axx / 3.0 * Dxx
        return Fields(dx, rho, Dxx, Dzz, eta, eta2, p, sigma_xx, p + matrix_zz + fiber_zz,
                      fiber_zz, matrix_zz)

    def residual(self, s, v, hdot, dt, eta0, mass, A4, front):
        """Nodal force balances R_1..R_N (scaled) and the cell fields.

        front: None for a traction-free front, else the prescribed front velocity (m/s).
        """
        f = self.fields(s, v, hdot, dt, eta0, mass, A4)
        h = s.h + hdot * dt
        lam = friction.effective_coefficient(v[1:], self.fr.lambda_, self.fr.m, self.fr.v0,
                                             self.fr.v_floor)
        dxn = 0.5 * f.dx                               # length belonging to nodes 1..N
        dxn[:-1] += 0.5 * f.dx[1:]
        R = -f.sigma_xx - 2.0 / h * lam * v[1:] * dxn
        R[:-1] += f.sigma_xx[1:]                       # the front node: traction-free
        if self.inertia:
            rho_n = 0.5 * (f.rho + np.append(f.rho[1:], f.rho[-1]))
            R -= rho_n * dxn * (v[1:] - s.v[1:]) / dt
        R = R / P_SCALE
        if front is not None:                          # the front is held (tool end reached)
            R[-1] = (v[-1] - front) / V_SCALE
        return R, f

    def force(self, f: Fields) -> float:
        """Compression force of the whole tool width, F = W sum(-sigma_zz dx) (N)."""
        return float(self.width * np.sum(f.mold_pressure * f.dx))

    # ------------------------------------------------------------------ solve
    def step(self, s: State, dt: float, eta0: float, front: float | None = None,
             hold: float | None = None, tol: float = 1e-6, maxiter: int = 40):
        """Solve one implicit step; returns (new state, fields, F, iterations) or None if it fails.

        front: None while the front flows freely, else its prescribed velocity (m/s):
        0 once the tool is filled, or the speed that lands it on the tool end in this step.
        hold: a closing speed (m/s) to keep over the step instead of the press constraint.
        tol: on the residual scaled by P_SCALE (1e-6: 0.1 Pa against ~1e7 Pa) and, times 100,
        on the last update scaled by V_SCALE (1e-7 m/s); switch, fill and final state agree
        with those of tol = 1e-9 to 7 digits at half the iterations (docs/oned.md).
        """
        mass, A4 = self.masses(s), self.closure(s.A)
        v, hdot = s.v.copy(), s.hdot
        if front is not None:
            v[-1] = front
        dx_old = s.dx

        def evaluate(v, hdot):
            R, f = self.residual(s, v, hdot, dt, eta0, mass, A4, front)
            cells = self.width * f.mold_pressure * f.dx
            F = float(cells.sum())
            g = (hdot - hold) / V_SCALE if hold is not None else self.press.constraint(s.h, hdot, F, dt)
            return R, g, cells, F, f

        # chord Newton: the Jacobian of the previous step of the same kind is reused and
        # refreshed only when the iteration stalls (it changes little from step to step)
        kind = (front is None, hold is None, self.press.mode)
        cache = self._jac_cache if self._jac_cache and self._jac_cache[0] == kind else None
        linear = None                  # (J, c, y2, denom) of the current Jacobian
        def sane(R, g, f):
            return np.isfinite(R).all() and np.isfinite(g) and (f.dx > 0).all()

        step_size, last, fresh = np.inf, np.inf, False
        R, g, cells, F, f = evaluate(v, hdot)
        if not sane(R, g, f):
            self._jac_cache = None
            return None
        for it in range(maxiter):
            norm = max(abs(R).max(), abs(g))
            if norm < tol and step_size < 1e2 * tol:
                break
            if cache is None or (norm > 0.25 * last and not fresh):
                J, dF = self._jacobian(evaluate, v, hdot, R, cells)
                eh = 1e-7 * max(abs(hdot), V_SCALE)
                Rh, gh, _, _, _ = evaluate(v, hdot + eh)
                try:
                    lu = self._factor(J)
                except (np.linalg.LinAlgError, ValueError):
                    self._jac_cache = None
                    return None
                cache = self._jac_cache = (kind, lu, dF, (Rh - R) / eh, (gh - g) / eh)
                fresh, linear = True, None
            else:
                fresh = fresh and norm <= 0.25 * last   # a stall forces a refresh next time
            if linear is None:
                _, lu, dF, bh, dh_ = cache
                c = (0.0 if hold is not None else self._dg_dF(s, hdot, F, dt)) * dF
                # bordered system [J b; c d] [dv; dh] = [R; g] by the Schur complement
                y2 = self._solve(lu, bh)
                denom = dh_ - c @ y2
                if denom == 0 or not np.isfinite(denom):
                    self._jac_cache = None
                    return None
                linear = (lu, c, y2, denom)
            lu, c, y2, denom = linear
            last = norm
            y1 = self._solve(lu, R)
            dh = (g - c @ y1) / denom
            dv = y1 - y2 * dh
            # damp updates that would invert a cell or jump far from the previous branch of
            # hdot; then backtrack while the residual grows (power-law stresses are stiff)
            alpha = 1.0
            for _ in range(40):
                vt = v[1:] - alpha * dv
                dvt = vt.copy()
                dvt[1:] -= vt[:-1]                      # the cells' node-velocity differences
                if (np.all(dx_old + dvt * dt > 0)
                        and abs(alpha * dh) <= 0.5 * abs(hdot) + V_SCALE):
                    break
                alpha *= 0.5
            for _ in range(12):
                vt = v.copy()
                vt[1:] -= alpha * dv
                trial = evaluate(vt, hdot - alpha * dh)
                if sane(trial[0], trial[1], trial[4]) and \
                        max(abs(trial[0]).max(), abs(trial[1])) < norm * (1 - 1e-4 * alpha):
                    break
                alpha *= 0.5
            else:
                if not sane(trial[0], trial[1], trial[4]):
                    self._jac_cache = None
                    return None
            v, hdot = vt, hdot - alpha * dh
            R, g, cells, F, f = trial
            step_size = alpha * max(abs(dv).max(), abs(dh)) / V_SCALE
        else:
            self._jac_cache = None
            return None
        new = s.copy()
        new.t, new.h, new.hdot, new.v, new.rho = s.t + dt, s.h + hdot * dt, hdot, v, f.rho
        new.filled = front is not None
        new.x = s.x * ((s.X + v[-1] * dt) / s.X) if self.stretched else s.x + v * dt
        new.A = self.advance_orientation(s.A, A4, f.Dxx, dt)
        return new, f, F, it

    def _jacobian(self, evaluate, v, hdot, R, cells):
        """dR/dv (banded (1, 1) on the Lagrangian grid, dense on the stretched one) and dF/dv."""
        N = self.N
        eps = 1e-7 * max(np.max(np.abs(v)), V_SCALE)
        if self.stretched:  # every cell length depends on the front velocity: dense
            J, dF = np.empty((N, N)), np.empty(N)
            for j in range(N):
                vp = v.copy()
                vp[j + 1] += eps
                Rp, _, cp, _, _ = evaluate(vp, hdot)
                J[:, j], dF[j] = (Rp - R) / eps, np.sum(cp - cells) / eps
            return J, dF
        # Lagrangian: R_i depends on v_i..v_{i+2}, a cell on its two nodes, so unknowns three
        # apart can be perturbed together (colouring)
        J, dF = np.zeros((3, N)), np.zeros(N)
        for colour in range(3):
            cols = np.arange(colour, N, 3)
            vp = v.copy()
            vp[cols + 1] += eps
            Rp, _, cp, _, _ = evaluate(vp, hdot)
            dR, dc = (Rp - R) / eps, (cp - cells) / eps
            J[1, cols] = dR[cols]
            up = cols[cols >= 1]
            J[0, up] = dR[up - 1]                     # row j-1, column j
            lo = cols[cols + 1 < N]
            J[2, lo] = dR[lo + 1]                     # row j+1, column j
            dF[cols] = dc[cols] + np.append(dc[1:], 0.0)[cols]
        return J, dF

    def _factor(self, J):
        """LU factors of dR/dv, reused for every solve with this Jacobian."""
        if self.stretched:
            return lu_factor(J)
        # banded rows: J[0, j] = a_{j-1, j}, J[1, j] = a_jj, J[2, j] = a_{j+1, j}
        dl, d, du, du2, ipiv, info = lapack.dgttrf(J[2, :-1], J[1], J[0, 1:])
        if info != 0:
            raise np.linalg.LinAlgError("singular Jacobian")
        return dl, d, du, du2, ipiv

    def _solve(self, lu, r):
        if self.stretched:
            return lu_solve(lu, r)
        x, info = lapack.dgttrs(*lu, r)
        return x

    def _dg_dF(self, s, hdot, F, dt) -> float:
        """d g / d F of the press constraint (finite difference: g is linear or constant in F)."""
        dF = 1e-6 * self.press.max_force
        return (self.press.constraint(s.h, hdot, F + dF, dt) - self.press.constraint(s.h, hdot, F, dt)) / dF

    def advance_orientation(self, A: np.ndarray, A4: np.ndarray, Dxx: np.ndarray, dt: float) -> np.ndarray:
        """Planar Jeffery over a step with constant D_xx: Heun's method (second order).

        A4 are the closure's moments of A, already computed for the step's stresses.
        """
        k1 = self.closure.rate(A, Dxx, A4)
        k2 = self.closure.rate(A + dt * k1, Dxx)
        return A + 0.5 * dt * (k1 + k2)
