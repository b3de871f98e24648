"""libsmc's orientation functions (solver/libsmc/fiberOrientation, run through the smcClosure
utility) against foamsmc.orientation: every independent component of the four closures, the
Jeffery/Folgar-Tucker rate and the projection onto physical tensors, on random valid A and
velocity gradients, to 1e-10."""

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from foamsmc.orientation import closures, jeffery
from test_orientation import random_orientation

ROOT = Path(__file__).resolve().parent.parent
COMPONENTS = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)]     # OpenFOAM's symmTensor order

pytestmark = pytest.mark.skipif(not (ROOT / "build" / "bin" / "smcClosure").exists()
                                and not os.environ.get("FOAMSMC_REQUIRE_SMCFOAM"),
                                reason="smcClosure is not built (./Alltest builds it)")


def smc_closure(closure: str, A: np.ndarray, L: np.ndarray, xi=1.0, C_I=0.0):
    """Run smcClosure on A (n, 3, 3) and L (n, 3, 3): A4 (n, 6, 6) as A4:E_(kl) rows,
    the Jeffery rate (n, 6) and projectPhysical(A) (n, 6), symmTensor components."""
    lines = [" ".join(f"{x:.17g}" for x in [*(a[i, j] for i, j in COMPONENTS), *l.ravel()])
             for a, l in zip(A, L)]
    cmd = f"source etc/openfoam.sh && setup_openfoam >/dev/null && smcClosure {closure} {xi} {C_I}"
    out = subprocess.run(["bash", "-c", cmd], cwd=ROOT, input="\n".join(lines) + "\n",
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    v = np.array([[float(x) for x in line.split()] for line in out.stdout.splitlines()])
    assert v.shape == (len(A), 48)
    return v[:, :36].reshape(-1, 6, 6), v[:, 36:42], v[:, 42:]


def sym6(T):
    """symmTensor components of (..., 3, 3)."""
    return np.stack([T[..., i, j] for i, j in COMPONENTS], axis=-1)


@pytest.fixture(scope="module")
def samples():
    rng = np.random.default_rng(7)
    A = random_orientation(rng, 60)
    L = rng.normal(size=(len(A), 3, 3))
    return A, L


@pytest.mark.parametrize("closure", ["linear", "quadratic", "hybrid", "ibof"])
def test_closures_agree_with_python(samples, closure):
    A, L = samples
    A4_cpp, rate_cpp, _ = smc_closure(closure, A, L)
    A4 = closures.get(closure)(A)
    # column c = (k, l): A4_ij(kl) symmetrised in kl, as smcClosure prints it
    ref = np.stack([sym6(0.5 * (A4[..., k, l] + A4[..., l, k])) for k, l in COMPONENTS], axis=1)
    err = np.abs(A4_cpp - ref).max()
    rate = sym6(jeffery.jeffery_rate(A, L, closure=closure))
    err_rate = np.abs(rate_cpp - rate).max() / np.abs(rate).max()
    print(f"\n{closure}: A4 {err:.1e}, Jeffery rate {err_rate:.1e}")
    assert err < 1e-10 and err_rate < 1e-10


def test_folgar_tucker_and_shape_factor_agree_with_python(samples):
    A, L = samples
    _, rate_cpp, _ = smc_closure("ibof", A, L, xi=0.9, C_I=0.01)
    rate = sym6(jeffery.jeffery_rate(A, L, xi=0.9, closure="ibof", C_I=0.01))
    assert np.abs(rate_cpp - rate).max() < 1e-10 * np.abs(rate).max()


def test_projection_agrees_with_python(samples):
    """Valid A come back unchanged; A with one or two negative eigenvalues (a planar state
    that drifted, or worse) are projected as foamsmc.orientation.jeffery.project_physical
    does; the result is symmetric PSD with unit trace."""
    A, L = samples
    rng = np.random.default_rng(3)
    one = A + np.einsum("ni,nj->nij", *[rng.normal(size=(len(A), 3))] * 2) * -0.02
    two = np.array([np.diag([1.1, -0.04, -0.06]), np.diag([-0.01, 0.52, 0.49])])
    for B in (A, one, two):
        _, _, P = smc_closure("ibof", B, np.zeros_like(B))
        ref = sym6(jeffery.project_physical(B))
        assert np.abs(P - ref).max() < 1e-10
    assert np.abs(P - sym6(B)).max() > 0.01          # the negative ones were changed
    _, _, P = smc_closure("ibof", np.array([np.diag([0.5, 0.5, 0.0])]), np.zeros((1, 3, 3)))
    assert P[0].tolist() == [0.5, 0.0, 0.0, 0.5, 0.0, 0.0]   # planar isotropic stays exact
