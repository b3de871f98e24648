"""Hydrodynamic power-law mold friction (model.md §1.3 and 4).

    tau = -lambda (|v_s|/v0)^(m-1) v_s

lambda in Pa s/m, v0 and the slip velocity v_s in m/s, tau in Pa.

Regularisation.  For m < 1 the effective coefficient lambda (|v_s|/v0)^(m-1)
diverges as v_s -> 0.  foamsmc evaluates it with |v_s| replaced by
max(|v_s|, v_floor): below the floor the law is linear (Newtonian slip with
coefficient lambda (v_floor/v0)^(m-1)), so tau stays continuous, odd in v_s
and finite in slope.  The default floor, 1e-3 v0 (1 um/s for v0 = 1 mm/s), is
far below the slip velocities of a molding trial (0.1 to 100 mm/s).
"""

from __future__ import annotations

import numpy as np

#: Default floor of |v_s| relative to v0.
FLOOR_RELATIVE = 1e-3


def effective_coefficient(v_s, lam, m, v0, v_floor=None):
    """lambda_eff = lambda (max(|v_s|, v_floor)/v0)^(m-1), Pa s/m, so that tau = -lambda_eff v_s."""
    v_floor = FLOOR_RELATIVE * v0 if v_floor is None else v_floor
    speed = np.maximum(np.abs(np.asarray(v_s, dtype=float)), v_floor)
    return lam * (speed / v0) ** (m - 1.0)


def friction_stress(v_s, lam, m, v0, v_floor=None):
    """Friction shear stress on the SMC, tau = -lambda_eff(v_s) v_s (Pa); opposes the slip.

    ``v_s`` may be an array of scalar slip velocities or of vectors (..., k),
    in which case |v_s| is the vector norm.
    """
    v = np.asarray(v_s, dtype=float)
    return -effective_coefficient(v, lam, m, v0, v_floor) * v


def friction_stress_vector(v_s, lam, m, v0, v_floor=None):
    """As :func:`friction_stress` for tangential slip vectors of shape (..., 3)."""
    v = np.asarray(v_s, dtype=float)
    speed = np.linalg.norm(v, axis=-1)
    return -effective_coefficient(speed, lam, m, v0, v_floor)[..., None] * v


def wall_slip_speed(u_c, eta_over_delta, lam, m, v0, v_floor=None, tol=1e-12, maxiter=50):
    """Slip speed |u_s| at a wall face from the cell-centre speed |u_c| (model.md §4).

    Solves the face balance lambda_eff(u_s) u_s = (eta/delta)(u_c - u_s), i.e.
    lambda v0^(1-m) u_s^m + (eta/delta) u_s = (eta/delta) u_c, by Newton.
    The left side is monotone in u_s, so the root is unique and lies in
    [0, u_c].  This is the reference for the powerLawSlip boundary condition.
    """
    uc = np.abs(np.asarray(u_c, dtype=float))
    a = np.asarray(eta_over_delta, dtype=float)
    v_floor = FLOOR_RELATIVE * v0 if v_floor is None else v_floor
    us = uc * a / (a + effective_coefficient(uc, lam, m, v0, v_floor))  # fixed-point start
    for _ in range(maxiter):
        lam_eff = effective_coefficient(us, lam, m, v0, v_floor)
        r = lam_eff * us + a * (us - uc)
        # d(lam_eff us)/dus = m lam_eff above the floor, lam_eff below it
        dr = np.where(us > v_floor, m, 1.0) * lam_eff + a
        step = r / dr
        us = np.clip(us - step, 0.0, uc)
        if np.all(np.abs(step) <= tol * np.maximum(uc, v_floor)):
            break
    return us
