"""Paste viscosity of the SMC (model.md §1.1 and 1.4).

All functions are vectorised over numpy arrays and work in SI units:
viscosities in Pa s, shear rates in 1/s, temperatures in K.
"""

from __future__ import annotations

import numpy as np

#: Shaqfeh & Fredrickson's constant for random fiber suspensions.
SHAQFEH_FREDRICKSON_C = 0.1585


def zero_shear_viscosity(T, D1, T_star, alpha1, alpha2):
    """WLF-like temperature dependence, eta0(T) = D1 exp(-alpha1 (T - T*) / (alpha2 + T - T*)).

    Meyer et al. 2022, eq. (cross_wlf).  T, T_star in K (or both in degC);
    alpha2 is a temperature difference in K.  Returns Pa s.
    """
    dT = np.asarray(T, dtype=float) - T_star
    return D1 * np.exp(-alpha1 * dT / (alpha2 + dT))


def shear_thinning(shear_rate, shear_rate_0, n):
    """Cross factor 1 / (1 + (gamma_dot/gamma_dot_0)^(1-n)) of the viscosity (-)."""
    g = np.abs(np.asarray(shear_rate, dtype=float))
    return 1.0 / (1.0 + (g / shear_rate_0) ** (1.0 - n))


def cross_wlf(shear_rate, T, D1, shear_rate_0, n, T_star, alpha1, alpha2):
    """Cross-WLF-like viscosity eta(gamma_dot, T) = eta0(T) / (1 + (gamma_dot/gamma_dot_0)^(1-n)).

    Meyer et al. 2022, eq. (cross_wlf); the transition rate gamma_dot_0 limits
    the viscosity at small shear rates (there is no true plateau).  Pa s.
    """
    return zero_shear_viscosity(T, D1, T_star, alpha1, alpha2) * shear_thinning(shear_rate, shear_rate_0, n)


def deviator(D):
    """Deviatoric part D' = D - (tr D / 3) I of tensors ``D`` of shape (..., 3, 3)."""
    D = np.asarray(D, dtype=float)
    return D - np.trace(D, axis1=-2, axis2=-1)[..., None, None] / 3.0 * np.eye(3)


def equivalent_shear_rate(D):
    """Equivalent shear rate gamma_dot = sqrt(2 D':D') of strain-rate tensors (..., 3, 3), 1/s.

    model.md §1.1: the deviator is used so that pure compaction
    (D = d I) does not shear-thin the matrix.  Simple shear v_x = g y gives g.
    """
    Dd = deviator(D)
    return np.sqrt(2.0 * np.einsum("...ij,...ij->...", Dd, Dd))


def eta2_ratio(volume_fraction, aspect_ratio, C=SHAQFEH_FREDRICKSON_C):
    """eta2/eta = 4 f r_p^2 / (3 [ln(1/f) + ln ln(1/f) + C]) (Shaqfeh & Fredrickson 1990).

    model.md §1.4; with f = 0.23 and r_p = 127.9 this is about 2490.
    """
    f = np.asarray(volume_fraction, dtype=float)
    L = np.log(1.0 / f)
    return 4.0 * f * np.asarray(aspect_ratio, dtype=float) ** 2 / (3.0 * (L + np.log(L) + C))


def eta2(eta, volume_fraction, aspect_ratio, C=SHAQFEH_FREDRICKSON_C):
    """Fiber viscosity eta2 = eta * :func:`eta2_ratio` (Pa s)."""
    return np.asarray(eta, dtype=float) * eta2_ratio(volume_fraction, aspect_ratio, C)
