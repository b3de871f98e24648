"""Tests of foamsmc.orientation.closures and .jeffery (model.md §1.4, 6.1).

fiberoripy (the paper's first author's package) is the independent reference.
"""

from itertools import permutations

import numpy as np
import pytest
from scipy.linalg import expm

import fiberoripy.closures as fc
import fiberoripy.orientation as fo

from foamsmc.orientation import closures, jeffery

NAMES = ["linear", "quadratic", "hybrid", "ibof"]
FIBERORIPY = {"linear": fc.linear_closure, "quadratic": fc.quadratic_closure,
              "hybrid": fc.hybrid_closure, "ibof": fc.IBOF_closure}


def random_rotations(rng, n):
    """n random proper rotation matrices (QR of Gaussian matrices, sign-fixed)."""
    Q, R = np.linalg.qr(rng.normal(size=(n, 3, 3)))
    Q = Q * np.sign(np.diagonal(R, axis1=1, axis2=2))[:, None, :]
    Q[np.linalg.det(Q) < 0, :, 0] *= -1.0
    return Q


def random_orientation(rng, n):
    """n random valid A: symmetric PSD, trace 1 (Dirichlet eigenvalues, random axes),
    plus the edge cases isotropic, aligned and planar."""
    lam = rng.dirichlet([1.0, 1.0, 1.0], size=n)
    Q = random_rotations(rng, n)
    A = np.einsum("nik,nk,njk->nij", Q, lam, Q)
    edges = np.array([np.eye(3) / 3, np.diag([1.0, 0, 0]), np.diag([0.5, 0.5, 0]), np.diag([0.7, 0.3, 0])])
    return np.concatenate([A, edges])


@pytest.fixture
def A_rand():
    return random_orientation(np.random.default_rng(42), 200)


# ---------------------------------------------------------------- closures

@pytest.mark.parametrize("name", NAMES)
def test_closure_batched_shape_and_pointwise(name):
    rng = np.random.default_rng(1)
    A = random_orientation(rng, 20)[:24].reshape(4, 6, 3, 3)
    A4 = closures.get(name)(A)
    assert A4.shape == (4, 6, 3, 3, 3, 3)
    single = np.array([[closures.get(name)(A[i, j]) for j in range(6)] for i in range(4)])
    np.testing.assert_allclose(A4, single, rtol=0, atol=1e-14)


@pytest.mark.parametrize("name", NAMES)
def test_closure_against_fiberoripy(name, A_rand):
    np.testing.assert_allclose(closures.get(name)(A_rand), FIBERORIPY[name](A_rand), rtol=0, atol=1e-10)


def test_ibof_coefficients_against_fiberoripy_source():
    # The coefficient table is the C++-relevant constant: compare digit for digit.
    import inspect
    import re
    src = inspect.getsource(fc.IBOF_closure)
    nums = [float(x) for x in re.findall(r"-?\d\.\d+e-?\d+", src)]
    assert len(nums) == 63
    ref = np.array(nums).reshape(3, 21).T  # fiberoripy lists the beta_3, beta_4, beta_6 rows
    np.testing.assert_array_equal(closures.IBOF_COEFFICIENTS, ref)


