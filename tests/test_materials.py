"""Viscosity, compaction EOS and friction models against the paper's numbers and identities."""

import numpy as np
import pytest

from foamsmc.materials import compaction, friction, viscosity


def test_cross_wlf_reproduces_the_papers_curve(card, data_dir):
    """model.md §1.1: the paper's parameters give its plotted fit within 0.8 %."""
    from foamsmc.tables import read_csv
    c = read_csv(data_dir / "viscosity_paste_paper_fit.csv")
    eta = card.viscosity(c["shear_rate_1_per_s"], c["temperature_C"] + 273.15)
    err = np.abs(eta / (c["viscosity_kPa_s"] * 1e3) - 1)
    assert err.max() < 0.008


def test_cross_wlf_limits(card):
    v = card.viscosity
    # at T = T* eta0 = D1; at gamma_dot = gamma_dot_0 the viscosity is half of eta0
    assert viscosity.zero_shear_viscosity(v.T_star, v.D1, v.T_star, v.alpha1, v.alpha2) == v.D1
    assert v(v.shear_rate_0, v.T_star) == pytest.approx(v.D1 / 2)
    # power-law slope n - 1 at high rates; hotter is thinner
    g = np.array([1e3, 1e4])
    slope = np.diff(np.log(v(g, 350.0))) / np.diff(np.log(g))
    assert slope[0] == pytest.approx(v.n - 1, abs=2e-3)
    assert v(1.0, 418.15) < v(1.0, 297.15)


def test_equivalent_shear_rate():
    g = 3.7
    L = np.zeros((3, 3)); L[0, 1] = g           # simple shear v_x = g y
    D = 0.5 * (L + L.T)
    assert viscosity.equivalent_shear_rate(D) == pytest.approx(g)
    # planar elongation D = diag(e, 0, -e): sqrt(2 D:D) = 2 e
    assert viscosity.equivalent_shear_rate(np.diag([1.5, 0, -1.5])) == pytest.approx(3.0)
    # pure compaction does not shear
    assert viscosity.equivalent_shear_rate(np.eye(3) * 2.0) == pytest.approx(0.0, abs=1e-14)
    batch = np.stack([D, np.diag([1.5, 0, -1.5])])
    assert viscosity.equivalent_shear_rate(batch) == pytest.approx([g, 3.0])


def test_eta2_shaqfeh_fredrickson():
    f, r = 0.23, 127.9
    L = np.log(1 / f)
    assert viscosity.eta2_ratio(f, r) == pytest.approx(4 * f * r**2 / (3 * (L + np.log(L) + 0.1585)))
    assert viscosity.eta2(10.0, f, r) == pytest.approx(10 * viscosity.eta2_ratio(f, r))
    assert viscosity.eta2_ratio(f, r) == pytest.approx(2490, rel=2e-3)


