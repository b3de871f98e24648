"""The smcFoam case pipeline: build-case writes the case's values in SI, blockMesh and
setFields make the stack and the temperature profile foamsmc wrote, run follows the solver
(a stand-in script here: smcFoam is built separately) and post converts press.dat."""

import csv
import os
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile

from foamsmc.cli import main
from foamsmc.config.case import load_case
from foamsmc.errors import InputError
from foamsmc.foam import build_case, post_case, run_case
from foamsmc.foam.build import Mesh, stack_temperature, stack_temperature_slabs
from foamsmc.foam.fields import read_internal_field
from foamsmc.foam.post import VentLossWarning, read_press_dat
from foamsmc.oned.output import column_key as output_key
from foamsmc.foam.run import FoamRunError, Progress, foam_command, parse_line, prepare_case
from foamsmc.materials import thermal
from foamsmc.oned.temperature import ChargeTemperature

ROOT = Path(__file__).resolve().parent.parent
CASE = ROOT / "cases" / "press_rheometer_75.yaml"
COARSE = ["numerics.foam.cells_x=16", "numerics.foam.cells_z=4"]
# OpenFOAM (Debian's v1912) is installed here and in CI (etc/openfoam.sh installs it).
needs_openfoam = pytest.mark.skipif(not Path("/usr/bin/blockMesh").exists(),
                                    reason="OpenFOAM (blockMesh) is not installed")


def parsed(d: Path, name: str):
    return ParsedParameterFile(str(d / name))


@pytest.fixture(scope="module")
def case():
    return load_case(CASE, COARSE)


@pytest.fixture(scope="module")
def built(case, tmp_path_factory):
    return build_case(case, tmp_path_factory.mktemp("foam") / "case")


@pytest.fixture(scope="module")
def meshed(built, tmp_path_factory):
    """A copy of the built case after blockMesh and setFields, with cell centres and volumes."""
    d = tmp_path_factory.mktemp("meshed") / "case"
    shutil.copytree(built, d)
    prepare_case(d)                    # ./Allrun -prepare, then foamsmc's cell-centre check
    foam_command(["postProcess", "-func", "writeCellCentres", "-time", "0"], d, "log.C")
    foam_command(["postProcess", "-func", "writeCellVolumes", "-time", "0"], d, "log.V")
    return d


# --------------------------------------------------------------------------- dictionaries

def test_dictionaries_hold_the_case_in_si(case, built):
    g, m, pr = case.geometry, case.material, case.press
    press = parsed(built, "constant/pressProperties")
    assert press["maxForce"] == pytest.approx(pr.max_force, rel=1e-12) == 4.4e6
    assert press["widthScale"] == pytest.approx(g.tool_width / 0.05, rel=1e-12) == 9
    assert press["profile"] == [[0.01, -0.001], [0, -0.001]]
    assert press["sensors"] == pytest.approx({n: s.x for n, s in g.sensors.items()}, rel=1e-12)
    assert press["sensors"]["P2"] == pytest.approx(0.146)
    assert (press["controller"], press["controlPeriod"], press["endAfterSwitch"]) == \
        ("exact", 0.01, 8)   # output.end_after_switch: smcFoam runs through the hold
    assert (press["Pp"], press["Pi"], press["Kp"], press["Ti"]) == (0.5, 0.5, 0.5, 0.05)
    assert (press["topPatch"], press["bottomPatch"]) == ("topMold", "bottomMold")

    tp = parsed(built, "constant/transportProperties")
    assert tp["phases"] == ["smc", "air"] and tp["sigma"] == 0
    wlf, v = tp["smc"]["crossWLFCoeffs"], m.viscosity
    for key, want in (("D1", v.D1), ("shearRate0", v.shear_rate_0), ("n", v.n),
                      ("Tstar", v.T_star), ("alpha1", v.alpha1), ("alpha2", v.alpha2),
                      ("rho", m.density)):
        assert wlf[key] == pytest.approx(want, rel=1e-12), key
    assert (wlf["D1"], wlf["Tstar"], wlf["alpha2"]) == pytest.approx((72e3, 313.88, 105.96))
    assert tp["smc"]["transportModel"] == "crossWLF" and tp["smc"]["rho"] == 1480
    assert tp["air"]["nu"] == pytest.approx(1e-3) and tp["air"]["transportModel"] == "Newtonian"

    th = parsed(built, "constant/thermalProperties")
    assert th["smc"]["Cp"] == 1530 and th["smc"]["kappa"] == pytest.approx(0.163)
    assert parsed(built, "constant/g")["value"] == "(0 0 0)" or \
        list(parsed(built, "constant/g")["value"]) == [0, 0, 0]

    ctl = parsed(built, "system/controlDict")
    assert ctl["application"] == "smcFoam" and ctl["endTime"] == case.output.max_time == 60
    assert (ctl["deltaT"], ctl["maxDeltaT"], ctl["writeInterval"], ctl["maxAlphaCo"]) == \
        pytest.approx((1e-4, 5e-3, 0.1, 0.5))   # max_delta_t 5 ms in the case
    assert ctl["maxDeltaTFilled"] == pytest.approx(25e-3)   # the case's, for the hold
    assert ctl["maxCo"] == 5          # the flow Courant number is limited by the air at the vent
    assert str(ctl["adjustTimeStep"]) == "yes"
    assert parsed(built, "system/decomposeParDict")["numberOfSubdomains"] == 2   # the case's processors

    U = parsed(built, "0/U")["boundaryField"]
    for patch, moving in (("bottomMold", "false"), ("topMold", "true")):
        bc = U[patch]
        assert bc["type"] == "powerLawSlip" and bc["alpha"] == "alpha.smc"
        assert (bc["lambda"], bc["m"], bc["v0"]) == pytest.approx((3e6, 0.6, 1e-3))
        assert str(bc["moving"]) == moving
    assert (U["vent"]["type"], U["vent"]["fixedIn"]) == ("vent", "smc")   # closed for SMC
    assert U["frontAndBack"]["type"] == "empty"
    T = parsed(built, "0/T")["boundaryField"]["bottomMold"]
    assert T["type"] == "moldHeatFlux"
    assert (T["Tmold"], T["conductance"]) == pytest.approx((418.15, 403))
    pv = parsed(built, "0/p_rgh")["boundaryField"]["vent"]
    assert (pv["type"], pv["fixedIn"]) == ("vent", "air")               # ambient for air
    assert os.access(built / "Allrun", os.X_OK) and os.access(built / "Allclean", os.X_OK)
    assert str(ROOT) not in (built / "Allrun").read_text()       # relocatable


