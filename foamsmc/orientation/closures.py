"""Fourth-order closure approximations A4 = closure(A) (model.md §1.4).

Every closure takes a symmetric second-order orientation tensor ``A`` of shape
(..., 3, 3) with tr A = 1 and returns A4 of shape (..., 3, 3, 3, 3), batched
over the leading axes without python loops over points.  Units-free.

Exactness (asserted by ``tests/test_orientation.py`` on random valid A):

- linear: fully symmetric, A4_ijkk = A_ij and A4_iijj = 1 exactly;
- quadratic, hybrid: only the symmetries ij<->kl, i<->j, k<->l; the
  contraction on the (kl) pair A4_ijkk = A_ij and A4_iijj = 1 are exact;
- ibof: fully symmetric by construction, A4_ijkk = A_ij and A4_iijj = 1
  to rounding (beta_1, beta_2, beta_5 enforce them exactly).

For quadratic and hybrid the other contraction A4_ikjk is (A.A)_ij resp. a
mix, not A_ij.  Only the quadratic closure, and hence the hybrid one (f = 1
when det A = 0), keep a planar A (A_zz = 0) exactly planar, A4_ijzz = 0;
linear gives A4_zzzz = -3/35 and IBOF small nonzero A4_xxzz, A4_zzzz
(model.md §1.4).

References
----------
- Advani, S.G., Tucker, C.L., "The use of tensors to describe and predict
  fiber orientation in short fiber composites", J. Rheol. 31 (1987) 751-784
  (linear, quadratic and hybrid closures).
- Chung, D.H., Kwon, T.H., "Invariant-based optimal fitting closure
  approximation for the numerical prediction of flow-induced fiber
  orientation", J. Rheol. 46 (2002) 169-194, doi:10.1122/1.1423312 (IBOF).
"""

from __future__ import annotations

from typing import Callable

import numpy as np

_I = np.eye(3)


def _symmetrise(T):
    """Fully symmetric part of T_ijkl that is already symmetric in ij and in kl.

    The 24 index permutations then reduce to the 6 pairings below, each
    weighted 1/6; S is linear, so a sum of outer products is symmetrised once.
    """
    return (T + np.einsum("...ikjl->...ijkl", T) + np.einsum("...iljk->...ijkl", T)
            + np.einsum("...klij->...ijkl", T) + np.einsum("...jlik->...ijkl", T)
            + np.einsum("...jkil->...ijkl", T)) / 6.0


def _outer(B, C):
    return np.einsum("...ij,...kl->...ijkl", B, C)


def _sym_outer(B, C):
    """Fully symmetric part S(B (x) C)_ijkl of the outer product of symmetric B, C."""
    return _symmetrise(_outer(B, C))


def _as_tensor(A):
    A = np.asarray(A, dtype=float)
    if A.shape[-2:] != (3, 3):
        raise ValueError(f"orientation tensor must have shape (..., 3, 3), got {A.shape}")
    return A


def linear(A):
    """Linear closure (Hand 1962; Advani & Tucker 1987):

    A4_ijkl = -1/35 (d_ij d_kl + d_ik d_jl + d_il d_jk)
              + 1/7 (A_ij d_kl + A_ik d_jl + A_il d_jk + A_kl d_ij + A_jl d_ik + A_jk d_il),

    i.e. A4 = -3/35 S(I(x)I) + 6/7 S(I(x)A).  Exact for the isotropic state,
    fully symmetric, and contracts exactly to A when tr A = 1.
    """
    A = _as_tensor(A)
    I = np.broadcast_to(_I, A.shape)
    return -3.0 / 35.0 * _sym_outer(I, I) + 6.0 / 7.0 * _sym_outer(I, A)


def quadratic(A):
    """Quadratic closure A4_ijkl = A_ij A_kl (Doi 1981; Advani & Tucker 1987).

    Exact for perfectly aligned fibers; not fully symmetric (only
    ij<->kl and minor symmetries), contracts exactly only on the (kl) pair.
    """
    A = _as_tensor(A)
    return np.einsum("...ij,...kl->...ijkl", A, A)


def hybrid(A):
    """Hybrid closure A4 = (1 - f) linear(A) + f quadratic(A), f = 1 - 27 det A
    (Advani & Tucker 1987).  f = 0 isotropic, f = 1 aligned.  Same symmetry
    and contraction properties as the quadratic closure.
    """
    A = _as_tensor(A)
    f = (1.0 - 27.0 * np.linalg.det(A))[..., None, None, None, None]
    return (1.0 - f) * linear(A) + f * quadratic(A)


#: Exponents (p, q) of the 21 monomials II^p III^q of the complete fifth-order
#: polynomial used for beta_3, beta_4, beta_6 (Chung & Kwon 2002), in the
#: order of the paper's coefficient table.
IBOF_EXPONENTS = np.array([
    (0, 0), (1, 0), (2, 0), (0, 1), (0, 2), (1, 1), (2, 1), (1, 2), (3, 0), (0, 3),
    (3, 1), (2, 2), (1, 3), (4, 0), (0, 4), (4, 1), (3, 2), (2, 3), (1, 4), (5, 0), (0, 5),
])