class TestCompaction:
    E = np.array([0.0, -0.1, -0.15, -0.2])
    p = np.array([0.0, 10e5, 40e5, 120e5])

    @pytest.mark.parametrize("kind", ["pchip", "linear"])
    def test_interpolates_table_points_and_is_monotone(self, kind):
        eos = compaction.CompactionEOS(self.E, self.p, kind)
        assert eos.pressure_of_strain(self.E) == pytest.approx(self.p)
        Es = np.linspace(0, -0.3, 400)
        assert np.all(np.diff(eos.pressure_of_strain(Es)) >= 0)
        assert np.all(eos.dpressure_dstrain(Es) <= 0)

    def test_linear_between_points(self):
        eos = compaction.CompactionEOS(self.E, self.p, "linear")
        assert eos.pressure_of_strain(-0.125) == pytest.approx(25e5)

    @pytest.mark.parametrize("kind", ["pchip", "linear"])
    def test_extrapolation_with_last_slope(self, kind):
        eos = compaction.CompactionEOS(self.E, self.p, kind)
        s = -eos.dpressure_dstrain(-0.2 + 1e-9)
        assert eos.pressure_of_strain(-0.25) == pytest.approx(120e5 + s * 0.05, rel=1e-6)
        if kind == "linear":
            assert s == pytest.approx(80e5 / 0.05)

    def test_no_tension_or_regularising_slope(self):
        assert compaction.CompactionEOS(self.E, self.p).pressure_of_strain(0.05) == 0.0
        eos = compaction.CompactionEOS(self.E, self.p, tension_modulus=1e5)
        assert eos.pressure_of_strain(0.05) == pytest.approx(-5e3)

    def test_density_form_and_inverse(self, card):
        eos, rho0 = card.eos, card.density
        rho = rho0 / np.exp(-0.2)                       # E = ln(rho0/rho) = -0.2
        assert eos.pressure(rho, rho0) == pytest.approx(eos.pressure_of_strain(-0.2))
        p = np.array([1e5, 30e5, 122e5, 200e5])
        assert eos.pressure_of_strain(eos.strain_of_pressure(p)) == pytest.approx(p, rel=1e-8)
        # dp/drho by finite differences
        h = 1e-4
        fd = (eos.pressure(rho * (1 + h), rho0) - eos.pressure(rho * (1 - h), rho0)) / (2 * h * rho)
        assert eos.dpressure_ddensity(rho, rho0) == pytest.approx(fd, rel=1e-4)

    @pytest.mark.parametrize("E, p, expect", [
        ([0, -0.1, -0.05], [0, 1, 2], "Hencky strain must decrease"),
        ([0, -0.1, -0.2], [0, 2, 1], "pressure must increase"),
        ([0.1, -0.1], [0, 1], "> 0"),
        ([0], [0], "at least two rows"),
    ])
    def test_rejects_bad_tables(self, E, p, expect):
        with pytest.raises(ValueError, match=expect):
            compaction.CompactionEOS(E, p)


class TestFriction:
    lam, m, v0 = 3e6, 0.6, 1e-3

    def test_power_law_and_sign(self):
        v = np.array([1e-4, 1e-3, 1e-2, -1e-2])
        tau = friction.friction_stress(v, self.lam, self.m, self.v0)
        assert tau == pytest.approx(-self.lam * (np.abs(v) / self.v0) ** (self.m - 1) * v)
        assert np.all(tau * v < 0)             # opposes the slip
        assert tau[1] == pytest.approx(-3e3)   # at v0: lambda v0 = 3 kPa

    def test_regularisation_is_linear_below_floor_and_continuous(self):
        vf = friction.FLOOR_RELATIVE * self.v0
        lam_f = self.lam * friction.FLOOR_RELATIVE ** (self.m - 1)
        v = np.array([0.0, 0.1 * vf, 0.5 * vf])
        assert friction.friction_stress(v, self.lam, self.m, self.v0) == pytest.approx(-lam_f * v)
        a = friction.friction_stress(vf * (1 - 1e-9), self.lam, self.m, self.v0)
        b = friction.friction_stress(vf * (1 + 1e-9), self.lam, self.m, self.v0)
        assert a == pytest.approx(b, rel=1e-6)

    def test_vector_form_is_parallel_to_slip(self):
        v = np.array([[3e-3, 4e-3, 0.0]])
        t = friction.friction_stress_vector(v, self.lam, self.m, self.v0)
        assert np.cross(t, v) == pytest.approx(np.zeros((1, 3)), abs=1e-12)
        assert np.linalg.norm(t) == pytest.approx(self.lam * 5.0 ** self.m * self.v0)

    @pytest.mark.parametrize("a", [1e2, 1e5, 1e8])
    def test_wall_slip_newton_balances_the_face(self, a):
        """model.md §1.3: lambda_eff(u_s) u_s = (eta/delta)(u_c - u_s), one root in [0, u_c]."""
        uc = np.array([1e-5, 1e-3, 5e-2])
        us = friction.wall_slip_speed(uc, a, self.lam, self.m, self.v0)
        lhs = friction.effective_coefficient(us, self.lam, self.m, self.v0) * us
        assert lhs == pytest.approx(a * (uc - us), rel=1e-9)
        assert np.all((us >= 0) & (us <= uc))
