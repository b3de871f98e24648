"""`foamsmc fit thermal` and `foamsmc fit friction`: recovery from synthetic data, bad input."""

import numpy as np
import pytest
import yaml
from scipy import integrate

from foamsmc import units
from foamsmc.characterization import friction as ff
from foamsmc.characterization import thermal as ft
from foamsmc.errors import InputError
from foamsmc.materials.friction import friction_stress

# --------------------------------------------------------------------------- thermal

TIMES = np.arange(0.0, 301.0, 2.0)
SENSORS = ft.PAPER_SENSORS[:8]          # T1..T8 at 0, 1.1, ..., 7.7 mm


def test_thermal_fit_recovers_paper_values_from_noisy_histories():
    """1 % noise: additive Gaussian, sigma = 1 % of T_M - T_0 (1.21 K), on every sample."""
    T = ft.synthesize(TIMES, SENSORS, noise=0.01, seed=1)
    r = ft.fit(TIMES, SENSORS, T)
    assert r.parameters["conductivity"] == pytest.approx(0.163, rel=0.05)
    assert r.parameters["gap_conductance"] == pytest.approx(403.0, rel=0.05)
    assert r.parameters["rms_residual"] == pytest.approx(1.21, rel=0.1)   # the noise, no misfit
    assert "0.163 W/(m K)" in r.report and "403 W/(m^2 K)" in r.report


def test_thermal_fit_is_exact_without_noise_and_uses_the_known_quantities():
    known = {"rho": 1500.0, "cp": 1400.0, "TM": 413.15, "T0": 293.15, "H": 0.012}
    T = ft.synthesize(TIMES, SENSORS, kappa=0.25, k=800.0, noise=0.0, **known)
    r = ft.fit(TIMES, SENSORS, T, **known)
    assert r.parameters["conductivity"] == pytest.approx(0.25, rel=1e-5)
    assert r.parameters["gap_conductance"] == pytest.approx(800.0, rel=1e-5)


def test_thermal_run_writes_a_card_fragment(tmp_path):
    T = ft.synthesize(TIMES, SENSORS, noise=0.005)
    csv = tmp_path / "stack.csv"
    ft.write_csv(csv, TIMES, SENSORS, T, comment="synthetic stack\nT1 on the mold")
    assert csv.read_text().splitlines()[2].startswith("time_s,T_0mm_C,T_1.1mm_C,T_2.2mm_C")
    r = ft.run(csv, tmp_path / "out", TM="145 degC", T0="24 °C", rho="1480 kg/m^3")
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == [
        "thermal_fit.png", "thermal_fit.txt", "thermal_fit.yaml"]
    card = yaml.safe_load((tmp_path / "out" / "thermal_fit.yaml").read_text())["thermal"]
    assert units.parse(card["conductivity"], "conductivity") == pytest.approx(0.163, rel=0.02)
    assert units.parse(card["gap_conductance"], "heat transfer coefficient") == \
        pytest.approx(403, rel=0.02)
    assert units.parse(card["specific_heat"], "specific heat") == 1530
    assert r.parameters["TM"] == pytest.approx(418.15)


def test_thermal_read_sorts_sensors_and_converts_to_si(tmp_path):
    csv = tmp_path / "t.csv"
    csv.write_text("# comment\ntime_s,T_2.2mm_C,T_0mm_C\n0,24,24\n10,30,100\n")
    times, z, T = ft.read(csv)
    np.testing.assert_allclose(z, [0.0, 2.2e-3])
    np.testing.assert_allclose(T[1], [373.15, 303.15])


@pytest.mark.parametrize("text, where", [
    ("T_0mm_C,T_1.1mm_C\n24,24\n", "missing column"),
    ("time_s,T_0mm_C,T_1.1mm_C\n0,24,24\n10,30,x\n", ":3: column 'T_1.1mm_C'"),
    ("time_s,T_0mm_C,T1_C\n0,24,24\n", "key 'T1_C'"),
    ("time_s,T_0mm_C,T_1.1cm_C\n0,24,24\n", "key 'T_1.1cm_C'"),
    ("time_s,T_0mm_C\n0,24\n0,25\n", "key 'time_s'"),
])
def test_thermal_bad_input_names_file_and_place(tmp_path, text, where):
    csv = tmp_path / "bad.csv"
    csv.write_text(text)
    with pytest.raises(InputError) as exc:
        ft.run(csv, tmp_path / "out")
    assert str(csv) in str(exc.value) and where in str(exc.value)
    assert not (tmp_path / "out").exists()


def test_thermal_bad_options(tmp_path):
    with pytest.raises(InputError, match="key 'TM'.*unit is missing"):
        ft.run(tmp_path / "x.csv", tmp_path, TM=145)
    with pytest.raises(InputError, match="key 'kappa'"):
        ft.run(tmp_path / "x.csv", tmp_path, kappa="1 W/(m K)")
    csv = tmp_path / "t.csv"
    csv.write_text("time_s,T_12mm_C\n0,24\n10,25\n")
    with pytest.raises(InputError, match="sensor heights"):
        ft.run(csv, tmp_path)


# --------------------------------------------------------------------------- friction

LAM, M, V0 = 3.0e6, 0.6, 1e-3


