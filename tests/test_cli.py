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
    if name not in ("material show", "run", "post"):        # post renews DIR/results itself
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
