"""Tests of foamsmc.orientation.stress: the one stress form of model.md §1.4."""

import numpy as np
import pytest

from foamsmc.orientation import closures, jeffery, stress

ETA, ETA2, P = 3.0e4, 2490 * 3.0e4, 1.2e5


def planar_fibers(theta, weights=None):
    """Exact planar A, A4 (moments of fibers p = (cos, sin, 0)): A_zz = 0 and A4_ijzz = 0."""
    p = np.stack([np.cos(theta), np.sin(theta), np.zeros_like(theta)], axis=-1)
    w = np.full(len(theta), 1.0 / len(theta)) if weights is None else weights / np.sum(weights)
    return np.einsum("n,ni,nj->ij", w, p, p), np.einsum("n,ni,nj,nk,nl->ijkl", w, p, p, p, p)


def stretched_planar(a, n=400):
    """Planar isotropic fibers after stretch a in x (model.md §6.1), exact moments."""
    th = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return planar_fibers(np.arctan2(np.sin(th), a * np.cos(th)))


def random_sym(rng, shape):
    M = rng.normal(size=shape + (3, 3))
    return 0.5 * (M + np.swapaxes(M, -1, -2))


def test_viscosity_tensor_reproduces_stress_for_compressible_D():
    rng = np.random.default_rng(11)
    n = 50
    lam = rng.dirichlet([1, 1, 1], size=n)
    Q, _ = np.linalg.qr(rng.normal(size=(n, 3, 3)))
    A = np.einsum("nik,nk,njk->nij", Q, lam, Q)
    A4 = closures.ibof(A)
    D = random_sym(rng, (n,))
    assert np.abs(np.trace(D, axis1=1, axis2=2)).min() > 1e-3  # compressible
    eta = rng.uniform(1e3, 1e5, n)
    eta2 = 2490 * eta
    p = rng.uniform(0, 1e6, n)
    V = stress.viscosity_tensor(eta, eta2, A, A4)
    assert V.shape == (n, 3, 3, 3, 3)
    sig = stress.stress(p, eta, eta2, A, A4, D)
    np.testing.assert_allclose(np.einsum("nijkl,nkl->nij", V, D), sig + p[:, None, None] * np.eye(3),
                               rtol=1e-12, atol=1e-12 * np.abs(sig).max())


def test_matrix_and_fiber_parts():
    rng = np.random.default_rng(12)
    D = random_sym(rng, ())
    A = np.diag([0.6, 0.3, 0.1])
    A4 = closures.ibof(A)
    Dd = D - np.trace(D) / 3 * np.eye(3)
    np.testing.assert_allclose(stress.stress(0.0, ETA, 0.0, A, A4, D), 2 * ETA * Dd, rtol=1e-14)
    np.testing.assert_allclose(stress.stress(P, 0.0, 0.0, A, A4, D), -P * np.eye(3))
    fib = stress.fiber_stress(A, A4, D, ETA2)
    # fiber part is contracted with D itself, and is trace-free since A4_iikl = A_kl
    np.testing.assert_allclose(fib, ETA2 * (np.einsum("ijkl,kl->ij", A4, D) - np.sum(A * D) / 3 * np.eye(3)))
    assert abs(np.trace(fib)) < 1e-12 * np.abs(fib).max()
    # V has minor but not major symmetry
    V = stress.viscosity_tensor(ETA, ETA2, A, A4)
    np.testing.assert_allclose(V, np.transpose(V, (1, 0, 2, 3)), atol=1e-9)
    np.testing.assert_allclose(V, np.transpose(V, (0, 1, 3, 2)), atol=1e-9)
    assert abs(V[2, 2, 0, 0] - V[0, 0, 2, 2]) > 0.1 * ETA2


@pytest.mark.parametrize("a", [1.0, 2.5, 4.0])
def test_planar_components_from_full_tensor(a):
    A, A4 = stretched_planar(a)
    assert A[2, 2] == 0 and np.abs(A4[..., 2]).max() == 0  # exactly planar
    Axx_exact, Axxxx_exact = jeffery.planar_elongation_exact(a)
    assert A[0, 0] == pytest.approx(Axx_exact, abs=1e-13)
    assert A4[0, 0, 0, 0] == pytest.approx(Axxxx_exact, abs=1e-13)
    V = stress.viscosity_tensor(ETA, ETA2, A, A4)
    pc = stress.planar_components(ETA, ETA2, A[0, 0], A4[0, 0, 0, 0])
    scale = ETA2
    np.testing.assert_allclose([V[0, 0, 0, 0], V[0, 0, 2, 2], V[2, 2, 0, 0], V[2, 2, 2, 2]], list(pc),
                               rtol=0, atol=1e-12 * scale)
    for Dxx, Dzz in [(0.3, -0.1), (-0.2, -0.5), (0.4, -0.4)]:  # compressible and not
        D = np.diag([Dxx, 0.0, Dzz])
        sig = stress.stress(P, ETA, ETA2, A, A4, D)
        assert sig[0, 0] == pytest.approx(-P + pc.V_xxxx * Dxx + pc.V_xxzz * Dzz, rel=1e-12, abs=1e-9 * scale)
        assert sig[2, 2] == pytest.approx(-P + pc.V_zzxx * Dxx + pc.V_zzzz * Dzz, rel=1e-12, abs=1e-9 * scale)


