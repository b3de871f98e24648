"""The command line as a whole: every option has its help, every command that writes has
-o/--overwrite (or its own output rule) and -q, and each --set example is valid for its
command."""

import argparse
import re

import pytest

from foamsmc.cli import build_parser, main
from foamsmc.config.case import load_case
from foamsmc.config.material import load_material

CASE = "cases/press_rheometer_75.yaml"


def commands():
    """(name, parser) of every leaf command, e.g. ('fit viscosity', ...)."""
    out = []

    def walk(prefix, parser):
        subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
        if not subs:
            out.append((prefix.strip(), parser))
        for a in subs:
            for name, p in a.choices.items():
                walk(f"{prefix} {name}", p)
    walk("", build_parser())
    return out


@pytest.mark.parametrize("name, parser", commands(), ids=[n for n, _ in commands()])
def test_every_option_has_help_and_the_writers_ask_before_overwriting(name, parser):
    options = {s: a for a in parser._actions for s in a.option_strings}
    for a in parser._actions:
        if not isinstance(a, argparse._HelpAction):
            assert a.help, f"{name}: {a.dest} has no help"
    # post renews DIR/results itself, a study resumes (and only adds runs)
    if name not in ("material show", "run", "post", "study"):
        assert "--overwrite" in options, name
    if name != "material show":
        assert "-q" in options, name
    if "--set" in options:
        example = re.search(r"e\.g\. --set ([^=\s]+)=('[^']*'|\S+)", options["--set"].help)
        key, value = example.group(1), example.group(2).strip("'")
        if name in ("material show", "report"):
            load_material("UPPH-GF-SMC", [f"{key}={value}"])
        else:
            load_case(CASE, [f"{key}={value}"])


def test_quiet_prints_nothing(tmp_path, capsys):
    assert main(["oned", CASE, "-q", "-o", str(tmp_path / "a")]) == 0
    assert main(["compare", str(tmp_path / "a"), "-q", "-o", str(tmp_path / "c")]) == 0
    assert capsys.readouterr().out == ""
    assert main(["compare", str(tmp_path / "a"), "-o", str(tmp_path / "c"), "--overwrite"]) == 0
    assert "wrote" in capsys.readouterr().out


def test_study_runs_every_combination_once_and_resumes(tmp_path, capsys):
    """foamsmc study with the 1D model: 2 x 2 combinations, each its own folder and case (a
    run's peak force is that of the same case run directly), the table with the varied values
    and the runs' metrics; run again with one value more, only the two new runs are solved;
    bad values are refused before any run."""
    import csv

    from foamsmc.oned import run
    out = tmp_path / "study"
    vary = ["--vary", "press.max_force=3000 kN,4400 kN",
            "--vary", "process.mold_temperature=140 degC,150 degC"]
    assert main(["study", CASE, *vary, "-o", str(out), "-q"]) == 0
    rows = list(csv.DictReader(open(out / "study.csv")))
    assert [r["press.max_force"] for r in rows] == ["3000 kN"] * 2 + ["4400 kN"] * 2
    assert [r["process.mold_temperature"] for r in rows] == ["140 degC", "150 degC"] * 2
    assert (out / "study.png").is_file() and len(list((out / "runs").iterdir())) == 4
    # each run is the case with its overrides: its peak force is that of a direct 1D run
    direct = run(load_case(CASE, ["press.max_force=3000 kN",
                                  "process.mold_temperature=150 degC"]), progress=False)
    peak = max(r.F for r in direct.records) / 1e3
    assert float(rows[1]["peak force (kN)"]) == pytest.approx(peak, rel=1e-4)
    stamp = {p.name: (p / "timeseries.csv").stat().st_mtime_ns for p in (out / "runs").iterdir()}
    assert main(["study", CASE, "--vary", "press.max_force=3000 kN,4400 kN,5000 kN",
                 "--vary", "process.mold_temperature=140 degC,150 degC", "-o", str(out)]) == 0
    said = capsys.readouterr().out
    assert said.count("done before, kept") == 4 and len(list((out / "runs").iterdir())) == 6
    assert all((out / "runs" / n / "timeseries.csv").stat().st_mtime_ns == t
               for n, t in stamp.items())
    # bad input before any run
    assert main(["study", CASE, "--vary", "press.max_force", "-o", str(tmp_path / "x")]) == 2
    assert main(["study", CASE, "--vary", "press.max_force=3 kN,-1 kN",
                 "-o", str(tmp_path / "y")]) == 2
    assert not (tmp_path / "x").exists() and not (tmp_path / "y").exists()
