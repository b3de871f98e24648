"""Bad run folders and run results are refused like every bad input (docs/refuses.md): exit
code 2, a message naming the file and the line or key and what was expected, no traceback,
nothing written. One family per test: field files that do not fit the mesh or are not finite
(post, export), press.dat out of time order or with impossible values (post), timeseries.csv
with empty times or forces (compare).

The run folders are made up: the tiny strip built and meshed (blockMesh), with a write time
and a press.dat written here; the solver is not run.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from foamsmc.cli import main
from foamsmc.errors import InputError
from foamsmc.foam.pressdat import read_press_dat

ROOT = Path(__file__).resolve().parent.parent
CELLS = 240                                       # tiny_strip: 40 x 1 x 6
needs_openfoam = pytest.mark.skipif(not Path("/usr/bin/blockMesh").exists(),
                                    reason="OpenFOAM (blockMesh) is not installed")


def field(cls: str, name: str, internal: str) -> str:
    return (f"FoamFile {{ version 2.0; format ascii; class {cls}; object {name}; }}\n"
            "dimensions [0 0 0 0 0 0 0];\n"
            f"internalField {internal};\n"
            'boundaryField { ".*" { type zeroGradient; } }\n')


def scalars(values) -> str:
    return f"nonuniform List<scalar> {len(values)}\n(\n" + "\n".join(
        f"{v:g}" for v in values) + "\n)"


def tensors(rows) -> str:
    return f"nonuniform List<symmTensor> {len(rows)}\n(\n" + "\n".join(
        "(" + " ".join(f"{v:g}" for v in r) + ")" for r in rows) + "\n)"


HEADER = "# t h hdot F mode smcMass smcOut Axx Ayy Axy X p_P1 p_P2 p_P3 p_P4 p_P5\n"


def line(t: float, F: float | None = None, mode: str = "velocity", mass: float = 0.45,
         h: float | None = None, X: float = 0.16) -> str:
    F = 1e5 * t if F is None else F
    h = 0.0045 - 1e-3 * t if h is None else h
    return (f"{t:.10g} {h:.10g} -0.001 {F:.10g} {mode} {mass:g} 0 0.5 0.5 0 {X:g} "
            "1e5 1e5 1e5 1e5 1e5\n")


STEPS = [line(t) for t in np.round(np.arange(0, 0.0501, 0.0025), 6)]    # 21 lines, 2 .. 22


@pytest.fixture(scope="module")
def meshed(tmp_path_factory):
    """The tiny strip built and meshed, no time after 0."""
    from foamsmc.config.case import load_case
    from foamsmc.foam import build_case
    from foamsmc.foam.environment import foam_command
    d = build_case(load_case(ROOT / "tests" / "cases" / "tiny_strip.yaml"),
                   tmp_path_factory.mktemp("rr") / "case")
    foam_command(["blockMesh"], d, "log.blockMesh")
    return d


@pytest.fixture
def run(meshed, tmp_path):
    """A finished run of the tiny strip as smcFoam leaves it: a write time 0.05 with A and
    alpha.smc, press.dat and the solver's log."""
    d = tmp_path / "run"
    shutil.copytree(meshed, d)
    (d / "0" / "alpha.smc").write_text(field("volScalarField", "alpha.smc",  # as setFields
                                             scalars(np.arange(CELLS) % 40 < 30)))
    (d / "0.05").mkdir()
    (d / "0.05" / "alpha.smc").write_text(field("volScalarField", "alpha.smc",
                                                scalars(np.ones(CELLS))))
    (d / "0.05" / "A").write_text(field("volSymmTensorField", "A",
                                        tensors([(0.6, 0, 0, 0.4, 0, 0)] * CELLS)))
    (d / "postProcessing").mkdir()
    (d / "postProcessing" / "press.dat").write_text(HEADER + "".join(STEPS))
    (d / "log.smcFoam").write_text("Time = 0.05\n\nEnd\n")
    return d


