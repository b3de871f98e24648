"""What the fits, the CSV reader and the output checks refuse (docs/refuses.md), one family a
test: exit code 2, the file and the key/option/line named, no traceback, nothing written, and
the check made before any work (the work itself is replaced by a function that fails the test).
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np
import pytest

from foamsmc.cli import build_parser, main
from foamsmc.errors import InputError

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "data"
TINY = ROOT / "tests" / "cases" / "tiny_strip.yaml"
CARD = ROOT / "foamsmc" / "cards" / "UPPH-GF-SMC.yaml"


def _run(argv, capsys) -> tuple[int, str]:
    """main's exit code (argparse's refusals too) and stderr."""
    try:
        code = main([str(a) for a in argv])
    except SystemExit as exc:
        code = int(exc.code)
    err = capsys.readouterr().err
    assert "Traceback" not in err, err
    return code, err


def _tree(root: Path) -> dict:
    return {p.relative_to(root).as_posix(): (p.read_bytes() if p.is_file() else None)
            for p in sorted(root.rglob("*"))}


def _refused(argv, capsys, root: Path, *expect: str) -> str:
    before = _tree(root)
    code, err = _run(argv, capsys)
    assert code == 2, err
    for e in expect:
        assert e in err, err
    assert _tree(root) == before, "something was written or removed"
    return err


# ---------------------------------------------------------------- 1. CSV cells
def test_a_csv_cell_over_the_field_limit_is_refused_with_the_file_and_line(tmp_path, capsys):
    from foamsmc.tables import read_csv
    f = tmp_path / "trials.csv"
    f.write_text("trial,hencky_strain,pressure_bar\n1,-0.03,1\n1," + "1" * 140_000 + ",4\n")
    with pytest.raises(InputError) as exc:
        read_csv(f, ["trial"])
    assert str(exc.value).startswith(f"{f}:3: ") and "131072 characters" in str(exc.value)
    for fit in ("compaction", "viscosity", "thermal", "friction"):
        _refused(["fit", fit, f, "-o", tmp_path / "out"], capsys, tmp_path, f"{f}:3")
    # and a long text cell is cut in the message, not echoed whole
    f.write_text("trial,hencky_strain,pressure_bar\n1,-0.03," + "x" * 100_000 + "\n")
    with pytest.raises(InputError) as exc:
        read_csv(f)
    assert len(str(exc.value)) < 400


# ---------------------------------------------------------------- 2. and 3. output locations
@pytest.fixture
def world(tmp_path, monkeypatch):
    """Inputs of every command, a file to write under, a current folder; every command's work
    replaced by a failure (a refusal must come before it)."""
    import importlib
    compaction, overview, compare, build, export, oned, study = (
        importlib.import_module(f"foamsmc.{m}") for m in (
            "characterization.compaction", "characterization.overview", "compare",
            "foam.build", "foam.export", "oned", "study"))

    def work(*a, **k):
        raise AssertionError("the command started its work before refusing its output")
    for module, name in [(oned, "run"), (compare, "compare"), (build, "build_case"),
                         (export, "export"), (study, "_run_oned"),
                         (overview, "characterization_report"), (compaction, "run")]:
        monkeypatch.setattr(module, name, work)
    shutil.copy(TINY, tmp_path / "c.yaml")
    shutil.copy(CARD, tmp_path / "mycard.yaml")
    shutil.copy(DATA / "compaction_trials.csv", tmp_path / "trials.csv")
    (tmp_path / "run").mkdir()
    (tmp_path / "run" / "timeseries.csv").write_text("t_s,F_kN\n0,1\n1,2\n")
    (tmp_path / "afile").write_text("a user's file\n")
    (tmp_path / "work").mkdir()
    monkeypatch.chdir(tmp_path / "work")
    return tmp_path


def _argv(command: str, out: str, w: Path, case=None, run=None, card=None, trials=None):
    case, run = case or w / "c.yaml", run or w / "run"
    card, trials = card or w / "mycard.yaml", trials or w / "trials.csv"
    return {
        "oned": ["oned", case, "-q", "-o", out, "--overwrite"],
        "compare": ["compare", run, "-q", "-o", out, "--overwrite"],
        "report": ["report", "--data", DATA, "--card", card, "-q", "-o", out, "--overwrite"],
        "build-case": ["build-case", case, "-q", "-o", out, "--overwrite"],
        "study": ["study", case, "--vary", "process.mold_temperature=140 degC,150 degC", "-q",
                  "-o", out],
        "fit": ["fit", "compaction", trials, "-q", "-o", out, "--overwrite"],
        "export": ["export", run, "-q", "-o", out + ".vtu" if out else out, "--overwrite"],
    }[command]


COMMANDS = ["oned", "compare", "report", "build-case", "study", "fit", "export"]


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize("where, expect", [
    ("{w}/afile/x", "is a file"),                       # under a file
    ("/proc/foo", "cannot be written"),                 # writable to os.access as root
    ("", "empty string"),                               # Path('') is '.'
    (".", "current folder"),
    ("..", "current folder or holds it"),
])
def test_output_locations_are_refused_before_any_work(world, capsys, command, where, expect):
    if where == "/proc/foo" and not Path("/proc").is_dir():
        pytest.skip("no /proc")
    if command in ("fit", "export", "study") and where in (".", ".."):
        return         # files added to a folder (a study adds runs/): the current one is fine
    out = where.format(w=world)
    _refused(_argv(command, out, world), capsys, world, expect)
    assert not Path("/proc/foo").exists()


def test_an_unwritable_folder_is_found_by_trying_not_by_asking(tmp_path, monkeypatch):
    """os.access says yes to root for a read-only file system: the check makes a temporary
    entry, and reports its failure."""
    import tempfile

    from foamsmc.outputs import Outputs

    def refuse(*a, **k):
        raise PermissionError(13, "Read-only file system")
    monkeypatch.setattr(tempfile, "mkdtemp", refuse)
    for files in (None, ["a.csv"]):
        with pytest.raises(InputError, match="cannot be written .Read-only file system"):
            Outputs(tmp_path / "out", files=files)
    monkeypatch.undo()
    Outputs(tmp_path / "out")
    assert list(tmp_path.iterdir()) == []                 # the probe is removed


@pytest.mark.parametrize("command", ["oned", "compare", "report", "build-case", "fit", "export"])
def test_an_output_holding_the_commands_own_input_is_refused(world, capsys, command):
    """--overwrite replaced the folder, and with it the case, card or data it was given."""
    proj = world / "proj"
    proj.mkdir()
    (proj / "notes.txt").write_text("notes\n")
    inputs = {"case": proj / "c.yaml", "card": proj / "mycard.yaml",
              "run": proj / "run", "trials": proj / "compaction_fit.txt"}
    shutil.copy(TINY, inputs["case"])
    shutil.copy(CARD, inputs["card"])
    shutil.copytree(world / "run", inputs["run"])
    shutil.copy(DATA / "compaction_trials.csv", inputs["trials"])
    argv = _argv(command, str(proj), world, **inputs)
    if command == "export":                              # the part mesh it maps onto
        (proj / "part.vtu").write_text("mesh\n")
        argv = ["export", world / "run", "--map", proj / "part.vtu", "-o", proj / "part.vtu",
                "--overwrite"]
    _refused(argv, capsys, world, str(proj), "an input of this command")


def test_the_current_folder_and_its_ancestors_are_not_replaced(world, capsys):
    (world / "work" / "c.yaml").write_text(TINY.read_text())
    (world / "work" / "notes.txt").write_text("notes\n")
    for out in (".", "..", str(world), "/"):
        _refused(["oned", "c.yaml", "-q", "-o", out, "--overwrite"], capsys, world,
                 "current folder")
    # post renews DIR/results as a whole: not from inside it
    import importlib
    post = importlib.import_module("foamsmc.foam.post")
    (world / "case" / "results").mkdir(parents=True)
    os.chdir(world / "case" / "results")
    with pytest.MonkeyPatch.context() as m:
        m.setattr(post, "post_case", lambda *a, **k: pytest.fail("post ran"))
        _refused(["post", "..", "--no-oned"], capsys, world, "current folder")
    # from a folder above the run, post goes ahead
    os.chdir(world)
    (world / "case" / "results" / "summary.txt").write_text("summary\n")
    with pytest.MonkeyPatch.context() as m:
        m.setattr(post, "post_case", lambda d, oned=None: Path(d) / "results")
        assert main(["post", "case", "--no-oned"]) == 0


def test_export_checks_its_file_before_reading_the_run(world, capsys):
    (world / "ex").mkdir()
    (world / "ex" / "x.vtu").write_text("exported before\n")
    for out, expect in [("x.txt", "a vtu file ends in .vtu"),
                        (f"{world}/ex/x.vtu", "holds x.vtu already"),
                        (f"{world}/afile/x.vtu", "is a file")]:
        _refused(["export", world / "run", "-o", out], capsys, world, expect, "-o/--output")
    _refused(["export", world / "run", "--format", "abaqus", "-o", f"{world}/ex/x.vtu"], capsys,
             world, "ends in .inp")


def test_study_checks_its_folders_before_the_first_run(world, capsys):
    from foamsmc.study import variants
    _refused(["study", world / "c.yaml", "--vary", "process.mold_temperature=140 degC",
              "-o", world / "afile" / "s"], capsys, world, "is a file")
    # a run's folder that is a file: refused before the first run (the work would fail)
    s = world / "s" / "runs"
    s.mkdir(parents=True)
    (s / "mold_temperature-150degC").write_text("x")
    _refused(["study", world / "c.yaml", "--vary", "process.mold_temperature=140 degC,150 degC",
              "-o", world / "s"], capsys, world, "mold_temperature-150degC", "is a file")
    assert len(variants(["a=1,2,3", "b=1,2,3"])) == 9


# ---------------------------------------------------------------- 4. bounds of options
def test_counting_options_are_bounded_and_say_so_in_their_help(tmp_path, capsys):
    from foamsmc import cli, study
    from foamsmc.characterization import compaction
    assert (cli.MAX_LEVELS, cli.COMPACTION_EXTRAPOLATION) == (compaction.MAX_LEVELS,
                                                             compaction.EXTRAPOLATION)
    out = tmp_path / "out"
    _refused(["fit", "compaction", DATA / "compaction_trials.csv", "--levels", "100000000",
              "-o", out], capsys, tmp_path, "--levels", "at least 2 and at most 1000")
    _refused(["fit", "compaction", DATA / "compaction_trials.csv", "--levels", "9" * 5000,
              "-o", out], capsys, tmp_path, "--levels")
    _refused(["run", tmp_path, "--np", "100000"], capsys, tmp_path, "--np", "at most 1024")
    with pytest.raises(InputError, match=r"--vary.*40 x 40 = 1600 combinations.*at most 1000"):
        study.variants([f"a={','.join(map(str, range(40)))}",
                        f"b={','.join(map(str, range(40)))}"])
    with pytest.raises(InputError, match="--levels"):
        compaction.fit(compaction.read(DATA / "compaction_trials.csv"), levels=10**8)
    helps = {a.dest: a.help for a in _subparser("fit", "compaction")._actions}
    assert "2 to 1000" in helps["levels"] and "1.2 times" in helps["p_max"]
    assert "1 to 1024" in {a.dest: a.help for a in _subparser("run")._actions}["np"]
    assert "at most 1000 runs" in {a.dest: a.help for a in _subparser("study")._actions}["vary"]


def _subparser(*names):
    import argparse
    p = build_parser()
    for n in names:
        p = next(a for a in p._actions if isinstance(a, argparse._SubParsersAction)).choices[n]
    return p


# ---------------------------------------------------------------- 5. fits that cannot be determined
VISCOSITY_HEADER = "temperature_C,specimen,shear_rate_1_per_s,viscosity_kPa_s\n"


def test_viscosity_needs_shear_rates_per_temperature_and_temperatures(tmp_path, capsys):
    out = tmp_path / "out"
    one = tmp_path / "one.csv"
    one.write_text(VISCOSITY_HEADER + "20,1,50,13.2\n")
    _refused(["fit", "viscosity", one, "-o", out], capsys, tmp_path, str(one),
             "1 shear rate(s)", "nothing was written")
    lines = (DATA / "viscosity_paste_measured.csv").read_text().splitlines()
    rows = [r for r in lines if r[:1].isdigit()]
    only20 = tmp_path / "only20.csv"
    only20.write_text(VISCOSITY_HEADER + "\n".join(r for r in rows if r.startswith("20,")) + "\n")
    _refused(["fit", "viscosity", only20, "-o", out], capsys, tmp_path, str(only20),
             "1 temperature(s)", "T_star, alpha1 and alpha2")
    cold = tmp_path / "cold.csv"
    cold.write_text(VISCOSITY_HEADER + "\n".join(rows) + "\n-300,1,50,13.2\n")
    _refused(["fit", "viscosity", cold, "-o", out], capsys, tmp_path,
             f"{cold}:{len(rows) + 2}: column 'temperature_C'", "absolute zero")
    # report --data runs the same fit: refused the same way, nothing written
    data = tmp_path / "data"
    shutil.copytree(DATA, data)
    shutil.copy(one, data / "viscosity_paste_measured.csv")
    _refused(["report", "--data", data, "-o", out, "-q"], capsys, tmp_path, "1 shear rate(s)")


def test_viscosity_without_temperature_dependence_is_not_a_wlf_fit():
    """Three temperatures with one curve: alpha1 runs to 0 and T*, alpha2 are anything."""
    from foamsmc.characterization import viscosity
    from foamsmc.materials.viscosity import cross_wlf
    T = np.repeat([293.15, 313.15, 353.15], 12)
    g = np.tile(np.geomspace(0.5, 50, 12), 3)
    with pytest.raises(InputError, match="edge of its search range, alpha1"):
        viscosity.fit(T, g, cross_wlf(g, 313.15, 50e3, 0.1, 0.45, 310.0, 9.0, 120.0))


def test_compaction_refuses_one_trial_and_extrapolation(tmp_path, capsys):
    out = tmp_path / "out"
    two = tmp_path / "two.csv"
    two.write_text("trial,hencky_strain,pressure_bar\n1,-0.03,1\n1,-0.06,4\n")
    _refused(["fit", "compaction", two, "-o", out], capsys, tmp_path, str(two), "1 trial(s)")
    two.write_text("trial,hencky_strain,pressure_bar\n1,-0.03,1\n1,-0.06,4\n"
                   "2,-0.031,1\n2,-0.062,4\n")
    _refused(["fit", "compaction", two, "-o", out], capsys, tmp_path, "trial 1 reaches 4 bar",
             "--p-max at most 4.8 bar")
    trials = DATA / "compaction_trials.csv"
    _refused(["fit", "compaction", trials, "--p-max", "1e6 bar", "-o", out], capsys, tmp_path,
             "trial 3 reaches 121.71 bar", "at most 146.1 bar")
    # within the factor: done, and the report says which trials were extrapolated
    code, _ = _run(["fit", "compaction", trials, "--p-max", "140 bar", "-o", out], capsys)
    assert code == 0
    assert "trial 3: 121.71 bar" in (out / "compaction_fit.txt").read_text()


def test_friction_needs_a_span_of_slip_speeds_and_a_card_range_fit(tmp_path, capsys):
    from foamsmc.characterization import friction
    out = tmp_path / "out"
    flat = tmp_path / "flat.csv"
    flat.write_text("time_s,gap_mm,p_32mm_bar,p_146mm_bar\n"
                    + "".join(f"{i},{4.5 - 0.0001 * i:.4f},30,20\n" for i in range(50)))
    _refused(["fit", "friction", flat, "-o", out], capsys, tmp_path, str(flat),
             "a factor of 1:", "spanning a factor of 2")
    steep = tmp_path / "steep.csv"                   # m = 2.5: outside the card's (0, 2]
    friction.write_csv(steep, *friction.synthesize(3e6, 2.5, 1e-3))
    _refused(["fit", "friction", steep, "-o", out], capsys, tmp_path, str(steep),
             "friction.m = 2.5", "a material card refuses")


def _stack(path: Path, **kw) -> Path:
    from foamsmc.characterization import thermal
    t = np.arange(0.0, 301.0, 10.0)
    thermal.write_csv(path, t, thermal.PAPER_SENSORS[:8], thermal.synthesize(t, **kw))
    return path


def test_thermal_refuses_degenerate_data_and_options_naming_them(tmp_path, capsys):
    from foamsmc.characterization import thermal
    out = tmp_path / "out"
    flat = tmp_path / "flat.csv"
    flat.write_text("time_s,T_0mm_C,T_1.1mm_C,T_2.2mm_C\n"
                    + "".join(f"{10 * i},24,24,24\n" for i in range(30)))
    _refused(["fit", "thermal", flat, "-o", out], capsys, tmp_path, str(flat),
             "change by at most 0 K")
    good = _stack(tmp_path / "good.csv", noise=0.005)
    cold = tmp_path / "cold.csv"
    rows = good.read_text().splitlines()
    rows[2] = "10,-400" + rows[2][rows[2].index(",", 3):]
    cold.write_text("\n".join(rows) + "\n")
    _refused(["fit", "thermal", cold, "-o", out], capsys, tmp_path,
             f"{cold}:3: column 'T_0mm_C'", "absolute zero")
    for option, value, expect in [
            ("--mold-temperature", "24 degC", "within 5 K of the initial temperature"),
            ("--specific-heat", "1e30 J/(kg K)", "thermal.specific_heat"),
            ("--density", "0 kg/m^3", "greater than 0"),
            ("--height", "1 km", "geometry.stack_height"),
            ("--initial-temperature", "900 degC", "process.initial_temperature")]:
        _refused(["fit", "thermal", good, option, value, "-o", out], capsys, tmp_path,
                 f"key '{option}'", expect)
    # contact so good that the gap conductance is anything: not determined
    _refused(["fit", "thermal", _stack(tmp_path / "k.csv", k=1e7, noise=0.01), "-o", out],
             capsys, tmp_path, "do not determine")
    with pytest.raises(InputError, match="within 5 K"):      # the API refuses it too
        thermal.fit(np.arange(5.0), [0.0], np.full((5, 1), 300.0), TM=300.0, T0=300.0)


# ---------------------------------------------------------------- 6. options by their names
@pytest.mark.parametrize("argv, option", [
    (["thermal", "{good}", "--mold-temperature", "-300 degC"], "--mold-temperature"),
    (["thermal", "{good}", "--height", "5 bar"], "--height"),
    (["friction", "{good}", "--min-drop", "-5 bar"], "--min-drop"),
    (["friction", "{good}", "--min-drop", "5 mm"], "--min-drop"),
    (["friction", "{good}", "--p-covered", "5 mm"], "--p-covered"),
    (["friction", "{good}", "--v0", "0 mm/s"], "--v0"),
])
def test_messages_name_the_option_typed(tmp_path, capsys, argv, option):
    good = _stack(tmp_path / "good.csv", noise=0.005)
    err = _refused(["fit", *[a.format(good=good) for a in argv], "-o", tmp_path / "out"],
                   capsys, tmp_path, f"key '{option}'")
    for internal in ("'TM'", "'H'", "'dp_min'", "'p_covered'", "'v0'"):
        assert internal not in err


# ---------------------------------------------------------------- 6. study and compare folders
STUDY_VARY = ["--vary", "geometry.tool_length=200 mm,210 mm"]


def test_study_refuses_a_folder_it_did_not_write(world, capsys):
    """A study folder that exists, is not empty and has no .foamsmc-results marker is the
    user's: refused, not written into (its study.csv was replaced)."""
    out = world / "out"
    out.mkdir()
    (out / "study.csv").write_text("my own table\n")
    _refused(["study", world / "c.yaml", "-o", out, "-q", *STUDY_VARY], capsys, world,
             str(out), "-o/--output", ".foamsmc-results", "study.csv")
    assert (out / "study.csv").read_text() == "my own table\n"


