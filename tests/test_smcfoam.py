"""smcFoam on a tiny 2D strip (tests/cases/tiny_strip.yaml, 40 x 6 cells, 50 ms of closing at
1 mm/s): the exact squeeze flows of model.md §6.2 and 6.3, the case pipeline as a user runs
it (build-case, DIR/Allrun, post) against the 1D model of the same case, and serial against
2 ranks, restarts, the fiber orientation (6.1) and the squeeze with the fiber stress. The paste
is made Newtonian and isothermal (n = 1 gives eta = D1/2; alpha1 = 0) and, for the 1D model,
incompressible (smcFoam has no compaction yet) and without fiber stress (NO_FIBERS)."""

import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from foamsmc.cli import main
from foamsmc.config.case import load_case
from foamsmc.foam import build_case, dictionary, run_case
from foamsmc.foam.post import read_press_dat
from foamsmc.tables import read_csv

ROOT = Path(__file__).resolve().parent.parent
CASE = ROOT / "tests" / "cases" / "tiny_strip.yaml"
NEWTONIAN = ["material.viscosity.n=1", "material.viscosity.alpha1=0"]
# Fibers without stress (eta2/eta ~ 1e-6; their orientation still evolves).
NO_FIBERS = ["material.fibers.volume_fraction=1e-9"]
# A stiff EOS (1e4 bar at 1 % compaction): the SMC as good as incompressible, for the
# incompressible exact solutions; and what the 1D model needs to solve the same problem.
STIFF = ["material.compaction.table=stiff",
         "material.compaction.tables.stiff.hencky_strain=[0, -0.01]",
         "material.compaction.tables.stiff.pressure=[0, 10000]"]
ONED_ALIKE = [*STIFF, *NO_FIBERS]
FRICTIONLESS = ["material.friction.lambda=0 Pa s/m"]

needs_smcfoam = pytest.mark.skipif(
    shutil.which("blockMesh") is None and not Path("/usr/bin/blockMesh").exists(),
    reason="OpenFOAM is not installed (./Alltest installs it and builds smcFoam)")
pytestmark = needs_smcfoam


# The incompressible SMC of the exact solutions 6.2 and 6.3 (smcFoam without compaction).
INCOMPRESSIBLE = ["numerics.foam.compaction=false"]


def tiny(*overrides, compressible: bool = False):
    """The tiny strip, Newtonian; smcFoam's SMC incompressible unless compressible."""
    return load_case(CASE, [*NEWTONIAN, *([] if compressible else INCOMPRESSIBLE), *overrides])


def eta(case) -> float:
    """The Newtonian viscosity of the n = 1, alpha1 = 0 card: D1/2 (Pa s)."""
    return case.material.viscosity.D1 / 2