@pytest.mark.parametrize("name", NAMES)
def test_closure_trace_and_kl_contraction(name, A_rand):
    A4 = closures.get(name)(A_rand)
    np.testing.assert_allclose(np.einsum("...iijj->...", A4), 1.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.einsum("...ijkk->...ij", A4), A_rand, rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", NAMES)
def test_closure_minor_and_pair_symmetry(name, A_rand):
    A4 = closures.get(name)(A_rand)
    for perm in [(1, 0, 2, 3), (0, 1, 3, 2), (2, 3, 0, 1)]:
        np.testing.assert_allclose(A4, np.transpose(A4, (0,) + tuple(p + 1 for p in perm)), atol=1e-13)


@pytest.mark.parametrize("name", ["linear", "ibof"])
def test_closure_full_symmetry_and_all_contractions(name, A_rand):
    A4 = closures.get(name)(A_rand)
    for perm in permutations(range(4)):
        np.testing.assert_allclose(A4, np.transpose(A4, (0,) + tuple(p + 1 for p in perm)), rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.einsum("...ikjk->...ij", A4), A_rand, rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", ["quadratic", "hybrid"])
def test_quadratic_hybrid_not_fully_symmetric(name, A_rand):
    # Documented limitation: A_ij A_kl != A_ik A_jl, so the (ik) contraction is not A.
    A4 = closures.get(name)(A_rand[:200])
    assert np.abs(A4 - np.transpose(A4, (0, 1, 3, 2, 4))).max() > 1e-2
    assert np.abs(np.einsum("...ikjk->...ij", A4) - A_rand[:200]).max() > 1e-2


def test_closure_limits():
    iso = np.eye(3) / 3
    I = np.eye(3)
    A4_iso = (np.einsum("ij,kl->ijkl", I, I) + np.einsum("ik,jl->ijkl", I, I) + np.einsum("il,jk->ijkl", I, I)) / 15
    for name in ["linear", "hybrid"]:  # exact for random 3D orientation
        np.testing.assert_allclose(closures.get(name)(iso), A4_iso, atol=1e-15)
    np.testing.assert_allclose(closures.ibof(iso), A4_iso, atol=1e-3)  # fitted: approximate
    aligned = np.diag([1.0, 0, 0])
    exact = np.zeros((3, 3, 3, 3))
    exact[0, 0, 0, 0] = 1.0
    for name in ["quadratic", "hybrid"]:
        np.testing.assert_allclose(closures.get(name)(aligned), exact, atol=1e-15)
    np.testing.assert_allclose(closures.ibof(aligned), exact, atol=2e-3)


def test_planar_state_preservation():
    # model.md §1.4: IBOF gives A_xxzz ~ 2.7e-4, A_zzzz ~ -1.9e-4 at A_xx = 0.95.
    A = np.diag([0.95, 0.05, 0.0])
    A4 = closures.ibof(A)
    print(f"\nIBOF at A_xx=0.95, A_zz=0: A_xxzz={A4[0, 0, 2, 2]:.3e}, A_zzzz={A4[2, 2, 2, 2]:.3e}")
    assert A4[0, 0, 2, 2] == pytest.approx(2.7e-4, rel=0.05)
    assert A4[2, 2, 2, 2] == pytest.approx(-1.9e-4, rel=0.05)
    for name in ["quadratic", "hybrid"]:  # f = 1 when det A = 0
        np.testing.assert_allclose(closures.get(name)(A)[..., 2], 0.0, atol=1e-15)
    assert closures.linear(A)[2, 2, 2, 2] == pytest.approx(-3 / 35)


def test_planar_ibof_components_equal_the_full_closure():
    """The 1D model's planar IBOF (III = 0 written out) against the 3D tensor closure."""
    rng = np.random.default_rng(3)
    w, th = rng.uniform(0, 1, 500), rng.uniform(0, np.pi, 500)
    Axx, Axy = 0.5 + (w - 0.5) * np.cos(2 * th), (w - 0.5) * np.sin(2 * th)
    A = np.zeros((500, 3, 3))
    A[:, 0, 0], A[:, 1, 1], A[:, 0, 1], A[:, 1, 0] = Axx, 1 - Axx, Axy, Axy
    A4 = closures.ibof(A)
    got = closures.ibof_planar_xx(Axx, 1 - Axx, Axy)
    np.testing.assert_allclose(got, np.stack([A4[:, 0, 0, 0, 0], A4[:, 1, 1, 0, 0],
                                              A4[:, 0, 1, 0, 0]], -1), atol=1e-13)


def test_get_registry():
    assert closures.get("IBOF") is closures.ibof
    assert closures.get(closures.hybrid) is closures.hybrid
    assert set(closures.CLOSURES) == set(NAMES)
    with pytest.raises(ValueError, match="unknown closure"):
        closures.get("orthotropic")
    with pytest.raises(ValueError):
        closures.ibof(np.eye(2))


# ---------------------------------------------------------------- Jeffery

def test_velocity_gradient_parts():
    L = np.arange(9.0).reshape(3, 3)
    D, W = jeffery.velocity_gradient_parts(L)
    np.testing.assert_array_equal(D + W, L)
    np.testing.assert_array_equal(D, D.T)
    np.testing.assert_array_equal(W, -W.T)
    # convention L_ij = dv_i/dx_j: simple shear v_x = g y has L_xy = g
    D, W = jeffery.velocity_gradient_parts(np.array([[0, 2.0, 0], [0, 0, 0], [0, 0, 0]]))
    assert D[0, 1] == 1.0 and W[0, 1] == 1.0


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("xi,C_I", [(1.0, 0.0), (0.9, 0.01)])
def test_jeffery_rate_against_fiberoripy(name, xi, C_I):
    rng = np.random.default_rng(3)
    A = random_orientation(rng, 30)
    L = rng.normal(size=A.shape)
    rate = jeffery.jeffery_rate(A, L, xi=xi, closure=name, C_I=C_I)
    assert rate.shape == A.shape
    for Ai, Li, ri in zip(A, L, rate):
        D, W = jeffery.velocity_gradient_parts(Li)
        ref = fo.folgar_tucker_ode(Ai, FIBERORIPY[name](Ai), D, W, xi, Ci=C_I)
        np.testing.assert_allclose(ri, ref, rtol=0, atol=1e-12)


def test_jeffery_rate_broadcasts_single_L():
    A = random_orientation(np.random.default_rng(4), 5)
    L = np.diag([1.0, 0.0, -1.0])
    np.testing.assert_allclose(jeffery.jeffery_rate(A, L),
                               jeffery.jeffery_rate(A, np.broadcast_to(L, A.shape)), atol=0)


def test_rigid_rotation_rate_and_solution():
    # A rigid rotation p' = W.p must give A' = W.A - A.W and A(t) = R A0 R^T;
    # the paper's printed "W.A + A.W" is antisymmetric and fails both.
    rng = np.random.default_rng(5)
    omega = np.array([0.3, -1.1, 0.7])
    W = np.array([[0, -omega[2], omega[1]], [omega[2], 0, -omega[0]], [-omega[1], omega[0], 0]])
    A0 = random_orientation(rng, 3)
    rate = jeffery.jeffery_rate(A0, W, closure="ibof")
    np.testing.assert_allclose(rate, W @ A0 - A0 @ W, atol=1e-15)
    assert np.abs((W @ A0 + A0 @ W) - rate).max() > 0.1
    t_end = 2.0
    t, A = jeffery.integrate(A0, W, (0.0, t_end), t_eval=[0.0, 1.0, t_end])
    for tk, Ak in zip(t, A):
        R = expm(W * tk)
        np.testing.assert_allclose(Ak, R @ A0 @ R.T, rtol=0, atol=1e-8)


def test_planar_elongation_exact_values():
    Axx, Axxxx = jeffery.planar_elongation_exact([1.0, 4.0])
    np.testing.assert_allclose(Axx, [0.5, 0.8])
    np.testing.assert_allclose(Axxxx, [3 / 8, 36 / 50])
    # Independent check: moments of planar isotropic fibers stretched by a in x.
    a = 4.0
    th = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    p = np.stack([a * np.cos(th), np.sin(th)])
    p /= np.linalg.norm(p, axis=0)
    assert np.mean(p[0] ** 2) == pytest.approx(a / (a + 1), abs=1e-13)
    assert np.mean(p[0] ** 4) == pytest.approx(a * (2 * a + 1) / (2 * (a + 1) ** 2), abs=1e-13)


def _planar_elongation(closure, a_values, rate=1.0):
    L = rate * np.diag([1.0, 0.0, -1.0])
    t_eval = np.log(a_values) / rate  # stretch a = exp(rate t)
    return jeffery.integrate(np.diag([0.5, 0.5, 0.0]), L, (0.0, t_eval[-1]), closure=closure, t_eval=t_eval)[1]


def test_planar_elongation_ibof_against_exact():
    a = np.array([1.5, 2.0, 3.0, 4.0])
    A = _planar_elongation("ibof", a, rate=2.5)
    Axx_exact, Axxxx_exact = jeffery.planar_elongation_exact(a)
    err = A[:, 0, 0] - Axx_exact
    err4 = closures.ibof(A)[:, 0, 0, 0, 0] - Axxxx_exact
    print(f"\nIBOF planar elongation at a=4: A_xx={A[-1, 0, 0]:.6f} (exact 0.8, error {err[-1]:+.3e}), "
          f"A_xxxx error {err4[-1]:+.3e}, A_zz={A[-1, 2, 2]:+.3e}")
    assert A[-1, 0, 0] == pytest.approx(0.80099, abs=5e-5)  # model.md §6.1
    assert np.all(np.abs(err) < 2e-3)
    assert np.all(np.abs(err4) < 2e-3)
    np.testing.assert_allclose(np.trace(A, axis1=1, axis2=2), 1.0, atol=1e-9)
    np.testing.assert_allclose(A[:, 0, 1], 0.0, atol=1e-12)


def test_planar_elongation_quadratic_is_far_off():
    # The exact solution does discriminate closures: quadratic/hybrid over-align.
    A = _planar_elongation("quadratic", np.array([4.0]))
    assert A[-1, 0, 0] - 0.8 > 0.1


def test_planar_elongation_against_fiberoripy_jeffery_ode():
    # Independent implementation: integrate fiberoripy's jeffery_ode with its IBOF closure.
    from scipy.integrate import solve_ivp
    L = np.diag([1.0, 0.0, -1.0])
    D, W = jeffery.velocity_gradient_parts(L)

    def rhs(t, y):
        a = y.reshape(3, 3)
        return fo.jeffery_ode(a, fc.IBOF_closure(a), D, W, 1.0).ravel()

    t_end = np.log(4.0)
    ref = solve_ivp(rhs, (0, t_end), np.diag([0.5, 0.5, 0.0]).ravel(), rtol=1e-10, atol=1e-12).y[:, -1]
    ours = _planar_elongation("ibof", np.array([4.0]))[-1]
    np.testing.assert_allclose(ours, ref.reshape(3, 3), rtol=0, atol=1e-8)


def test_integrate_batched_and_time_dependent_L():
    A0 = random_orientation(np.random.default_rng(6), 2)  # 2 random + 4 edge cases
    L = lambda t: np.array([[0, np.cos(t), 0], [0, 0, 0], [0, 0, 0.0]])  # noqa: E731
    t, A = jeffery.integrate(A0, L, (0.0, 1.0), t_eval=[1.0])
    assert A.shape == (1, 6, 3, 3)
    for i in range(6):
        _, Ai = jeffery.integrate(A0[i], L, (0.0, 1.0), t_eval=[1.0])
        np.testing.assert_allclose(A[0, i], Ai[0], atol=1e-8)


# ---------------------------------------------------------------- Folgar-Tucker

def test_folgar_tucker_no_flow_no_change():
    A = random_orientation(np.random.default_rng(7), 10)
    np.testing.assert_array_equal(jeffery.jeffery_rate(A, np.zeros((3, 3)), C_I=0.05), 0.0)
    # a rigid rotation has gamma_dot = 0 as well: the C_I term must vanish
    W = np.array([[0, -1.0, 0], [1.0, 0, 0], [0, 0, 0]])
    np.testing.assert_allclose(jeffery.jeffery_rate(A, W, C_I=0.05), jeffery.jeffery_rate(A, W), atol=1e-15)


@pytest.mark.parametrize("name", ["ibof", "hybrid"])
def test_folgar_tucker_shear_pulls_toward_isotropy(name):
    g = 2.0
    L = np.array([[0, g, 0], [0, 0, 0], [0, 0, 0.0]])
    A0 = np.diag([1.0, 0.0, 0.0])  # aligned with the flow: a fixed point of Jeffery
    t_eval = np.linspace(0, 5.0, 11)
    _, Aj = jeffery.integrate(A0, L, (0, 5.0), closure=name, t_eval=t_eval)
    _, Af = jeffery.integrate(A0, L, (0, 5.0), closure=name, C_I=0.05, t_eval=t_eval)
    np.testing.assert_allclose(np.trace(Af, axis1=1, axis2=2), 1.0, atol=1e-9)
    iso = np.eye(3) / 3
    dist_j = np.linalg.norm(Aj[-1] - iso)
    dist_f = np.linalg.norm(Af[-1] - iso)
    assert dist_f < dist_j - 0.05
    assert Af[-1, 2, 2] > 0.01 and Af[-1, 1, 1] > 0.01  # out-of-plane spread from interaction
    # the initial rate is exactly 2 C_I gamma_dot (I - 3A)
    r0 = jeffery.jeffery_rate(A0, L, closure=name, C_I=0.05) - jeffery.jeffery_rate(A0, L, closure=name)
    np.testing.assert_allclose(r0, 2 * 0.05 * g * (np.eye(3) - 3 * A0), atol=1e-13)


# ---------------------------------------------------------------- projection

def test_project_physical():
    A = random_orientation(np.random.default_rng(8), 20)
    np.testing.assert_allclose(jeffery.project_physical(A), A, atol=1e-14)
    bad = np.array([[0.7, 0.05, 0.0], [0.0, 0.32, 0.01], [0.0, 0.01, -0.02]])
    P = jeffery.project_physical(np.stack([bad, np.zeros((3, 3)), -np.eye(3)]))
    assert P.shape == (3, 3, 3)
    np.testing.assert_allclose(P, np.swapaxes(P, -1, -2), atol=0)
    np.testing.assert_allclose(np.trace(P, axis1=1, axis2=2), 1.0, atol=1e-14)
    assert np.linalg.eigvalsh(P).min() > -1e-15
    np.testing.assert_allclose(P[1], np.eye(3) / 3, atol=1e-15)
    np.testing.assert_allclose(P[2], np.eye(3) / 3, atol=1e-15)
    # clipping only removes the negative eigen-direction of the symmetric part
    lam, Q = np.linalg.eigh(0.5 * (bad + bad.T))
    lam[lam < 0] = 0
    np.testing.assert_allclose(P[0], Q @ np.diag(lam / lam.sum()) @ Q.T, atol=1e-14)


def test_abaqus_deck_of_known_orientations(tmp_path):
    """The deck read back: C3D8R elements, sets by SMC fraction, local axis 1 along the main
    principal direction of each element's A, principal values and fiber fraction per element."""
    from foamsmc.structural.abaqus import read_deck, write_deck
    points = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1, 2)], float)
    idx = {tuple(p): i for i, p in enumerate(points.astype(int))}
    hexes = np.array([[idx[(x, 0, 0)], idx[(x + 1, 0, 0)], idx[(x + 1, 1, 0)], idx[(x, 1, 0)],
                       idx[(x, 0, 1)], idx[(x + 1, 0, 1)], idx[(x + 1, 1, 1)], idx[(x, 1, 1)]]
                      for x in (0, 1)])
    th = np.deg2rad(30)
    e1 = np.array([np.cos(th), np.sin(th), 0])
    A0 = 0.8 * np.outer(e1, e1) + 0.2 * np.outer([-e1[1], e1[0], 0], [-e1[1], e1[0], 0])
    A = np.stack([A0, np.diag([0.5, 0.5, 0.0])])
    write_deck(tmp_path / "d.inp", points, hexes, A, np.array([0.23, 0.0]), np.array([1.0, 0.0]),
               "test")
    deck = read_deck(tmp_path / "d.inp")
    assert len(deck["*NODE"]) == 12 and len(deck["*ELEMENT, TYPE=C3D8R, ELSET=ALL"]) == 2
    assert deck["*ELSET, ELSET=SMC"] == [["1"]] and deck["*ELSET, ELSET=AIR"] == [["2"]]
    axes = deck["*DISTRIBUTION, NAME=FIBER_AXES, LOCATION=ELEMENT, TABLE=FIBER_AXES_TABLE"]
    assert axes[0][0] == "" and [r[0] for r in axes[1:]] == ["1"]          # default, then SMC
    a = np.array(axes[1][1:4], float)
    assert abs(a @ e1) == pytest.approx(1, abs=1e-9)                        # axis 1: the fibers
    state = deck["*DISTRIBUTION, NAME=FIBER_STATE, LOCATION=ELEMENT, TABLE=FIBER_STATE_TABLE"]
    assert np.array(state[1][1:], float) == pytest.approx([0.8, 0.2, 0.0, 0.23], abs=1e-9)
    assert "*ORIENTATION, NAME=FIBERS, DEFINITION=COORDINATES" in deck
    assert "*SOLID SECTION, ELSET=SMC, MATERIAL=SMC, ORIENTATION=FIBERS" in deck