def test_a_moved_case_says_what_it_needs_and_cleans_back_to_as_built(built, tmp_path):
    """A built case runs wherever OpenFOAM v1912 and smcFoam are on PATH: without them its
    Allrun says so (and installs or builds nothing); Allclean undoes Allrun -prepare."""
    import subprocess
    d = tmp_path / "moved"
    shutil.copytree(built, d)
    bare = {"PATH": "/usr/bin:/bin", "HOME": os.environ.get("HOME", "/root")}
    r = subprocess.run(["./Allrun"], cwd=d, env=bare, capture_output=True, text=True)
    assert r.returncode == 1 and "smcFoam is not on PATH" in r.stderr and "foamsmc run" in r.stderr
    assert sorted(p.name for p in d.iterdir()) == sorted(p.name for p in built.iterdir())
    r = subprocess.run(["bash", "-c", f'source "{ROOT}/etc/bashrc" && ./Allrun -prepare'],
                       cwd=d, env=bare, capture_output=True, text=True)   # by hand
    assert r.returncode == 0, r.stderr
    assert (d / "constant" / "polyMesh").is_dir() and (d / "0" / "alpha.smc").is_file()
    (d / "0.5").mkdir()
    (d / "processor0").mkdir()
    r = subprocess.run(["./Allclean"], cwd=d, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in d.iterdir()) == sorted(p.name for p in built.iterdir())
    assert (d / "0" / "T").is_file() and not (d / "0" / "alpha.smc").exists()


