"""Bad input is refused the same way everywhere: exit code 2, a message that starts with the
file and names the key or line and what was expected, no traceback, nothing written.

The property tests draw bad values into every leaf of a valid case and card (hypothesis;
HYPOTHESIS_PROFILE=long runs many more examples locally), the regression tests below them
check one family each.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings, strategies as st

from foamsmc.cli import main
from foamsmc.config.case import load_case
from foamsmc.config.material import card_path
from foamsmc.errors import InputError

ROOT = Path(__file__).resolve().parent.parent
CASE = ROOT / "cases" / "press_rheometer_75.yaml"

settings.register_profile("ci", max_examples=60, deadline=None,
                          suppress_health_check=[HealthCheck.function_scoped_fixture])
settings.register_profile("long", max_examples=2000, deadline=None,
                          suppress_health_check=[HealthCheck.function_scoped_fixture])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


def _leaves(data, loc=()):
    """Every leaf of a YAML document as (path, value)."""
    if isinstance(data, dict):
        for k, v in data.items():
            yield from _leaves(v, loc + (k,))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            yield from _leaves(v, loc + (i,))
    else:
        yield loc, data


def _document(path: Path) -> dict:
    """The case with its card spliced in, so that every card key is a leaf too."""
    data = yaml.safe_load(path.read_text())
    data["material"] = yaml.safe_load(card_path(data["material"]).read_text())
    return data


CASE_DATA = _document(CASE)
LEAVES = [loc for loc, v in _leaves(CASE_DATA) if not isinstance(v, bool)]

#: Values no key of a case or card accepts where a number or quantity is expected.
NON_FINITE = [float("inf"), float("-inf"), float("nan"), "inf bar", "nan mm", "-inf kN",
              "1e999 mm", "inf", ".nan"]


def _set(data: dict, loc: tuple, value):
    node = data
    for p in loc[:-1]:
        node = node[p]
    node[loc[-1]] = value


def _write(tmp_path: Path, data: dict) -> Path:
    f = tmp_path / "case.yaml"
    f.write_text(yaml.safe_dump(data, sort_keys=False))
    return f


@given(loc=st.sampled_from(LEAVES), bad=st.sampled_from(NON_FINITE))
def test_a_non_finite_value_anywhere_is_refused_naming_its_key(tmp_path, loc, bad):
    data = yaml.safe_load(yaml.safe_dump(CASE_DATA))
    value = dict(_leaves(data))[loc]
    if isinstance(value, str) and not re.match(r"\s*[-+.\d]", value):
        return                                    # a word (a name, a closure): not a number
    _set(data, loc, bad)
    f = _write(tmp_path, data)
    with pytest.raises(InputError) as exc:
        load_case(f)
    msg = str(exc.value)
    assert msg.startswith(str(f))
    assert ".".join(map(str, loc)) in msg, msg


@given(loc=st.sampled_from(LEAVES),
       bad=st.one_of(st.text(max_size=12), st.integers(-10**30, 10**30),
                     st.floats(allow_nan=True, allow_infinity=True), st.none(),
                     st.lists(st.integers(), max_size=3), st.sampled_from(
                         ["-300 degC", "0 K", "-1 K", "12 parsec", "1 bar bar", "mm", "1e400"])))
def test_any_value_anywhere_is_accepted_or_refused_cleanly(tmp_path, loc, bad):
    """Whatever a leaf holds, validation either accepts it or raises an InputError that
    starts with the file: never another exception (the CLI would show a traceback)."""
    data = yaml.safe_load(yaml.safe_dump(CASE_DATA))
    _set(data, loc, bad)
    f = _write(tmp_path, data)
    try:
        case = load_case(f)
    except InputError as exc:
        assert str(exc).startswith(str(f))
        return
    import math
    for l, v in _leaves(data):                   # what was accepted is finite
        if isinstance(v, float):
            assert math.isfinite(v), (l, v)
    assert case.process.mold_temperature > 0 and case.process.initial_temperature > 0


@pytest.mark.parametrize("text, expect", [
    ("name: a\nname: b\n", "key 'name' given twice (first on line 1)"),
    ("name: a\ngeometry:\n  tool_length: 1 m\n  tool_length: 2 m\n", "given twice"),
    (b"name: \xff\xfe\n", "not UTF-8"),
    ("name: a\nx: .inf\n", "not a finite number"),
    ("name: a\nx: [1, .nan]\n", "key 'x.1'"),
])
def test_yaml_families(tmp_path, capsys, text, expect):
    f = tmp_path / "case.yaml"
    f.write_bytes(text if isinstance(text, bytes) else text.encode())
    out = tmp_path / "out"
    for cmd in (["build-case", str(f), "-o", str(out)], ["oned", str(f), "-o", str(out)]):
        assert main(cmd) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"foamsmc: error: {f}") and expect in err, err
        assert "Traceback" not in err
    assert not out.exists()


def test_a_byte_order_mark_is_read_as_utf8(tmp_path):
    f = tmp_path / "case.yaml"
    f.write_bytes(b"\xef\xbb\xbf" + CASE.read_bytes())
    assert load_case(f).name == "press_rheometer_75"


@pytest.mark.parametrize("value, expect", [
    ("-300 degC", "absolute zero"), ("0 K", "absolute zero"), ("inf degC", "not a finite")])
def test_temperatures_at_or_below_absolute_zero(value, expect):
    for key in ("process.mold_temperature", "material.viscosity.T_star"):
        with pytest.raises(InputError, match=expect) as exc:
            load_case(CASE, [f"{key}={value}"])
        assert key in str(exc.value)


@pytest.mark.parametrize("item, expect", [
    ("geometry.tool_length=1 km", "1e[+]06 mm is not a plausible value: expected from 1 mm to 1e[+]04 mm"),
    ("geometry.stack_height=45 cm", "expected from 0.1 mm to 200 mm"),
    ("process.mold_temperature=1450 degC", "expected from -100 degC to 400 degC"),
    ("process.initial_temperature=-200 degC", "expected from -100 degC to 400 degC"),
    ("press.max_force=4400 MN", "at most 1e[+]06 kN"),
    ("press.profile=[[10 mm, -1 m/s], [0 mm, -2 m/s]]", "press.profile.1.1.*at least -1000 mm/s"),
    ("output.end_after_switch=8 h", "at most 3600 s"),
    ("material.density=1.9 kg/m^3", "from 100 kg/m"),
    ("material.fibers.length=25 m", "expected from 0.1 mm to 1000 mm"),
])
def test_implausible_magnitudes_are_refused_with_the_range(item, expect):
    with pytest.raises(InputError, match=expect) as exc:
        load_case(CASE, [item])
    assert item.split("=")[0].split(".")[0] in str(exc.value)


@pytest.mark.parametrize("item, expect", [
    ("geometry.sensors.P1=[32 mm, 300 mm]", "P1 at y = 300 mm lies beside the tool"),
    ("geometry.sensors.P1=[32 mm, -226 mm]", "P1 at y = -226 mm lies beside the tool"),
    ("geometry.sensors.P9=900 mm", "P9 at x = 900 mm lies beyond the tool"),
])
def test_sensors_beside_or_beyond_the_tool(item, expect):
    with pytest.raises(InputError, match=expect):
        load_case(CASE, [item])
    assert load_case(CASE, ["geometry.sensors.P1=[32 mm, 225 mm]"]).geometry.sensors["P1"].y == 0.225


@pytest.mark.parametrize("item, expect", [
    ("press.profile.7.0=1 mm", "needs an index 0 ... 1"),
    ("press.profile.x=1 mm", "needs an index 0 ... 1"),
    ("press.max_force.0=1 kN", "holds a value"),
    ("geometry.0=1", "is not a list"),
    ("press.max_force=.inf", "not a finite number"),
])
def test_set_overrides_with_bad_list_indices_or_values(item, expect):
    with pytest.raises(InputError, match=expect) as exc:
        load_case(CASE, [item])
    assert str(exc.value).startswith(str(CASE))


# ---------------------------------------------------------------- output locations
def test_results_are_not_overwritten_unasked_and_the_folder_is_checked_first(tmp_path, capsys):
    from foamsmc.outputs import MARK
    out = tmp_path / "oned"
    out.mkdir()
    (out / "timeseries.csv").write_text("kept\n")
    args = ["oned", str(ROOT / "tests" / "cases" / "tiny_strip.yaml"), "-q", "-o", str(out)]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert str(out) in err and "--overwrite" in err
    # a folder foamsmc did not write is not replaced, even when asked
    assert main(args + ["--overwrite"]) == 2
    assert "did not write" in capsys.readouterr().err
    (out / MARK).write_text("results written by foamsmc\n")      # foamsmc's results
    assert main(args) == 2
    err = capsys.readouterr().err
    assert str(out) in err and "--overwrite" in err
    assert (out / "timeseries.csv").read_text() == "kept\n"
    # under a file: refused before the solve (no time is spent, nothing is made)
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(args[:-1] + [str(blocker / "sub")]) == 2
    assert "is a file" in capsys.readouterr().err
    # asked: replaced as a whole, nothing of the old left, no temporary folder left behind
    assert main(args + ["--overwrite"]) == 0
    assert (out / "timeseries.csv").read_text() != "kept\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file", "oned"]


def test_a_failing_command_leaves_the_old_results_and_no_partial_ones(tmp_path, monkeypatch):
    from foamsmc.oned import output
    from foamsmc.outputs import MARK
    out = tmp_path / "oned"
    out.mkdir()
    (out / MARK).write_text("results written by foamsmc\n")
    (out / "summary.txt").write_text("old\n")

    def broken(result, outdir, wall=None):
        (Path(outdir) / "timeseries.csv").write_text("half")
        raise OSError("disk full")

    monkeypatch.setattr(output, "write", broken)
    with pytest.raises(OSError):
        main(["oned", str(ROOT / "tests" / "cases" / "tiny_strip.yaml"), "-q", "-o", str(out),
              "--overwrite"])
    assert sorted(p.name for p in out.iterdir()) == sorted([MARK, "summary.txt"])
    assert (out / "summary.txt").read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["oned"]


def test_fits_keep_an_existing_card_fragment(tmp_path, capsys, data_dir):
    (tmp_path / "viscosity_fit.yaml").write_text("good: card\n")
    args = ["fit", "viscosity", str(data_dir / "viscosity_paste_measured.csv"), "-o", str(tmp_path)]
    if not (data_dir / "viscosity_paste_measured.csv").is_file():
        pytest.skip("no viscosity data")
    assert main(args) == 2
    assert "viscosity_fit.yaml" in capsys.readouterr().err
    assert (tmp_path / "viscosity_fit.yaml").read_text() == "good: card\n"


def test_compare_refuses_labels_that_do_not_match_the_runs(tmp_path, capsys):
    run = tmp_path / "run"
    run.mkdir()
    (run / "timeseries.csv").write_text("t,F\n0,1\n1,2\n")
    out = tmp_path / "cmp"
    assert main(["compare", str(run), str(run), "--label", "a", "-o", str(out)]) == 2
    assert "--label" in capsys.readouterr().err
    assert not out.exists()


# ---------------------------------------------------------------- runs
def _fake_case(d: Path, allrun: str) -> Path:
    """A case folder whose Allrun is ``allrun`` (bash): the run's control without OpenFOAM."""
    from foamsmc.foam.build import decompose_par_dict
    (d / "system").mkdir(parents=True)
    (d / "constant").mkdir()
    (d / "system" / "controlDict").write_text("application smcFoam;\nendTime 1;\n")
    (d / "system" / "decomposeParDict").write_text(decompose_par_dict(2))
    (d / "constant" / "pressProperties").write_text("endAfterSwitch 1;\n")
    (d / "Allrun").write_text("#!/bin/bash\ncd \"${0%/*}\"\n" + allrun + "\n")
    (d / "Allrun").chmod(0o755)
    return d


