"""Viscosity and compaction fits: the paper's curves from its data, and recovery of known models."""

import subprocess
import sys

import numpy as np
import pytest
import yaml

from foamsmc.characterization import compaction, viscosity
from foamsmc.config.material import load_material
from foamsmc.errors import InputError
from foamsmc.materials.viscosity import cross_wlf


def test_viscosity_fit_reproduces_papers_curve(data_dir, tmp_path):
    r = viscosity.run(data_dir / "viscosity_paste_measured.csv", tmp_path,
                      paper_curve=data_dir / "viscosity_paste_paper_fit.csv")
    assert r.parameters["max_deviation_from_paper_curve"] < 0.05
    assert r.parameters["n"] == pytest.approx(0.385, abs=0.02)
    assert r.parameters["shear_rate_0"] == 0.1          # fixed, not fitted
    assert "paper" in r.report and "72" in r.report
    # the written fragment is a valid card fragment giving the same model
    frag = yaml.safe_load((tmp_path / "viscosity_fit.yaml").read_text())
    m = load_material(overrides=[f"viscosity.{k}={v}" for k, v in frag["viscosity"].items()])
    assert m.viscosity(5.0, 330.0) == pytest.approx(
        cross_wlf(5.0, 330.0, *(r.parameters[k] for k in
                                ("D1", "shear_rate_0", "n", "T_star", "alpha1", "alpha2"))), rel=1e-4)
    for suffix in ("yaml", "png", "txt"):
        assert (tmp_path / f"viscosity_fit.{suffix}").stat().st_size > 100


def test_viscosity_fit_recovers_a_known_model():
    """Synthetic specimens with 2 % noise from known parameters: n and eta(T, gamma_dot) recovered."""
    rng = np.random.default_rng(1)
    true = dict(D1=50e3, shear_rate_0=0.1, n=0.45, T_star=310.0, alpha1=9.0, alpha2=120.0)
    T = np.repeat([293.15, 313.15, 333.15, 353.15], 3 * 12)
    g = np.tile(np.geomspace(0.5, 50, 12), 12)
    eta = cross_wlf(g, T, **true) * (1 + 0.02 * rng.standard_normal(g.size))
    r = viscosity.fit(T, g, eta)
    assert r.parameters["n"] == pytest.approx(true["n"], rel=0.02)
    fitted = cross_wlf(g, T, *(r.parameters[k] for k in
                               ("D1", "shear_rate_0", "n", "T_star", "alpha1", "alpha2")))
    assert np.max(np.abs(fitted / cross_wlf(g, T, **true) - 1)) < 0.02


def test_viscosity_bad_csv(tmp_path):
    p = tmp_path / "v.csv"
    p.write_text("temperature_C,specimen,shear_rate_1_per_s\n20,1,5\n")
    with pytest.raises(InputError, match=r"v.csv.*missing column.*viscosity_kPa_s"):
        viscosity.read(p)
    p.write_text("temperature_C,specimen,shear_rate_1_per_s,viscosity_kPa_s\n20,1,5,3\n20,1,5\n")
    with pytest.raises(InputError, match=r"v.csv:3.*expected 4 values"):
        viscosity.read(p)


def test_compaction_fit_reproduces_papers_interpolation(data_dir, tmp_path):
    r = compaction.run(data_dir / "compaction_trials.csv", tmp_path,
                       reference=data_dir / "compaction_interpolation_figure.csv")
    assert r.parameters["max_strain_difference"] < 0.005
    frag = yaml.safe_load((tmp_path / "compaction_fit.yaml").read_text())["compaction"]
    t = frag["tables"]["fitted"]
    m = load_material(overrides=[f"compaction.tables.fitted.{k}={v!r}" if isinstance(v, str)
                                 else f"compaction.tables.fitted.{k}={v}" for k, v in t.items()]
                      + ["compaction.table=fitted"])
    assert m.eos.pressure_of_strain(t["hencky_strain"][-1]) == pytest.approx(120e5, rel=1e-4)


def test_compaction_fit_recovers_a_known_curve():
    """Trials scattered symmetrically about a known curve average back to it."""
    E_true = lambda p: -0.25 * (1 - np.exp(-p / 30e5))  # noqa: E731
    P = np.linspace(0.25e5, 125e5, 30)
    trials = {i: (E_true(P) * (1 + s), P) for i, s in enumerate((-0.05, 0.0, 0.05), 1)}
    r = compaction.fit(trials)
    levels = r.parameters["pressure"]
    inside = levels <= 125e5
    # linear interpolation of a smooth curve on 30 points: error well below 5e-3
    assert np.max(np.abs(r.parameters["hencky_strain"][inside] - E_true(levels[inside]))) < 2e-3


def test_compaction_nonmonotonic_trial(tmp_path):
    p = tmp_path / "c.csv"
    p.write_text("trial,hencky_strain,pressure_bar\n1,-0.1,10\n1,-0.05,20\n")
    with pytest.raises(InputError, match="c.csv.*trial 1.*not monotonic"):
        compaction.read(p)


def test_cli_fit_viscosity_prints_and_writes(data_dir, tmp_path):
    out = subprocess.run([sys.executable, "-m", "foamsmc.cli", "fit", "viscosity",
                          str(data_dir / "viscosity_paste_measured.csv"), "-o", str(tmp_path)],
                         capture_output=True, text=True, check=True).stdout
    assert "D1" in out and "paper" in out and "T_star" in out
    assert (tmp_path / "viscosity_fit.yaml").is_file()


def test_cli_bad_input_exits_2_and_writes_nothing(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("temperature_C,specimen,shear_rate_1_per_s,viscosity_kPa_s\n20,1,five,3\n")
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "foamsmc.cli", "fit", "viscosity", str(bad),
                        "-o", str(out)], capture_output=True, text=True)
    assert r.returncode == 2
    assert "bad.csv:2" in r.stderr and "shear_rate_1_per_s" in r.stderr
    assert not out.exists()