@needs_openfoam
def test_the_users_function_objects_join_the_case(built, tmp_path):
    """system/userFunctions (optional) is included in controlDict's functions, as OpenFOAM
    itself reads it (foamDictionary -expand); a case without it reads as before."""
    import subprocess
    d = tmp_path / "user"
    shutil.copytree(built, d)
    bare = {"PATH": "/usr/bin:/bin", "HOME": os.environ.get("HOME", "/root")}
    cmd = (f'source "{ROOT}/etc/bashrc" >/dev/null 2>&1; '
           'foamDictionary -expand -entry functions system/controlDict')
    r = subprocess.run(["bash", "-c", cmd], cwd=d, env=bare, capture_output=True, text=True)
    assert r.returncode == 0 and "probes" not in r.stdout, r.stderr
    (d / "system" / "userFunctions").write_text(
        "probes { type probes; libs (\"libsampling.so\"); fields (p); "
        "probeLocations ((0.01 0 0.001)); }\n")
    r = subprocess.run(["bash", "-c", cmd], cwd=d, env=bare, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "probes" in r.stdout and "probeLocations" in r.stdout


@pytest.mark.skipif(not (ROOT / "build" / "openfoam-src").is_dir(),
                    reason="the OpenFOAM source tree of etc/openfoam.sh is not unpacked")
def test_setup_openfoam_in_a_shell_that_sourced_bashrc_has_wmake():
    """etc/bashrc puts smcFoam on PATH; setup_openfoam after it (what foamsmc run does
    there) must still add wmake's folder, or the solver's build check fails
    (wmakeLnInclude: command not found)."""
    import subprocess
    bare = {"PATH": "/usr/bin:/bin", "HOME": os.environ.get("HOME", "/root")}
    cmd = ('source etc/bashrc && source etc/openfoam.sh && setup_openfoam >/dev/null '
           '&& command -v wmakeLnInclude && command -v smcFoam')
    r = subprocess.run(["bash", "-c", cmd], cwd=ROOT, env=bare, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split()[0].endswith("wmake/wmakeLnInclude")
    assert r.stdout.split()[1] == str(ROOT / "build" / "bin" / "smcFoam")


def test_case_copy_validates_back_to_the_same_case(case, built):
    assert load_case(built / "case.yaml").model_dump() == case.model_dump()


def test_3d_strip_has_symmetric_sides(tmp_path):
    c = load_case(CASE, COARSE + ["numerics.foam.dimension=3d", "numerics.foam.cells_y=3"])
    d = build_case(c, tmp_path / "c3")
    assert parsed(d, "0/U")["boundaryField"]["sides"]["type"] == "symmetry"
    assert "sides" in (d / "system/blockMeshDict").read_text()
    assert Mesh.from_case(c).n_cells == 16 * 3 * 4


# --------------------------------------------------------------------------- mesh and fields

def _points(d: Path) -> np.ndarray:
    """constant/polyMesh/points as an (N, 3) array."""
    text = (d / "constant/polyMesh/points").read_text()
    num = r"([-+0-9.eE]+)"
    return np.array(re.findall(rf"\({num} {num} {num}\)", text[text.index("}"):]), dtype=float)


@needs_openfoam
def test_mesh_stack_and_temperature(case, meshed):
    g, f = case.geometry, case.numerics.foam
    pts = _points(meshed)
    assert pts.min(axis=0) == pytest.approx([0, -f.strip_width / 2, 0], abs=1e-15)
    assert pts.max(axis=0) == pytest.approx([g.tool_length, f.strip_width / 2, g.stack_height],
                                            rel=1e-12)
    C = read_internal_field(meshed / "0/C")
    V = read_internal_field(meshed / "0/V")
    alpha = read_internal_field(meshed / "0/alpha.smc")
    assert len(C) == len(V) == len(alpha) == 16 * 4
    stack = g.stack_length * g.stack_height * f.strip_width
    assert np.sum(alpha * V) == pytest.approx(stack, rel=1e-9)
    assert np.sum(V) == pytest.approx(g.tool_length * g.stack_height * f.strip_width, rel=1e-9)

    # 0/T at the cell centres OpenFOAM reports: ChargeTemperature's profile in the stack
    T = read_internal_field(meshed / "0/T")
    r = 11                             # the odd refinement of 4 layers to >= 40 slab cells
    fine = case.model_copy(update={"numerics": case.numerics.model_copy(update={
        "oned": case.numerics.oned.model_copy(update={"thickness_cells": 4 * r})})})
    profile = ChargeTemperature(fine).profile
    zc = fine.numerics.oned.thickness_cells
    z_slab = (np.arange(zc) + 0.5) * g.stack_height / zc
    in_stack = C[:, 0] < g.stack_length
    assert in_stack.sum() == 12 * 4
    want = np.where(in_stack, np.interp(C[:, 2], z_slab, profile), case.process.initial_temperature)
    assert T == pytest.approx(want, abs=1e-6)           # setFields writes 10 digits
    # and the physics: the exact pre-heating solution (paper section 2.1) to 0.1 K
    th = case.material.thermal
    exact = thermal.robin_slab_series(C[in_stack, 2], case.process.preheat_time, g.stack_height,
                                      th.conductivity, th.gap_conductance, case.material.density,
                                      th.specific_heat, case.process.initial_temperature,
                                      case.process.mold_temperature)
    assert T[in_stack] == pytest.approx(exact, abs=0.1)
    T_layers = stack_temperature(case)
    assert T_layers[0] > T_layers[-1] > case.process.initial_temperature


def test_a_mesh_refined_by_hand_gets_the_stack_and_its_temperature(case, built, tmp_path):
    """blockMeshDict's cell counts doubled after build-case: Allrun -prepare still sets the
    stack (setFields' box) and its pre-heated profile (one box per slab of the conduction
    grid) on the finer mesh, from the cells' centres."""
    d = tmp_path / "refined"
    shutil.copytree(built, d)
    bmd = d / "system" / "blockMeshDict"
    bmd.write_text(re.sub(r"\((\d+) 1 (\d+)\) simpleGrading",
                          lambda m: f"({2 * int(m[1])} 1 {2 * int(m[2])}) simpleGrading",
                          bmd.read_text()))
    prepare_case(d)
    foam_command(["postProcess", "-func", "writeCellCentres", "-time", "0"], d, "log.C")
    C = read_internal_field(d / "0/C")
    T = read_internal_field(d / "0/T")
    alpha = read_internal_field(d / "0/alpha.smc")
    g = case.geometry
    assert len(C) == len(T) == 4 * 16 * 4                  # twice the cells each way
    in_stack = C[:, 0] < g.stack_length
    assert (alpha[in_stack] == 1).all() and (alpha[~in_stack] == 0).all()
    z, profile = stack_temperature_slabs(case)
    k = np.clip(np.searchsorted(z, C[:, 2]) - 1, 0, len(profile) - 1)
    assert T[in_stack] == pytest.approx(profile[k[in_stack]], abs=1e-6)
    assert T[~in_stack] == pytest.approx(case.process.initial_temperature)


# --------------------------------------------------------------------------- bad input

def test_bad_case_fails_before_anything_is_written(tmp_path, capsys):
    out = tmp_path / "never"
    assert main(["build-case", str(CASE), "-o", str(out), "--set", "numerics.foam.cells_z=0"]) == 2
    err = capsys.readouterr().err
    assert "numerics.foam.cells_z" in err and "press_rheometer_75.yaml" in err
    assert not out.exists()
    with pytest.raises(InputError, match="vent_fraction"):
        load_case(CASE, ["numerics.foam.vent_fraction=0.01"])
    with pytest.raises(InputError, match="air_viscosity"):
        load_case(CASE, ["numerics.foam.air_viscosity=1e-3"])      # no unit


@pytest.mark.parametrize("overrides, key", [
    (["numerics.foam.cells_x=10"], "cells_x"),        # 80 mm cells: P6 and P7 share one
    (["numerics.foam.compaction=false", "numerics.foam.vent_open_to_end=0"],
     "vent_open_to_end"),                              # a hold the incompressible SMC cannot
])
def test_case_the_mesh_or_solver_cannot_run_fails_in_build_case(tmp_path, capsys, overrides,
                                                                 key):
    """A mesh too coarse to tell the sensors apart, a hold after filling without compaction:
    exit 2 naming the file and the key with what was expected, nothing written."""
    out = tmp_path / "never"
    assert main(["build-case", str(CASE), "-o", str(out),
                 *[a for o in overrides for a in ("--set", o)]]) == 2
    err = capsys.readouterr().err
    assert key in err and "press_rheometer_75.yaml" in err and ("expected" in err or "needs" in err)
    assert not out.exists()


def test_existing_folder_is_kept_unless_overwrite(case, tmp_path):
    other = tmp_path / "mine"
    other.mkdir()
    (other / "notes.txt").write_text("keep me")
    with pytest.raises(InputError, match="not empty"):
        build_case(case, other)
    with pytest.raises(InputError, match="not a case folder"):
        build_case(case, other, overwrite=True)
    assert (other / "notes.txt").read_text() == "keep me"
    d = build_case(case, tmp_path / "c")
    build_case(load_case(CASE, COARSE + ["numerics.foam.processors=2"]), d, overwrite=True)
    assert parsed(d, "system/decomposeParDict")["numberOfSubdomains"] == 2


# --------------------------------------------------------------------------- post

def _press_dat(path: Path, case, t_switch=1.5, vent_kg=2e-4, repeat_from=None):
    """A synthetic press.dat: closing at 1 mm/s, force control from t_switch."""
    g = case.geometry
    t = np.round(np.arange(0, 3.0001, 0.01), 10)
    h = g.stack_height - 1e-3 * np.minimum(t, t_switch)
    F = np.minimum(4.4e6, 4.4e6 * t / t_switch)
    mode = np.where(t >= t_switch, "force", "velocity")
    m0 = case.material.density * g.stack_length * g.stack_height * g.tool_width
    sensors = list(g.sensors)
    lines = ["# t h hdot F mode smcMass smcOut " + " ".join(f"p_{n}" for n in sensors)]
    for i in range(len(t)):
        out = vent_kg * t[i] / t[-1]
        p = [1.2e7 * (1 - s.x / g.tool_length) * t[i] / 3 for s in g.sensors.values()]
        lines.append(f"{t[i]:.10g} {h[i]:.10g} {-1e-3 if t[i] < t_switch else 0:g} {F[i]:.10g} "
                     f"{mode[i]} {m0 - out:.10g} {out:.10g} " + " ".join(f"{v:.10g}" for v in p))
    if repeat_from is not None:                      # a resumed run writing times again
        lines += [ln for ln in lines[1:] if float(ln.split()[0]) >= repeat_from]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    return {"t": t, "h": h, "F": F, "mode": mode, "m0": m0}


def _rows(path: Path) -> tuple[list[str], list[dict]]:
    with path.open() as fh:
        rows = list(csv.DictReader(fh))
    return list(rows[0]), rows


def test_post_converts_press_dat(case, built, tmp_path):
    d = tmp_path / "post"
    shutil.copytree(built, d)
    syn = _press_dat(d / "postProcessing/press.dat", case, repeat_from=2.5)
    out = post_case(d)
    header, rows = _rows(out / "timeseries.csv")
    assert header == ["t_s", "t_rel_s", "h_mm", "hdot_mm_per_s", "F_kN", "mode"] + \
        [f"p_{n}_bar" for n in case.geometry.sensors] + ["smcMass_g", "smcOut_g"]
    rows = [{output_key(k): v for k, v in r.items()} for r in rows]
    assert len(rows) == len(syn["t"])                  # the repeated times are merged
    F = np.array([float(r["F"]) for r in rows])
    assert F == pytest.approx(syn["F"] / 1e3, abs=1e-4)          # kN
    assert [float(r["h"]) for r in rows] == pytest.approx(syn["h"] * 1e3, abs=1e-6)  # mm
    assert float(rows[0]["hdot"]) == pytest.approx(-1.0)                          # mm/s
    i = int(np.argmax(syn["t"] >= 1.5))
    assert rows[i - 1]["t_rel"] == "" and float(rows[i]["t_rel"]) == 0.0
    assert float(rows[-1]["t_rel"]) == pytest.approx(1.5)
    assert rows[-1]["mode"] == "force" and rows[0]["mode"] == "velocity"
    p = read_press_dat(d / "postProcessing/press.dat")
    assert float(rows[-1]["p_P1"]) == pytest.approx(p["p_P1"][-1] / 1e5, abs=1e-5)   # bar
    assert float(rows[0]["smcMass"]) == pytest.approx(syn["m0"] * 1e3, abs=1e-4)     # g
    assert float(rows[-1]["smcOut"]) == pytest.approx(0.2, abs=1e-4)
    assert (out / "results.png").is_file()
    text = (out / "summary.txt").read_text()
    assert "0.0111 %" in text and "left through the vent" not in text    # 0.2 g of 1798 g
    assert "WARNING: the run is unfinished" in text        # a press.dat without a solver log


def test_post_warns_about_vent_loss_and_overlays_oned(case, built, tmp_path):
    d = tmp_path / "leak"
    shutil.copytree(built, d)
    _press_dat(d / "postProcessing/press.dat", case, vent_kg=0.01)   # 0.56 %
    from foamsmc.oned import run
    with pytest.warns(VentLossWarning, match="vent"):
        out = post_case(d, oned=run(case, progress=False))
    assert "WARNING" in (out / "summary.txt").read_text()
    assert (out / "results_vs_oned.png").is_file() and (out / "oned/timeseries.csv").is_file()


@needs_openfoam
def test_post_reports_the_air_a_filled_tool_still_holds(case, meshed, tmp_path):
    """The front at the tool's end is not a full tool: the air left at the last write time
    (the cells' 1 - alpha weighed by their volumes, here against OpenFOAM's own cell centres
    and volumes) is reported with where it sits, and a warning from 0.1 % of the tool's
    volume."""
    from foamsmc.foam.post import air_left, summary
    d = tmp_path / "air"
    shutil.copytree(meshed, d)
    centres = read_internal_field(d / "0" / "C")
    v = read_internal_field(d / "0" / "V")
    L, dz = case.geometry.tool_length, case.geometry.stack_height / case.numerics.foam.cells_z
    alpha = np.ones(len(centres))
    pocket = (centres[:, 0] > L - 0.1) & (centres[:, 2] < dz)  # the last 2 of 16 columns, bottom
    alpha[pocket] = 0.25
    (d / "2").mkdir()
    (d / "2" / "alpha.smc").write_text(
        "FoamFile { version 2.0; format ascii; class volScalarField; object alpha.smc; }\n"
        "dimensions [0 0 0 0 0 0 0];\n"
        f"internalField nonuniform List<scalar> {len(alpha)}\n(\n"
        + "\n".join(f"{a:g}" for a in alpha) + "\n);\nboundaryField {}\n")
    air, x0, x1 = air_left(d, case)
    # 2 of the 64 cells, 3/4 air
    assert pocket.sum() == 2 and air == pytest.approx(0.75 * v[pocket].sum() / v.sum(), rel=1e-12)
    assert (x0, x1) == pytest.approx((centres[pocket, 0].min(), centres[pocket, 0].max()))
    data = read_press_dat(_press_dat(d / "postProcessing/press.dat", case) and
                          d / "postProcessing/press.dat")
    data["X"] = np.where(data["t"] >= 2.5, L, 0.6 * L)
    text = summary(data, case, d)
    assert f"air left in the tool      {air * 100:.2f} %" in text
    assert "does not fill the tool" in text
    alpha[:] = 1
    (d / "2" / "alpha.smc").write_text((d / "2" / "alpha.smc").read_text().split("(")[0]
                                       + "(\n" + "\n".join("1" for _ in alpha)
                                       + "\n);\nboundaryField {}\n")
    text = summary(data, case, d)
    assert "air left in the tool      0.00 %" in text and "does not fill" not in text


def test_press_dat_errors_name_the_file(tmp_path):
    f = tmp_path / "press.dat"
    f.write_text("# t h hdot F mode\n0 0.0045 -0.001 0 velocity\n")
    with pytest.raises(InputError, match="missing columns smcMass, smcOut") as e:
        read_press_dat(f)
    assert str(f) in str(e.value)
    f.write_text("# t h hdot F mode smcMass smcOut\n0 0.0045 -0.001 velocity 1 0\n")
    with pytest.raises(InputError, match=r"press.dat:2: 6 values for 7 columns"):
        read_press_dat(f)
    good = "# t h hdot F mode smcMass smcOut\n0 0.0045 -0.001 0 velocity 1 0\n"
    for bad in ("nan", "inf", "-inf"):
        f.write_text(good + f"0.1 0.0044 -0.001 {bad} velocity 1 0\n")
        with pytest.raises(InputError, match=r"press.dat:3: column 'F': not a finite number"):
            read_press_dat(f)
    f.write_bytes(good.encode() + b"0.1 0.0044 \xff\xfe\x00\x00\n")
    with pytest.raises(InputError, match=r"press.dat:3: not text"):
        read_press_dat(f)
    # a run killed while writing a line: everything before it is read
    f.write_text(good + "0.1 0.0044 -0.001 12 velocity 1 0\n0.2 0.00")
    with pytest.warns(UserWarning, match="incomplete last line"):
        assert read_press_dat(f)["F"].tolist() == [0, 12]


# --------------------------------------------------------------------------- run

def test_log_lines_and_progress():
    assert parse_line("Time = 0.0125") == {"t": 0.0125}
    assert parse_line("Time = 1e-05") == {"t": 1e-05}
    assert parse_line("Press: t = 1.5, h = 0.0030, hdot = -0.001, F = 4.4e+06, mode = force") == \
        {"t": 1.5, "h": 0.003, "hdot": -0.001, "F": 4.4e6, "mode": "force"}
    assert parse_line("Courant Number mean: 0.01 max: 0.4") is None
    assert parse_line("Press: switch to force control at t = 1.3, h = 0.003, F = 4.4e6") is None
    assert parse_line("Press: start at t = 0, h = 0.0045, hdot = -0.001") is None
    p = Progress(0.0, 60.0, 8.0, enabled=False)
    for line in ("Time = 1.5", "Press: t = 1.5, h = 0.003, hdot = -0.001, F = 4.4e6, mode = force",
                 "Time = 1.6"):
        p.feed(line)
    assert (p.t, p.t_switch, p.end) == (1.6, 1.5, 9.5)
    # the bar's total before the switch: the expected end (the 1D model's switch + 8 s), moved
    # on when the run gets there unswitched, and replaced by the run's own switch
    p = Progress(0.0, 60.0, 8.0, enabled=False, expected=9.3)
    assert p.end == 9.3
    p.feed("Time = 9.4")
    assert p.end == pytest.approx(17.4)
    p.feed("Press: t = 9.5, h = 0.003, hdot = -0.001, F = 4.4e6, mode = force")
    assert (p.t_switch, p.end) == (9.5, 17.5)


FAKE_SOLVER = r'''#!/usr/bin/env python3
"""Stands in for smcFoam: prints Time/Press lines, writes press.dat and time folders."""
import os, pathlib, re, shutil, sys, time
def entry(f, k):
    return re.search(rf"^\s*{k}\s+([^;\s]+);", pathlib.Path(f).read_text(), re.M).group(1)
end = float(entry("system/controlDict", "endTime"))
after = float(entry("constant/pressProperties", "endAfterSwitch"))
names = [p.name for p in pathlib.Path(".").iterdir() if p.is_dir()]
times = sorted(float(n) for n in names if re.fullmatch(r"[0-9.]+(e-?\d+)?", n))
t = times[-1] if entry("system/controlDict", "startFrom") == "latestTime" else 0.0
print("trapFpe: Floating point exception trapping enabled (FOAM_SIGFPE).", flush=True)
print(f"Starting time loop at {t:g}", flush=True)
dat = pathlib.Path("postProcessing/press.dat")
dat.parent.mkdir(exist_ok=True)
if not dat.exists():
    dat.write_text("# t h hdot F mode smcMass smcOut p_P1\n")
switch = 0.5
while t < min(end, switch + after) - 1e-9:
    t = round(t + 0.05, 10)
    mode = "force" if t >= switch else "velocity"
    print(f"Time = {t:g}\n\nPress: t = {t:g}, h = {0.0045 - 1e-3 * t:g}, hdot = -0.001, "
          f"F = {1e6 * t:g}, mode = {mode}", flush=True)
    with dat.open("a") as fh:
        fh.write(f"{t:g} {0.0045 - 1e-3 * t:g} -0.001 {1e6 * t:g} {mode} 1.8 {1e-6 * t:g} 1e5\n")
    if os.environ.get("FAKE_FAIL") == "fpe" and t >= 0.3:
        print("PIMPLE: iteration 7\nDILUPBiCGStab:  Solving for Ux, Initial residual = 0.5, "
              "Final residual = 1e-13, No Iterations 60\n#0  Foam::error::printStack(Foam::"
              "Ostream&) at ??:?\n#1  Foam::sigFpe::sigHandler(int) at ??:?\n#2  ? in "
              "/lib/x86_64-linux-gnu/libc.so.6\n#3  Foam::GAMGSolver::solve(Foam::Field<double>&)"
              " const at ??:?\nFloating point exception (core dumped)", flush=True)
        sys.exit(136)
    if os.environ.get("FAKE_FAIL") == "term" and t >= 0.3:
        print("mpirun noticed that process rank 1 with PID 0 on node vm exited on signal 15 "
              "(Terminated).", flush=True)
        sys.exit(1)
    if os.environ.get("FAKE_FAIL") and t >= 0.3:
        print("--> FOAM FATAL ERROR: fake failure at t = %g" % t, flush=True)
        sys.exit(1)
    if abs(t / 0.25 - round(t / 0.25)) < 1e-9:
        shutil.copytree("0", f"{t:g}")
    time.sleep(0.01)
print("End")
'''


@needs_openfoam
def test_run_follows_the_solver_resumes_and_reports_failures(tmp_path, monkeypatch, capsys):
    c = load_case(CASE, COARSE + ["numerics.foam.end_after_switch=0.2 s", "output.max_time=1 s",
                                  "numerics.foam.processors=1",
                                  "numerics.foam.max_delta_t=50 ms"])   # the stand-in's step
    d = build_case(c, tmp_path / "run")
    bindir = tmp_path / "bin"
    bindir.mkdir()
    (bindir / "fakeSmcFoam").write_text(FAKE_SOLVER)
    (bindir / "fakeSmcFoam").chmod(0o755)
    monkeypatch.setenv("PATH", f"{bindir}:{os.environ['PATH']}")
    ctl = d / "system/controlDict"
    ctl.write_text(ctl.read_text().replace("application     smcFoam;",
                                           "application     fakeSmcFoam;"))

    r = run_case(d, progress=True)
    assert r.time == pytest.approx(0.7) and r.t_switch == pytest.approx(0.5)
    assert "smcFoam t = " in capsys.readouterr().out            # status lines off a terminal
    assert (d / "constant/polyMesh/faces").is_file() and (d / "0/alpha.smc").is_file()

    with pytest.raises(FoamRunError, match="has results already"):
        run_case(d, progress=False)                             # a fresh run would re-mesh

    r = run_case(d, resume=True, progress=False)                # from the latest time, 0.5
    assert r.time == pytest.approx(0.7)
    log = (d / "log.fakeSmcFoam").read_text()
    assert "Starting time loop at 0\n" in log and "Starting time loop at 0.5\n" in log
    assert "startFrom       latestTime;" in ctl.read_text()
    assert len(read_press_dat(d / "postProcessing/press.dat")["t"]) == 14

    shutil.rmtree(d / "0.5")
    monkeypatch.setenv("FAKE_FAIL", "1")
    with pytest.raises(FoamRunError) as e:
        run_case(d, resume=True, progress=False)
    msg = str(e.value)
    assert "fakeSmcFoam failed" in msg and "FOAM FATAL ERROR: fake failure at t = 0.3" in msg
    assert msg.splitlines()[0].endswith("fakeSmcFoam: fake failure at t = 0.3; last 30 lines "
                                        f"of {d / 'log.fakeSmcFoam'}:")
    assert len(msg.splitlines()) <= 31

    monkeypatch.setenv("FAKE_FAIL", "fpe")          # OpenFOAM's trap: the cause in words
    with pytest.raises(FoamRunError) as e:
        run_case(d, resume=True, progress=False)
    first = str(e.value).splitlines()[0]
    assert "fakeSmcFoam stopped on a floating-point exception" in first
    for where in ("at t = 0.3 s", "outer iteration 7", "after solving for Ux (initial residual "
                  "0.5)", "in Foam::GAMGSolver::solve", "max_delta_t"):
        assert where in first, where

    monkeypatch.setenv("FAKE_FAIL", "term")         # killed from outside: not called divergence
    with pytest.raises(FoamRunError) as e:
        run_case(d, resume=True, progress=False)
    first = str(e.value).splitlines()[0]
    assert "rank 1 was stopped by signal 15 (Terminated) from outside" in first
    assert "floating-point" not in first


# --------------------------------------------------------------------------- orientation file

def _orientation_csv(path: Path, points: np.ndarray, A: np.ndarray) -> None:
    rows = [[*p, a[0, 0], a[1, 1], a[2, 2], a[0, 1], a[1, 2], a[0, 2]] for p, a in zip(points, A)]
    with path.open("w", newline="") as fh:
        fh.write("# orientation tensors at points (m)\n")
        w = csv.writer(fh)
        w.writerow(["x", "y", "z", "A11", "A22", "A33", "A12", "A23", "A13"])
        w.writerows(rows)


@needs_openfoam
def test_initial_orientation_from_a_file(meshed, tmp_path):
    """fibers.initial_orientation = a CSV of tensors at points: each cell of 0/A holds the
    tensor of its nearest point (checked against blockMesh's own cell centres, by brute force),
    a row off a physical tensor by its digits' rounding projected onto one; the file goes into
    the case folder and its case.yaml."""
    rng = np.random.default_rng(1)
    pts = np.column_stack([rng.uniform(0, 0.9, 60), np.zeros(60), rng.uniform(0, 4.5e-3, 60)])
    a = rng.uniform(0.5, 0.95, 60)                     # in-plane, varying along the strip
    A = np.zeros((60, 3, 3))
    A[:, 0, 0], A[:, 1, 1] = a, 1 - a
    A[0] = np.diag([0.6, 0.4 + 1e-7, -1e-7])           # rounding's negative A_zz: projected
    csv_path = tmp_path / "orientation.csv"
    _orientation_csv(csv_path, pts, A)
    case = load_case(CASE, COARSE + [f"fibers.initial_orientation={csv_path}"])
    d = build_case(case, tmp_path / "case")
    got = read_internal_field(d / "0" / "A")                       # xx xy xz yy yz zz
    C = read_internal_field(meshed / "0" / "C")
    nearest = np.argmin(((C[:, None, :] - pts[None, :, :]) ** 2).sum(-1), axis=1)
    assert len(got) == len(C) and len(set(nearest)) > 10
    expect = A[nearest]
    fix = nearest == 0
    expect[fix] = np.diag([0.6, 0.4 + 1e-7, 0.0]) / (1 + 1e-7)
    assert got[:, 0] == pytest.approx(expect[:, 0, 0], abs=1e-9)
    assert got[:, 3] == pytest.approx(expect[:, 1, 1], abs=1e-9)
    assert got[:, 5] == pytest.approx(expect[:, 2, 2], abs=1e-9)
    assert (d / "constant" / "initialOrientation.csv").is_file()
    again = load_case(d / "case.yaml")                             # the copy finds its file
    assert Path(again.fibers.initial_orientation) == (d / "constant" / "initialOrientation.csv").resolve()


def test_bad_orientation_file_fails_before_anything_is_written(tmp_path, capsys):
    out = tmp_path / "never"
    assert main(["build-case", str(CASE), "-o", str(out),
                 "--set", "fibers.initial_orientation=missing.csv"]) == 2
    assert "fibers.initial_orientation" in capsys.readouterr().err and not out.exists()
    bad = tmp_path / "bad.csv"
    _orientation_csv(bad, np.zeros((2, 3)), np.array([np.eye(3), np.eye(3) / 3]))   # trace 3
    assert main(["build-case", str(CASE), "-o", str(out),
                 "--set", f"fibers.initial_orientation={bad}"]) == 2
    err = capsys.readouterr().err
    assert "bad.csv" in err and "trace" in err and not out.exists()
    _orientation_csv(bad, np.zeros((1, 3)), np.array([np.diag([0.6, 0.41, -0.01])]))
    assert main(["build-case", str(CASE), "-o", str(out),
                 "--set", f"fibers.initial_orientation={bad}"]) == 2   # a negative eigenvalue
    err = capsys.readouterr().err
    assert "bad.csv" in err and "eigenvalue" in err and not out.exists()
    with pytest.raises(InputError, match="1D model starts from planar isotropic"):
        from foamsmc.oned import run
        good = tmp_path / "good.csv"
        _orientation_csv(good, np.zeros((1, 3)), np.array([np.diag([0.5, 0.5, 0])]))
        run(load_case(CASE, [f"fibers.initial_orientation={good}"]), progress=False)


def test_fill_time_and_force_hold_of_a_press_history():
    """post's fill time is the first step whose front reaches the tool's end; the force hold
    counts from three control periods after the first step in force control."""
    from foamsmc.foam.post import fill_time, force_hold

    t = np.arange(0, 1.0, 0.01)
    mode = np.where(t < 0.2, "velocity", "force")
    F = np.where(t < 0.2, 1e3 * t, 1000.0 * (1 + 0.01 * np.cos(50 * t)))
    F[np.isclose(t, 0.25)] = 1050.0                       # one step 5 % off, after 3 periods
    X = np.minimum(0.6 + t, 0.8)
    hdot = np.where(t < 0.2, -1e-3, -1e-4)
    data = {"t": t, "mode": mode, "F": F, "X": X, "hdot": hdot}
    assert fill_time(data, 0.8) == pytest.approx(0.2)
    assert fill_time({**data, "X": np.full_like(t, 0.7)}, 0.8) is None
    hold = force_hold(data, 1000.0, 0.01)
    held = t >= 0.2 + 0.03 - 1e-12
    e = F[held] / 1000.0 - 1
    assert hold["steps"] == held.sum() and hold["max"] == pytest.approx(0.05)
    assert hold["rms"] == pytest.approx(np.sqrt(np.mean(e ** 2)))
    assert hold["hdot_sign_changes"] == 0
    assert force_hold({**data, "mode": np.full(t.size, "velocity")}, 1000.0, 0.01) is None


def test_post_says_when_dictionaries_were_edited_after_build_case(case, built, tmp_path):
    d = tmp_path / "edited"
    shutil.copytree(built, d)
    _press_dat(d / "postProcessing/press.dat", case)
    assert "differ from what case.yaml" not in (post_case(d) / "summary.txt").read_text()
    f = d / "system" / "fvSolution"
    f.write_text(f.read_text().replace("nOuterCorrectors", "nOuterCorrectors 3; //", 1))
    text = (post_case(d) / "summary.txt").read_text()
    assert "system/fvSolution differ from what case.yaml gives" in text


def test_templates_are_package_data():
    """Every case template is covered by pyproject's package-data patterns, so that an
    installed foamsmc (not only this checkout) builds cases."""
    import fnmatch
    import tomllib

    root = Path(__file__).resolve().parent.parent
    patterns = tomllib.loads((root / "pyproject.toml").read_text())["tool"]["setuptools"][
        "package-data"]["foamsmc"]
    files = [p.relative_to(root / "foamsmc").as_posix()
             for p in (root / "foamsmc" / "templates").rglob("*") if p.is_file()]
    assert len(files) >= 20
    # setuptools' '*' does not cross '/'
    missing = [f for f in files if not any(fnmatch.fnmatch(f, pat) and f.count("/") == pat.count("/")
                                           for pat in patterns)]
    assert not missing, missing


def test_the_progress_bar_expects_the_end_from_the_oned_switch(tmp_path):
    """The run's progress bar expects the end at the 1D model's switch of the same case plus
    endAfterSwitch, not at endTime; a case the 1D model cannot run keeps endTime."""
    from foamsmc.foam.run import expected_end
    from foamsmc.oned import run as oned_run
    switching = load_case(CASE, [*COARSE, "press.max_force=44.9 kN"])
    d = build_case(switching, tmp_path / "switching")
    t_switch = oned_run(switching, progress=False).t_switch
    assert t_switch is not None
    assert expected_end(d, 60.0, 0.5) == pytest.approx(t_switch + 0.5, rel=1e-6)
    assert expected_end(d, 0.2, 0.5) == 0.2                     # never beyond endTime
    (d / "case.yaml").write_text("geometry: [not a case]\n")
    assert expected_end(d, 60.0, 0.5) == 60.0


@pytest.mark.parametrize("sources, expected", [
    ({"sources.list.d/debian.sources":
      "Types: deb\nURIs: http://mirror.example/debian\nSuites: bookworm bookworm-updates\n"
      "Components: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n"},
     "http://mirror.example/debian\t/usr/share/keyrings/debian-archive-keyring.gpg"),
    ({"sources.list": "# a comment\ndeb [arch=amd64 signed-by=/k.gpg] http://m.example/d bookworm main\n"},
     "http://m.example/d\t/k.gpg"),
    ({"sources.list": "deb http://m.example/d bullseye main\n"}, ""),      # another suite
    ({}, ""),
])
def test_the_openfoam_source_comes_from_the_systems_own_mirror(tmp_path, sources, expected):
    """etc/openfoam.sh takes the Debian mirror for the openfoam source package from the
    system's apt configuration (deb822 or one-line), never from a host of its own; with none,
    setup_openfoam stops and says to set FOAMSMC_DEBSRC_URI."""
    import subprocess
    for name, text in sources.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    r = subprocess.run(["bash", "-c", f'source "{ROOT}/etc/openfoam.sh" && '
                        '_foamsmc_of_mirror bookworm'], capture_output=True, text=True,
                       env={**os.environ, "FOAMSMC_APT_ETC": str(tmp_path)})
    assert r.returncode == 0 and r.stdout.strip("\n") == expected
    text = (ROOT / "etc" / "openfoam.sh").read_text()
    assert "set FOAMSMC_DEBSRC_URI" in text and "deb.debian.org" not in text