def test_planar_components_with_ibof_are_only_approximate():
    # What the full expression gives when A4 comes from IBOF of a planar A:
    # V_xxzz = -2/3 eta + eta2 A4_xxzz, V_zzzz = 4/3 eta + eta2 A4_zzzz (A_zz = 0).
    A = np.diag([0.95, 0.05, 0.0])
    A4 = closures.ibof(A)
    V = stress.viscosity_tensor(ETA, ETA2, A, A4)
    pc = stress.planar_components(ETA, ETA2, A[0, 0], A4[0, 0, 0, 0])
    assert V[0, 0, 0, 0] == pytest.approx(pc.V_xxxx, rel=1e-12)
    assert V[2, 2, 0, 0] == pytest.approx(pc.V_zzxx + ETA2 * A4[2, 2, 0, 0], rel=1e-12)
    assert V[0, 0, 2, 2] == pytest.approx(pc.V_xxzz + ETA2 * A4[0, 0, 2, 2], rel=1e-12)
    assert V[2, 2, 2, 2] == pytest.approx(pc.V_zzzz + ETA2 * A4[2, 2, 2, 2], rel=1e-12)
    # eta2 A4_xxzz is of the order of the matrix term 2/3 eta (model.md §1.4)
    assert 0.5 < ETA2 * A4[0, 0, 2, 2] / (2 / 3 * ETA) < 2


def test_planar_components_values_and_broadcast():
    pc = stress.planar_components(np.array([1.0, 2.0]), 10.0, 0.6, 0.5)
    np.testing.assert_allclose(pc.V_xxxx, [4 / 3 + 10 * (0.5 - 0.2), 8 / 3 + 10 * (0.5 - 0.2)])
    np.testing.assert_allclose(pc.V_zzxx, [-2 / 3 - 2.0, -4 / 3 - 2.0])
    np.testing.assert_allclose(pc.V_xxzz, [-2 / 3, -4 / 3])
    np.testing.assert_allclose(pc.V_zzzz, [4 / 3, 8 / 3])


def test_pure_z_compaction_gives_no_fiber_stress_for_planar_fibers():
    rng = np.random.default_rng(13)
    A, A4 = planar_fibers(rng.uniform(0, 2 * np.pi, 37), rng.uniform(0.1, 1, 37))
    D = np.diag([0.0, 0.0, -0.7])
    np.testing.assert_array_equal(stress.fiber_stress(A, A4, D, ETA2), 0.0)
    sig = stress.stress(P, ETA, ETA2, A, A4, D)
    np.testing.assert_allclose(sig, -P * np.eye(3) + 2 * ETA * (D - np.trace(D) / 3 * np.eye(3)))
    # 6.4: mold pressure = p + 4/3 eta |D_zz|
    assert -sig[2, 2] == pytest.approx(P + 4 / 3 * ETA * 0.7)
    # with IBOF's A4 of the same A the fiber stress is small but not zero
    fib = stress.fiber_stress(A, closures.ibof(A), D, ETA2)
    assert 0 < np.abs(fib).max() < 1e-2 * ETA2 * 0.7


@pytest.mark.parametrize("a", [1.0, 4.0])
def test_squeeze_flow_identity(a):
    # Incompressible plane squeeze D = diag(-d, 0, d):
    # sigma_zz - sigma_xx = d (4 eta + eta2 A_xxxx) (model.md §6.2).
    A, A4 = stretched_planar(a)
    d = -0.35
    sig = stress.stress(P, ETA, ETA2, A, A4, np.diag([-d, 0.0, d]))
    _, Axxxx = jeffery.planar_elongation_exact(a)
    assert sig[2, 2] - sig[0, 0] == pytest.approx(d * (4 * ETA + ETA2 * Axxxx), rel=1e-12)
    pc = stress.planar_components(ETA, ETA2, A[0, 0], A4[0, 0, 0, 0])
    assert pc.V_xxxx - pc.V_zzxx + pc.V_zzzz - pc.V_xxzz == pytest.approx(4 * ETA + ETA2 * Axxxx, rel=1e-12)
