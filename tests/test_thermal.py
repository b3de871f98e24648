"""Transverse heat conduction: closed forms, eigen-series and the finite-volume solver."""

import math

import numpy as np
import pytest
from scipy import integrate

from foamsmc.materials import thermal as th

KAPPA, K, RHO, CP = 0.163, 403.0, 1480.0, 1530.0
T0, TM = 297.15, 418.15
H = 0.011


def series(z, t, H=H, k=K):
    return th.robin_slab_series(z, t, H, KAPPA, k, RHO, CP, T0, TM)


# --------------------------------------------------------------------------- eigen-series

def test_eigenvalues_solve_the_characteristic_equation_in_their_branches():
    for bi in (0.01, 1.0, K * H / KAPPA, 1e4):
        beta = th.robin_eigenvalues(bi, 50)
        n = np.arange(1, 51)
        assert np.all(beta > (n - 1) * np.pi) and np.all(beta < (n - 0.5) * np.pi)
        np.testing.assert_allclose(beta * np.tan(beta), bi, rtol=1e-8)


def test_series_limits():
    z = np.linspace(0.1, 1.0, 10) * H
    # at t = 0 the series converges slowly (C_n ~ 1/n, alternating): 200 terms give 0.01 K
    np.testing.assert_allclose(series(z, 0.0), T0, atol=0.02)
    np.testing.assert_allclose(series(z, 1e6), TM, atol=1e-9)
    # heating is monotone in time and in the distance from the mold
    T = series(z[None, :], np.array([10.0, 100.0, 600.0])[:, None])
    assert np.all(np.diff(T, axis=0) > 0) and np.all(np.diff(T, axis=1) < 1e-9)


def test_series_balances_heat_through_the_gap():
    """rho c_p H (mean T(t) - T0) = int_0^t k (T_M - T(0, t')) dt' (sign of the Robin condition)."""
    t_end = 300.0
    z = np.linspace(0.0, H, 2001)
    stored = RHO * CP * integrate.trapezoid(series(z, t_end) - T0, z)
    t = t_end * np.linspace(0.0, 1.0, 20001) ** 2   # T(0, t) - T0 ~ sqrt(t): cluster early samples
    inflow = integrate.trapezoid(K * (TM - series(0.0, t)), t)
    assert stored == pytest.approx(inflow, rel=1e-5)


# --------------------------------------------------------------------------- Dirichlet average

def test_dirichlet_average_limits():
    assert th.dirichlet_average_temperature(0.0, T0, TM) == pytest.approx(T0, abs=1e-6)
    assert th.dirichlet_average_temperature(50.0, T0, TM) == pytest.approx(TM, abs=1e-9)
    fo = np.geomspace(1e-6, 1.0, 50)
    assert np.all(np.diff(th.dirichlet_average_temperature(fo, T0, TM)) > 0)
    # the tail correction makes few terms accurate at small Fo too
    np.testing.assert_allclose(th.dirichlet_average_temperature(fo, T0, TM, nterms=20),
                               th.dirichlet_average_temperature(fo, T0, TM, nterms=2000),
                               atol=1e-3)


def test_dirichlet_average_short_time_asymptote():
    """Two walls at T_M: mean T - T0 ~ (T_M - T0) 4 sqrt(Fo/pi) for Fo -> 0 (independent check)."""
    fo = 1e-5
    rise = th.dirichlet_average_temperature(fo, T0, TM) - T0
    assert rise == pytest.approx((TM - T0) * 4 * math.sqrt(fo / math.pi), rel=1e-6)


def test_fourier_number_of_a_closing_gap():
    h0, hdot = 10e-3, -1e-3
    t = np.linspace(0.0, 6.0, 6001)
    np.testing.assert_allclose(th.fourier_number(t, h0 + hdot * t, KAPPA, RHO, CP),
                               th.fourier_number_closing(t, h0, hdot, KAPPA, RHO, CP), rtol=1e-6)


# --------------------------------------------------------------------------- finite volumes

def fv_robin(n, times, dt_max=0.25, **kw):
    s = th.SlabConduction(n, KAPPA, RHO, CP, bottom=th.Contact(K, TM), **kw)
    return s, s.solve(T0, times, H, dt_max=dt_max)


def test_fv_matches_robin_series():
    times = np.array([0.0, 10.0, 30.0, 60.0, 120.0, 300.0, 600.0])
    s, T = fv_robin(50, times)
    exact = series(s.cell_centres(H)[None, :], times[:, None])
    err = np.abs(T - exact).max(axis=1)
    assert err[2:].max() < 0.1          # from 30 s on, 50 cells on 11 mm
    assert err[1] < 0.3                 # the steep early boundary layer (0.23 K at 10 s)


