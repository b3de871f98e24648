"""Bundles inside smcFoam: the drag's reaction on the matrix, on the tiny strip.

200 straight bundles of ten 2.5 mm segments lie along x in the frictionless Newtonian squeeze
flow, which stretches them at D = -hdot/h. Held inextensible, each is a rigid rod in uniaxial
extension: the matrix drags its segments with eta l cPar D s (s from the rod's centre) and it
dissipates eta cPar D^2 l^3 N (N^2 - 1)/12 (model.md §5, the slender-body drag of
bundleProperties). Two-way, the press pays for that work on top of the matrix's own:
dF hdot = P + dPhi, where dPhi >= 0 is the change of the matrix's dissipation (the undisturbed
squeeze flow has the least dissipation of all flows with the same mold motion). One-way, the
bundles must not change the matrix at all."""

import shutil
from pathlib import Path

import numpy as np
import pytest

from foamsmc.foam.bundle_results import read_dat
from foamsmc.config.case import load_case
from foamsmc.foam import build_case, run_case
from foamsmc.foam.post import read_press_dat
from foamsmc.foam.run import FoamRunError

ROOT = Path(__file__).resolve().parent.parent
CASE = ROOT / "tests" / "cases" / "tiny_strip.yaml"
#: the two-way runs compared across decompositions converged further than the default 1e-3
CONVERGED = ["numerics.foam.force_tolerance=1e-4"]
SQUEEZE = ["material.viscosity.n=1", "material.viscosity.alpha1=0",
           "material.friction.lambda=0 Pa s/m", "material.fibers.volume_fraction=1e-4",
           "bundles.seed=1", "bundles.contact=false",   # rigid rods, each on its own
           "numerics.foam.compaction=false"]      # the rods' stretching rate is -hdot/h
BUNDLES, SEGMENTS, SEGMENT = 200, 10, 2.5e-3

pytestmark = pytest.mark.skipif(not (ROOT / "build" / "bin" / "smcFoam").exists(),
                                reason="smcFoam is not built (./Alltest builds it)")


def aligned_bundles(path: Path) -> None:
    """BUNDLES straight bundles along x, centres in the charge away from its front."""
    rng = np.random.default_rng(3)
    rows = []
    for b in range(BUNDLES):
        xc, zc = rng.uniform(0.02, 0.10), rng.uniform(1e-3, 3.5e-3)
        for k in range(SEGMENTS + 1):
            rows.append((b, k, xc + (k - SEGMENTS / 2) * SEGMENT, 0.025, zc, 1, 0))
    np.savetxt(path, np.array(rows), delimiter=",", comments="",
               header="bundle,node,x,y,z,sheet,tagged",
               fmt=["%d", "%d", "%.12g", "%.12g", "%.12g", "%d", "%d"])


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """press.dat (and bundles.dat) of the squeeze without bundles, one-way and two-way."""
    out = {}
    # "none_<c>": the same case without its bundles (the orientation-tensor fiber stress is
    # off with two-way coupled bundles and on with one-way, build.fiber_stress_ratio)
    for run in ("none_one_way", "none_two_way", "one_way", "two_way"):
        coupling = run.removeprefix("none_")
        d = tmp_path_factory.mktemp("coupling") / run
        case = load_case(CASE, [*SQUEEZE, f"bundles.coupling={coupling}",
                                *(CONVERGED if run == "two_way" else [])])
        build_case(case, d)
        if run.startswith("none"):
            (d / "constant" / "bundleProperties").unlink()
        else:
            aligned_bundles(d / "constant" / "bundles.csv")
        run_case(d, progress=False)
        bundles = d / "postProcessing" / "bundles.dat"
        out[run] = (case, read_press_dat(d / "postProcessing" / "press.dat"),
                         np.loadtxt(bundles) if bundles.exists() else None, d)
    return out


def test_one_way_bundles_leave_the_matrix_alone(runs):
    _, none, _, _ = runs["none_one_way"]
    _, one, b, _ = runs["one_way"]
    assert np.array_equal(none["t"], one["t"])
    assert np.max(np.abs(one["F"] / none["F"] - 1)) < 1e-9
    assert np.all(b[:, 6:9] == 0)                           # no reaction one-way