def tree(root: Path) -> dict:
    """Every file under ``root`` with its size and modification time."""
    return {p.relative_to(root).as_posix(): (p.stat().st_size, p.stat().st_mtime_ns)
            for p in sorted(root.rglob("*"))}


def refused(argv: list[str], capfd, *expect: str) -> str:
    """``foamsmc argv`` exits with 2 and a message holding ``expect`` and no traceback (main
    turns only InputError into exit code 2: anything else is raised here)."""
    assert main(argv) == 2
    err = capfd.readouterr().err
    assert "Traceback" not in err and " ERR| " not in err, err       # VTK's reader's errors
    for e in expect:
        assert e in err, err
    return err


# ---------------------------------------------------------------- field files (post, export)
BAD_FIELDS = {
    "three values": ("alpha.smc", field("volScalarField", "alpha.smc",
                                        "nonuniform List<scalar> 3 (1 1 1)"),
                     "3 values for the mesh's 240 cells"),
    "one cell short": ("alpha.smc", field("volScalarField", "alpha.smc",
                                          scalars(np.ones(CELLS - 1))),
                       "239 values for the mesh's 240 cells"),
    "vectors in a scalar field": ("alpha.smc", field(
        "volScalarField", "alpha.smc", f"nonuniform List<vector> {CELLS} ("
        + " ".join(["(1 0 0)"] * CELLS) + ")"), "a volScalarField has 1 per cell"),
    "cut off": ("A", field("volSymmTensorField", "A", tensors(
        [(0.6, 0, 0, 0.4, 0, 0)] * CELLS))[:1500], "the file is cut off"),
    "more values than its count": ("alpha.smc", field(
        "volScalarField", "alpha.smc", f"nonuniform List<scalar> {CELLS} ("
        + " ".join(["1"] * (CELLS + 1)) + ")"), "List<scalar> 240 holds 241 values"),
    "a list shorter than its count": ("alpha.smc", field(
        "volScalarField", "alpha.smc", f"nonuniform List<scalar> {CELLS} (1 1 1)"),
        "internalField"),
    "nan in a cell": ("A", field("volSymmTensorField", "A", tensors(
        [(0.6, 0, 0, 0.4, 0, 0)] * 7 + [(np.nan, 0, 0, 0.5, 0, 0)]
        + [(0.6, 0, 0, 0.4, 0, 0)] * (CELLS - 8))), "cell 7 is not a finite number"),
    "uniform nan": ("A", field("volSymmTensorField", "A", "uniform (nan 0 0 0.5 0 0)"),
                    "not a finite number"),
    "uniform inf": ("alpha.smc", field("volScalarField", "alpha.smc", "uniform inf"),
                    "not a finite number"),
    "five components": ("A", field("volSymmTensorField", "A", "uniform (0.5 0 0 0.5 0)"),
                        "internalField: expected numbers"),
    "vectors in a tensor field": ("A", field(
        "volSymmTensorField", "A", f"nonuniform List<vector> {CELLS} ("
        + " ".join(["(1 0 0)"] * CELLS) + ")"), "a volSymmTensorField has 6 per cell"),
    "a word": ("alpha.smc", field("volScalarField", "alpha.smc", "uniform banana"),
               "internalField"),
}


@pytest.mark.parametrize("bad", list(BAD_FIELDS))
def test_field_files_that_do_not_fit_the_mesh_are_refused_naming_the_file(tmp_path, bad):
    name, text, expect = BAD_FIELDS[bad]
    from foamsmc.foam.fields import read_internal_field
    (tmp_path / name).write_text(text)
    with pytest.raises(InputError) as e:
        read_internal_field(tmp_path / name, CELLS)
    assert str(e.value).startswith(f"{tmp_path / name}: ") and expect in str(e.value)


@needs_openfoam
@pytest.mark.parametrize("bad", ["three values", "cut off", "vectors in a scalar field",
                                 "nan in a cell", "uniform nan"])
