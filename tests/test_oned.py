"""The 1D press-rheometer model against the exact solutions of model.md §6, conservation
and convergence."""

import numpy as np
import pytest

from foamsmc.config.case import load_case
from foamsmc.materials import thermal
from foamsmc.oned import output, run
from foamsmc.oned.temperature import ChargeTemperature
from foamsmc.orientation.jeffery import planar_elongation_exact

CASE = "cases/press_rheometer_75.yaml"
# A stiff EOS (1e4 bar at 1 % compaction): the flow is incompressible to ~1e-6.
STIFF = ["material.compaction.table=stiff",
         "material.compaction.tables.stiff.hencky_strain=[0, -0.01]",
         "material.compaction.tables.stiff.pressure=[0, 10000]"]
# Constant viscosity: Newtonian (n = 1 gives eta = D1/2) and isothermal (alpha1 = 0).
NEWTONIAN = ["material.viscosity.n=1", "material.viscosity.alpha1=0"]
OPEN = ["geometry.tool_length=10 m", "press.max_force=1 GN"]   # no filling, no switch


def case(*overrides):
    return load_case(CASE, list(overrides))


def squeeze(*overrides, until="0.5 s", cells=40):
    return run(case(*STIFF, *NEWTONIAN, *OPEN, f"output.max_time={until}",
                    f"numerics.oned.cells={cells}", *overrides), progress=False)


def test_newtonian_frictionless_squeeze_force():
    """model.md §6.2 without fibers: F = 4 eta |hdot| X W / h."""
    r = squeeze("material.viscosity.D1=20 kPa s", "material.friction.lambda=0 Pa s/m",
                "material.fibers.volume_fraction=1e-9")
    eta, W = 10e3, 0.45
    t, F, h, X, hdot = (r.series(k) for k in ("t", "F", "h", "X", "hdot"))
    exact = 4 * eta * np.abs(hdot) * X * W / h
    sel = t > 0.02
    err = np.max(np.abs(F[sel] / exact[sel] - 1))
    print(f"6.2 Newtonian squeeze: largest relative force error {err:.2e}")
    assert err < 0.01
    # incompressible plug flow: the front follows X h = X0 h0
    assert X[-1] * h[-1] == pytest.approx(0.6 * 4.5e-3, rel=1e-4)


def test_squeeze_with_fiber_stress_and_orientation():
    """6.2 with fibers, F = W X |hdot|/h [4 eta + eta2 a(2a+1)/(2(a+1)^2)], and 6.1 for A_xx."""
    r = squeeze("material.viscosity.D1=20 kPa s", "material.friction.lambda=0 Pa s/m",
                until="2.25 s")
    c = r.case
    eta, W = 10e3, c.geometry.tool_width
    eta2 = c.material.fibers.eta2_ratio * eta
    t, F, h, X, hdot = (r.series(k) for k in ("t", "F", "h", "X", "hdot"))
    a = c.geometry.stack_height / h
    exact = W * X * np.abs(hdot) / h * (4 * eta + eta2 * a * (2 * a + 1) / (2 * (a + 1) ** 2))
    sel = t > 0.02
    errF = np.max(np.abs(F[sel] / exact[sel] - 1))
    print(f"6.2 squeeze with fiber stress: largest relative force error {errF:.2e}")
    assert errF < 0.01
    Axx_exact, _ = planar_elongation_exact(a)
    Axx = r.series("A_avg")[:, 0]
    err = np.max(np.abs(Axx - Axx_exact))
    print(f"IBOF A_xx error against the exact planar elongation up to a = {a[-1]:.2f}: {err:.2e}")
    assert a[-1] > 1.9 and err < 2e-3


def test_friction_dominated_plug_flow():
    """model.md §6.3: pressure profile and force of friction-dominated plug flow."""
    r = squeeze("material.viscosity.D1=1 Pa s", "material.fibers.volume_fraction=1e-9",
                until="0.3 s", cells=80)
    fr = r.case.material.friction
    lam, m, v0, W = fr.lambda_, fr.m, fr.v0, r.case.geometry.tool_width
    last = r.records[-1]
    h, X, rate = last.h, last.X, abs(last.hdot) / last.h
    pref = 2 * lam / (h * v0 ** (m - 1)) * rate ** m
    F_exact = pref * W * X ** (m + 2) / (m + 2)
    p_exact = pref * (X ** (m + 1) - last.x ** (m + 1)) / (m + 1)
    inner = last.x < 0.9 * X
    errp = np.max(np.abs(last.mold_pressure[inner] / p_exact[inner] - 1))
    print(f"6.3 friction-dominated: force error {last.F / F_exact - 1:.2e}, "
          f"pressure profile error {errp:.2e}")
    assert last.F == pytest.approx(F_exact, rel=0.01)
    assert errp < 0.01