@pytest.fixture(scope="module")
def friction_run(tmp_path_factory):
    """The pipeline as a user runs it: build-case, DIR/Allrun, post (with the 1D model)."""
    d = tmp_path_factory.mktemp("smcfoam") / "friction"
    overrides = [*NEWTONIAN, *ONED_ALIKE]
    assert main(["build-case", str(CASE), "-o", str(d),
                 *[a for o in overrides for a in ("--set", o)]]) == 0
    proc = subprocess.run([str(d / "Allrun")], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr + (d / "log.smcFoam").read_text()[-3000:]
    assert main(["post", str(d)]) == 0
    return d


@pytest.fixture(scope="module")
def frictionless_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("smcfoam") / "frictionless"
    build_case(tiny(*FRICTIONLESS, *NO_FIBERS), d)
    run_case(d, progress=False)
    return d


def press(d: Path) -> dict[str, np.ndarray]:
    return read_press_dat(d / "postProcessing" / "press.dat")


def rows(path: Path) -> dict[str, np.ndarray]:
    """A timeseries.csv by column key (t_rel is empty before the switch)."""
    from foamsmc.oned.output import read_timeseries
    return read_timeseries(path)


def friction_exact(case, h, hdot, x):
    """model.md §6.3 plus the uniform viscous part 4 eta |hdot|/h of plug flow: mold
    pressure at x (Pa) and force on the tool (N) at gap h, front X = X0 h0/h."""
    g, fr = case.geometry, case.material.friction
    lam, m, v0 = fr.lambda_, fr.m, fr.v0
    X = g.stack_length * g.stack_height / h
    rate = abs(hdot) / h
    pref = 2 * lam / (h * v0 ** (m - 1)) * rate ** m
    viscous = 4 * eta(case) * rate
    p = pref * (X ** (m + 1) - np.asarray(x) ** (m + 1)) / (m + 1) + viscous
    F = g.tool_width * (pref * X ** (m + 2) / (m + 2) + viscous * X)
    return p, F


def test_newtonian_frictionless_squeeze(frictionless_run):
    """model.md §6.2: F = 4 eta |hdot| X W / h with X = X0 h0/h, and the mold pressure
    4 eta |hdot|/h everywhere under the stack; the SMC mass stays in the domain."""
    case = load_case(frictionless_run / "case.yaml")
    g = case.geometry
    p = press(frictionless_run)
    h, hdot, F = p["h"], p["hdot"], p["F"]
    X = g.stack_length * g.stack_height / h
    exact = 4 * eta(case) * np.abs(hdot) * X * g.tool_width / h
    errF = np.abs(F / exact - 1)
    sensors = np.array([p[f"p_{n}"] for n in g.sensors])      # all under the stack
    errp = np.abs(sensors / (4 * eta(case) * np.abs(hdot) / h) - 1)
    print(f"\n6.2 smcFoam: force error {errF.max():.2e}, sensor error {errp.max():.2e} "
          f"over {len(h)} steps to h = {h[-1] * 1e3:.4f} mm")
    assert len(h) > 20 and h[-1] < g.stack_height - 0.04e-3
    assert errF.max() < 0.03
    assert errp.max() < 0.03
    assert np.abs(p["smcMass"] / p["smcMass"][0] - 1).max() < 1e-6
    assert np.all(p["mode"] == "velocity") and hdot == pytest.approx(-1e-3)


def test_friction_dominated_pressure_profile(friction_run):
    """model.md §6.3 (lambda = 3 MN s/m^3, m = 0.6: the viscous part is 0.3 %): the
    sensor pressures along the stack within 5 % of the exact profile's peak, the force
    within 3 %."""
    case = load_case(friction_run / "case.yaml")
    p = press(friction_run)
    x = np.array([s.x for s in case.geometry.sensors.values()])
    worst_p = worst_F = 0.0
    for i in range(5, len(p["t"])):                  # after the start-up steps
        pe, Fe = friction_exact(case, p["h"][i], p["hdot"][i], x)
        sim = np.array([p[f"p_{n}"][i] for n in case.geometry.sensors])
        worst_p = max(worst_p, np.abs(sim - pe).max() / pe[0])
        worst_F = max(worst_F, abs(p["F"][i] / Fe - 1))
    print(f"\n6.3 smcFoam: profile error {worst_p:.2e} of p(0), force error {worst_F:.2e}")
    assert worst_p < 0.05
    assert worst_F < 0.03


def test_pipeline_results_match_the_oned_model(friction_run):
    """post's timeseries.csv (engineers' units) against press.dat and the 1D model of the
    same case that post ran into results/oned: force and sensors within 3 %."""
    p = press(friction_run)
    ts = rows(friction_run / "results" / "timeseries.csv")
    assert ts["F"] == pytest.approx(p["F"] / 1e3, rel=1e-5)                 # kN
    assert ts["p_P1"] == pytest.approx(p["p_P1"] / 1e5, rel=1e-5)           # bar
    oned = rows(friction_run / "results" / "oned" / "timeseries.csv")
    sel = ts["t"] > 0.005
    worst = {}
    for k in ["F", "p_P1", "p_P2", "p_P3", "p_P4"]:
        ref = np.interp(ts["t"][sel], oned["t"], oned[k])
        worst[k] = np.abs(ts[k][sel] / ref - 1).max()
    print("\nsmcFoam against the 1D model: " + ", ".join(f"{k} {v:.2e}" for k, v in worst.items()))
    assert max(worst.values()) < 0.03
    for f in ("results.png", "results_vs_oned.png", "summary.txt", "orientation.png"):
        assert (friction_run / "results" / f).is_file()
    # ParaView: the write times with the fields
    assert {"U", "p", "T", "alpha.smc"} <= {f.name for f in (friction_run / "0.05").iterdir()}


def test_parallel_run_matches_serial(friction_run, tmp_path):
    """2 ranks (decomposePar, mpirun, reconstructPar) against the serial run of the pipeline
    test: force and sensor histories within 0.5 %."""
    d = tmp_path / "parallel"
    build_case(load_case(friction_run / "case.yaml", ["numerics.foam.processors=2"]), d)
    assert main(["run", str(d), "--np", "2", "-q"]) == 0
    a, b = press(friction_run), press(d)
    assert len(a["t"]) == len(b["t"]) and a["t"] == pytest.approx(b["t"], rel=1e-9)
    errF = np.abs(b["F"] / a["F"] - 1).max()
    errp = max(np.abs(b[k] / a[k] - 1).max() for k in a if k.startswith("p_"))
    print(f"\n2 ranks against serial: force {errF:.2e}, sensors {errp:.2e}")
    assert errF < 0.005 and errp < 0.005
    assert (d / "processor1").is_dir() and (d / "0.05" / "U").is_file()   # reconstructed
    # the utilities load libsmc (controlDict libs): the vent is reconstructed as itself, not as
    # a generic patch field (whose refValue, mapped from the rank without vent faces, came back
    # as an unreadable List<scalar> of garbage)
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile
    U = ParsedParameterFile(str(d / "0.05" / "U"))["boundaryField"]
    assert U["vent"]["type"] == "vent" and str(U["vent"]["refValue"]) == "uniform (0 0 0)"


def test_resume_after_the_switch_continues_the_run(tmp_path):
    """A run stopped after the switch to force control (at 35 ms, between write times) and
    resumed from its last time gives the press history of the uninterrupted run: the
    controller's state (mode, speed, measured sensitivity) and the vent's SMC tally come back
    from <time>/uniform/pressState, and press.dat keeps the lines from before the restart. The
    resume runs on 2 ranks (decomposePar carries the state to the processors)."""
    overrides = [*NO_FIBERS, "press.max_force=44.9 kN", "numerics.foam.write_interval=10 ms",
                 "output.max_time=60 ms"]
    whole, part = tmp_path / "whole", tmp_path / "part"
    build_case(tiny(*overrides), whole)
    build_case(tiny(*overrides[:-1], "output.max_time=35 ms"), part)
    run_case(whole, progress=False)
    run_case(part, progress=False)
    # the step that ends a run is written whatever the write interval (10 ms here)
    assert (part / "0.035" / "U").is_file()
    a = press(whole)
    t_switch = a["t"][np.argmax(a["mode"] == "force")]
    assert 0 < t_switch < 0.035, "the switch must come before the stop at 35 ms"
    cd = part / "system" / "controlDict"
    cd.write_text(cd.read_text().replace("endTime         0.035;", "endTime         0.06;"))
    assert "0.06" in cd.read_text()
    run_case(part, np=2, resume=True, progress=False)
    b = press(part)
    assert b["t"][0] == a["t"][0] and b["t"][-1] == pytest.approx(0.06)   # nothing lost
    late = a["t"] > 0.035
    assert (b["mode"][b["t"] > 0.035] == "force").all()
    Fb = np.interp(a["t"][late], b["t"], b["F"])
    errF = np.abs(Fb / a["F"][late] - 1).max()
    hb = np.interp(a["t"][late], b["t"], b["h"])
    errh = np.abs(hb - a["h"][late]).max()
    print(f"\nresumed at 35 ms against the whole run: force {errF:.2e}, gap {errh * 1e9:.1f} nm")
    # the outer iterations stop within force_tolerance (1e-3): a restart from the written
    # fields may stop them an iteration apart
    assert errF < 3e-3 and errh < 1e-7


def case_dt(d: Path) -> float:
    """The case's largest time step (controlDict maxDeltaT)."""
    return dictionary.number(d / "system/controlDict", "maxDeltaT")


@pytest.mark.parametrize("write_format", ["ascii", "binary"])
def test_a_run_resumed_from_a_write_time_is_the_same_run(tmp_path, write_format):
    """A force-controlled run resumed from one of its write times (after the switch) on the
    same rank count continues it to 1e-7 in force, sensor pressures and gap at every step,
    whatever the fields' format: every piece of state comes back from the time folder
    (fields, psi.smc, fiberStress, the mold friction's slip factors, the controller's state
    in uniform/pressState, the solver's uncut step there too), the old-time fields are the
    written ones (not made lazily from the fields moveMold.H scales to a new speed), the
    steps land on the write times by themselves, so the resumed run takes the same steps,
    and press.dat's lines after the restart time are superseded by the resumed run's."""
    overrides = [*NO_FIBERS, "press.max_force=44.9 kN", "numerics.foam.write_interval=10 ms",
                 "output.max_time=60 ms", f"numerics.foam.write_format={write_format}"]
    whole = tmp_path / "whole"
    build_case(tiny(*overrides), whole)
    run_case(whole, progress=False)
    a = press(whole)
    assert a["mode"][a["t"] < 0.03][-1] == "force"          # resumed in force control
    part = tmp_path / "part"
    shutil.copytree(whole, part)
    for p in part.iterdir():
        if re.fullmatch(r"[0-9.e-]+", p.name) and float(p.name) > 0.03 + 1e-12:
            shutil.rmtree(p)
    run_case(part, resume=True, progress=False)
    b = press(part)
    late = a["t"] > 0.03 + 1e-9
    err = {k: np.abs(np.interp(a["t"][late], b["t"], b[k]) / a[k][late] - 1).max()
           for k in ["F", "h"] + [k for k in a if k.startswith("p_")]}
    print(f"\nresumed at 30 ms against the uninterrupted run ({write_format}): "
          + ", ".join(f"{k} {v:.1e}" for k, v in err.items()))
    assert len(b["t"]) == len(a["t"]) and np.allclose(b["t"], a["t"], rtol=1e-12)
    assert max(err.values()) < 1e-7


def test_a_parallel_run_resumes_on_any_rank_count_and_decomposition(tmp_path):
    """A 2-rank run stopped at 20 ms, reconstructed, resumed serially, on 3 ranks (more than
    the machine's cores: Allrun's mpirun oversubscribes) and on 2 ranks split 1:9 by hand
    (decomposition method manual): each continues the uninterrupted serial run within the
    serial-vs-parallel tolerance (0.5 %). libsmc's conditions (the vent, the mold friction)
    are decomposed and reconstructed as themselves (controlDict libs)."""
    overrides = [*NO_FIBERS, "output.max_time=40 ms", "numerics.foam.write_interval=10 ms"]
    whole = tmp_path / "whole"
    build_case(tiny(*overrides), whole)
    run_case(whole, progress=False)
    a = press(whole)
    part = tmp_path / "part"
    build_case(tiny(*overrides[:-2], "output.max_time=20 ms", "numerics.foam.write_interval=10 ms",
                    "numerics.foam.processors=2"), part)
    run_case(part, progress=False)
    cd = part / "system" / "controlDict"
    cd.write_text(cd.read_text().replace("endTime         0.02;", "endTime         0.04;"))
    n_cells = 240
    for name, np_, manual in (("serial", 1, False), ("three", 3, False), ("lopsided", 2, True)):
        d = tmp_path / name
        shutil.copytree(part, d)
        if manual:
            for p in d.glob("processor*"):
                shutil.rmtree(p)
            owner = [0] * (n_cells // 10) + [1] * (n_cells - n_cells // 10)
            (d / "constant" / "cellDecomposition").write_text(
                "FoamFile { version 2.0; format ascii; class labelList; object "
                "cellDecomposition; }\n" + f"{n_cells}\n(\n" + "\n".join(map(str, owner)) + "\n)\n")
            dpd = d / "system" / "decomposeParDict"
            dpd.write_text("FoamFile { version 2.0; format ascii; class dictionary; object "
                           "decomposeParDict; }\nnumberOfSubdomains 2;\nmethod manual;\n"
                           "coeffs { dataFile \"cellDecomposition\"; }\n")
        run_case(d, np=None if manual else np_, resume=True, progress=False)
        b = press(d)
        late = a["t"] > 0.02 + 1e-9
        errF = np.abs(np.interp(a["t"][late], b["t"], b["F"]) / a["F"][late] - 1).max()
        errp = max(np.abs(np.interp(a["t"][late], b["t"], b[k]) / a[k][late] - 1).max()
                   for k in a if k.startswith("p_"))
        print(f"\nresumed {name} at 20 ms against the whole serial run: force {errF:.2e}, "
              f"sensors {errp:.2e}")
        assert b["t"][-1] == pytest.approx(0.04) and errF < 0.005 and errp < 0.005, name


ELONGATION = (*FRICTIONLESS, *ONED_ALIKE, "geometry.stack_length=100 mm",
              "press.profile=[[10 mm, -20 mm/s], [0 mm, -20 mm/s]]", "output.max_time=100 ms",
              "numerics.foam.write_interval=50 ms")


@pytest.fixture(scope="module")
def elongation_run(tmp_path_factory):
    """The frictionless squeeze to a = 1.8 at 20 mm/s (6.1; export)."""
    d = build_case(tiny(*ELONGATION), tmp_path_factory.mktemp("smcfoam") / "elongation")
    run_case(d, progress=False)
    return d


def test_binary_fields_are_read_like_ascii(elongation_run, tmp_path):
    """numerics.foam.write_format binary: the same run writes binary time folders (and
    setFields' 0/), which foamsmc reads (foamlib) to the ASCII run's values within their 10
    written digits; export and post work on it."""
    from foamsmc.foam.fields import read_cells

    d = build_case(tiny(*ELONGATION, "numerics.foam.write_format=binary"), tmp_path / "binary")
    run_case(d, progress=False)
    assert b"format      binary" in (d / "0.1" / "A").read_bytes()[:1000]
    a, b = (read_cells(x, ("A", "alpha.smc", "U"), "0.1") for x in (elongation_run, d))
    for name in ("A", "alpha.smc", "U"):
        scale = np.abs(a.fields[name]).max()
        assert np.abs(b.fields[name] - a.fields[name]).max() <= 1e-9 * scale, name
    assert np.allclose(b.points, a.points, rtol=1e-9, atol=1e-12)
    assert main(["export", str(d), "-o", str(tmp_path / "b.vtu")]) == 0
    assert main(["post", str(d), "--no-oned"]) == 0


def test_planar_elongation_orientation(elongation_run):
    """model.md §6.1 in smcFoam: the frictionless squeeze stretches every SMC element by
    a = h0/h in x and not in y, so that planar isotropic fibers reach A_xx = a/(a + 1) (exact,
    closure-free). The SMC-average A_xx against the exact value, against Python's IBOF
    integration of the same stretching (foamsmc.orientation.jeffery) and against the 1D model
    of the same case: within 0.01 (the target) -- measured within about 1e-3."""
    from foamsmc.oned import run
    from foamsmc.orientation import jeffery

    d = elongation_run
    case = load_case(d / "case.yaml")
    p = press(d)
    h0, hdot = case.geometry.stack_height, -20e-3
    a = h0 / p["h"]
    exact, _ = jeffery.planar_elongation_exact(a)
    # IBOF along the same history: D = diag(-hdot/h, 0, hdot/h), h = h0 + hdot t
    t_end = float(p["t"][-1])
    _, A = jeffery.integrate(np.diag([0.5, 0.5, 0.0]),
                             lambda t: np.diag([-hdot, 0.0, hdot]) / (h0 + hdot * t),
                             (0.0, t_end), t_eval=p["t"])
    ibof = A[:, 0, 0]
    oned = run(case, progress=False)
    oned_Axx = np.interp(p["t"], oned.series("t"), oned.series("A_avg")[:, 0])
    errs = {"exact": np.abs(p["Axx"] - exact).max(), "IBOF": np.abs(p["Axx"] - ibof).max(),
            "1D": np.abs(p["Axx"] - oned_Axx).max()}
    print(f"\n6.1 smcFoam to a = {a[-1]:.3f}: A_xx {p['Axx'][-1]:.5f} (exact {exact[-1]:.5f}, "
          f"IBOF {ibof[-1]:.5f}, 1D {oned_Axx[-1]:.5f}); max differences "
          + ", ".join(f"{k} {v:.1e}" for k, v in errs.items()))
    assert a[-1] > 1.75
    assert max(errs.values()) < 0.01
    # the fibers stay in the plane but for a tilt at the front (A_zz ~ 1e-5)
    assert np.abs(p["Axx"] + p["Ayy"] - 1).max() < 1e-4 and np.abs(p["Axy"]).max() < 1e-9
    assert np.abs(p["smcMass"] / p["smcMass"][0] - 1).max() < 1e-3


def test_front_position_in_planar_elongation(elongation_run):
    """press.dat's X, the front's tip (the farthest edge of a cell at least half SMC), in the
    frictionless squeeze whose front is straight and exact: X = X0 h0/h. Within half a cell
    (2.5 mm) and 0.5 mm for the smeared front (measured -2.58 to +2.46 mm)."""
    case = load_case(elongation_run / "case.yaml")
    p = press(elongation_run)
    g = case.geometry
    exact = g.stack_length * g.stack_height / p["h"]
    dx = g.tool_length / case.numerics.foam.cells_x
    err = p["X"] - exact
    print(f"\nfront: X {p['X'][-1] * 1e3:.1f} mm at the end (exact {exact[-1] * 1e3:.2f} mm); "
          f"X - exact from {err.min() * 1e3:+.2f} to {err.max() * 1e3:+.2f} mm, cells of "
          f"{dx * 1e3:.1f} mm")
    assert exact[-1] > 1.75 * g.stack_length
    assert np.abs(err).max() < dx / 2 + 0.5e-3


def fiber_squeeze(tmp_path, max_delta_t: str):
    """The frictionless Newtonian squeeze with the card's fibers (eta2/eta ~ 2490): force
    history against model.md §6.2 with the fiber stress,
    F = W X (|hdot|/h) [4 eta + eta2 A_xxxx], A_xxxx of 6.1 at a = h0/h."""
    from foamsmc.orientation import jeffery

    case = tiny(*FRICTIONLESS, f"numerics.foam.max_delta_t={max_delta_t}")
    d = build_case(case, tmp_path / f"fibers_{max_delta_t.replace(' ', '')}")
    run_case(d, progress=False)
    g, p = case.geometry, press(d)
    h, hdot = p["h"], p["hdot"]
    a = g.stack_height / h
    _, A4 = jeffery.planar_elongation_exact(a)
    eta_ = eta(case)
    eta2 = case.material.fibers.eta2_ratio * eta_
    exact = g.tool_width * g.stack_length * a * np.abs(hdot) / h * (4 * eta_ + eta2 * A4)
    return case, p, p["F"] / exact - 1


def test_squeeze_with_fiber_stress_and_time_step_convergence(tmp_path):
    """model.md §6.2 with the fiber stress at the card's eta2/eta ~ 2490 (the force ~235
    times the paste's alone): within 3 % at every step, stable, and the same answer as the
    time step halves (the explicit fiber stress and orientation converge in time: what is
    left, ~1 %, is the mesh's, the same at both steps)."""
    errs, runs = {}, {}
    for dt in ("2.5 ms", "1.25 ms"):
        case, p, err = fiber_squeeze(tmp_path, dt)
        errs[dt], runs[dt] = np.abs(err).max(), (p, err)
        assert np.all(np.isfinite(p["F"])) and len(p["F"]) > 20
    assert case.material.fibers.eta2_ratio > 2000
    (p1, e1), (p2, e2) = runs["2.5 ms"], runs["1.25 ms"]
    late = p1["t"] > 5e-3
    change = np.abs(np.interp(p1["t"][late], p2["t"], e2) - e1[late]).max()
    print("\n6.2 with fiber stress: max force error " + ", ".join(
        f"{e:.2e} at dt {dt}" for dt, e in errs.items()) + f"; change on halving dt {change:.1e}")
    assert max(errs.values()) < 0.03
    assert change < 3e-3


def test_export_writes_the_orientation_per_element(elongation_run, tmp_path):
    """foamsmc export: vtu and abaqus files carry, cell by cell, the orientation tensor of the
    solver's own field file (and the same as VTK's OpenFOAM reader reads it, independently of
    foamsmc's parser), the fiber volume fraction (card value times the SMC fraction) and the
    mesh of the last write time."""
    import meshio
    import pyvista as pv

    from foamsmc.foam.fields import read_internal_field

    d = elongation_run
    last = "0.1"
    A_file = read_internal_field(d / last / "A")                  # xx xy xz yy yz zz
    alpha = read_internal_field(d / last / "alpha.smc")
    phi_f = load_case(d / "case.yaml").material.fibers.volume_fraction

    assert main(["export", str(d), "-o", str(tmp_path / "a.vtu")]) == 0
    vtu = meshio.read(tmp_path / "a.vtu")
    A = vtu.cell_data["A"][0].reshape(-1, 3, 3)
    assert len(A) == len(A_file) == 240
    for c, (i, j) in enumerate([(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)]):
        assert A[:, i, j] == pytest.approx(A_file[:, c], abs=1e-6)
        assert A[:, j, i] == pytest.approx(A_file[:, c], abs=1e-6)
    assert np.trace(A, axis1=1, axis2=2) == pytest.approx(1, abs=1e-6)
    reader = pv.OpenFOAMReader(str(d / "case.foam"))
    reader.set_active_time_value(float(last))
    reader.cell_to_point_creation = False
    A_vtk = np.asarray(reader.read()["internalMesh"].cell_data["A"])  # xx yy zz xy yz xz
    for c, (i, j) in enumerate([(0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2)]):
        assert A[:, i, j] == pytest.approx(A_vtk[:, c], abs=1e-6)
    phi = vtu.cell_data["fiber_volume_fraction"][0]
    assert phi == pytest.approx(phi_f * np.clip(alpha, 0, 1), abs=1e-6)
    assert vtu.points[:, 2].max() == pytest.approx(press(d)["h"][-1], rel=1e-6)   # moved mesh

    assert main(["export", str(d), "--format", "abaqus", "-o", str(tmp_path / "a.inp")]) == 0
    from foamsmc.structural.abaqus import principal_axes, read_deck
    deck = read_deck(tmp_path / "a.inp")
    elements = np.array(deck["*ELEMENT, TYPE=C3D8R, ELSET=ALL"], dtype=int)
    assert (elements[:, 1:] - 1 == vtu.cells[0].data).all()         # the same cells, C3D8R
    axes = {int(r[0]): np.array(r[1:4], dtype=float)
            for r in deck["*DISTRIBUTION, NAME=FIBER_AXES, LOCATION=ELEMENT, TABLE=FIBER_AXES_TABLE"][1:]}
    k = max(axes, key=lambda e: A[e - 1, 0, 0])                      # the most aligned cell
    assert abs(axes[k] @ principal_axes(A[k - 1:k])[1][0, :, 0]) == pytest.approx(1, abs=1e-8)
    assert abs(axes[k][0]) > 0.9                                      # stretched along x
    table = np.loadtxt(tmp_path / "a_orientation.csv", delimiter=",", skiprows=2)
    assert table[:, 0].tolist() == list(range(1, 241))              # element labels
    assert table[:, 4] == pytest.approx(A_file[:, 0], abs=1e-6)     # A11
    assert table[:, 9] == pytest.approx(A_file[:, 2], abs=1e-6)     # A13
    assert table[:, 10] == pytest.approx(phi, abs=1e-9)

    assert main(["export", str(d), "--time", "7"]) == 2             # no such write time
    assert main(["export", str(tmp_path)]) == 2                     # not a case folder

    # mapped onto a part mesh in mm (Abaqus C3D8 from meshio), 4 mm thick against the run's
    # final gap: every element carries the A of the run's cell its centroid falls in (found
    # here by the cells' bounding boxes, x as it is, z relative to the thickness)
    from test_mapping import box
    P, hexes = box(13, 2, 5, (0, 200), (0, 450), (0, 4))
    meshio.write(tmp_path / "part.inp", meshio.Mesh(P, [("hexahedron", hexes)]))
    assert main(["export", str(d), "--map", str(tmp_path / "part.inp"), "--mesh-unit", "mm",
                 "--format", "abaqus", "-o", str(tmp_path / "mapped.inp")]) == 0
    mapped = read_deck(tmp_path / "mapped.inp")
    assert len(mapped["*ELEMENT, TYPE=C3D8R, ELSET=ALL"]) == len(hexes)
    assert "** units: mm" in (tmp_path / "mapped.inp").read_text()
    rows = np.loadtxt(tmp_path / "mapped_orientation.csv", delimiter=",", skiprows=2)
    c = P[hexes].mean(axis=1) * 1e-3
    c[:, 2] *= vtu.points[:, 2].max() / 4e-3
    corners = vtu.points[vtu.cells[0].data]
    inside = ((corners.min(axis=1)[None] <= c[:, None]) & (c[:, None] <= corners.max(axis=1)[None]))
    cell = inside[:, :, [0, 2]].all(axis=2).argmax(axis=1)
    assert rows[:, 4] == pytest.approx(A[cell, 0, 0], abs=1e-6)        # A11
    assert rows[:, 5] == pytest.approx(A[cell, 1, 1], abs=1e-6)        # A22
    assert rows[:, 10] == pytest.approx(phi[cell], abs=1e-9)
    # tetrahedra go to vtu, not to the hexahedral deck; nothing is written
    meshio.write(tmp_path / "tets.vtu", meshio.Mesh(P, [("tetra", hexes[:, :4])]))
    assert main(["export", str(d), "--map", str(tmp_path / "tets.vtu"), "--format", "abaqus",
                 "-o", str(tmp_path / "tets.inp")]) == 2
    assert not (tmp_path / "tets.inp").exists()
    assert main(["export", str(d), "--map", str(tmp_path / "tets.vtu"), "--mesh-unit", "kg",
                 "-o", str(tmp_path / "t.vtu")]) == 2


def navier_slip_profile(zeta, beta):
    """Newtonian squeeze flow between plates with linear mold friction tau = lambda u_s
    (lubrication): U_x / u_mean = [1.5 (1 - 4 zeta^2) + beta] / (1 + beta), zeta = z/h - 1/2,
    beta = 6 eta / (lambda h) (beta -> 0: no slip, the parabola; beta -> inf: plug flow)."""
    return (1.5 * (1 - 4 * np.asarray(zeta) ** 2) + beta) / (1 + beta)


def test_through_gap_profile_of_the_navier_slip_squeeze(tmp_path):
    """foamsmc.foam.gap on the squeeze with linear friction, beta = 6 eta/(lambda h) = 1 (half
    of the flow by slip, half by shear): U_x(z) of the columns under the stack against the
    exact lubrication profile, the mean velocity against mass conservation
    (-hdot x / h), and the plug-flow departure measures (shear, z_peak, eta_ratio, dT)."""
    from foamsmc.foam import gap

    h0 = 4.5e-3
    eta_ = eta(tiny())
    lam = 6 * eta_ / h0                                  # beta = 1 at the start
    case = tiny(*NO_FIBERS, "material.friction.m=1", f"material.friction.lambda={lam} Pa s/m",
                "numerics.foam.cells_z=12", "output.max_time=10 ms",
                "numerics.foam.write_interval=5 ms")
    d = build_case(case, tmp_path / "slip")
    run_case(d, progress=False)
    p = press(d)
    worst = worst_mean = 0.0
    for x in (0.03, 0.06, 0.09):
        prof = gap.survey(d, {"x": x}).profiles([0.01])["x"][0]
        hdot = np.interp(prof.time, p["t"], p["hdot"])
        beta = 6 * eta_ / (lam * prof.gap)
        exact = navier_slip_profile(prof.z / prof.gap - 0.5, beta)
        m = prof.departure()
        worst = max(worst, np.abs(prof.u / m["u_mean"] - exact).max())
        worst_mean = max(worst_mean, abs(m["u_mean"] / (-hdot * prof.x / prof.gap) - 1))
        assert m["shear"] == pytest.approx(exact.max() - exact.min(), abs=0.03)
        assert 0.4 < m["z_peak"] < 0.6 and m["eta_ratio"] < 1 + 1e-6   # eta uniform (alpha1 = 0)
        assert m["dT"] > 10.0             # the stack was pre-heated from below, the top is not
    print(f"\nNavier-slip squeeze through the gap (12 cells): profile error {worst:.2e} of the "
          f"mean, mean velocity {worst_mean:.2e}, shear {m['shear']:.3f} vs exact "
          f"{exact.max() - exact.min():.3f}")
    assert worst < 0.03
    assert worst_mean < 0.01


def friction_lubrication(case, h, hdot, x, eta_shear):
    """model.md §6.3 without the plug-flow assumption: lubrication flow across the gap
    with shear viscosity eta_shear and the power-law friction at the molds. At each x the
    mean speed is u = |hdot| x/h and the profile u_s + 1.5 (u - u_s)(1 - 4 zeta^2), so the
    wall shear 6 eta_shear (u - u_s)/h balances the friction lambda v0^(1-m) u_s^m (solved
    for u_s); the mold pressure is the integral of the wall shear 2 tau/h from the front
    X = X0 h0/h. Returns the friction part of the mold pressure at x (Pa) and of the force
    (N); eta_shear -> inf gives friction_exact's plug flow."""
    from scipy.optimize import brentq

    g, fr = case.geometry, case.material.friction
    lam, m, v0 = fr.lambda_, fr.m, fr.v0
    X = g.stack_length * g.stack_height / h
    xs = np.linspace(0, X, 401)
    k = 6 * eta_shear / h

    def tau(xi):
        u = abs(hdot) * xi / h
        if u == 0:
            return 0.0
        us = brentq(lambda s: lam * v0 ** (1 - m) * s ** m - k * (u - s), 0, u)
        return k * (u - us)

    grad = np.array([2 * tau(xi) / h for xi in xs])
    # p(x) = int_x^X grad: cumulative trapezoid from the front
    cum = np.concatenate([[0], np.cumsum((grad[1:] + grad[:-1]) / 2 * np.diff(xs))])
    p_of = cum[-1] - cum
    F = g.tool_width * np.trapezoid(p_of, xs)
    return np.interp(x, xs, p_of), F


def test_friction_holds_the_whole_wall_traction_with_the_fiber_stress(tmp_path):
    """model.md §6.3 with the card's fiber stress (eta2/eta ~ 2490) and fibers aligned
    along the flow (A = diag(0.95, 0.05, 0), IBOF A_xzxz = 2.7e-4): the friction law holds
    for the SMC's whole traction on the mold, viscous and fiber stress. The mold pressure is
    then the friction profile of lubrication flow with the shear viscosity
    eta + eta2 A_xzxz (the plug flow of 6.3 within 3 %; friction_lubrication) plus the
    uniform (4 eta + eta2 (A_xxxx - 2 A_xxzz + A_zzzz)) |hdot|/h of the elongation: within
    2 % of its peak, the force within 2 %. Friction balanced against the viscous traction
    alone leaves the fiber stress's wall shear on top, 1 + eta2 A_xzxz/eta = 1.68 times the
    friction's gradient (+17 % of the peak, +12 % in force)."""
    from foamsmc.orientation import closures

    table = tmp_path / "aligned.csv"
    table.write_text("x,y,z,A11,A22,A33,A12,A23,A13\n0,0,0,0.95,0.05,0,0,0,0\n")
    lam = 3e7                              # Pa s/m (m = 0.6): friction ~ the fiber stress
    case = tiny(f"material.friction.lambda={lam} Pa s/m",
                f"fibers.initial_orientation={table}")
    d = build_case(case, tmp_path / "aligned")
    run_case(d, progress=False)
    p = press(d)
    eta_ = eta(case)
    eta2 = case.material.fibers.eta2_ratio * eta_
    x = np.array([s.x for s in case.geometry.sensors.values()])
    worst_p = worst_F = plug = 0.0
    for i in np.flatnonzero(p["t"] > 10e-3):           # after the start from rest
        A4 = closures.ibof(np.diag([p["Axx"][i], p["Ayy"][i], 0.0]))
        elongation = (4 * eta_ + eta2 * (A4[0, 0, 0, 0] - 2 * A4[0, 0, 2, 2] + A4[2, 2, 2, 2]))
        uniform = elongation * abs(p["hdot"][i]) / p["h"][i]
        pe, Fe = friction_lubrication(case, p["h"][i], p["hdot"][i], x,
                                      eta_ + eta2 * A4[0, 2, 0, 2])
        X = case.geometry.stack_length * case.geometry.stack_height / p["h"][i]
        pe, Fe = pe + uniform, Fe + case.geometry.tool_width * uniform * X
        sim = np.array([p[f"p_{n}"][i] for n in case.geometry.sensors])
        worst_p = max(worst_p, np.abs(sim - pe).max() / pe[0])
        worst_F = max(worst_F, abs(p["F"][i] / Fe - 1))
        pp, _ = friction_exact(case, p["h"][i], p["hdot"][i], x)
        plug = max(plug, abs((pp[0] - 4 * eta_ * abs(p["hdot"][i]) / p["h"][i] + uniform)
                             / pe[0] - 1))
    A4 = closures.ibof(np.diag([0.95, 0.05, 0.0]))
    ratio = 1 + eta2 * A4[0, 2, 0, 2] / eta_
    print(f"\n6.3 with aligned fibers (wall shear {ratio:.2f} x the viscous; plug flow within "
          f"{plug:.1e}): profile error {worst_p:.2e} of p(0), force error {worst_F:.2e}")
    assert ratio > 1.5                     # the fiber stress's wall shear is not small
    assert plug < 0.03
    assert worst_p < 0.02
    assert worst_F < 0.02


def test_fiber_stress_is_weighted_once_by_the_smc_fraction(tmp_path):
    """The frictionless squeeze with the card's fibers: the fiber stress is the SMC's
    eta2 A4:D times the SMC fraction, eta2 = eta2Ratio times the SMC's own viscosity, so a
    cell of the flow front at alpha carries alpha times the fiber stress of the full cells
    behind it (the same planar elongation; within 25 %: the front cell's Gauss gradient
    sees the air beyond, 16 % here). The alpha-weighted mixture viscosity in eta2 would
    weight it twice, alpha^2."""
    from foamsmc.foam.fields import read_cells

    d = build_case(tiny(*FRICTIONLESS), tmp_path / "front")
    run_case(d, progress=False)
    cells = read_cells(d, ("fiberStress", "alpha.smc"))
    sxx, alpha = cells.fields["fiberStress"][:, 0, 0], cells.fields["alpha.smc"]
    x = cells.centroids[:, 0]
    full = (alpha > 0.999) & (x < 0.1)
    ref = np.median(sxx[full])
    front = (alpha > 0.2) & (alpha < 0.8)
    ratio = sxx[front] / ref / alpha[front]
    print(f"\nfiber stress at the front: sigma_xx/(alpha sigma_xx of the full cells) "
          f"{ratio.min():.3f} .. {ratio.max():.3f} at alpha {alpha[front].min():.3f} .. "
          f"{alpha[front].max():.3f} (full cells within {sxx[full].std() / ref:.1e})")
    assert front.any() and ref > 0
    assert np.all(np.abs(ratio - 1) < 0.25)


def test_a_diverging_run_stops_saying_where_and_when(tmp_path):
    """smcFoam's divergence check (divergenceCheck.H): a speed beyond maxVelocity or a force
    that is not finite stops the run with the time, the outer iteration, the force and the
    largest speed with its cell, and what to try. Triggered here by a limit below the tiny
    strip's closing speed, 1 mm/s."""
    from foamsmc.foam.run import FoamRunError

    d = build_case(tiny("output.max_time=20 ms"), tmp_path / "diverging")
    f = d / "system" / "fvSolution"
    f.write_text(f.read_text().replace("    forceTolerance", "    maxVelocity 1e-4;\n"
                                       "    forceTolerance", 1))
    with pytest.raises(FoamRunError) as e:
        run_case(d, progress=False)
    text = str(e.value)
    assert "the pressure-velocity iterations diverged at t = " in text
    assert "outer iteration 1: press force" in text and "maxVelocity 0.0001 m/s" in text
    assert "largest speed" in text and "numerics.foam.max_delta_t" in text
    assert re.search(r"the largest speed, \S+ m/s, in cell \d+ at \(", (d / "log.smcFoam").read_text())
    assert (d / "0" / "U").is_file()                                  # nothing lost


def test_relaxed_viscosity_update_leaves_the_solution(tmp_path):
    """PIMPLE viscosityRelaxation (the shear-thinning paste's eta(gamma_dot) relaxed
    geometrically between outer iterations, updateProperties.H) changes how the outer
    iterations get to a step's solution, not the solution: the tiny strip with the card's
    n = 0.385 (isothermal) and EOS (the compacting SMC updates its mixture, so its viscosity, in
    every outer iteration), the outer iterations converged tightly, the force and sensor
    histories with omega = 0.5 within 0.3 % of the unrelaxed ones. The log shows each outer
    iteration's estimated distance of the force from convergence."""
    runs, iterations = {}, {}
    for omega in (1.0, 0.5):
        d = tmp_path / f"omega{omega:g}"
        build_case(load_case(CASE, ["material.viscosity.alpha1=0", *NO_FIBERS,
                                    "numerics.foam.force_tolerance=1e-6",
                                    "numerics.foam.outer_correctors=300",
                                    f"numerics.foam.viscosity_relaxation={omega:g}"]), d)
        run_case(d, progress=False)
        runs[omega] = press(d)
        log = (d / "log.smcFoam").read_text()
        assert "estimated error" in log
        iterations[omega] = log.count("PIMPLE: iteration")
    assert iterations[0.5] != iterations[1.0]           # the switch acts
    a, b = runs[1.0], runs[0.5]
    assert len(a["t"]) == len(b["t"]) and a["t"] == pytest.approx(b["t"], rel=1e-9)
    late = a["t"] > 0.01
    errF = np.abs(b["F"][late] / a["F"][late] - 1).max()
    errp = max(np.abs(b[k][late] - a[k][late]).max() / np.abs(a[k][late]).max()
               for k in a if k.startswith("p_"))
    print(f"\nviscosity relaxed 0.5 against unrelaxed: force {errF:.2e}, sensors {errp:.2e}")
    assert errF < 3e-3 and errp < 3e-3