def test_post_and_export_refuse_fields_that_do_not_fit_the_mesh(run, capfd, bad):
    name, text, expect = BAD_FIELDS[bad]
    (run / "0.05" / name).write_text(text)
    before = tree(run)
    refused(["post", str(run), "--no-oned"], capfd, f"{run / '0.05' / name}: ", expect)
    refused(["export", str(run), "-o", str(run.parent / "x.vtu")], capfd,
            f"{run / '0.05' / name}: ", expect)
    if bad == "three values":                      # the default output, the other format
        refused(["export", str(run), "--format", "abaqus"], capfd, expect)
    assert tree(run) == before                     # no results/, case.foam untouched
    assert not (run.parent / "x.vtu").exists()


@needs_openfoam
def test_a_good_run_is_posted_and_exported(run, capfd):
    """The checks refuse what is wrong only: the same run with sound fields is read, a
    uniform field in 0/ too, and the air report still skips a mesh that is not case.yaml's."""
    from foamsmc.foam.export import read_orientation
    assert main(["post", str(run), "--no-oned"]) == 0
    assert (run / "results" / "orientation.png").is_file()
    assert main(["export", str(run), "-o", str(run.parent / "x.vtu")]) == 0
    assert (run.parent / "x.vtu").stat().st_size > 1000
    capfd.readouterr()
    mesh = read_orientation(run, "0")              # 0/A uniform, 0/alpha.smc a list
    assert mesh.cell_data["A"][0].shape == (CELLS, 3, 3)