def test_study_refuses_a_run_folder_that_is_not_a_finished_run(world, capsys):
    """A run's folder holding a user's file is named and refused, not replaced (it was
    deleted); so is a marked study whose run folder is not foamsmc's."""
    run = world / "out" / "runs" / "tool_length-200mm"
    run.mkdir(parents=True)
    (run / "mythesis.tex").write_text("chapter 1\n")
    _refused(["study", world / "c.yaml", "-o", world / "out", "-q", *STUDY_VARY], capsys, world,
             str(run), "mythesis.tex", "not a finished run")
    (world / "out" / ".foamsmc-results").write_text("a study\n")
    _refused(["study", world / "c.yaml", "-o", world / "out", "-q", *STUDY_VARY], capsys, world,
             str(run), "mythesis.tex")
    assert (run / "mythesis.tex").read_text() == "chapter 1\n"


def test_study_refuses_a_run_of_other_settings_than_the_case_gives(world, capsys):
    """A finished run whose stored case.yaml differs from the case (edited since) is not kept
    silently: refused, naming the run and the key."""
    from foamsmc.config.case import load_case, write_case
    out = world / "out"
    out.mkdir()
    (out / ".foamsmc-results").write_text("a study\n")
    for length, temp in (("200", "140 degC"), ("210", None)):
        run = out / "runs" / f"tool_length-{length}mm"
        run.mkdir(parents=True)
        (run / ".foamsmc-results").write_text("results\n")
        (run / "timeseries.csv").write_text("t_s,F_kN\n0,1\n1,2\n")
        sets = [f"geometry.tool_length={length} mm"]
        write_case(load_case(world / "c.yaml", sets + ([f"process.mold_temperature={temp}"]
                                                       if temp else [])), run / "case.yaml")
    err = _refused(["study", world / "c.yaml", "-o", out, "-q", *STUDY_VARY], capsys, world,
                   "tool_length-200mm", "process.mold_temperature", "other settings")
    assert "tool_length-210mm" not in err


def test_a_key_given_to_vary_twice_is_named(world, capsys):
    _refused(["study", world / "c.yaml", "-o", world / "out", "-q", *STUDY_VARY,
              "--vary", "geometry.tool_length=220 mm,230 mm"], capsys, world,
             "--vary", "'geometry.tool_length' is given to --vary twice")


def test_compare_refuses_set_without_case(world, capsys):
    _refused(["compare", world / "run", "-o", world / "out", "-q",
              "--set", "press.max_force=.inf"], capsys, world, "--set", "needs --case")