def test_a_failed_resume_leaves_the_decomposition_as_it_was(tmp_path):
    from foamsmc.foam.run import LOCK, FoamRunError, run_case
    d = _fake_case(tmp_path / "case", 'echo "FAILED: mpirun (log: log.smcFoam)" >&2; exit 1')
    before = (d / "system" / "decomposeParDict").read_text()
    with pytest.raises(FoamRunError, match="mpirun failed"):
        run_case(d, np=3, resume=True, progress=False)
    assert (d / "system" / "decomposeParDict").read_text() == before
    assert not (d / LOCK).exists()


def test_one_run_per_case_and_a_stale_lock_is_taken_over(tmp_path, capsys):
    import subprocess
    import sys

    from foamsmc.foam.run import LOCK, run_case
    d = _fake_case(tmp_path / "case", "exit 0")
    (d / LOCK).write_text(f"{os.getpid()}\n")               # a live process holds it
    with pytest.raises(InputError, match="a run of this case is going on"):
        run_case(d, resume=True, progress=False)
    gone = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True).stdout.strip()
    (d / LOCK).write_text(gone + "\n")                        # its process has ended
    run_case(d, resume=True, progress=False)
    assert "stale" in capsys.readouterr().err
    assert not (d / LOCK).exists()


@pytest.mark.parametrize("signame", ["SIGTERM", "SIGINT"])
def test_a_signal_stops_the_whole_run(tmp_path, signame):
    """foamsmc run stopped by a signal stops Allrun and what it started (here a sleep standing
    for mpirun and the solver), releases the lock, keeps the case and exits with 130."""
    import signal
    import subprocess
    import sys
    import time

    from foamsmc.foam.run import LOCK
    d = _fake_case(tmp_path / "case", "sleep 60 & echo $! > child.pid; wait")
    (d / "case.yaml").write_text("name: fake\n")
    # (SIGINT as a terminal delivers it: a test run in the background inherits it ignored)
    proc = subprocess.Popen([sys.executable, "-m", "foamsmc.cli", "run", str(d), "--resume",
                             "-q"], stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    for _ in range(100):
        if (d / "child.pid").is_file() and (d / "child.pid").read_text().strip():
            break
        time.sleep(0.1)
    child = int((d / "child.pid").read_text())
    proc.send_signal(getattr(signal, signame))
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err
    assert "stopped by " + signame in err and "--resume" in err
    for _ in range(50):                   # gone, or a zombie its new parent has not reaped
        try:
            state = Path(f"/proc/{child}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except FileNotFoundError:
            break
        if state == "Z":
            break
        time.sleep(0.1)
    else:
        pytest.fail(f"process {child} (state {state}) outlived the run")
    assert not (d / LOCK).exists()


def test_run_state_tells_finished_unfinished_and_decomposed_runs(tmp_path):
    from foamsmc.foam.run import run_state
    d = _fake_case(tmp_path / "case", "exit 0")
    for t in ("0", "0.5"):
        (d / t).mkdir()
    assert not run_state(d).finished and "unfinished" in run_state(d).warnings()[0]
    (d / "log.smcFoam").write_text("Time = 0.5\n\nEnd\n\nFinalising parallel run\n")
    assert run_state(d).finished and run_state(d).warnings() == []
    (d / "processor0" / "0.75").mkdir(parents=True)
    state = run_state(d)
    assert (state.latest, state.latest_decomposed) == (0.5, 0.75)
    assert "only in processor*/" in state.warnings()[0]


# ---------------------------------------------------------------- CSV tables
@pytest.mark.parametrize("content, expect", [
    (b"a,b\n1,2\n3,\xff\n", "not UTF-8"),
    (b"a,b\n1,2\n3,nan\n", "line 3"),
    (b"a,b\n1,inf\n", "expected a finite number"),
    (b"a,b\n1,2,3\n", "expected 2 values"),
])
def test_csv_tables_refuse_what_no_fit_can_use(tmp_path, content, expect):
    from foamsmc.tables import read_csv
    f = tmp_path / "t.csv"
    f.write_bytes(content)
    with pytest.raises(InputError) as exc:
        read_csv(f, ["a", "b"])
    assert str(exc.value).startswith(str(f)) and expect in str(exc.value).replace(":3", " line 3")


def test_csv_tables_accept_a_byte_order_mark(tmp_path):
    from foamsmc.tables import read_csv
    f = tmp_path / "t.csv"
    f.write_bytes(b"\xef\xbb\xbfa,b\n1,2\n")
    assert read_csv(f, ["a", "b"])["a"].tolist() == [1.0]


def _exit_code(argv) -> int:
    """main's exit code, also for argparse's refusals (SystemExit)."""
    try:
        return main(argv)
    except SystemExit as exc:
        return int(exc.code)


@pytest.mark.parametrize("args, expect", [
    (["compaction", "{data}/compaction_trials.csv", "--levels", "0"], "at least 2"),
    (["compaction", "{data}/compaction_trials.csv", "--p-max", "0 bar"], "positive pressure"),
    (["compaction", "{one}"], "not monotonic"),
    (["friction", "{data}/compaction_trials.csv", "--v0", "0 mm/s"], "reference velocity"),
])
def test_fits_refuse_degenerate_options_and_data(tmp_path, capsys, data_dir, args, expect):
    one = tmp_path / "one.csv"
    one.write_text("trial,hencky_strain,pressure_bar\n1,0,0\n1,-0.1,10\n")
    out = tmp_path / "out"
    argv = ["fit", *[a.format(data=data_dir, one=one) for a in args], "-o", str(out)]
    assert _exit_code(argv) == 2
    err = capsys.readouterr().err
    assert expect in err and "Traceback" not in err
    assert not out.exists()


def test_overwrite_replaces_only_a_results_folder(tmp_path, capsys):
    """--overwrite replaces what foamsmc wrote as a whole, never a folder with other things in
    it (`-o .` in a project folder would have lost everything in it)."""
    run = tmp_path / "run"
    run.mkdir()
    (run / "timeseries.csv").write_text("t_s,F_kN\n0,1\n1,2\n")
    home = tmp_path / "home"
    (home / "my_project").mkdir(parents=True)
    assert main(["compare", str(run), "-o", str(home), "--overwrite"]) == 2
    assert "did not write" in capsys.readouterr().err and (home / "my_project").is_dir()
    out = tmp_path / "cmp"
    assert main(["compare", str(run), "-o", str(out)]) == 0
    assert main(["compare", str(run), "-o", str(out), "--overwrite"]) == 0     # its own: replaced
    assert (out / "compare.csv").is_file()


# ---------------------------------------------------------------- output handling, as a family
_ENTRY = st.sampled_from(["file", "folder", "marked folder", "folder with a folder"])


def _make(path: Path, kind: str) -> None:
    from foamsmc.outputs import MARK
    if kind == "file":
        path.write_text("a user's file\n")
        return
    path.mkdir()
    (path / "old.csv").write_text("old\n")
    if kind == "marked folder":
        (path / MARK).write_text("x\n")
    if kind == "folder with a folder":
        (path / "cad").mkdir()
        (path / "cad" / "part.step").write_text("geometry\n")


def _tree(root: Path) -> dict:
    return {p.relative_to(root).as_posix(): (p.read_bytes() if p.is_file() else None)
            for p in sorted(root.rglob("*"))}


@given(target=st.sampled_from(["absent", "file", "under a file", "empty folder", "folder",
                               "marked folder", "folder with a folder"]),
       siblings=st.lists(st.sampled_from(["notes.txt", ".out.old", ".out.x.part", "out2"]),
                         unique=True, max_size=3),
       shared=st.booleans(), overwrite=st.booleans(), fail=st.booleans())
@settings(max_examples=int(os.environ.get("OUTPUT_EXAMPLES", 120)))
def test_output_handling_never_loses_what_it_was_not_asked_to_replace(
        tmp_path_factory, target, siblings, shared, overwrite, fail):
    """Every state of the output location (absent, a file, under a file, empty, with results,
    with foamsmc's mark, holding a user's sub-folder; beside other entries, also ones named
    like foamsmc's temporary folders), with and without --overwrite, for a folder a command
    owns and for files in a shared folder, with the write succeeding or failing half-way:
    refused before anything is written, or done; entries beside the target never touched; a
    failed write leaves everything as it was; a replaced folder holds the new results only."""
    from foamsmc.outputs import MARK, Outputs

    root = tmp_path_factory.mktemp("out")
    for name in siblings:
        _make(root / name, "file" if "." in name[1:] else "marked folder")
    out = root / "out"
    if target == "under a file":
        _make(out, "file")
        out = out / "sub"
    elif target == "empty folder":
        out.mkdir()
    elif target != "absent":
        _make(out, target)
    before = _tree(root)
    names = ["result.csv", "result.png"]
    try:
        o = Outputs(out, files=names if shared else None, overwrite=overwrite)
    except InputError as exc:
        assert str(exc).startswith(str(out)) and _tree(root) == before
        assert _refused(target, shared, overwrite), (target, shared, overwrite)
        return
    assert not _refused(target, shared, overwrite), (target, shared, overwrite)
    try:
        with o.writing() as tmp:
            (tmp / "result.csv").write_text("new\n")
            if fail:
                raise RuntimeError("the solve failed half-way")
            (tmp / "result.png").write_text("png\n")
    except RuntimeError:
        assert _tree(root) == before                      # nothing half-written, nothing lost
        return
    after = _tree(root)
    inside = f"{out.relative_to(root).as_posix()}/"
    assert {k: v for k, v in after.items() if not k.startswith(inside) and k != inside[:-1]} \
        == {k: v for k, v in before.items() if not k.startswith(inside) and k != inside[:-1]}
    assert (out / "result.csv").read_text() == "new\n"
    if shared:                                # files in a shared folder: the others stay
        kept = {k: v for k, v in before.items() if k.startswith(inside)
                and k[len(inside):] not in names}
        assert all(after.get(k) == v for k, v in kept.items())
    else:                                     # the folder is the results, and nothing else
        assert sorted(p.name for p in out.iterdir()) == sorted(names + [MARK])


def _refused(target: str, shared: bool, overwrite: bool) -> bool:
    """What the output check must refuse: not a folder; a folder a command owns that holds
    anything, unless --overwrite and foamsmc wrote it (the shared folder's existing files here
    are never the command's own names)."""
    if target in ("file", "under a file"):
        return True
    if shared or target in ("absent", "empty folder"):
        return False
    return not overwrite or target != "marked folder"


def test_compare_refuses_a_timeseries_whose_time_goes_back(tmp_path, capsys):
    f = tmp_path / "timeseries.csv"
    f.write_text("t_s,F_kN\n0.0,1\n0.1,2\n0.1,3\n0.2,4\n")
    assert main(["compare", str(f), "-o", str(tmp_path / "c")]) == 2
    err = capsys.readouterr().err
    assert f"{f}:4" in err and "the time does not increase" in err
    assert not (tmp_path / "c").exists()