def test_drag_of_rigid_rods_in_extension(runs):
    """One-way power against the exact rigid-rod dissipation, and lengths within 1 %."""
    case, press, b, d = runs["one_way"]
    text = (d / "constant" / "bundleProperties").read_text()
    c_par = float(text.split("\ndragParallel")[1].split(";")[0])
    eta = case.material.viscosity.D1 / 2
    t = b[:, 0]
    D = -np.interp(t, press["t"], press["hdot"]) / np.interp(t, press["t"], press["h"])
    exact = BUNDLES * eta * c_par * D**2 * SEGMENT**3 * SEGMENTS * (SEGMENTS**2 - 1) / 12
    ratio = b[:, 5] / exact
    print(f"one-way power / rigid rods: {ratio.min():.4f} .. {ratio.max():.4f}")
    assert np.all(np.abs(ratio - 1) < 0.01)
    assert b[:, 1].max() < 0.01


def test_two_way_press_pays_the_bundles_work(runs):
    """dF hdot/widthScale within 1 % of P; the matrix gets the opposite of the drag."""
    _, none, _, _ = runs["none_two_way"]
    case, two, b, _ = runs["two_way"]
    width = case.geometry.tool_width / case.numerics.foam.strip_width
    t = b[:, 0]
    late = t > t[0]                    # the reaction acts from the second step on
    dF = (np.interp(t, two["t"], two["F"]) - np.interp(t, none["t"], none["F"])) / width
    work = dF * -np.interp(t, two["t"], two["hdot"])
    ratio = work[late] / b[late, 5]
    print(f"two-way: press work of the bundles / their dissipation {ratio.min():.4f} .. "
          f"{ratio.max():.4f}; force {dF[late].mean() * width:.0f} N on "
          f"{np.interp(0.02, none['t'], none['F']):.0f} N")
    assert np.all(np.abs(ratio - 1) < 0.01)
    drag, reaction = b[:, 2:5], b[:, 6:9]
    scale = b[:, 5].max() / np.abs(two["hdot"]).max()        # N, a segment drag's order
    assert np.max(np.abs(drag + reaction)) < 1e-9 * scale


def test_post_writes_the_bundle_results(runs):
    """foamsmc post on the two-way run: the bundles' orientation over time and on the cells
    (length-weighted), their volume on the cells equal to theirs, their top view and VTU."""
    from foamsmc.foam.bundle_results import read_csv
    from foamsmc.foam.post import post_case
    from foamsmc.tables import read_csv as read_table

    case, press, _, d = runs["two_way"]
    out = post_case(d)
    series = read_table(out / "bundles_timeseries.csv")
    assert series["t_s"][0] == 0 and series["t_s"][-1] == pytest.approx(press["t"][-1])
    # rods along the stretching direction stay along it, inextensible
    assert np.all(series["Axx"] > 1 - 1e-9)
    assert np.abs(series["total_length_m"] / series["total_length_m"][0] - 1).max() < 1e-6
    cells = read_table(out / "bundles_cells.csv")
    last = read_csv(d / f"{press['t'][-1]:g}" / "bundles.csv", case.material.fibers.bundle_area)
    from foamsmc.foam.build import Mesh
    h = press["h"][-1]
    volumes = Mesh.from_case(case).volumes() * h / case.geometry.stack_height
    assert np.sum(cells["fiber_fraction"] * volumes) == pytest.approx(last.fiber_volume(),
                                                                       rel=1e-9)
    weight = cells["fiber_fraction"] * volumes
    assert np.sum(weight * cells["Axx"]) / weight.sum() == pytest.approx(series["Axx"][-1],
                                                                          rel=1e-9)
    assert (out / "bundles_top.png").stat().st_size > 10_000
    assert (out / f"bundles_{press['t'][-1]:g}.vtu").is_file()
    text = (out / "summary.txt").read_text()
    assert f"{BUNDLES} at t =" in text and "x the matrix" in text