def test_synthetic_pressure_integrates_the_friction_law():
    """p(x) of model.md §6.3 equals int_x^X (2/h) |tau(|hdot| x'/h)| dx' (independent check)."""
    times, h, x, p = ff.synthesize(LAM, M, V0, n_times=5)
    rate = -np.gradient(h, times) / h
    X = 0.6 * 4.5e-3 / h
    for i in range(len(times)):
        for j in np.flatnonzero(x < X[i]):
            ref, _ = integrate.quad(
                lambda s: -2 / h[i] * friction_stress(rate[i] * s, LAM, M, V0), x[j], X[i])
            assert p[i, j] == pytest.approx(ref, rel=1e-9)
        assert np.all(p[i, x >= X[i]] == 0)


def test_pair_evaluation_signs_and_values():
    """Two sensors, linear pressure drop: tau < 0 from the force balance, v_s > 0 while closing."""
    times = np.array([0.0, 1.0, 2.0])
    gap = np.array([4.0e-3, 3.9e-3, 3.8e-3])
    x = np.array([0.1, 0.3])
    p = np.array([[50e5, 30e5], [52e5, 30e5], [53e5, 49e5]])   # last: dp = 4 bar < 5 bar
    pr = ff.pairs(times, gap, x, p)
    assert len(pr) == 2
    np.testing.assert_allclose(pr.tau, [4.0e-3 * -20e5 / 0.4, 3.9e-3 * -22e5 / 0.4])
    np.testing.assert_allclose(pr.v_s, [1e-4 / 4.0e-3 * 0.2, 1e-4 / 3.9e-3 * 0.2])
    # opening gap: nothing is used
    assert len(ff.pairs(times, gap[::-1], x, p)) == 0


def test_friction_fit_paper_evaluation_recovers_parameters():
    """The paper's mid-point evaluation alone, noise-free: biased by the pair averaging, < 5 %."""
    r = ff.fit(*ff.synthesize(LAM, M, V0), refine=False)
    assert r.parameters["lambda"] == pytest.approx(LAM, rel=0.05)
    assert r.parameters["m"] == pytest.approx(M, rel=0.05)


def test_friction_fit_refined_is_exact_without_noise():
    r = ff.fit(*ff.synthesize(LAM, M, V0))
    assert r.parameters["lambda"] == pytest.approx(LAM, rel=1e-6)
    assert r.parameters["m"] == pytest.approx(M, rel=1e-6)


@pytest.mark.parametrize("lam, m", [(3.0e6, 0.6), (1.5e6, 0.8)])
def test_friction_fit_recovers_parameters_from_noisy_sensors(lam, m):
    """Sensor noise: additive Gaussian, sigma = 0.5 bar on every covered sensor reading."""
    r = ff.fit(*ff.synthesize(lam, m, V0, noise=0.5e5, seed=3))
    assert r.parameters["lambda"] == pytest.approx(lam, rel=0.05)
    assert r.parameters["m"] == pytest.approx(m, rel=0.05)
    assert r.parameters["pairs"] > 500


def test_friction_run_pools_trials_and_writes_a_card_fragment(tmp_path):
    paths = []
    for i, X0 in enumerate((0.6, 0.5)):
        paths.append(tmp_path / f"trial{i}.csv")
        ff.write_csv(paths[-1], *ff.synthesize(LAM, M, V0, X0=X0, noise=0.2e5, seed=i),
                     comment="synthetic")
    assert paths[0].read_text().splitlines()[1] == (
        "time_s,gap_mm,p_32mm_bar,p_146mm_bar,p_248mm_bar,p_450mm_bar,p_552mm_bar,"
        "p_604mm_bar,p_709mm_bar")
    r = ff.run(paths, tmp_path / "out", dp_min="5 bar")
    card = yaml.safe_load((tmp_path / "out" / "friction_fit.yaml").read_text())["friction"]
    assert units.parse(card["lambda"], "friction coefficient") == pytest.approx(LAM, rel=0.05)
    assert card["m"] == pytest.approx(M, rel=0.05)
    assert card["v0"] == "1 mm/s"
    assert "trial1.csv" in r.report and "3 MN s/m^3" in r.report
    assert (tmp_path / "out" / "friction_fit.png").stat().st_size > 0


@pytest.mark.parametrize("text, where", [
    ("time_s,p_32mm_bar\n0,1\n", "missing column(s) ['gap_mm']"),
    ("time_s,gap_mm,p_32mm_bar\n0,4.5,1\n0.1,4.4,1O\n", ":3: column 'p_32mm_bar'"),
    ("time_s,gap_mm,p_32mm_bar,P2_bar\n0,4.5,1,1\n", "key 'P2_bar'"),
    ("time_s,gap_mm,p_32_bar\n0,4.5,1\n", "key 'p_32_bar'"),
    ("time_s,gap_mm,p_32mm_bar\n0,0,1\n1,4,1\n", "key 'gap_mm'"),
])
def test_friction_bad_input_names_file_and_place(tmp_path, text, where):
    csv = tmp_path / "bad.csv"
    csv.write_text(text)
    with pytest.raises(InputError) as exc:
        ff.run(csv, tmp_path / "out")
    assert str(csv) in str(exc.value) and where in str(exc.value)


def test_friction_too_few_pairs_names_the_file(tmp_path):
    csv = tmp_path / "flat.csv"
    csv.write_text("time_s,gap_mm,p_32mm_bar,p_146mm_bar\n0,4.5,10,9\n1,4.4,10,9\n")
    with pytest.raises(InputError, match="flat.csv.*need pairs"):
        ff.run(csv, tmp_path / "out")
    with pytest.raises(InputError, match="key 'dp_min'"):
        ff.run(csv, tmp_path / "out", dp_min="5")
