"""Anisotropic viscous stress of the fiber suspension (model.md §1.4).

foamsmc uses ONE stress form in every solver:

    sigma = -p I + 2 eta D' + eta2 (A4:D - (1/3) (A:D) I),

D' = D - (tr D / 3) I.  The fiber part is contracted with D itself, not D'
(the paper's sigma = -p I + V:D' disagrees with its own 1D reduction under
compaction; model.md §1.4).  Consequences: rods are stressed only by
their own stretching rate, so a planar fiber state gives no fiber stress in
pure z-compaction; and for a closure with A4_iikl = A_kl the fiber part is
trace-free, so p is the mean stress.

Viscosities in Pa s, rates in 1/s, stresses in Pa.  Batched: A, D (..., 3, 3),
A4 (..., 3, 3, 3, 3), eta/eta2/p scalars or arrays of shape (...).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from foamsmc.materials.viscosity import deviator

_I = np.eye(3)
#: Symmetric fourth-order identity P_ijkl = (d_ik d_jl + d_il d_jk)/2.
P_SYM = 0.5 * (np.einsum("ik,jl->ijkl", _I, _I) + np.einsum("il,jk->ijkl", _I, _I))
#: I (x) I, (I (x) I)_ijkl = d_ij d_kl.
I_I = np.einsum("ij,kl->ijkl", _I, _I)


def _s(x, n):
    """Scalar field x of shape (...) with n trailing axes added for broadcasting."""
    return np.asarray(x, dtype=float)[(...,) + (None,) * n]


def fiber_stress(A, A4, D, eta2):
    """Fiber stress eta2 (A4:D - (1/3)(A:D) I), (A4:D)_ij = A4_ijkl D_kl (model.md §1.4)."""
    A, A4, D = (np.asarray(x, dtype=float) for x in (A, A4, D))
    A4D = np.einsum("...ijkl,...kl->...ij", A4, D)
    AD = np.einsum("...kl,...kl->...", A, D)
    return _s(eta2, 2) * (A4D - _s(AD, 2) / 3.0 * _I)


def stress(p, eta, eta2, A, A4, D):
    """Total stress sigma = -p I + 2 eta D' + eta2 (A4:D - (1/3)(A:D) I) (model.md §1.4)."""
    D = np.asarray(D, dtype=float)
    return -_s(p, 2) * _I + 2.0 * _s(eta, 2) * deviator(D) + fiber_stress(A, A4, D, eta2)


def viscosity_tensor(eta, eta2, A, A4):
    """Fourth-order viscosity V with sigma + p I = V : D for any D, compressible included:

    V = 2 eta (P_sym - (1/3) I(x)I) + eta2 (A4 - (1/3) I(x)A),

    (I(x)A)_ijkl = d_ij A_kl, P_sym the symmetric identity.  The matrix part
    maps D to 2 eta D'.  V has the minor symmetries but is not major
    symmetric (V_ijkl != V_klij), so V_zzxx != V_xxzz.  Shape (..., 3, 3, 3, 3).
    """
    A, A4 = np.asarray(A, dtype=float), np.asarray(A4, dtype=float)
    matrix = 2.0 * _s(eta, 4) * (P_SYM - I_I / 3.0)
    fiber = _s(eta2, 4) * (A4 - np.einsum("ij,...kl->...ijkl", _I, A) / 3.0)
    return matrix + fiber


class PlanarViscosity(NamedTuple):
    """Planar plug-flow components: sigma_xx = -p + V_xxxx D_xx + V_xxzz D_zz,
    sigma_zz = -p + V_zzxx D_xx + V_zzzz D_zz."""

    V_xxxx: np.ndarray
    V_xxzz: np.ndarray
    V_zzxx: np.ndarray
    V_zzzz: np.ndarray


def planar_components(eta, eta2, A_xx, A_xxxx):
    """The four planar plug-flow components of :func:`viscosity_tensor` (model.md §1.4):

    V_xxxx = 4/3 eta + eta2 (A_xxxx - A_xx/3),  V_xxzz = -2/3 eta,
    V_zzxx = -2/3 eta - eta2 A_xx/3,             V_zzzz = 4/3 eta,

    for D = diag(D_xx, 0, D_zz) (any tr D) and an exactly planar fiber state
    (A_zz = 0 and A4_ijzz = 0, as any real planar distribution has).  The full
    expression gives V_xxzz = -2/3 eta + eta2 A4_xxzz and
    V_zzzz = 4/3 eta + eta2 (A4_zzzz - A_zz/3); a closure that does not keep
    the state planar (IBOF: A4_xxzz ~ 3e-4, A4_zzzz ~ -2e-4 at A_xx = 0.95)
    would add eta2-sized errors there, which is why the 1D model uses these
    in-plane components.  Returns a :class:`PlanarViscosity` (a tuple).
    """
    eta, eta2, A_xx, A_xxxx = np.broadcast_arrays(*(np.asarray(x, dtype=float)
                                                   for x in (eta, eta2, A_xx, A_xxxx)))
    return PlanarViscosity(
        V_xxxx=4.0 / 3.0 * eta + eta2 * (A_xxxx - A_xx / 3.0),
        V_xxzz=-2.0 / 3.0 * eta,
        V_zzxx=-2.0 / 3.0 * eta - eta2 * A_xx / 3.0,
        V_zzzz=4.0 / 3.0 * eta,
    )