def test_compaction_at_full_coverage_follows_the_eos():
    """model.md §6.4: at 100 % coverage the mold pressure is the EOS of ln(h/h0)."""
    r = run(load_case("cases/compaction_100.yaml", ["numerics.oned.cells=20"]), progress=False)
    c = r.case
    h0 = c.geometry.stack_height
    worst = 0.0
    for rec in r.records[1:]:
        p_eos = c.material.eos.pressure_of_strain(np.log(rec.h / h0))
        if p_eos > 5e5:  # where the slow closing's viscous part (~0.01 bar) is negligible
            worst = max(worst, abs(np.mean(rec.mold_pressure) / p_eos - 1))
            assert np.mean(rec.mold_pressure) == pytest.approx(p_eos, rel=0.01)
            assert rec.F == pytest.approx(p_eos * c.geometry.tool_length * c.geometry.tool_width,
                                          rel=0.01)
    print(f"6.4 compaction: largest relative deviation from the EOS above 5 bar {worst:.2e}")
    assert r.t_switch is not None and r.records[-1].X == pytest.approx(c.geometry.tool_length)


@pytest.fixture(scope="module")
def pr75():
    return run(case("output.end_after_switch=5 s"), progress=False)


def test_press_rheometer_75_switches_fills_and_reaches_nominal_pressure(pr75):
    r = pr75
    F_max = r.case.press.max_force
    assert r.t_switch is not None and r.t_fill is not None and r.t_fill > r.t_switch
    t, F = r.series("t"), r.series("F")
    after = t > r.t_switch + 0.05
    # exact force control: F = F_max at every control instant (within the period's spread)
    assert np.max(np.abs(F[after] / F_max - 1)) < 0.01
    # after filling every sensor reads the nominal pressure F_max / (L W) = 122 bar
    p_nom = F_max / (r.case.geometry.tool_length * r.case.geometry.tool_width)
    for name, p in output.sensor_pressures(r).items():
        assert p[-1] == pytest.approx(p_nom, rel=0.01), name
    # mass: int rho h dx is invariant on the Lagrangian grid
    assert r.mass_error < 1e-6


def test_press_rheometer_75_with_the_thickness_averaged_viscosity():
    """viscosity_average: viscosity (the mean of eta0(T(z)), ~5 times eta0 of the mean T in the
    cold core): the stiffer charge overshoots F_max within the step that reaches it and, after
    the switch, may push back harder than F_max with the mold standing: the overshooting step
    is the switch (not a millisecond step cut to land on F_max), the press holds
    the gap for a period where no speed gives F_max, and the trial ends at nominal pressure."""
    r = run(case("numerics.oned.viscosity_average=viscosity"), progress=False)
    F_max = r.case.press.max_force
    assert r.t_switch is not None and r.t_fill is not None and r.t_fill > r.t_switch
    t, F = r.series("t"), r.series("F")
    after = t > r.t_switch
    assert np.all(np.abs(F[after] / F_max - 1) < 0.05)        # within the periods' spread
    p_nom = F_max / (r.case.geometry.tool_length * r.case.geometry.tool_width)
    for name, p in output.sensor_pressures(r).items():
        assert p[-1] == pytest.approx(p_nom, rel=0.01), name
    assert r.mass_error < 1e-6
    print(f"\n1D, mean of eta0(T(z)): switch {r.t_switch:.3f} s, full {r.t_fill - r.t_switch:.2f} s "
          f"after it, peak {F.max() / 1e3:.0f} kN")


def test_timeseries_columns(pr75, tmp_path):
    output.write(pr75, tmp_path)
    header = (tmp_path / "timeseries.csv").read_text().splitlines()[0].split(",")
    for col in ["t_s", "t_rel_s", "h_mm", "hdot_mm_per_s", "F_kN", "X_mm", "mode", "T_avg_degC",
                "p_P1_bar", "p_P9_bar", "Axx", "Ayy", "Axy", "F_compaction_kN", "F_fiber_kN",
                "F_friction_kN"]:
        assert col in header
    fr = output.frame(pr75)
    # the two force decompositions add up to the force
    total = fr["F_compaction"] + fr["F_matrix"] + fr["F_fiber"]
    assert np.allclose(total, fr["F"], rtol=1e-9, atol=1e-6)
    # the CSV holds the same numbers
    import csv
    rows = list(csv.DictReader((tmp_path / "timeseries.csv").open()))
    assert float(rows[-1]["F_kN"]) == pytest.approx(fr["F"][-1], abs=1e-4)
    assert rows[0]["t_rel_s"] == "" and float(rows[-1]["t_rel_s"]) > 4.9
    back = output.read_timeseries(tmp_path / "timeseries.csv")         # read back by key
    assert back["F"] == pytest.approx(fr["F"], abs=1e-4) and list(back["mode"]) == list(fr["mode"])
    assert "switch to force control" in output.summary(pr75)
    profiles = (tmp_path / "profiles.csv").read_text().splitlines()[0].split(",")
    assert profiles == ["t_rel_requested_s", "t_rel_s", "x_mm", "rho_kg_per_m3", "v_mm_per_s",
                        "p_mold_bar", "Axx"]