def test_case_with_bundles_through_build_case_allrun_and_post(tmp_path):
    """The tiny strip with the card's whole bundle population (~14 000 bundles, two-way,
    tagged second sheet) as a user runs it: build-case, DIR/Allrun, post. The bundles carry
    the fiber stress (the orientation-tensor one is off), stay between the molds, keep
    their lengths and do not interpenetrate more than they started; post puts their volume
    on the cells."""
    import subprocess

    from foamsmc.foam.bundle_results import read_csv
    from foamsmc.cli import main
    from foamsmc.foam.build import Mesh
    from foamsmc.tables import read_csv as read_table

    d = tmp_path / "bundles"
    sets = ["bundles.seed=1", "bundles.tagged=[2]", "output.max_time=10 ms",
            "numerics.foam.write_interval=5 ms"]
    assert main(["build-case", str(CASE), "-o", str(d),
                 *[a for s in sets for a in ("--set", s)]]) == 0
    assert "eta2Ratio       0;" in (d / "constant" / "orientationProperties").read_text()
    proc = subprocess.run([str(d / "Allrun")], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr + (d / "log.smcFoam").read_text()[-3000:]
    assert main(["post", str(d), "--no-oned"]) == 0
    case = load_case(d / "case.yaml")
    press = read_press_dat(d / "postProcessing" / "press.dat")
    series = read_table(d / "results" / "bundles_timeseries.csv")
    assert len(series["t_s"]) >= 3 and series["t_s"][-1] == pytest.approx(0.01)
    last = read_csv(d / "0.01" / "bundles.csv", case.material.fibers.bundle_area)
    assert last.count > 10_000 and last.tagged.sum() > 0.2 * last.count
    h = press["h"][-1]
    z = last.nodes[:, 2]
    assert z.min() >= 0 and z.max() <= h                          # between the molds
    b = read_dat(d / "postProcessing" / "bundles.dat")
    assert b["lengthError"].max() < 0.01                          # lengths within 1 %
    # contact (on by default): the random stack's overlaps tolerated, none deepened by more
    # than 10 % of 2R
    assert b["contacts"].min() > 0.5 * b["toleratedContacts"][0] > 1e5
    assert b["deepContacts"].max() == 0
    cells = read_table(d / "results" / "bundles_cells.csv")
    volumes = Mesh.from_case(case).volumes() * h / case.geometry.stack_height
    inside = np.sum(cells["fiber_fraction"] * volumes)
    assert inside == pytest.approx(last.fiber_volume(), rel=0.01)  # a few cut at the sides
    assert "CPU seconds" in (d / "results" / "summary.txt").read_text()


def test_two_ranks_move_the_coupled_bundles_as_one(runs, tmp_path):
    """The two-way run decomposed on 2 ranks: the same press force and the same bundles as
    the serial run (segment positions within 1 % of a segment length)."""
    from foamsmc.foam.bundle_results import read_csv

    case, serial, _, ds = runs["two_way"]
    d = tmp_path / "two_ranks"
    build_case(load_case(CASE, [*SQUEEZE, *CONVERGED, "bundles.coupling=two_way",
                                "numerics.foam.processors=2"]), d)
    aligned_bundles(d / "constant" / "bundles.csv")
    run_case(d, progress=False)
    par = read_press_dat(d / "postProcessing" / "press.dat")
    assert (d / "postProcessing" / "bundles.dat").is_file()
    errF = np.abs(np.interp(serial["t"], par["t"], par["F"]) / serial["F"] - 1).max()
    t = f"{serial['t'][-1]:g}"
    a = read_csv(ds / t / "bundles.csv", 1.0).nodes
    b = read_csv(d / t / "bundles.csv", 1.0).nodes
    dx = np.abs(a - b).max()
    print(f"\n2 ranks vs serial, two-way: force {errF:.1e}, nodes {dx:.1e} m apart")
    # the outer iterations converge on the rods' stiffness from one side: at the default
    # force_tolerance 1e-3 each run stops up to 3.5e-3 short, at 1e-4 1e-3 (1e-5: the same)
    assert errF < 2e-3
    assert dx < 0.01 * SEGMENT


@pytest.fixture(scope="module")
def compacting(tmp_path_factory):
    """press.dat of the tiny strip as the card has it (compacting, shear-thinning, hot molds,
    friction) over 10 ms: with its full bundle population two-way (no contact) and without."""
    out = {}
    for run in ("matrix", "bundles"):
        d = tmp_path_factory.mktemp("compacting") / run
        case = load_case(CASE, ["bundles.seed=1", "bundles.contact=false",
                                "output.max_time=10 ms"])
        build_case(case, d)
        if run == "matrix":           # the same case, no fiber stress (build.fiber_stress_ratio)
            (d / "constant" / "bundleProperties").unlink()
        run_case(d, progress=False)
        out[run] = read_press_dat(d / "postProcessing" / "press.dat")
    return out


def test_two_way_bundles_stiffen_a_compacting_charge(compacting):
    """The bundles' drag acts on the matrix a step late and is stiff (~700 times the paste's
    viscosity), so what the flow changes in their tension over the step is taken with the
    step (bundleCloud::reaction). They add resistance: the press force is the matrix's alone or
    more at every step (within 2 %), 5 % more at 10 ms, and it rises as smoothly. (Held to its last velocity by an implicit
    drag -K (U - U^n) instead, the charge pushed with 0.29 of the matrix's force at 10 ms.)"""
    matrix, bundles = compacting["matrix"], compacting["bundles"]
    ratio = bundles["F"] / np.interp(bundles["t"], matrix["t"], matrix["F"])
    print(f"\ncompacting strip, two-way bundles / matrix alone: {ratio.min():.4f} .. "
          f"{ratio.max():.4f}, {ratio[-1]:.4f} at {bundles['t'][-1] * 1e3:.0f} ms "
          f"({bundles['F'][-1]:.0f} N)")
    # (0.9915 on the first coupled step: the drag of the first, still settling, flow)
    assert ratio.min() > 0.98
    assert ratio[-1] > 1.05
    assert np.all(np.diff(bundles["F"]) > 0)


def test_resumed_bundles_continue_the_coupling(tmp_path):
    """A run with two-way bundles stopped at 5 ms and resumed is the uninterrupted run to 1e-7
    in force, gap and sensor pressures, step for step: the last step's reaction comes back
    from <time>/bundleF etc. (without it the resumed run's first step has no bundle reaction:
    1.8 % low at 10 ms), the solver's uncut time step from uniform/pressState, the mixture
    viscosity the mold friction first sees from <time>/mu (computed afresh from the
    written velocity instead, the sensors were 6e-6 off)."""
    sets = ["bundles.seed=1", "bundles.contact=false", "numerics.foam.write_interval=5 ms"]
    whole, part = tmp_path / "whole", tmp_path / "part"
    build_case(load_case(CASE, [*sets, "output.max_time=10 ms"]), whole)
    build_case(load_case(CASE, [*sets, "output.max_time=5 ms"]), part)
    run_case(whole, progress=False)
    run_case(part, progress=False)
    assert (part / "0.005" / "bundleF").is_file()
    cd = part / "system" / "controlDict"
    cd.write_text(cd.read_text().replace("endTime         0.005;", "endTime         0.01;"))
    run_case(part, resume=True, progress=False)
    a = read_press_dat(whole / "postProcessing" / "press.dat")
    b = read_press_dat(part / "postProcessing" / "press.dat")
    assert b["t"][-1] == pytest.approx(0.01) and "last step's reaction read" in (
        part / "log.smcFoam").read_text()
    late = a["t"] > 0.005 + 1e-9
    err = {k: np.abs(np.interp(a["t"][late], b["t"], b[k]) / a[k][late] - 1).max()
           for k in ["F", "h"] + [k for k in a if k.startswith("p_")]}
    print("\nresumed at 5 ms against the whole run, two-way bundles: "
          + ", ".join(f"{k} {v:.1e}" for k, v in err.items()))
    # the same steps (the solver's uncut step comes back from uniform/pressState: before, the
    # resumed run took other steps after the restart and its force was 1 % off)
    assert np.allclose(b["t"][-len(a["t"][late]):], a["t"][late], rtol=1e-9)
    assert max(err.values()) < 1e-7
    # bundles.dat keeps the steps before the restart, as press.dat does
    wb = read_dat(whole / "postProcessing" / "bundles.dat")
    pb = read_dat(part / "postProcessing" / "bundles.dat")
    before = wb["t"][wb["t"] <= 0.005 + 1e-9]
    assert np.array_equal(pb["t"][:len(before)], before) and pb["t"][-1] == pytest.approx(0.01)
    assert np.all(np.diff(pb["matrixSeconds"]) >= 0)

    # without the bundles of its start time a resumed run stops and says why
    (part / "0.01" / "bundles.csv").unlink()
    cd.write_text(cd.read_text().replace("endTime         0.01;", "endTime         0.015;"))
    with pytest.raises(FoamRunError):
        run_case(part, resume=True, progress=False)
    assert '0.01/bundles.csv" is missing' in (part / "log.smcFoam").read_text()