#: IBOF fitting coefficients, columns beta_3, beta_4, beta_6 (Chung & Kwon 2002,
#: the fifth-order fit).  Checked digit for digit against fiberoripy 1.4
#: (``fiberoripy.closures.IBOF_closure``) and C. L. Tucker's MATLAB transcription.
IBOF_COEFFICIENTS = np.array([
    [0.24940908165786e2, -0.497217790110754e0, 0.234146291570999e2],
    [-0.435101153160329e3, 0.234980797511405e2, -0.412048043372534e3],
    [0.372389335663877e4, -0.391044251397838e3, 0.319553200392089e4],
    [0.703443657916476e4, 0.153965820593506e3, 0.573259594331015e4],
    [0.823995187366106e6, 0.152772950743819e6, -0.485212803064813e5],
    [-0.133931929894245e6, -0.213755248785646e4, -0.605006113515592e5],
    [0.880683515327916e6, -0.400138947092812e4, -0.477173740017567e5],
    [-0.991630690741981e7, -0.185949305922308e7, 0.599066486689836e7],
    [-0.159392396237307e5, 0.296004865275814e4, -0.110656935176569e5],
    [0.800970026849796e7, 0.247717810054366e7, -0.460543580680696e8],
    [-0.237010458689252e7, 0.101013983339062e6, 0.203042960322874e7],
    [0.379010599355267e8, 0.732341494213578e7, -0.556606156734835e8],
    [-0.337010820273821e8, -0.147919027644202e8, 0.567424911007837e9],
    [0.322219416256417e5, -0.104092072189767e5, 0.128967058686204e5],
    [-0.257258805870567e9, -0.635149929624336e8, -0.152752854956514e10],
    [0.214419090344474e7, -0.247435106210237e6, -0.499321746092534e7],
    [-0.449275591851490e8, -0.902980378929272e7, 0.132124828143333e9],
    [-0.213133920223355e8, 0.724969796807399e7, -0.162359994620983e10],
    [0.157076702372204e10, 0.487093452892595e9, 0.792526849882218e10],
    [-0.232153488525298e5, 0.138088690964946e5, 0.466767581292985e4],
    [-0.395769398304473e10, -0.160162178614234e10, -0.128050778279459e11],
])


def ibof_invariants(A):
    """Second and third invariants II = (tr(A)^2 - tr(A.A))/2, III = det A, shape (...)."""
    A = _as_tensor(A)
    tr = np.trace(A, axis1=-2, axis2=-1)
    II = 0.5 * (tr**2 - np.einsum("...ij,...ji->...", A, A))
    return II, np.linalg.det(A)


def ibof_betas(A):
    """The six IBOF coefficients beta_1..beta_6 (Chung & Kwon 2002), each shape (...).

    beta_3, beta_4, beta_6 are the fitted fifth-order polynomials in (II, III);
    beta_1, beta_2, beta_5 follow from the exact symmetry and normalisation
    conditions (A4_ijkk = A_ij via Cayley-Hamilton), as in the paper.
    """
    II, III = ibof_invariants(A)
    # powers 0..5 by repeated products (much cheaper than 21 float powers per point)
    P2 = np.cumprod(np.concatenate([np.ones_like(II)[..., None], np.repeat(II[..., None], 5, -1)], -1), -1)
    P3 = np.cumprod(np.concatenate([np.ones_like(III)[..., None], np.repeat(III[..., None], 5, -1)], -1), -1)
    mono = P2[..., IBOF_EXPONENTS[:, 0]] * P3[..., IBOF_EXPONENTS[:, 1]]
    b3, b4, b6 = np.moveaxis(mono @ IBOF_COEFFICIENTS, -1, 0)
    b1 = 3.0 / 5.0 * (-1.0 / 7.0
                      + 1.0 / 5.0 * b3 * (1.0 / 7.0 + 4.0 / 7.0 * II + 8.0 / 3.0 * III)
                      - b4 * (1.0 / 5.0 - 8.0 / 15.0 * II - 14.0 / 15.0 * III)
                      - b6 * (1.0 / 35.0 - 24.0 / 105.0 * III - 4.0 / 35.0 * II
                              + 16.0 / 15.0 * II * III + 8.0 / 35.0 * II**2))
    b2 = 6.0 / 7.0 * (1.0 - 1.0 / 5.0 * b3 * (1.0 + 4.0 * II) + 7.0 / 5.0 * b4 * (1.0 / 6.0 - II)
                      - b6 * (-1.0 / 5.0 + 2.0 / 3.0 * III + 4.0 / 5.0 * II - 8.0 / 5.0 * II**2))
    b5 = -4.0 / 5.0 * b3 - 7.0 / 5.0 * b4 - 6.0 / 5.0 * b6 * (1.0 - 4.0 / 3.0 * II)
    return b1, b2, b3, b4, b5, b6