def test_convergence_halving_grid_and_time_step():
    """Halving the grid spacing and the step changes switch, fill time and peak force < 0.5 %."""
    out = []
    for cells, tol in ((80, 0.005), (160, 0.0025)):
        r = run(case("output.end_after_switch=1.2 s", f"numerics.oned.cells={cells}",
                     f"numerics.oned.change_tolerance={tol}",
                     f"numerics.oned.dt_max={0.05 * tol / 0.005} s"), progress=False)
        out.append((r.t_switch, r.t_fill - r.t_switch, r.series("F").max()))
    for name, a, b in zip(("switch", "fill", "peak force"), *out):
        print(f"convergence: {name} {a:.5g} -> {b:.5g} ({100 * (a / b - 1):+.2f} %)")
        assert abs(a / b - 1) < 0.005


def test_inertia_is_negligible():
    fills = []
    for inertia in ("false", "true"):
        r = run(case("output.end_after_switch=1.2 s", "numerics.oned.cells=40",
                     f"numerics.oned.inertia={inertia}"), progress=False)
        fills.append(r.t_fill - r.t_switch)
    assert fills[1] == pytest.approx(fills[0], rel=0.005)


def test_stretched_grid_matches_exact_affine_squeeze():
    """The paper's stretched coordinate is exact for affine velocity (frictionless squeeze)."""
    r = squeeze("material.viscosity.D1=20 kPa s", "material.friction.lambda=0 Pa s/m",
                "material.fibers.volume_fraction=1e-9", "numerics.oned.grid=stretched", cells=20)
    t, F, h, X, hdot = (r.series(k) for k in ("t", "F", "h", "X", "hdot"))
    exact = 4 * 10e3 * np.abs(hdot) * X * 0.45 / h
    assert np.max(np.abs(F[t > 0.02] / exact[t > 0.02] - 1)) < 0.01


def test_dirichlet_temperature_is_the_closed_form():
    c = case("numerics.oned.temperature=dirichlet")
    T = ChargeTemperature(c)
    h0, hdot, dt = c.geometry.stack_height, -1e-3, 1e-3
    h = h0
    for _ in range(1000):
        T.advance(dt, h, h + hdot * dt)
        h += hdot * dt
    m = c.material
    F = thermal.fourier_number_closing(1.0, h0, hdot, m.thermal.conductivity, m.density,
                                       m.thermal.specific_heat)
    assert T.average == pytest.approx(thermal.dirichlet_average_temperature(
        F, c.process.initial_temperature, c.process.mold_temperature), abs=1e-9)


def test_model_fields_match_the_material_functions():
    """The 1D model's inlined shear rate and planar stresses equal the general 3D functions."""
    from foamsmc.materials.viscosity import equivalent_shear_rate
    from foamsmc.oned.model import Model
    from foamsmc.orientation.closures import ibof
    from foamsmc.orientation.stress import stress
    from foamsmc.press import Controller
    c = case("numerics.oned.cells=8")
    m = Model(c, Controller.from_case(c.press), ChargeTemperature(c))
    s = m.initial_state()
    s.A[:] = [0.7, 0.3, 0.0]
    v = np.linspace(0, 0.05, 9)
    dt, eta0 = 1e-3, 5e4
    f = m.fields(s, v, -1e-3, dt, eta0, m.masses(s), m.closure(s.A))
    D = np.zeros((8, 3, 3))
    D[:, 0, 0], D[:, 2, 2] = f.Dxx, f.Dzz
    gdot = equivalent_shear_rate(D)
    assert f.eta == pytest.approx(eta0 / (1 + (gdot / 0.1) ** (1 - c.material.viscosity.n)))
    A = np.zeros((8, 3, 3))
    A[:, 0, 0], A[:, 1, 1] = 0.7, 0.3
    inplane = np.arange(3) < 2      # the 1D model keeps the in-plane moments only
    A4 = ibof(A) * np.einsum("i,j,k,l->ijkl", inplane, inplane, inplane, inplane)
    sig = stress(f.p, f.eta, f.eta2, A, A4, D)
    assert f.sigma_xx == pytest.approx(sig[:, 0, 0], rel=1e-9)
    assert f.mold_pressure == pytest.approx(-sig[:, 2, 2], rel=1e-9)


def test_progress_moves_before_the_switch_and_reports_off_a_terminal(capsys):
    """Off a terminal the 1D model prints status lines of simulated time: during velocity
    control too, against an end estimated from the force's rise (within 1 % of the true end
    over the last 0.2 s before the switch, within a factor 2.2 before), then against
    t_switch + end_after_switch."""
    import re
    r = run(case("output.end_after_switch=1 s"), progress=True)
    lines = [l for l in capsys.readouterr().out.splitlines() if l.startswith("1D model t =")]
    got = [(float(a), float(b), rest) for a, b, rest in
           (re.match(r"1D model t = (\S+) s of (\S+) s  (.*)", l).groups() for l in lines)]
    end = r.t_switch + 1.0
    before = [g for g in got if g[2].startswith("velocity control")]
    after = [g for g in got if g[2].startswith("force control")]
    assert len(before) >= 2 and after
    assert all(end / 2.2 <= total <= 2.2 * end for _, total, _ in before)
    assert all(total == pytest.approx(end, rel=0.01) for t, total, _ in before
               if t > r.t_switch - 0.2)
    assert all(total == pytest.approx(end, rel=1e-3) for _, total, _ in after)