def test_fv_converges_at_second_order():
    times = np.array([0.0, 10.0])
    errs = []
    for n in (25, 50, 100):
        s, T = fv_robin(n, times, dt_max=0.02)
        errs.append(np.abs(T[-1] - series(s.cell_centres(H), 10.0)).max())
    rates = np.log2(np.array(errs[:-1]) / errs[1:])
    assert np.all(rates > 1.8), errs


def test_fv_symmetric_slab_equals_half_slab_with_adiabatic_top():
    """Robin on both sides of a 2H slab = Robin + adiabatic on H (checks the top contact)."""
    s = th.SlabConduction(100, KAPPA, RHO, CP, bottom=th.Contact(K, TM), top=th.Contact(K, TM))
    T = s.solve(T0, [0.0, 200.0], 2 * H, dt_max=0.25)[-1]
    z = s.cell_centres(2 * H)
    np.testing.assert_allclose(T, T[::-1], atol=1e-9)
    np.testing.assert_allclose(T[:50], series(z[:50], 200.0), atol=0.02)


def test_fv_dirichlet_limit_matches_closed_form_average():
    """Huge gap conductance on both sides: the FV mean approaches the paper's T-bar."""
    h = 4.5e-3
    s = th.SlabConduction(200, KAPPA, RHO, CP, bottom=th.Contact(1e9, TM),
                          top=th.Contact(math.inf, TM))
    times = np.linspace(0.0, 60.0, 61)
    mean = s.average(s.solve(T0, times, h, dt_max=0.02))
    exact = th.dirichlet_average_temperature_constant_gap(times, h, KAPPA, RHO, CP, T0, TM)
    assert np.abs(mean - exact).max() < 0.02


def test_fv_closing_gap_matches_fourier_integral():
    """Moving mold: the material-coordinate FV reproduces T-bar(kappa t/(rho c_p h0 h))."""
    h0, hdot = 10e-3, -1e-3
    times = np.linspace(0.0, 5.5, 56)
    exact = th.dirichlet_average_temperature(
        th.fourier_number_closing(times, h0, hdot, KAPPA, RHO, CP), T0, TM)
    errs = []
    for n in (100, 200):
        s = th.SlabConduction(n, KAPPA, RHO, CP, bottom=th.Contact(math.inf, TM),
                              top=th.Contact(math.inf, TM))
        mean = s.average(s.solve(T0, times, lambda t: h0 + hdot * t, dt_max=0.01))
        errs.append(np.abs(mean - exact)[5:].max())
    assert errs[1] < 0.05 and errs[0] / errs[1] > 3.5, errs


def test_fv_adiabatic_conserves_heat_and_stays_bounded():
    s = th.SlabConduction(40, KAPPA, RHO, CP)                 # both sides adiabatic
    T_init = np.where(np.arange(40) < 20, TM, T0)
    T = s.solve(T_init, [0.0, 50.0, 5000.0], H, dt_max=50.0)  # large steps: stable
    np.testing.assert_allclose(s.average(T), s.average(T_init), rtol=1e-12)
    np.testing.assert_allclose(T[-1], 0.5 * (T0 + TM), atol=1e-3)


@pytest.mark.parametrize("theta", [0.5, 1.0])
def test_fv_sudden_contact_with_large_steps_does_not_overshoot(theta):
    s, T = fv_robin(50, np.linspace(0.0, 600.0, 13), dt_max=50.0, theta=theta)
    assert T.min() >= T0 - 1e-9 and T.max() <= TM + 1e-9


def test_fv_step_rejects_wrong_profile_shape():
    s = th.SlabConduction(10, KAPPA, RHO, CP)
    with pytest.raises(ValueError, match="10 cell temperatures"):
        s.step(np.full(9, T0), 1.0, H)


def test_preheated_profile_is_the_robin_slab_series():
    """The pre-heating shared by the 1D model and smcFoam's 0/T (materials.thermal) against the
    exact series of a slab heated through the gap conductance with an adiabatic top."""
    import numpy as np

    from foamsmc.materials.thermal import preheated_profile, robin_slab_series
    h0, kappa, rho, cp, k = 4.5e-3, 0.163, 1480.0, 1530.0, 403.0
    T = preheated_profile(90, h0, kappa, rho, cp, k, 297.15, 418.15, 10.0)
    z = (np.arange(90) + 0.5) * h0 / 90
    exact = robin_slab_series(z, 10.0, h0, kappa, k, rho, cp, 297.15, 418.15)
    assert np.abs(T - exact).max() < 0.05
    assert np.array_equal(preheated_profile(8, h0, kappa, rho, cp, k, 297.15, 418.15, 0.0),
                          np.full(8, 297.15))