def ibof(A):
    """IBOF closure of Chung & Kwon (2002), fifth-order ("IBOF5") fit:

    A4 = b1 S(I(x)I) + b2 S(I(x)A) + b3 S(A(x)A) + b4 S(I(x)A^2) + b5 S(A(x)A^2) + b6 S(A^2(x)A^2),

    S = full symmetrisation, A^2 = A.A, beta_i from :func:`ibof_betas`.
    Fully symmetric by construction, contracts to A.  Matches
    ``fiberoripy.closures.IBOF_closure`` to rounding.
    """
    A = _as_tensor(A)
    A2 = A @ A
    I = np.broadcast_to(_I, A.shape)
    b = [bi[..., None, None] for bi in ibof_betas(A)]
    # S is linear: group the six products by their first factor, symmetrise once
    T = (_outer(I, b[0] * I + b[1] * A + b[3] * A2) + _outer(A, b[2] * A + b[4] * A2)
         + _outer(A2, b[5] * A2))
    return _symmetrise(T)


def _ibof_planar_betas():
    """Coefficients (8, 6) of beta_1..beta_6 as polynomials in II for III = 0 (powers 0..7):
    beta_3, beta_4, beta_6 are the fit's II^p terms, beta_1, beta_2, beta_5 follow from them
    as in :func:`ibof_betas`."""
    P = np.polynomial.polynomial
    rows = [int(np.flatnonzero((IBOF_EXPONENTS == (p, 0)).all(axis=1))[0]) for p in range(6)]
    b3, b4, b6 = IBOF_COEFFICIENTS[rows].T
    b1 = 3 / 5 * P.polyadd(P.polyadd([-1 / 7], P.polymul(b3, [1 / 35, 4 / 35])),
                           -P.polyadd(P.polymul(b4, [1 / 5, -8 / 15]),
                                      P.polymul(b6, [1 / 35, -4 / 35, 8 / 35])))
    b2 = 6 / 7 * P.polyadd(P.polyadd([1.0], -P.polymul(b3, [1 / 5, 4 / 5])),
                           P.polyadd(P.polymul(b4, [7 / 30, -7 / 5]),
                                     -P.polymul(b6, [-1 / 5, 4 / 5, -8 / 5])))
    b5 = P.polyadd(P.polyadd(-4 / 5 * b3, -7 / 5 * b4), -6 / 5 * P.polymul(b6, [1, -4 / 3]))
    out = np.zeros((8, 6))
    for k, c in enumerate([b1, b2, b3, b4, b5, b6]):
        out[:len(c), k] = c
    return out


_IBOF_PLANAR_BETAS = _ibof_planar_betas()


def ibof_planar_xx(Axx, Ayy, Axy):
    """(A4_xxxx, A4_yyxx, A4_xyxx) of :func:`ibof` for planar states (A_zz = A_xz = A_yz = 0)
    from the three in-plane components (arrays of any shape; stacked on a last axis): what
    the planar Jeffery equations and the 1D model's stresses need.

    A planar A has III = det A = 0, so every beta is a polynomial in II (degree 7), and the
    six symmetrised products S(B (x) C) of :func:`ibof` reduce to the formulas below, with
    I = (1, 1, 0), A = (a, b, c) and A.A = (s1, s2, s3) as (xx, yy, xy).
    """
    a, b, c = (np.asarray(x, dtype=float) for x in (Axx, Ayy, Axy))
    tr = a + b
    II = 0.5 * (tr * tr - (a * a + b * b + 2.0 * c * c))
    C = _IBOF_PLANAR_BETAS
    x = II[..., None]
    beta = x * C[7] + C[6]
    for k in range(5, -1, -1):                     # Horner, the six polynomials at once
        beta *= x
        beta += C[k]
    b1, b2, b3, b4, b5, b6 = (beta[..., k] for k in range(6))
    s1, s2, s3 = a * a + c * c, b * b + c * c, c * tr
    out = np.empty(II.shape + (3,))
    out[..., 0] = b1 + b2 * a + b4 * s1 + b3 * a * a + b5 * a * s1 + b6 * s1 * s1
    out[..., 1] = b1 / 3 + (b2 * tr + b4 * (s1 + s2) + b3 * (2 * a * b + 4 * c * c)
                            + b5 * (b * s1 + a * s2 + 4 * c * s3) + b6 * (2 * s1 * s2 + 4 * s3 * s3)) / 6
    out[..., 2] = 0.5 * (b2 * c + b4 * s3 + b5 * (c * s1 + a * s3)) + b3 * a * c + b6 * s1 * s3
    return out


#: Registry of closures by (lower-case) name.
CLOSURES: dict[str, Callable] = {"linear": linear, "quadratic": quadratic, "hybrid": hybrid, "ibof": ibof}


def get(name):
    """Closure function for ``name`` (case-insensitive, see ``CLOSURES``); a callable passes through."""
    if callable(name):
        return name
    try:
        return CLOSURES[str(name).lower()]
    except KeyError:
        raise ValueError(f"unknown closure '{name}', expected one of {sorted(CLOSURES)}") from None