@needs_openfoam
def test_the_air_report_checks_its_field_too(run, capfd):
    """post's air report reads alpha.smc at the last write time (here one without A, after
    the orientation's): checked against the mesh like every field read."""
    f = run / "postProcessing" / "press.dat"
    f.write_text(HEADER + "".join(line(t, X=0.2 if t > 0.04 else 0.16)
                                  for t in np.round(np.arange(0, 0.0501, 0.0025), 6)))
    (run / "0.075").mkdir()
    (run / "0.075" / "alpha.smc").write_text(field("volScalarField", "alpha.smc",
                                                   scalars(np.ones(CELLS // 2))))
    refused(["post", str(run), "--no-oned"], capfd, f"{run / '0.075' / 'alpha.smc'}: ",
            "120 values for the mesh's 240 cells")
    assert not (run / "results").exists()


def test_field_files_are_checked_by_the_field_class(tmp_path):
    """read_internal_field on its own: uniform and nonuniform told apart by the file, not
    by the number of values (a list of 3 scalars is not a vector), sizes and finiteness."""
    from foamsmc.foam.fields import mesh_cells, read_internal_field
    f = tmp_path / "f"
    f.write_text(field("volScalarField", "f", "nonuniform List<scalar> 3 (1 2 3)"))
    assert read_internal_field(f).tolist() == [1, 2, 3]
    assert read_internal_field(f, 3).tolist() == [1, 2, 3]
    with pytest.raises(InputError, match=r"/f: internalField: 3 values for the mesh's 6 cells"):
        read_internal_field(f, 6)
    f.write_text(field("volVectorField", "f", "uniform (1 2 3)"))
    assert read_internal_field(f, 2).shape == (2, 3)
    f.write_text(field("volVectorField", "f", "nonuniform List<scalar> 3 (1 2 3)"))
    with pytest.raises(InputError, match="a volVectorField has 3 per cell"):
        read_internal_field(f, 3)
    f.write_text(field("volScalarField", "f", "nonuniform List<scalar> 3 (1 -inf 3)"))
    with pytest.raises(InputError, match="cell 1 is not a finite number"):
        read_internal_field(f)
    mesh = tmp_path / "constant" / "polyMesh"
    mesh.mkdir(parents=True)
    (mesh / "owner").write_text("FoamFile { version 2.0; format ascii; class labelList; "
                                "object owner; }\n4 (0 0 1 2)\n")
    (mesh / "neighbour").write_text("FoamFile { version 2.0; format ascii; class labelList; "
                                    "object neighbour; }\n2 (1 3)\n")
    assert mesh_cells(tmp_path) == 4               # without OpenFOAM's nCells note
    (mesh / "owner").write_text('FoamFile { note "nPoints:8 nCells:7 nFaces:6"; }\n')
    assert mesh_cells(tmp_path) == 7


WRONG_FIELDS = {
    "A as vectors": ("A", field("volVectorField", "A", "uniform (1 0 0)"),
                     "declares class volVectorField; expected class volSymmTensorField"),
    "A as scalars": ("A", field("volScalarField", "A", scalars(np.full(CELLS, 0.5))),
                     "declares class volScalarField; expected class volSymmTensorField"),
    "alpha.smc as vectors": ("alpha.smc", field("volVectorField", "alpha.smc",
                                                "uniform (1 0 0)"),
                             "declares class volVectorField; expected class volScalarField"),
    "A not an orientation": ("A", field("volSymmTensorField", "A", tensors(
        [(0.6, 0, 0, 0.4, 0, 0)] * 5 + [(5, 0, 0, -3, 0, 0)]
        + [(0.6, 0, 0, 0.4, 0, 0)] * (CELLS - 6))),
        "the value of cell 5 is not an orientation tensor"),
    "A uniform, trace 2": ("A", field("volSymmTensorField", "A", "uniform (1 0 0 1 0 0)"),
                           "the uniform value is not an orientation tensor (trace 2"),
}


@needs_openfoam
@pytest.mark.parametrize("bad", list(WRONG_FIELDS))
def test_fields_of_another_class_or_not_orientations_are_refused(run, capfd, bad):
    """Each field smcFoam writes has its class (A a volSymmTensorField, alpha.smc a
    volScalarField): a file declaring another is refused, naming the class found and the one
    expected, and A's values must be orientation tensors (trace 1, eigenvalues in [0, 1])."""
    name, text, expect = WRONG_FIELDS[bad]
    (run / "0.05" / name).write_text(text)
    before = tree(run)
    refused(["post", str(run), "--no-oned"], capfd, f"{run / '0.05' / name}: ", expect)
    refused(["export", str(run), "-q", "-o", str(run.parent / "x.vtu")], capfd,
            f"{run / '0.05' / name}: ", expect)
    assert tree(run) == before
    assert not (run.parent / "x.vtu").exists()


def test_orientations_within_the_solvers_round_off_are_taken(tmp_path):
    from foamsmc.foam.fields import read_internal_field
    f = tmp_path / "A"
    f.write_text(field("volSymmTensorField", "A", tensors(
        [(0.6002, 0, 0, 0.4, 0, 0), (1.0005, 0, 0, 0, 0, -0.0004), (1 / 3, 0, 0, 1 / 3, 0,
                                                                    1 / 3)])))
    assert read_internal_field(f, 3).shape == (3, 6)


@needs_openfoam
def test_the_fields_are_checked_before_vtk_without_the_owners_note(run, capfd):
    """Without OpenFOAM's nCells note in constant/polyMesh/owner the cell count comes from
    the largest owner / neighbour label: the fields are still checked before VTK reads them."""
    from foamsmc.foam.fields import mesh_cells
    owner = run / "constant" / "polyMesh" / "owner"
    owner.write_text("".join(ln for ln in owner.read_text().splitlines(keepends=True)
                             if "nCells" not in ln))
    assert mesh_cells(run) == CELLS
    name, text, expect = BAD_FIELDS["three values"]
    (run / "0.05" / name).write_text(text)
    refused(["export", str(run), "-q", "-o", str(run.parent / "x.vtu")], capfd,
            f"{run / '0.05' / name}: ", expect)
    assert not (run.parent / "x.vtu").exists()


@needs_openfoam
def test_export_names_a_time_that_is_no_folder_and_a_missing_mesh(run, capfd):
    shutil.rmtree(run / "0.05")
    (run / "0.05").write_text("")
    argv = ["export", str(run), "-q", "-o", str(run.parent / "x.vtu")]
    err = refused(argv + ["--time", "0.05"], capfd, f"{run / '0.05'}: ", "--time 0.05",
                  "0.05 is not a write time folder")
    assert "run the case first" not in err
    shutil.rmtree(run / "constant" / "polyMesh")
    err = refused(argv + ["--time", "0"], capfd, f"{run}: ", "constant/polyMesh is missing")
    assert "run the case first" not in err
    assert not (run.parent / "x.vtu").exists()


@needs_openfoam
def test_a_part_mesh_with_an_undefined_node_is_refused_naming_element_and_node(run, capfd):
    m = run.parent / "m.inp"
    m.write_text("*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n*ELEMENT, TYPE=C3D8\n1, 1, 2, 3, 4, 5, 6, 7, 8\n")
    refused(["export", str(run), "-q", "--map", str(m), "-o", str(run.parent / "y.vtu")],
            capfd, f"{m}: ", "line 5: element 1 refers to node 3, which is not defined")
    assert not (run.parent / "y.vtu").exists()


# ---------------------------------------------------------------- press.dat (post)
def press(tmp_path: Path, lines: list[str]) -> Path:
    f = tmp_path / "press.dat"
    f.write_text(HEADER + "".join(lines))
    return f


# (the lines, the line refused, what the message says); data lines are 2 .. 22; the run
# wrote the times 0 and 0.05
BAD_PRESS = {
    "reverse order": (STEPS[::-1], 3, "does not go on increasing"),
    "one line appended with an earlier time": (
        STEPS + [line(0.0225, F=9e9, mode="force")], 23, "does not go on increasing"),
    "one line out of order in between": (
        STEPS[:8] + [line(0.005, F=7)] + STEPS[8:], 10, "no write time after 0 to resume"),
    "two lines swapped": (STEPS[:4] + [STEPS[5], STEPS[4]] + STEPS[6:], 7,
                          "no write time after 0 to resume"),
    "before the first line": (STEPS[4:] + STEPS[:3], 19, "before the first line"),
    "the last time again with other values": (STEPS + [line(0.05, F=1)], 23,
                                              "with other values"),
    "unknown mode": (STEPS[:5] + [line(0.0125, mode="banana")] + STEPS[6:], 7,
                     "column 'mode': 'banana', expected velocity or force"),
    "zero mass": ([line(t, mass=0) for t in (0, 0.01, 0.02)], 2, "column 'smcMass': 0"),
    "negative mass": (STEPS[:3] + [line(0.0075, mass=-1)] + STEPS[4:], 5, "'smcMass'"),
    "negative gap": (STEPS[:3] + [line(0.0075, h=-0.004)] + STEPS[4:], 5, "column 'h'"),
    "velocity after force": (STEPS[:3] + [line(0.0075, mode="force")] + STEPS[4:], 6,
                             "velocity control after force control"),
}


@pytest.mark.parametrize("bad", list(BAD_PRESS))
def test_press_dat_out_of_order_or_impossible_is_refused_with_the_line(tmp_path, bad):
    lines, n, expect = BAD_PRESS[bad]
    f = press(tmp_path, lines)
    with pytest.raises(InputError) as e:
        read_press_dat(f, write_times=[0.0, 0.05])
    assert str(e.value).startswith(f"{f}:{n}: ") and expect in str(e.value), str(e.value)


def test_a_resumed_runs_lines_supersede_the_earlier_ones(tmp_path):
    """What a restart writes is kept as one history: resumed from a write time, the steps
    after it again (the earlier run's lines from that time on superseded), also when it
    stopped before the earlier end, or repeats the one step written after the write time,
    or takes other steps (smcFoam's maxDeltaTFilled once the tool is full); a line written
    twice with the same values is harmless."""
    t = np.round(np.arange(0, 0.0501, 0.0025), 6)
    again = [line(x, F=2e5 * x) for x in t if x > 0.025]             # resumed from 0.025
    longer = [line(x, F=3e5 * x) for x in (0.0335, 0.0485, 0.0635)]   # from 0.025 too
    for lines, F_last, n in (
            (STEPS + again, 1e4, 21),                                # past the first end
            (STEPS + again[:3], 2e5 * t[13], 14),                    # stopped before it
            (STEPS + [line(0.05, F=77), line(0.0525)], 5250, 22),    # one step after 0.05
            (STEPS + longer, 3e5 * 0.0635, 17),                      # longer steps
            (STEPS[:5] + [STEPS[4]] + STEPS[5:], 5000, 21)):         # a line twice
        for times in (None, [0.0, 0.025, 0.05]):      # a file alone, one of a run
            d = read_press_dat(press(tmp_path, lines), write_times=times)
            assert len(d["t"]) == n and np.all(np.diff(d["t"]) > 0)
            assert d["F"][-1] == pytest.approx(F_last)


@needs_openfoam
def test_post_refuses_a_press_dat_it_would_have_cut(run, capfd):
    """The example of the report: a line appended with an earlier time cut the history to
    that time and reported its 9 000 000 kN as the peak force."""
    f = run / "postProcessing" / "press.dat"
    f.write_text(f.read_text() + line(0.0225, F=9e9, mode="force"))
    before = tree(run)
    err = refused(["post", str(run), "--no-oned"], capfd, f"{f}:23: ")
    assert "9000000" not in err and tree(run) == before


@needs_openfoam
def test_post_tells_a_restart_from_a_line_out_of_order_by_the_write_times(run, capfd):
    """In a run folder a restart must start at a write time, within the case's largest time
    step (controlDict's maxDeltaT, 2.5 ms for the tiny strip) after it: with a write time at
    25 ms, a line 10 ms after it between two in order is refused, a resumed run from it
    (here with other forces) is read."""
    (run / "0.025").mkdir()
    f = run / "postProcessing" / "press.dat"
    isolated = STEPS[:17] + [line(0.035, F=7)] + STEPS[17:]             # between 40 and 42.5 ms
    f.write_text(HEADER + "".join(isolated))
    refused(["post", str(run), "--no-oned"], capfd, f"{f}:19: ", "more than a time step",
            "write time 0.025 s")
    resumed = STEPS + [line(x, F=2e5 * x) for x in (0.0275, 0.03, 0.0325)]
    f.write_text(HEADER + "".join(resumed))
    d = read_press_dat(f)
    assert d["F"][-1] == pytest.approx(6500) and len(d["t"]) == 14


# ---------------------------------------------------------------- timeseries.csv (compare)
@pytest.mark.parametrize("content, n, expect", [
    ("t_s,F_kN\n0.0,1\n,2\n0.2,4\n", 3, "column 't_s': empty, expected the time"),
    ("t_s,F_kN,h_mm\n0.0,,4.5\n0.1,,4.4\n", 2, "column 'F_kN': empty, expected a number on "
     "every line (the whole column is empty)"),
    ("t_s,t_rel_s,F_kN\n0.0,,1\n0.1,,\n", 3, "column 'F_kN': empty"),
    ("# a comment\nt,F\n\n0.0,1\n0.0,2\n", 5, "the time does not increase"),   # older header
    ("t,F\n0.0,1\n,5\n", 3, "column 't': empty"),
])
def test_compare_refuses_empty_times_and_forces(tmp_path, capfd, content, n, expect):
    f = tmp_path / "timeseries.csv"
    f.write_text(content)
    refused(["compare", str(f), "-o", str(tmp_path / "cmp")], capfd, f"{f}:{n}: ", expect)
    assert not (tmp_path / "cmp").exists()


def test_compare_still_takes_empty_cells_where_a_run_has_no_value(tmp_path):
    """t_rel before the switch (or never) and columns a run lacks stay empty."""
    from foamsmc.compare import load_frame, metrics
    f = tmp_path / "timeseries.csv"
    f.write_text("t_s,t_rel_s,F_kN,X_mm\n0.0,,1,\n0.1,0,2,\n0.2,0.1,3,\n")
    m = metrics(load_frame(f))
    assert m["switch (s after contact)"] == 0.1 and m["peak force (kN)"] == 3
