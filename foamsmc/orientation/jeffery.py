"""Jeffery / Folgar-Tucker evolution of the orientation tensor (model.md §1.4, 6.1).

Convention: L_ij = dv_i/dx_j, D = (L + L^T)/2, W = (L - L^T)/2, so that a fiber
direction moving with a rigid rotation obeys p' = W.p.  All functions are
batched over leading axes: A (..., 3, 3), L (..., 3, 3) or broadcastable.
Time in s, rates in 1/s (or any consistent units).
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from . import closures as _closures

_I = np.eye(3)


def velocity_gradient_parts(L):
    """Split L_ij = dv_i/dx_j into strain rate D = (L + L^T)/2 and vorticity W = (L - L^T)/2."""
    L = np.asarray(L, dtype=float)
    Lt = np.swapaxes(L, -1, -2)
    return 0.5 * (L + Lt), 0.5 * (L - Lt)


def jeffery_rate(A, L, xi=1.0, closure="ibof", C_I=0.0):
    """Material rate dA/dt of Jeffery's equation with an optional Folgar-Tucker term:

    dA/dt = W.A - A.W + xi (D.A + A.D - 2 A4:D) + 2 C_I gamma_dot (I - 3 A),

    gamma_dot = sqrt(2 D:D), (A4:D)_ij = A4_ijkl D_kl, A4 = closure(A)
    (Jeffery 1922; Advani & Tucker 1987; Folgar & Tucker 1984, in the form
    of fiberoripy's ``folgar_tucker_ode``).

    Sign: Meyer et al. 2022 print "W.A + A.W"; that is a typo (docs/model.md
    1.4).  With D = 0 the correct form gives A(t) = R A0 R^T for the rotation
    R = exp(W t), which the printed one does not (it does not even keep A
    symmetric).  xi = 1 for long slender fibers; C_I = 0 (plain Jeffery) is
    the paper's choice for planar SMC flow.

    ``closure`` is a name from :data:`closures.CLOSURES` or a callable.
    Note gamma_dot uses the full D (as fiberoripy), not its deviator.
    Returns an array of the broadcast shape (..., 3, 3).
    """
    A = np.asarray(A, dtype=float)
    D, W = velocity_gradient_parts(L)
    A, D, W = np.broadcast_arrays(A, D, W)
    A4 = _closures.get(closure)(A)
    rate = W @ A - A @ W + xi * (D @ A + A @ D - 2.0 * np.einsum("...ijkl,...kl->...ij", A4, D))
    if C_I:
        gamma_dot = np.sqrt(2.0 * np.einsum("...ij,...ij->...", D, D))[..., None, None]
        rate = rate + 2.0 * C_I * gamma_dot * (_I - 3.0 * A)
    return rate


def integrate(A0, L, t_span, xi=1.0, closure="ibof", C_I=0.0, t_eval=None,
              method="RK45", rtol=1e-9, atol=1e-12):
    """Integrate :func:`jeffery_rate` from A0 over ``t_span`` with scipy's solve_ivp.

    A small helper for tests and benchmarks.  ``L`` is a constant velocity
    gradient (broadcastable against A0) or a callable ``L(t)``.  A0 may be
    batched, (..., 3, 3); all points are integrated as one ODE system.
    Returns ``(t, A)`` with A of shape (len(t), *A0.shape).  Raises
    RuntimeError if the integrator fails.
    """
    A0 = np.asarray(A0, dtype=float)
    L_of_t = L if callable(L) else (lambda t, _L=np.asarray(L, dtype=float): _L)
    shape = np.broadcast_shapes(A0.shape, np.shape(L_of_t(t_span[0])))

    def rhs(t, y):
        return jeffery_rate(y.reshape(shape), L_of_t(t), xi=xi, closure=closure, C_I=C_I).ravel()

    y0 = np.broadcast_to(A0, shape).ravel()
    sol = solve_ivp(rhs, t_span, y0, method=method, t_eval=t_eval, rtol=rtol, atol=atol)
    if not sol.success:
        raise RuntimeError(f"orientation integration failed: {sol.message}")
    return sol.t, np.moveaxis(sol.y, -1, 0).reshape((len(sol.t),) + shape)


def planar_elongation_exact(a):
    """Exact closure-free A_xx and A_xxxx for planar elongation (model.md §6.1).

    Initially planar isotropic fibers (A = diag(1/2, 1/2, 0)), xi = 1,
    stretched by ``a`` in x and not at all in y: A_xx = a/(a + 1),
    A_xy = 0, A_xxxx = a(2a + 1)/(2(a + 1)^2).  ``a`` may be an array.
    Returns ``(A_xx, A_xxxx)``.
    """
    a = np.asarray(a, dtype=float)
    return a / (a + 1.0), a * (2.0 * a + 1.0) / (2.0 * (a + 1.0) ** 2)


def project_physical(A):
    """Nearest-by-spectrum physical orientation tensor, for solvers.

    Symmetrises A, clips negative eigenvalues to zero and rescales the
    eigenvalues to sum 1 (tr A = 1), keeping the eigenvectors.  The result
    is symmetric, positive semi-definite with unit trace; a valid A is
    returned unchanged (to rounding).  A point whose eigenvalues all clip
    to zero becomes isotropic, I/3.  Batched, (..., 3, 3).
    """
    A = np.asarray(A, dtype=float)
    S = 0.5 * (A + np.swapaxes(A, -1, -2))
    lam, Q = np.linalg.eigh(S)
    lam = np.clip(lam, 0.0, None)
    total = lam.sum(axis=-1, keepdims=True)
    lam = np.where(total > 0.0, lam / np.where(total > 0.0, total, 1.0), 1.0 / 3.0)
    return np.einsum("...ik,...k,...jk->...ij", Q, lam, Q)
